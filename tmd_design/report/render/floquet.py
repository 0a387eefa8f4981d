"""Renderer of Floquet analyses: one periodic drift (table), a map over (amplitude, frequency)
(heat map with the zero contours of the exponent and of both frozen-time predictions), and the
``floquet`` studies of a problem."""

from __future__ import annotations

import numpy as np

from ..figures import figure, pretty

KINDS = ("floquet", "floquet_point", "floquet_map")

INTRO = ("A periodic drift r(t) = r0 + a sin(2 pi f t) is decided by the Floquet multipliers of the "
         "monodromy matrix over one period (CasADi integrator), not by the frozen-time growth rate "
         "or by the fraction of the period spent frozen-unstable; both frozen-time predictions are "
         "shown beside the exact answer.")


def point_summary(r) -> dict:
    """summary.json entry of one :class:`~tmd_design.floquet.FloquetResult`."""
    return {
        "parameter": r.drift.parameter,
        "kind": r.drift.kind,
        "r0": float(r.r0),
        "amplitude": float(r.amplitude),
        "frequency_hz": float(r.frequency_hz),
        "period_s": float(r.period_s),
        "floquet_exponent_per_s": float(r.exponent_per_s),
        # only the resolved ones (the others are rounding of the dominant ones), and the resolution
        "multipliers_abs": [float(x) for x in np.sort(np.abs(r.resolved_multipliers))[::-1]],
        "multiplier_resolution_abs": float(r.multiplier_resolution),
        "frozen_max_growth_rate_per_s": float(r.frozen_max_per_s),
        "frozen_mean_growth_rate_per_s": float(r.frozen_mean_per_s),
        "frozen_unstable_fraction": float(r.frozen_unstable_fraction),
        "neutral_tolerance_per_s": float(r.neutral_tolerance_per_s),
        "stable": r.stable,
    }


def map_summary(m) -> dict:
    """summary.json entry of one :class:`~tmd_design.floquet.FloquetMap`."""
    return {
        "parameter": m.drift.parameter,
        "kind": m.drift.kind,
        "r0": float(m.r0),
        "amplitudes": [float(x) for x in m.amplitudes],
        "frequencies_hz": [float(x) for x in m.frequencies_hz],
        "floquet_exponent_per_s": m.exponent_per_s.tolist(),
        "frozen_max_growth_rate_per_s": m.frozen_max_per_s.tolist(),
        "frozen_mean_growth_rate_per_s": m.frozen_mean_per_s.tolist(),
        "unstable_fraction_of_grid": float(m.unstable.mean()),
        "frozen_mean_misclassified_fraction": float(m.frozen_mean_misclassified.mean()),
        "frozen_max_misclassified_fraction": float(m.frozen_max_misclassified.mean()),
        "max_floquet_exponent_per_s": float(m.exponent_per_s.max()),
    }


def studies_summary(s) -> list[dict]:
    """summary.json ``floquet``: one entry per study, its point and map (None where absent)."""
    return [
        {"name": n, "design": d, "point": None if p is None else point_summary(p),
         "map": None if m is None else map_summary(m)}
        for n, d, p, m in s.entries
    ]


def summary(r):
    if r.kind == "floquet_point":
        return point_summary(r)
    if r.kind == "floquet_map":
        return map_summary(r)
    return studies_summary(r)


def drift_label(r) -> str:
    """The drift as a formula, e.g. ``ky_N_per_m = (1 + 0.3 sin(2 pi 1 t)) x nominal``."""
    core = f"{r.r0:g} + {r.amplitude:g} sin(2 pi {r.frequency_hz:g} t)"
    return f"{r.drift.parameter} = ({core}) x nominal" if r.drift.kind == "factor" else f"{r.drift.parameter}(t) = {core}"


def point_markdown(r) -> str:
    """Table of one periodic drift: exponent, largest multiplier, frozen-time predictions, verdict."""
    return "\n".join([
        f"**Floquet analysis**, {drift_label(r)}:",
        "",
        "| quantity | value |",
        "|---|---|",
        f"| Floquet exponent max log abs(rho) / T | {r.exponent_per_s:.6g} 1/s |",
        f"| largest abs multiplier | {np.abs(r.multipliers).max():.6g} |",
        f"| frozen-time max spectral abscissa | {r.frozen_max_per_s:.6g} 1/s |",
        f"| frozen-time mean spectral abscissa | {r.frozen_mean_per_s:.6g} 1/s |",
        f"| fraction of the period frozen-unstable | {r.frozen_unstable_fraction:.3f} |",
        f"| verdict (multipliers) | {'stable' if r.stable else 'unstable'} |",
        "",
    ])


def draw_map(m, ax=None):
    """Floquet exponent heat map over (amplitude, frequency) with the zero contours of the exponent
    and of the frozen-time mean and max predictions; returns the figure."""
    if ax is None:
        fig, ax = figure(size=(7, 4.8))
    fig = ax.figure
    a, f = m.amplitudes, m.frequencies_hz
    lim = float(np.nanmax(np.abs(m.exponent_per_s))) or 1.0
    mesh = ax.pcolormesh(a, f, m.exponent_per_s, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto")
    fig.colorbar(mesh, ax=ax, label="Floquet exponent max log|rho| / T [1/s]")
    if len(a) > 1 and len(f) > 1:
        for grid, color, ls, lab in (
            (m.exponent_per_s, "k", "solid", "Floquet exponent = 0"),
            (m.frozen_mean_per_s, "g", "dashed", "frozen mean sigma = 0"),
            (m.frozen_max_per_s, "m", "dotted", "frozen max sigma = 0"),
        ):
            if np.nanmin(grid) < 0 < np.nanmax(grid):
                ax.contour(a, f, grid, levels=[0.0], colors=color, linestyles=ls)
                ax.plot([], [], color=color, ls=ls, label=lab)  # legend proxy for the contour
    ax.set_xlabel("drift amplitude a [-]" if m.drift.kind == "factor" else
                  f"drift amplitude a of {pretty(m.drift.parameter)}")
    ax.set_ylabel("drift frequency f [Hz]")
    title = m.label or f"Floquet stability map, {m.drift.parameter}"
    top = float(np.nanmax(m.exponent_per_s))
    if top < 0:
        title += f"\nstable everywhere on the map (largest exponent {top:.3g} 1/s)"
    ax.set_title(title, fontsize=10)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize=8)
    return fig


def map_markdown(m, figures, stem: str | None = None) -> str:
    """The map figure and what it shows: unstable share, largest exponent, frozen-time misclassification."""
    link = figures.add(f"floquet_map_{stem or m.drift.parameter}", draw_map(m), "Floquet map", dpi=120)
    s = map_summary(m)
    return "\n".join([
        f"**Floquet stability map** ({m.label or m.drift.parameter}; r0 = {m.r0:g}):",
        "",
        link,
        "",
        f"- unstable (Floquet exponent > 0) on {100 * s['unstable_fraction_of_grid']:.1f} % of the grid; "
        f"max exponent {s['max_floquet_exponent_per_s']:.4g} 1/s",
        f"- frozen-time mean abscissa misclassifies {100 * s['frozen_mean_misclassified_fraction']:.1f} %, "
        f"frozen-time max {100 * s['frozen_max_misclassified_fraction']:.1f} % of the grid points",
        "",
    ])


def studies_markdown(s, figures) -> str:
    parts = [INTRO, ""]
    for n, d, p, m in s.entries:
        parts += [f"### Floquet `{n}` (design: {d})", ""]
        if p is not None:
            parts.append(point_markdown(p))
        if m is not None:
            parts.append(map_markdown(m, figures, stem=n))
    return "\n".join(parts)


def markdown(r, figures) -> str:
    if r.kind == "floquet_point":
        return point_markdown(r)
    if r.kind == "floquet_map":
        return map_markdown(r, figures)
    return studies_markdown(r, figures)
