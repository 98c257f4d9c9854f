"""Figures of one collision: velocity, force and deformation histories.

The figures are :class:`matplotlib.figure.Figure` objects, drawn without pyplot:
plotting never changes the backend (or the open figures) of a running session,
and importing this module does not import matplotlib at all. Labels are plain
text (no LaTeX); a collision set up from physical inputs is drawn in SI (µs,
µm, mN, m/s), a dimensionless one in the scales of ``docs/models.md``.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ehdcollide.core.result import Collision

#: One colour per model, used by every figure.
MODEL_COLOURS = {"rigid": "0.35", "lat": "tab:blue", "ehd": "tab:red", "wells": "tab:green"}

#: The file extensions :func:`save_history_plot` (and every ``savefig`` of the
#: package) writes: matplotlib's own writers, Pillow's for the bitmaps. The
#: command checks an output path against this list before it computes.
FORMATS = (".png", ".pdf", ".svg", ".svgz", ".eps", ".ps", ".jpg", ".jpeg", ".tif", ".tiff", ".webp")


def check_format(path, formats=FORMATS, what: str = "path") -> str:
    """The extension of ``path`` (lower case) or a ``ValueError`` naming ``formats``."""
    ext = Path(path).suffix.lower()
    if ext not in formats:
        got = f"'{ext}'" if ext else "no extension"
        raise ValueError(f"{what}: cannot write {got} (formats: {', '.join(f[1:] for f in formats)})")
    return ext


def new_figure(**kwargs) -> Figure:
    """A :class:`~matplotlib.figure.Figure` with its own Agg canvas (no pyplot)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(**kwargs)
    FigureCanvasAgg(fig)
    return fig


def _label(c: Collision) -> str:
    extra = f", ck = {c.options['ck']:g}" if isinstance(c.options.get("ck"), (int, float)) else ""
    return f"{c.model}{extra}"


def _axes_units(c: Collision):
    """Scale factors and labels of the time, length, velocity and force axes."""
    if c.scales is None:
        return (1.0, "v0 t / S0"), (1.0, "/ S0"), (1.0, "v / v0"), (1.0, "F / F0")
    sc = c.scales
    return ((sc.t0 * 1e6, "t (µs)"), (sc.S0 * 1e6, "(µm)"), (sc.v0, "v (m/s)"), (sc.F0 * 1e3, "F (mN)"))


def collision_window(c: Collision, pad: float = 0.05) -> tuple[float, float]:
    """Times ``(t0, t1)`` of the collision: where the force or the deformation
    exceed 0.1 % of their largest values, padded by ``pad`` of the span."""
    t = np.asarray(c.t)
    if t.size < 2:
        return (0.0, 1.0)
    f, a = np.abs(np.asarray(c.force)), np.abs(np.asarray(c.alpha))
    busy = (f > 1e-3 * f.max()) if f.max() > 0 else np.zeros(t.size, bool)
    if a.max() > 0:
        busy |= a > 1e-3 * a.max()
    if not busy.any():
        return float(t[0]), float(t[-1])
    lo, hi = float(t[busy][0]), float(t[busy][-1])
    span = max(hi - lo, 1e-12 * max(1.0, abs(hi)))
    return max(float(t[0]), lo - pad * span), min(float(t[-1]), hi + pad * span)


def history_figure(c: Collision) -> Figure:
    """Velocity against time, force against the separation, deformation against time.

    For the ``ehd`` model the film and pressure profiles at maximum flattening
    and near rebound are drawn below (cf. the paper's figure 3). The time axes
    show the collision (:func:`collision_window`).
    """
    (tk, tlab), (lk, lunit), (vk, vlab), (fk, flab) = _axes_units(c)
    if c.profiles is None or not c.ok:
        fig = new_figure(figsize=(13, 3.8), layout="constrained")
        top = fig
    else:
        from ehdcollide.models.ehd.plots import plot_profiles

        fig = new_figure(figsize=(13, 9.5), layout="constrained")
        top, bottom = fig.subfigures(2, 1, height_ratios=[1, 1.6])
        plot_profiles(c, bottom)
    axes = top.subplots(1, 3)
    colour = MODEL_COLOURS.get(c.model, "k")
    t = np.asarray(c.t) * tk
    window = tuple(w * tk for w in collision_window(c))
    outcome = "failed" if not c.ok else f"e = {c.restitution:.4g}"
    ax = axes[0]
    ax.plot(t, np.asarray(c.v) * vk, color=colour, label=_label(c))
    ax.axhline(0.0, color="0.7", lw=0.8)
    ax.set(xlabel=tlab, ylabel=vlab, title=f"St = {c.St:g}, ε = {c.eps:g}: {outcome}")
    ax.legend(frameon=False)
    ax = axes[1]
    ax.plot(np.asarray(c.S) * lk, np.asarray(c.force) * fk, color=colour)
    ax.axhline(0.0, color="0.7", lw=0.8)
    ax.set(xlabel=f"S {lunit}", ylabel=flab, title="force (F > 0 pushes apart)")
    ax = axes[2]
    ax.plot(t, np.asarray(c.alpha) * lk, color=colour, label="α")
    ax.plot(t, np.asarray(c.film) * lk, color=colour, ls="--", label="central film")
    ax.set(xlabel=tlab, ylabel=f"α, h(0) {lunit}", title="deformation")
    ax.legend(frameon=False)
    if t.size > 1 and window[1] > window[0]:
        for ax in (axes[0], axes[2]):
            ax.set_xlim(*window)
    return fig


def save_history_plot(c: Collision, path) -> None:
    """Write :func:`history_figure` to ``path`` (format from the extension, one of :data:`FORMATS`)."""
    check_format(path, FORMATS)
    history_figure(c).savefig(path, dpi=130)
