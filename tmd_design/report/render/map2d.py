"""Renderer of a two-parameter stability map: heat map with the sigma = 0 contour."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import TwoSlopeNorm

from ..figures import figure, pretty

KINDS = ("map",)


def summary(r) -> dict:
    lo, lo_x, lo_y = r.extreme("min")
    hi, hi_x, hi_y = r.extreme("max")
    return {
        "name": r.name,
        "kind": "map",
        "parameter": [r.x_parameter, r.y_parameter],
        "x_range": [float(r.x[0]), float(r.x[-1]), int(len(r.x))],
        "y_range": [float(r.y[0]), float(r.y[-1]), int(len(r.y))],
        "set": dict(r.overrides),
        "stable_fraction": r.stable_fraction,
        "min_growth_rate_per_s": lo,
        "min_growth_rate_at": [lo_x, lo_y],
        "max_growth_rate_per_s": hi,
        "max_growth_rate_at": [hi_x, hi_y],
        "critical_values": [],
        "unstable_intervals": [],
    }


def draw_map(r, ax=None):
    """Spectral abscissa heat map with the sigma = 0 contour and the markers; returns the figure."""
    if ax is None:
        fig, ax = figure(size=(6.4, 4.6))
    fig = ax.figure
    # Numerically-zero growth rates (neutral undamped points) are drawn as exactly zero so the
    # boundary contour does not trace LAPACK noise.
    S = np.where(np.abs(r.spectral_abscissa) <= r.tolerance, 0.0, r.spectral_abscissa)
    lim = float(np.max(np.abs(S))) or 1.0
    lo, hi = float(S.min()), float(S.max())
    norm = TwoSlopeNorm(vmin=min(lo, -1e-12 * lim), vcenter=0.0, vmax=max(hi, 1e-12 * lim))
    mesh = ax.pcolormesh(r.x, r.y, S, cmap="RdBu_r", norm=norm, shading="auto")
    fig.colorbar(mesh, ax=ax, label="spectral abscissa max Re λ [1/s]")
    level = r.tolerance if np.any(S == 0.0) else 0.0
    crosses = bool(np.any(S <= level) and np.any(S > level))
    if crosses:
        ax.contour(r.x, r.y, S, levels=[level], colors="k", linewidths=1.4)
        ax.plot([], [], color="k", lw=1.4, label="σ = 0")
    for label, mx, my in r.markers:
        ax.plot(mx, my, marker="*", ms=11, mec="k", mfc="gold", ls="none", label=label)
    ax.set_xlabel(pretty(r.x_parameter))
    ax.set_ylabel(pretty(r.y_parameter))
    title = f"Stability map: {r.name}"
    if not crosses:  # one colour everywhere: say which side of the boundary the whole map is on
        title += (f"\nunstable everywhere on the map (smallest {lo:+.3g} 1/s)" if lo > level
                  else f"\nstable everywhere on the map (largest {hi:+.3g} 1/s)")
    ax.set_title(title, fontsize=10)
    if r.markers or crosses:
        ax.legend(loc="upper right", facecolor="0.85")
    return fig


def markdown(r, figures) -> str:
    link = figures.add(f"{r.name}_map", draw_map(r), f"map {r.name}")
    s = summary(r)
    return "\n".join([
        f"### Map `{r.name}`: {r.x_parameter} x {r.y_parameter} ({len(r.x)} x {len(r.y)} points)", "",
        r.description, "",
        f"Stable fraction of the grid: {100 * s['stable_fraction']:.1f} %. Largest decay (min spectral abscissa) "
        f"{s['min_growth_rate_per_s']:.4g} 1/s at ({s['min_growth_rate_at'][0]:.4g}, {s['min_growth_rate_at'][1]:.4g}); "
        f"largest growth {s['max_growth_rate_per_s']:.4g} 1/s at ({s['max_growth_rate_at'][0]:.4g}, "
        f"{s['max_growth_rate_at'][1]:.4g}).", "",
        link, "",
    ])
