"""Frozen results of time-domain runs: one run (scenario x design) and a study of several."""

from __future__ import annotations

import pathlib
import re
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .envelope import Envelope, envelope
from .integrate import Trajectory
from ..jsonsafe import json_float as _f


@dataclass(frozen=True)
class RunResult:
    """One integrated scenario for one design, with its envelope analysis.

    ``envelope`` is the peak envelope of the displacement with the largest peak (``envelope_dof``);
    ``dof_growth_rates`` the whole-run fitted growth rate [1/s] of every DOF's envelope.
    ``t_abscissa_s``/``frozen_abscissa_per_s`` is the frozen-time spectral abscissa along the run.
    """

    scenario: str
    design: str
    trajectory: Trajectory
    envelope: Envelope
    envelope_dof: str
    dof_growth_rates: Mapping[str, float]
    t_abscissa_s: np.ndarray
    frozen_abscissa_per_s: np.ndarray
    description: str = ""

    @property
    def diverged(self) -> bool:
        return self.trajectory.diverged

    @property
    def divergence_time_s(self) -> float | None:
        return self.trajectory.divergence_time_s

    @property
    def amplitude_ratio(self) -> np.ndarray:
        """||z(t)|| / ||z(0)|| (scaled-state norm)."""
        return self.trajectory.amplitude / self.trajectory.amplitude0

    def to_summary(self) -> dict:
        tr, env = self.trajectory, self.envelope
        ratio = self.amplitude_ratio
        return {
            "scenario": self.scenario,
            "design": self.design,
            "diverged": bool(tr.diverged),
            "divergence_time_s": _f(tr.divergence_time_s),
            "divergence_factor": float(tr.divergence_factor),
            "completed": tr.completed,
            "integrated_until_s": float(tr.t_s[-1]),
            "final_amplitude_ratio": float(ratio[-1]),
            "peak_amplitude_ratio": float(ratio.max()),
            "growth_rate_per_s": _f(env.growth_rate),
            "envelope_dof": self.envelope_dof,
            "dof_growth_rates_per_s": {k: _f(v) for k, v in self.dof_growth_rates.items()},
            "window_growth_rates_per_s": [_f(x) for x in env.window_growth_rate],
            "window_start_s": [float(x) for x in env.window_start_s],
            "frozen_max_growth_rate_per_s": float(np.max(self.frozen_abscissa_per_s)),
            "frozen_mean_growth_rate_per_s": float(np.mean(self.frozen_abscissa_per_s)),
            "method": tr.method,
            "samples": int(tr.t_s.size),
            "wall_time_s": float(tr.wall_time_s),
            "message": tr.message,
        }

    def headline(self) -> str:
        if self.diverged:
            return f"diverged at t = {self.divergence_time_s:.3f} s"
        return (
            f"bounded over {self.trajectory.t_s[-1]:.3g} s (peak ratio {self.amplitude_ratio.max():.3g}, "
            f"fitted growth {self.envelope.growth_rate:.3g} 1/s)"
        )


def analyse(
    scenario: str,
    design: str,
    trajectory: Trajectory,
    t_abscissa_s: np.ndarray,
    frozen_abscissa_per_s: np.ndarray,
    window_s: float | None = None,
    description: str = "",
) -> RunResult:
    """Envelope analysis of a trajectory (dominant DOF by peak displacement)."""
    envs = {
        d: envelope(trajectory.t_s, np.abs(trajectory.q[:, i]), window_s, amplitude0=trajectory.amplitude0)
        for i, d in enumerate(trajectory.dof_names)
    }
    dom = max(envs, key=lambda d: float(np.max(np.abs(trajectory.dof(d)))))
    env = envs[dom]
    return RunResult(
        scenario=scenario,
        design=design,
        trajectory=trajectory,
        envelope=env,
        envelope_dof=dom,
        dof_growth_rates={d: e.growth_rate for d, e in envs.items()},
        t_abscissa_s=np.asarray(t_abscissa_s),
        frozen_abscissa_per_s=np.asarray(frozen_abscissa_per_s),
        description=description,
    )


def _slug(s: str) -> str:
    return re.sub(r"[^A-Za-z0-9_\-]+", "_", s).strip("_")


@dataclass(frozen=True)
class TimeDomainStudy:
    """Several runs (scenarios x designs) with findings (statements comparing with the seed)."""

    name: str
    runs: tuple[RunResult, ...]
    findings: tuple[str, ...] = ()
    extras: Mapping[str, object] = field(default_factory=dict)

    def scenarios(self) -> list[str]:
        return list(dict.fromkeys(r.scenario for r in self.runs))

    def run(self, scenario: str, design: str) -> RunResult:
        for r in self.runs:
            if r.scenario == scenario and r.design == design:
                return r
        raise KeyError(f"no run ({scenario!r}, {design!r}); runs: {[(r.scenario, r.design) for r in self.runs]}")

    def to_summary(self) -> dict:
        per: dict[str, dict] = {}
        for r in self.runs:
            per.setdefault(r.scenario, {})[r.design] = r.to_summary()
        out: dict = {"name": self.name, "runs": per, "findings": list(self.findings)}
        for key, val in self.extras.items():
            out[key] = val.to_summary() if hasattr(val, "to_summary") else val
        return out

    def report_markdown(self, fig_dir: pathlib.Path, rel: str) -> str:
        from . import plots

        fig_dir.mkdir(parents=True, exist_ok=True)
        lines = [f"### Time-domain study: {self.name}", ""]
        for sc in self.scenarios():
            runs = [r for r in self.runs if r.scenario == sc]
            lines += [f"#### Scenario `{sc}`", ""]
            if runs[0].description:
                lines += [runs[0].description, ""]
            lines += ["| design | diverged | divergence time [s] | peak ratio | final ratio | fitted growth [1/s] | frozen max sigma [1/s] |",
                      "|---|---|---|---|---|---|---|"]
            for r in runs:
                s = r.to_summary()
                dt = "-" if s["divergence_time_s"] is None else f"{s['divergence_time_s']:.3f}"
                g = "-" if s["growth_rate_per_s"] is None else f"{s['growth_rate_per_s']:.4g}"
                lines.append(
                    f"| {r.design} | {'yes' if r.diverged else 'no'} | {dt} | {s['peak_amplitude_ratio']:.3g} | "
                    f"{s['final_amplitude_ratio']:.3g} | {g} | {s['frozen_max_growth_rate_per_s']:.4g} |"
                )
            lines.append("")
            if len(runs) > 1:
                name = f"td_{_slug(self.name)}_{_slug(sc)}_compare.png"
                plots.plot_comparison(runs, fig_dir / name)
                lines += [f"![{sc}: designs compared]({rel}/{name})", ""]
            for r in runs:
                name = f"td_{_slug(self.name)}_{_slug(sc)}_{_slug(r.design)}.png"
                plots.plot_response(r, fig_dir / name)
                lines += [f"![{sc}, {r.design}]({rel}/{name})", ""]
        for key, val in self.extras.items():
            if hasattr(val, "report_markdown"):
                lines.append(val.report_markdown(fig_dir, rel))
        if self.findings:
            lines += ["**Findings**", ""] + [f"- {f}" for f in self.findings] + [""]
        return "\n".join(lines)
