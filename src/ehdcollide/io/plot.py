"""Figures of one collision: velocity, force and deformation histories."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ehdcollide.core.result import Collision  # noqa: E402

#: One colour per model, used by every figure.
MODEL_COLOURS = {"rigid": "0.35", "lat": "tab:blue", "ehd": "tab:red", "wells": "tab:green"}


def _label(c: Collision) -> str:
    extra = f", ck = {c.options['ck']:g}" if "ck" in c.options else ""
    return f"{c.model}{extra}"


def history_figure(c: Collision):
    """Velocity against time, force against ``S/S0``, deformation against time.

    For the ``ehd`` model the film and pressure profiles at maximum flattening
    and near rebound are drawn below (cf. the paper's figure 3).
    """
    if c.profiles is None:
        fig = plt.figure(figsize=(13, 3.8), layout="constrained")
        top = fig
    else:
        from ehdcollide.models.ehd.plots import plot_profiles

        fig = plt.figure(figsize=(13, 9.5), layout="constrained")
        top, bottom = fig.subfigures(2, 1, height_ratios=[1, 1.6])
        plot_profiles(c, bottom)
    axes = top.subplots(1, 3)
    colour = MODEL_COLOURS.get(c.model, "k")
    ax = axes[0]
    ax.plot(c.t, c.v, color=colour, label=_label(c))
    ax.axhline(0.0, color="0.7", lw=0.8)
    ax.set(xlabel=r"$v_0 t / S_0$", ylabel=r"$v / v_0$",
           title=f"St = {c.St:g}, $\\epsilon$ = {c.eps:g}: e = {c.restitution:.4g}")
    ax.legend(frameon=False)
    ax = axes[1]
    ax.plot(c.S, c.force, color=colour)
    ax.axhline(0.0, color="0.7", lw=0.8)
    ax.set(xlabel=r"$S / S_0$", ylabel=r"$F / F_0$", title="force (F > 0 pushes apart)")
    ax = axes[2]
    ax.plot(c.t, c.alpha, color=colour, label=r"$\alpha$")
    ax.plot(c.t, c.film, color=colour, ls="--", label="central film")
    ax.set(xlabel=r"$v_0 t / S_0$", ylabel=r"$\alpha / S_0$, $h(0) / S_0$", title="deformation")
    ax.legend(frameon=False)
    return fig


def save_history_plot(c: Collision, path: str) -> None:
    """Write :func:`history_figure` to ``path`` (format from the extension)."""
    fig = history_figure(c)
    fig.savefig(path, dpi=130)
    plt.close(fig)
