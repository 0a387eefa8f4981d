"""Frozen results of the robust design: the optimum, its verification and the baselines."""

from __future__ import annotations

import pathlib
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..models import SymbolicModel
from .scenarios import UncertainAxis
from .space import DesignSpace


@dataclass(frozen=True)
class BaselineResult:
    """A reference design under the same drift and the same dense verification."""

    name: str
    x: np.ndarray | None
    variables: list[dict[str, Any]]
    worst_case_growth_rate: float
    worst_case_at: dict[str, float]
    time_s: float
    settings: dict[str, Any] = field(default_factory=dict)
    space: DesignSpace | None = field(default=None, repr=False, compare=False)

    def to_summary(self) -> dict[str, Any]:
        return {
            "worst_case_growth_rate": float(self.worst_case_growth_rate),
            "worst_case_at": dict(self.worst_case_at),
            "time_s": float(self.time_s),
            "variables": list(self.variables),
            "settings": dict(self.settings),
        }


@dataclass(frozen=True)
class DesignResult:
    """The verified optimum of one objective (see :func:`tmd_design.design.solve.design_tmd`).

    Timings [s]: ``total_time_s`` is the optimiser with its verification: start screening, the
    IPOPT multi-start, the exchange loop and every LAPACK check (sampled scenarios and the full
    dense grid), plus, for ``min_mass`` run on its own, the min-max optimisation it starts from.
    It excludes the NLP build (``setup_time_s``; 0 when a :class:`~tmd_design.design.solve.Designer`
    was reused) and the sensitivity report (``sensitivity_time_s``). ``solver_time_s`` (IPOPT) and
    ``verification_time_s`` (LAPACK checks) are parts of ``total_time_s``.
    """

    objective: str
    x: np.ndarray
    variables: list[dict[str, Any]]
    worst_case_growth_rate: float
    worst_case_at: dict[str, float]
    worst_case_tolerance_factors: tuple[float, ...]
    scenario_worst_growth_rate: float
    margin_per_s: float
    solver_status: str
    iterations: int
    solver_time_s: float
    total_time_s: float
    verification_time_s: float
    sensitivity_time_s: float
    setup_time_s: float
    verified: bool
    feasible: bool
    knife_edge: bool
    knife_edge_threshold_per_s: float
    sensitivity: dict[str, dict[str, Any]]
    exchange_rounds: int
    n_scenarios: int
    n_dense: int
    multistart: list[dict[str, Any]]
    baselines: tuple[BaselineResult, ...]
    notes: tuple[str, ...]
    reference_frequency_hz: float
    host: SymbolicModel = field(repr=False, compare=False)
    space: DesignSpace = field(repr=False, compare=False)
    axes: tuple[UncertainAxis, ...] = field(repr=False, compare=False)
    corners: np.ndarray = field(repr=False, compare=False)

    @property
    def total_mass_ratio(self) -> float:
        return float(np.sum(self.x[self.space.kind_index("mass_ratio")]))

    def baseline(self, name: str) -> BaselineResult:
        for b in self.baselines:
            if b.name == name:
                return b
        raise KeyError(f"no baseline {name!r}; have {[b.name for b in self.baselines]}")

    def to_summary(self) -> dict[str, Any]:
        return {
            "objective": self.objective,
            "margin_per_s": float(self.margin_per_s),
            "reference_frequency_hz": float(self.reference_frequency_hz),
            "variables": list(self.variables),
            "total_mass_ratio": self.total_mass_ratio,
            "worst_case_growth_rate": float(self.worst_case_growth_rate),
            "worst_case_at": dict(self.worst_case_at),
            "worst_case_tolerance_factors": [float(v) for v in self.worst_case_tolerance_factors],
            "scenario_worst_growth_rate": float(self.scenario_worst_growth_rate),
            "solver_status": self.solver_status,
            "iterations": int(self.iterations),
            "solver_time_s": float(self.solver_time_s),
            "total_time_s": float(self.total_time_s),
            "verification_time_s": float(self.verification_time_s),
            "sensitivity_time_s": float(self.sensitivity_time_s),
            "setup_time_s": float(self.setup_time_s),
            "verified": bool(self.verified),
            "feasible": bool(self.feasible),
            "knife_edge": bool(self.knife_edge),
            "knife_edge_threshold_per_s": float(self.knife_edge_threshold_per_s),
            "sensitivity": {k: dict(v) for k, v in self.sensitivity.items()},
            "exchange_rounds": int(self.exchange_rounds),
            "n_scenarios": int(self.n_scenarios),
            "n_dense": int(self.n_dense),
            "multistart": list(self.multistart),
            "baselines": {b.name: b.to_summary() for b in self.baselines},
            "notes": list(self.notes),
        }

    def report_markdown(self, fig_dir: pathlib.Path, rel: str) -> str:
        """Write the figures into ``fig_dir`` and return a Markdown section referencing them."""
        from .plots import plot_drift_curves, plot_root_locus, plot_stability_map

        fig_dir = pathlib.Path(fig_dir)
        fig_dir.mkdir(parents=True, exist_ok=True)
        tag = self.objective
        figs = []
        if self.axes and self.axes[0].parameter:
            plot_drift_curves(self, fig_dir / f"design_{tag}_drift.png")
            figs.append((f"design_{tag}_drift.png", "Worst-case growth rate against the drift factor"))
            plot_root_locus(self, fig_dir / f"design_{tag}_root_locus.png")
            figs.append((f"design_{tag}_root_locus.png", "Root locus of the optimum against the drift factor"))
        if self.space.n_tmd == 1:
            plot_stability_map(self, fig_dir / f"design_{tag}_map.png")
            figs.append((f"design_{tag}_map.png", "Worst-case stability map over (mass ratio, damping ratio)"))
        lines = [f"## Robust TMD design: `{self.objective}`", ""]
        status = "verified" if self.verified else "NOT verified"
        lines.append(
            f"Worst-case growth rate {self.worst_case_growth_rate:.4f} 1/s at "
            + ", ".join(f"{k} = {v:.4g}" for k, v in self.worst_case_at.items())
            + f" ({status}, feasible: {self.feasible}, knife edge: {self.knife_edge}); IPOPT "
            f"`{self.solver_status}` after {self.iterations} iterations, {self.exchange_rounds} exchange "
            f"round(s), {self.n_scenarios} scenarios, dense check on {self.n_dense} points; "
            f"optimiser with verification {self.total_time_s:.2f} s (of which IPOPT {self.solver_time_s:.2f} s, "
            f"LAPACK checks {self.verification_time_s:.2f} s; NLP build {self.setup_time_s:.2f} s and "
            f"sensitivity report {self.sensitivity_time_s:.2f} s not included)."
        )
        lines += ["", "| TMD | mass ratio | tuning ratio | damping ratio | m [kg] | k [N/m] | d [N s/m] | f [Hz] |",
                  "|---|---|---|---|---|---|---|---|"]
        for v in self.variables:
            lines.append(
                f"| {v['name']} | {v['mass_ratio']:.4f} | {v['tuning_ratio']:.4f} | {v['damping_ratio']:.4f} | "
                f"{v['m_kg']:.4g} | {v['k_N_per_m']:.4g} | {v['d_N_s_per_m']:.4g} | {v['frequency_hz']:.2f} |"
            )
        lines += ["", "| design | worst-case growth rate [1/s] | at | time [s] |", "|---|---|---|---|"]
        lines.append(
            f"| optimum (IPOPT + verification) | {self.worst_case_growth_rate:.4f} | {_fmt_at(self.worst_case_at)} | "
            f"{self.total_time_s:.2f} |"
        )
        for b in self.baselines:
            lines.append(f"| {b.name} | {b.worst_case_growth_rate:.4f} | {_fmt_at(b.worst_case_at)} | {b.time_s:.2f} |")
        if self.sensitivity:
            lines += ["", "| variable | step | worst at -step [1/s] | worst at +step [1/s] | degradation [1/s] |",
                      "|---|---|---|---|---|"]
            for k, s in self.sensitivity.items():
                lines.append(
                    f"| {k} | {100 * s['relative_step']:.1f} %{'' if s['from_tolerance'] else ' (no tolerance)'} | "
                    f"{s['worst_minus_per_s']:.4f} | {s['worst_plus_per_s']:.4f} | {s['degradation_per_s']:.4f} |"
                )
        for n in self.notes:
            lines += ["", f"- {n}"]
        for name, caption in figs:
            lines += ["", f"![{caption}]({rel}/{name})"]
        return "\n".join(lines) + "\n"


def _fmt_at(at: dict[str, float]) -> str:
    return ", ".join(f"{k} = {v:.4g}" for k, v in at.items())
