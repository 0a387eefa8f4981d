"""Renderer of a calibration: status, the solutions (branches) side by side, their k_y windows."""

from __future__ import annotations

import numpy as np
from matplotlib.ticker import FormatStrFormatter, NullFormatter

from ...jsonsafe import json_float as _f
from ...jsonsafe import json_safe
from ..figures import Figures, figure

KINDS = ("calibration",)


# -- summary ----------------------------------------------------------------------------------------
def _complex(z: complex) -> dict:
    return {"real": _f(z.real), "imag": _f(z.imag)}


def window_summary(w) -> dict:
    """summary.json entry of a :class:`StabilityWindow` (drift factor r of k_y; rates in 1/s)."""
    return {
        "drift_parameter": "ky factor r (ky = r * ky_calibrated)",
        "lower_edge": _f(w.lower_edge),
        "upper_edge": _f(w.upper_edge),
        "distance_to_lower_edge": _f(w.distance_to_lower_edge),
        "distance_to_upper_edge": _f(w.distance_to_upper_edge),
        "nearest_edge": w.nearest_edge,
        "crossing": _f(w.crossing),
        "side_of_crossing": w.side_of_crossing,
        "peak": _f(w.peak),
        "peak_growth_rate_per_s": _f(w.peak_growth_rate_per_s),
        "side_of_peak": w.side_of_peak,
        "scan_range": [float(w.scan_range[0]), float(w.scan_range[1])],
    }


def moved_summary(m) -> dict:
    """summary.json entry of a parameter's nominal and calibrated value."""
    return {"nominal": _f(m.nominal), "value": _f(m.value), "ratio": _f(m.ratio),
            "log10_change": _f(m.log10_change), "moved": m.moved}


def _residuals(s) -> dict:
    return {
        "relative_error_frequency": _f(s.relative_error_frequency),
        "relative_error_growth_rate": _f(s.relative_error_growth_rate),
        "eigen_residual_relative": _f(s.eigen_residual),
        "constraint_violation_nondimensional": _f(s.constraint_violation),
    }


def _changes(s) -> dict:
    return {k: moved_summary(m) for k, m in s.parameter_changes.items()}


def solution_summary(s) -> dict:
    """summary.json entry of one verified solution (branch)."""
    return {
        "status": s.status,
        "free": {k: _f(v) for k, v in s.free_values.items()},
        "parameters": {k: _f(v) for k, v in s.parameters.items()},
        "moved_parameters": {m.name: moved_summary(m) for m in s.moved},
        "parameter_changes": _changes(s),
        "dominant_eigenvalue_per_s": _complex(s.dominant_eigenvalue_per_s),
        "matched_eigenvalue_per_s": _complex(s.matched_eigenvalue),
        "eigenvalues_per_s": [_complex(e) for e in s.eigenvalues if e.imag >= 0],
        "frequency_hz": _f(s.frequency_hz),
        "growth_rate_per_s": _f(s.growth_rate_per_s),
        "is_dominant": bool(s.is_dominant),
        "residuals": _residuals(s),
        "deviation": _f(s.deviation),
        "solver_status": s.solver_status,
        "iterations": int(s.iterations),
        "solve_time_s": _f(s.solve_time_s),
        "n_starts_converged_here": int(s.n_starts),
        "window": None if s.window is None else window_summary(s.window),
    }


def start_summary(s) -> dict:
    """summary.json entry of one start of the multi-start."""
    return {
        "start": {k: _f(v) for k, v in s.start.items()},
        "solver_status": s.solver_status,
        "iterations": int(s.iterations),
        "solve_time_s": _f(s.solve_time_s),
        "constraint_violation": _f(s.constraint_violation),
        "outcome": s.outcome,
    }


def _selected_summary(sol) -> dict:
    """The selected solution's entries at the top level (all None when the calibration failed)."""
    if sol is None:
        keys = ("parameters", "free_values", "dominant_eigenvalue_per_s", "frequency_hz", "growth_rate_per_s",
                "iterations", "solver_status", "residuals", "solve_time_s", "moved_parameters",
                "parameter_changes", "window")
        return dict.fromkeys(keys)
    return {
        "parameters": {k: _f(v) for k, v in sol.parameters.items()},
        "free_values": {k: _f(v) for k, v in sol.free_values.items()},
        "dominant_eigenvalue_per_s": _complex(sol.dominant_eigenvalue_per_s),
        "frequency_hz": _f(sol.frequency_hz),
        "growth_rate_per_s": _f(sol.growth_rate_per_s),
        "iterations": int(sol.iterations),
        "solver_status": sol.solver_status,
        "residuals": _residuals(sol),
        "solve_time_s": _f(sol.solve_time_s),
        "moved_parameters": {m.name: moved_summary(m) for m in sol.moved},
        "parameter_changes": _changes(sol),
        "window": None if sol.window is None else window_summary(sol.window),
    }


def summary(r) -> dict:
    """The ``calibration`` section of summary.json: the selected solution at the top level, then all."""
    out = {
        "status": r.status,
        "message": r.message,
        "target": {
            "frequency_hz": _f(r.target_frequency_hz),
            "growth_rate_per_s": _f(r.target_growth_rate_per_s),
            "eigenvalue_per_s": {"real": _f(r.target_growth_rate_per_s), "imag": _f(2 * np.pi * r.target_frequency_hz)},
        },
        "structural_damping": r.structural_damping,
        "free": list(r.free_names),
    }
    out.update(_selected_summary(r.solution if r.ok else None))
    out.update({
        "selected": r.selected,
        "selection_rule": r.selection_rule,
        "unique": r.unique,
        "uniqueness": r.uniqueness,
        "n_solutions": len(r.solutions),
        "solutions": [solution_summary(s) for s in r.solutions],
        "n_starts": len(r.starts),
        "starts": [start_summary(s) for s in r.starts],
        "total_time_s": _f(r.total_time_s),
        "best_reachable_growth_rate_per_s": _f(r.best_reachable_growth_rate_per_s),
    })
    return json_safe(out)


# -- figure -----------------------------------------------------------------------------------------
def _windowed(r) -> list:
    return [(k, s) for k, s in enumerate(r.solutions) if s.window is not None and s.window.curve_r is not None]


def draw_windows(r, ax=None):
    """Growth rate against the k_y drift factor r for each solution, window edges marked; the figure.

    Solutions without a window (no k_y parameter, or stable at r = 1) are left out.
    """
    if ax is None:
        _, ax = figure(size=(7.0, 4.2))
    lo_all, hi_all = [], []
    for k, s in _windowed(r):
        w = s.window
        (line,) = ax.semilogx(w.curve_r, w.curve_growth_rate_per_s, label=f"solution {k} ({w.side_of_crossing or '-'})")
        for edge in (w.lower_edge, w.upper_edge):
            if edge is not None:
                ax.axvline(edge, color=line.get_color(), ls=":", lw=1)
        if w.crossing is not None:
            ax.axvline(w.crossing, color=line.get_color(), ls="-.", lw=0.8)
        ax.plot([1.0], [s.growth_rate_per_s], "o", color=line.get_color())
        lo_all.append(w.lower_edge or w.scan_range[0])
        hi_all.append(w.upper_edge or w.scan_range[1])
    ax.axhline(0.0, color="k", lw=0.8)
    ax.axhline(r.target_growth_rate_per_s, color="0.5", ls="--", lw=0.8, label="target growth rate")
    xlo, xhi = min(lo_all + [1.0]) / 1.5, max(hi_all + [1.0]) * 1.5
    ax.set_xscale("log")  # also when no solution has a window (nothing drawn by semilogx)
    ax.set_xlim(xlo, xhi)
    nice = np.array([b * 10.0**e for e in range(-2, 3) for b in (1, 2, 5)])
    ax.set_xticks(nice[(nice >= xlo) & (nice <= xhi)])
    ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("ky drift factor r (ky = r ky,calibrated) [-]")
    ax.set_ylabel("spectral abscissa max Re(lambda) [1/s]")
    ax.set_title("Calibrated solutions in their ky window\n(dotted: stability edges, dash-dot: frequency crossing)",
                 fontsize=10)
    ax.legend(fontsize=8)
    return ax.figure


# -- Markdown ---------------------------------------------------------------------------------------
def _fmt(x: float | None, spec: str = ".6g") -> str:
    return "-" if x is None else format(x, spec)


def _window_rows(row, sols) -> None:
    w = [s.window for s in sols]
    row("side of frequency crossing", [(x.side_of_crossing or "-") if x else "-" for x in w])
    row("ky factor: lower / upper edge",
        [f"{_fmt(x.lower_edge, '.5f')} / {_fmt(x.upper_edge, '.5f')}" if x else "-" for x in w])
    row("distance to lower / upper edge",
        [f"{_fmt(x.distance_to_lower_edge, '.4f')} / {_fmt(x.distance_to_upper_edge, '.4f')}" if x else "-" for x in w])
    row("ky factor at crossing / peak growth",
        [f"{_fmt(x.crossing, '.4f')} / {_fmt(x.peak, '.4f')}" if x else "-" for x in w])


def _solutions_table(r) -> list[str]:
    sols = r.solutions
    head = "| quantity | " + " | ".join(
        f"solution {k}{' (selected)' if k == r.selected and r.ok else ''}" for k in range(len(sols))
    ) + " |"
    rows = [head, "|---|" + "---|" * len(sols)]

    def row(label: str, values: list[str]) -> None:
        rows.append(f"| {label} | " + " | ".join(values) + " |")

    row("status", [s.status for s in sols])
    for name in r.free_names:
        row(f"free: {name}", [_fmt(s.free_values[name], ".10g") for s in sols])
    for name in sols[0].parameters:
        row(name, [_fmt(s.parameters[name], ".10g") for s in sols])
    row("growth rate [1/s] (LAPACK)", [_fmt(s.growth_rate_per_s, ".9g") for s in sols])
    row("frequency [Hz] (LAPACK)", [_fmt(s.frequency_hz, ".9g") for s in sols])
    row("dominant eigenvalue [1/s]",
        [f"{s.dominant_eigenvalue_per_s.real:.6g} + {s.dominant_eigenvalue_per_s.imag:.6g}i" for s in sols])
    row("rel. error growth / freq.", [f"{s.relative_error_growth_rate:.1e} / {s.relative_error_frequency:.1e}" for s in sols])
    row("IPOPT status, iterations", [f"{s.solver_status}, {s.iterations}" for s in sols])
    row("solve time [s]", [_fmt(s.solve_time_s, ".3g") for s in sols])
    row("starts converged here", [str(s.n_starts) for s in sols])
    _window_rows(row, sols)
    return rows


def markdown(r, figures: Figures) -> str:
    """The section body: target, status, the solutions side by side, their windows, the starts."""
    lines = [
        f"Target: dominant eigenvalue {r.target_growth_rate_per_s:.6g} + i 2 pi {r.target_frequency_hz:.6g} Hz "
        f"(growth rate {r.target_growth_rate_per_s:.6g} 1/s). Structural damping: {r.structural_damping}. "
        f"Free: {', '.join(r.free_names)}.",
        "", f"**Status: {r.status}** - {r.message}", "", r.uniqueness, "",
    ]
    if r.solutions:
        lines += _solutions_table(r)
        if _windowed(r):
            lines += ["", figures.add("calibration_windows", draw_windows(r),
                                      "Growth rate against the ky drift factor for each solution")]
    ok_starts = sum(s.outcome.startswith("solution") for s in r.starts)
    lines += [
        "",
        f"{len(r.starts)} IPOPT starts, {ok_starts} reached a solution; total {r.total_time_s:.3g} s. "
        "Every solution was re-checked with LAPACK eigenvalues of the calibrated state matrix.",
    ]
    if r.best_reachable_growth_rate_per_s is not None:
        lines.append(
            f"Largest growth rate found at {r.target_frequency_hz:g} Hz within the bounds: "
            f"{r.best_reachable_growth_rate_per_s:.6g} 1/s."
        )
    return "\n".join(lines) + "\n"
