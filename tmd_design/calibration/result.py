"""Results of a calibration: every verified solution (branch), the selected one, the IPOPT records."""

from __future__ import annotations

import math
import pathlib
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..jsonsafe import json_float as _f

STATUS_OK = "ok"


@dataclass(frozen=True)
class StabilityWindow:
    """Where a calibrated model sits in its k_y window of instability.

    The drift factor r multiplies k_y (k_y = r k_y,calibrated; r = 1 is the calibrated model).
    ``lower_edge``/``upper_edge``: r where the spectral abscissa crosses zero around r = 1 (None:
    still unstable at the end of the scanned range). ``crossing``: r where the uncoupled natural
    frequencies sqrt(K11/M11) and sqrt(K22/M22) at mu = 0 coincide. ``peak``: r of the largest
    growth rate inside the window.
    """

    lower_edge: float | None
    upper_edge: float | None
    crossing: float | None
    peak: float | None
    peak_growth_rate: float | None
    scan_range: tuple[float, float]
    curve_r: np.ndarray | None = field(default=None, repr=False, compare=False)
    curve_growth_rate: np.ndarray | None = field(default=None, repr=False, compare=False)

    @property
    def side_of_crossing(self) -> str | None:
        if self.crossing is None:
            return None
        return "below_crossing" if 1.0 < self.crossing else "above_crossing"

    @property
    def side_of_peak(self) -> str | None:
        if self.peak is None:
            return None
        return "below_peak" if 1.0 < self.peak else "above_peak"

    @property
    def distance_to_lower_edge(self) -> float | None:
        """1 - r_low: the fractional k_y decrease that stabilises the model."""
        return None if self.lower_edge is None else 1.0 - self.lower_edge

    @property
    def distance_to_upper_edge(self) -> float | None:
        """r_high - 1: the fractional k_y increase that stabilises the model."""
        return None if self.upper_edge is None else self.upper_edge - 1.0

    @property
    def nearest_edge(self) -> str | None:
        lo, hi = self.distance_to_lower_edge, self.distance_to_upper_edge
        if lo is None and hi is None:
            return None
        if hi is None or (lo is not None and lo < hi):
            return "lower"
        return "upper"

    def to_summary(self) -> dict:
        return {
            "drift_parameter": "ky factor r (ky = r * ky_calibrated)",
            "lower_edge": _f(self.lower_edge),
            "upper_edge": _f(self.upper_edge),
            "distance_to_lower_edge": _f(self.distance_to_lower_edge),
            "distance_to_upper_edge": _f(self.distance_to_upper_edge),
            "nearest_edge": self.nearest_edge,
            "crossing": _f(self.crossing),
            "side_of_crossing": self.side_of_crossing,
            "peak": _f(self.peak),
            "peak_growth_rate": _f(self.peak_growth_rate),
            "side_of_peak": self.side_of_peak,
            "scan_range": [float(self.scan_range[0]), float(self.scan_range[1])],
        }


@dataclass(frozen=True)
class MovedParameter:
    """A free parameter's nominal (start / regulariser centre) and calibrated value."""

    name: str
    nominal: float
    value: float

    @property
    def ratio(self) -> float | None:
        return self.value / self.nominal if self.nominal != 0 else None

    @property
    def moved(self) -> bool:
        return not math.isclose(self.value, self.nominal, rel_tol=1e-6, abs_tol=1e-12)

    def to_summary(self) -> dict:
        r = self.ratio
        return {
            "nominal": _f(self.nominal),
            "value": _f(self.value),
            "ratio": _f(r),
            "log10_change": _f(math.log10(r)) if r is not None and r > 0 else None,
            "moved": self.moved,
        }


@dataclass(frozen=True)
class CalibrationSolution:
    """One solution of the eigenvalue condition, verified with LAPACK.

    ``status``: ``ok`` (the LAPACK eigenvalue nearest the target meets it to ``verify_rtol`` and is
    the dominant one), ``not_dominant`` (met, but another mode grows faster) or ``target_missed``.
    """

    status: str
    free_values: Mapping[str, float]
    parameters: Mapping[str, float]
    moved: tuple[MovedParameter, ...]
    eigenvalues: np.ndarray = field(repr=False)
    matched_eigenvalue: complex
    dominant_eigenvalue: complex
    is_dominant: bool
    relative_error_frequency: float
    relative_error_growth_rate: float
    eigen_residual: float
    constraint_violation: float
    deviation: float
    ipopt_status: str
    iterations: int
    solve_time_s: float
    n_starts: int
    window: StabilityWindow | None
    host_nominal: Mapping[str, float] = field(default_factory=dict, repr=False)

    @property
    def parameter_changes(self) -> dict[str, dict]:
        """Every host parameter that differs from the host's nominal value (the shape given)."""
        out = {}
        for k, v in self.parameters.items():
            v0 = self.host_nominal.get(k)
            if v0 is None or math.isclose(v, v0, rel_tol=1e-12, abs_tol=0.0):
                continue
            out[k] = MovedParameter(k, float(v0), float(v)).to_summary()
        return out

    @property
    def frequency_hz(self) -> float:
        return float(self.matched_eigenvalue.imag / (2 * np.pi))

    @property
    def growth_rate(self) -> float:
        return float(self.matched_eigenvalue.real)

    def to_summary(self) -> dict:
        return {
            "status": self.status,
            "free": {k: _f(v) for k, v in self.free_values.items()},
            "parameters": {k: _f(v) for k, v in self.parameters.items()},
            "moved_parameters": {m.name: m.to_summary() for m in self.moved},
            "parameter_changes": self.parameter_changes,
            "dominant_eigenvalue": {"real": _f(self.dominant_eigenvalue.real), "imag": _f(self.dominant_eigenvalue.imag)},
            "matched_eigenvalue": {"real": _f(self.matched_eigenvalue.real), "imag": _f(self.matched_eigenvalue.imag)},
            "eigenvalues": [
                {"real": _f(e.real), "imag": _f(e.imag)} for e in self.eigenvalues if e.imag >= 0
            ],
            "frequency_hz": _f(self.frequency_hz),
            "growth_rate": _f(self.growth_rate),
            "is_dominant": bool(self.is_dominant),
            "residuals": {
                "relative_error_frequency": _f(self.relative_error_frequency),
                "relative_error_growth_rate": _f(self.relative_error_growth_rate),
                "eigen_residual_relative": _f(self.eigen_residual),
                "constraint_violation_nondimensional": _f(self.constraint_violation),
            },
            "deviation": _f(self.deviation),
            "ipopt_status": self.ipopt_status,
            "iterations": int(self.iterations),
            "solve_time_s": _f(self.solve_time_s),
            "n_starts_converged_here": int(self.n_starts),
            "window": None if self.window is None else self.window.to_summary(),
        }


@dataclass(frozen=True)
class StartRecord:
    """What one start of the multi-start did."""

    start: Mapping[str, float]
    ipopt_status: str
    iterations: int
    solve_time_s: float
    constraint_violation: float
    outcome: str  # "solution <k>", "infeasible", "out_of_bounds", ...

    def to_summary(self) -> dict:
        return {
            "start": {k: _f(v) for k, v in self.start.items()},
            "ipopt_status": self.ipopt_status,
            "iterations": int(self.iterations),
            "solve_time_s": _f(self.solve_time_s),
            "constraint_violation": _f(self.constraint_violation),
            "outcome": self.outcome,
        }


@dataclass(frozen=True)
class CalibrationResult:
    """The calibration: status, all solutions found (verified), the selected one.

    ``status`` is ``ok`` only when the selected solution meets the target and is dominant;
    otherwise ``calibrated_nominal`` is None and ``message`` says why (``infeasible``: no start
    met the target within the bounds; ``not_dominant``: the target is matched only by a mode that
    is not the fastest growing; ``no_branch``: no solution on the requested side; ``target_missed``:
    IPOPT converged but LAPACK disagrees; ``failed``: no start converged and infeasibility is not
    established).
    """

    status: str
    message: str
    target_frequency_hz: float
    target_growth_rate: float
    structural_damping: str
    free_names: tuple[str, ...]
    solutions: tuple[CalibrationSolution, ...]
    selected: int | None
    selection_rule: str
    starts: tuple[StartRecord, ...]
    uniqueness: str
    total_time_s: float
    best_reachable_growth_rate: float | None = None

    @property
    def ok(self) -> bool:
        return self.status == STATUS_OK

    @property
    def solution(self) -> CalibrationSolution | None:
        return None if self.selected is None else self.solutions[self.selected]

    @property
    def calibrated_nominal(self) -> dict[str, float] | None:
        """SI values of every host parameter of the calibrated model; None unless status is ok."""
        if not self.ok or self.solution is None:
            return None
        return dict(self.solution.parameters)

    @property
    def unique(self) -> bool:
        return sum(s.status == STATUS_OK for s in self.solutions) == 1

    def to_summary(self) -> dict:
        sol = self.solution if self.ok else None
        return {
            "status": self.status,
            "message": self.message,
            "target": {
                "frequency_hz": _f(self.target_frequency_hz),
                "growth_rate": _f(self.target_growth_rate),
                "eigenvalue": {"real": _f(self.target_growth_rate), "imag": _f(2 * np.pi * self.target_frequency_hz)},
            },
            "structural_damping": self.structural_damping,
            "free": list(self.free_names),
            "parameters": None if sol is None else {k: _f(v) for k, v in sol.parameters.items()},
            "free_values": None if sol is None else {k: _f(v) for k, v in sol.free_values.items()},
            "dominant_eigenvalue": None
            if sol is None
            else {"real": _f(sol.dominant_eigenvalue.real), "imag": _f(sol.dominant_eigenvalue.imag)},
            "frequency_hz": None if sol is None else _f(sol.frequency_hz),
            "growth_rate": None if sol is None else _f(sol.growth_rate),
            "iterations": None if sol is None else int(sol.iterations),
            "ipopt_status": None if sol is None else sol.ipopt_status,
            "residuals": None if sol is None else sol.to_summary()["residuals"],
            "solve_time_s": None if sol is None else _f(sol.solve_time_s),
            "moved_parameters": None if sol is None else {m.name: m.to_summary() for m in sol.moved},
            "parameter_changes": None if sol is None else sol.parameter_changes,
            "window": None if sol is None or sol.window is None else sol.window.to_summary(),
            "selected": self.selected,
            "selection_rule": self.selection_rule,
            "unique": self.unique,
            "uniqueness": self.uniqueness,
            "n_solutions": len(self.solutions),
            "solutions": [s.to_summary() for s in self.solutions],
            "n_starts": len(self.starts),
            "starts": [s.to_summary() for s in self.starts],
            "total_time_s": _f(self.total_time_s),
            "best_reachable_growth_rate": _f(self.best_reachable_growth_rate),
        }

    def report_markdown(self, fig_dir: pathlib.Path, rel: str) -> str:
        """Markdown section; writes ``calibration_windows.png`` into ``fig_dir`` when solutions exist."""
        lines = ["## Calibration", ""]
        lines.append(
            f"Target: dominant eigenvalue {self.target_growth_rate:.6g} + i 2 pi {self.target_frequency_hz:.6g} Hz "
            f"(growth rate {self.target_growth_rate:.6g} 1/s). Structural damping: {self.structural_damping}. "
            f"Free: {', '.join(self.free_names)}."
        )
        lines += ["", f"**Status: {self.status}** - {self.message}", "", self.uniqueness, ""]
        if self.solutions:
            lines += _solutions_table(self)
            fig_dir = pathlib.Path(fig_dir)
            fig_dir.mkdir(parents=True, exist_ok=True)
            if plot_windows(self, fig_dir / "calibration_windows.png"):
                lines += [
                    "",
                    f"![Growth rate against the ky drift factor for each solution]({rel}/calibration_windows.png)",
                ]
        ok_starts = sum(s.outcome.startswith("solution") for s in self.starts)
        lines += [
            "",
            f"{len(self.starts)} IPOPT starts, {ok_starts} reached a solution; total {self.total_time_s:.3g} s. "
            "Every solution was re-checked with LAPACK eigenvalues of the calibrated state matrix.",
        ]
        if self.best_reachable_growth_rate is not None:
            lines.append(
                f"Largest growth rate found at {self.target_frequency_hz:g} Hz within the bounds: "
                f"{self.best_reachable_growth_rate:.6g} 1/s."
            )
        return "\n".join(lines) + "\n"


def _fmt(x: float | None, spec: str = ".6g") -> str:
    return "-" if x is None else format(x, spec)


def _solutions_table(result: CalibrationResult) -> list[str]:
    sols = result.solutions
    head = "| quantity | " + " | ".join(
        f"solution {k}{' (selected)' if k == result.selected and result.ok else ''}" for k in range(len(sols))
    ) + " |"
    rows = [head, "|---|" + "---|" * len(sols)]

    def row(label: str, values: list[str]) -> None:
        rows.append(f"| {label} | " + " | ".join(values) + " |")

    row("status", [s.status for s in sols])
    for name in result.free_names:
        row(f"free: {name}", [_fmt(s.free_values[name], ".10g") for s in sols])
    for name in sols[0].parameters:
        row(name, [_fmt(s.parameters[name], ".10g") for s in sols])
    row("growth rate [1/s] (LAPACK)", [_fmt(s.growth_rate, ".9g") for s in sols])
    row("frequency [Hz] (LAPACK)", [_fmt(s.frequency_hz, ".9g") for s in sols])
    row("dominant eigenvalue [1/s]", [f"{s.dominant_eigenvalue.real:.6g} + {s.dominant_eigenvalue.imag:.6g}i" for s in sols])
    row("rel. error growth / freq.", [f"{s.relative_error_growth_rate:.1e} / {s.relative_error_frequency:.1e}" for s in sols])
    row("IPOPT status, iterations", [f"{s.ipopt_status}, {s.iterations}" for s in sols])
    row("solve time [s]", [_fmt(s.solve_time_s, ".3g") for s in sols])
    row("starts converged here", [str(s.n_starts) for s in sols])
    w = [s.window for s in sols]
    row("side of frequency crossing", [(x.side_of_crossing or "-") if x else "-" for x in w])
    row("ky factor: lower / upper edge", [f"{_fmt(x.lower_edge, '.5f')} / {_fmt(x.upper_edge, '.5f')}" if x else "-" for x in w])
    row("distance to lower / upper edge", [f"{_fmt(x.distance_to_lower_edge, '.4f')} / {_fmt(x.distance_to_upper_edge, '.4f')}" if x else "-" for x in w])
    row("ky factor at crossing / peak growth", [f"{_fmt(x.crossing, '.4f')} / {_fmt(x.peak, '.4f')}" if x else "-" for x in w])
    return rows


def plot_windows(result: CalibrationResult, path: pathlib.Path) -> bool:
    """Growth rate against the k_y drift factor r for each solution, window edges marked.

    Returns False (and writes nothing) when no solution has a window.
    """
    sols = [(k, s) for k, s in enumerate(result.solutions) if s.window is not None and s.window.curve_r is not None]
    if not sols:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    lo_all, hi_all = [], []
    for k, s in sols:
        w = s.window
        (line,) = ax.semilogx(w.curve_r, w.curve_growth_rate, label=f"solution {k} ({w.side_of_crossing or '-'})")
        for edge in (w.lower_edge, w.upper_edge):
            if edge is not None:
                ax.axvline(edge, color=line.get_color(), ls=":", lw=1)
        if w.crossing is not None:
            ax.axvline(w.crossing, color=line.get_color(), ls="-.", lw=0.8)
        ax.plot([1.0], [s.growth_rate], "o", color=line.get_color())
        lo_all.append(w.lower_edge or w.scan_range[0])
        hi_all.append(w.upper_edge or w.scan_range[1])
    ax.axhline(0.0, color="k", lw=0.8)
    ax.axhline(result.target_growth_rate, color="0.5", ls="--", lw=0.8, label="target growth rate")
    xlo, xhi = min(lo_all + [1.0]) / 1.5, max(hi_all + [1.0]) * 1.5
    ax.set_xlim(xlo, xhi)
    nice = np.array([b * 10.0**e for e in range(-2, 3) for b in (1, 2, 5)])
    ax.set_xticks(nice[(nice >= xlo) & (nice <= xhi)])
    ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("ky drift factor r (ky = r ky,calibrated) [-]")
    ax.set_ylabel("spectral abscissa max Re(lambda) [1/s]")
    ax.set_title("Calibrated solutions in their ky window\n(dotted: stability edges, dash-dot: frequency crossing)", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return True
