"""The map plot: restitution over the (St, eps) plane, the stick/rebound boundary, eq. (30).

Drawn on a :class:`matplotlib.figure.Figure` (no pyplot): the backend of a
running session is never touched.
"""

from __future__ import annotations

import math

import numpy as np

from ehdcollide.core.result import REBOUND_THRESHOLD
from ehdcollide.studies.paths import check_plot_path


def map_figure(ds):
    """A :class:`~matplotlib.figure.Figure` of the map ``ds`` (log axes).

    The restitution (colour), the stick/rebound boundary (``e =
    REBOUND_THRESHOLD``, interpolated in ``log e``), the escape boundary where
    it is determined, failed points (red x) and eq. (30) dashed.
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    St, eps = ds["St"].values, ds["eps"].values
    e = ds["restitution"].values
    fig = Figure(figsize=(7, 5.2), layout="constrained")
    ax = fig.add_subplot()
    if St.size > 1 and eps.size > 1:
        top = float(np.nanmax(e)) if np.isfinite(e).any() else 1.0
        m = ax.pcolormesh(eps, St, np.ma.masked_invalid(e), shading="nearest", cmap="viridis",
                          vmin=0.0, vmax=max(1e-3, top))
        fig.colorbar(m, ax=ax, label="restitution coefficient e (max separating velocity / v0)")
        # the threshold crossing interpolated in log10(e): sharp transitions
        ef = np.log10(np.clip(np.where(np.isfinite(e), e, 0.0), 1e-12, None))
        try:
            ax.contour(eps, St, ef, levels=[math.log10(REBOUND_THRESHOLD)], colors="w", linewidths=1.8)
        except ValueError:
            pass
        esc = ds["escaped"].values
        if (esc == 1).any() and (esc == 0).any():
            ax.contour(eps, St, (esc == 1).astype(float), levels=[0.5], colors="orange",
                       linewidths=1.2, linestyles="--")
    else:
        ax.scatter(np.broadcast_to(eps, e.shape).ravel(), np.broadcast_to(St[:, None], e.shape).ravel(),
                   c=e.ravel(), cmap="viridis")
    bad = ds["outcome"].values == -1
    if bad.any():
        ii, jj = np.nonzero(bad)
        ax.plot(eps[jj], St[ii], "rx", ms=5, label="failed")
    ee = np.geomspace(eps.min(), min(eps.max(), 0.04 / 1.0001), 200)
    stc = 0.518 * np.log(1.0 / (25.0 * ee))
    ok = (stc >= St.min()) & (stc <= St.max())
    if ok.any():
        ax.plot(ee[ok], stc[ok], color="tab:red", ls="--", lw=1.4,
                label="paper eq. (30): St_c = 0.518 ln(1/(25 eps))")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("elasticity parameter eps (eq. 29)")
    ax.set_ylabel("Stokes number St (eq. 28)")
    opts = ds.attrs.get("options_json", "{}")
    ax.set_title(f"model {ds.attrs.get('model')} {opts if opts != '{}' else ''}".strip())
    extra = [Line2D([], [], color="w", lw=1.8, label=f"stick / rebound (e = {REBOUND_THRESHOLD:g})")]
    if (ds["escaped"].values == 1).any():
        extra.append(Line2D([], [], color="orange", ls="--", label="escape back to S0"))
    ax.legend(handles=list(ax.get_lines()) + extra, loc="lower left", fontsize=8, facecolor="0.8")
    return fig


def plot_map(ds, path: str) -> None:
    """Write :func:`map_figure` to ``path`` (any format matplotlib writes, by its extension)."""
    path = check_plot_path(path)
    map_figure(ds).savefig(path, dpi=120)
