"""Frozen results of time-domain runs: one run (scenario x design) and a study of several.

Plain data (numbers, strings, numpy arrays, nested results): they pickle, and the report
(:mod:`tmd_design.report.render.time_domain`) draws and words them without recomputing anything.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..floquet.result import FloquetResult
from .envelope import Envelope, envelope
from .integrate import Trajectory


@dataclass(frozen=True)
class RunResult:
    """One integrated scenario for one design, with its envelope analysis.

    ``envelope`` is the peak envelope of the displacement with the largest peak (``envelope_dof``);
    ``dof_growth_rates_per_s`` the whole-run fitted growth rate of every DOF's envelope.
    ``t_abscissa_s``/``frozen_abscissa_per_s`` is the frozen-time spectral abscissa along the run.
    ``anchor_distance_m`` is set for runs of the geometric nonlinear model (its anchor distance L),
    None for the linear model.
    """

    kind: ClassVar[str] = "time_domain_run"

    def plot(self, ax=None):
        """The amplitude ratio on a log axis on the given axis or a new figure; returns the figure."""
        from ..report.render.time_domain import draw_amplitude

        return draw_amplitude(self, ax)

    def rows(self) -> list[dict]:
        """One row per output time: t [s], every displacement [m] and velocity [m/s]."""
        tr = self.trajectory
        out = []
        for i, t in enumerate(tr.t_s):
            row = {"t_s": float(t)}
            row.update({f"q_{d}_m": float(tr.q[i, k]) for k, d in enumerate(tr.dof_names)})
            row.update({f"v_{d}_m_per_s": float(tr.v[i, k]) for k, d in enumerate(tr.dof_names)})
            out.append(row)
        return out

    def to_dataframe(self):
        """:meth:`rows` as a pandas DataFrame (pandas optional)."""
        from ..tabular import to_dataframe

        return to_dataframe(self.rows())

    scenario: str
    design: str
    trajectory: Trajectory
    envelope: Envelope
    envelope_dof: str
    dof_growth_rates_per_s: Mapping[str, float]
    t_abscissa_s: np.ndarray = field(repr=False)
    frozen_abscissa_per_s: np.ndarray = field(repr=False)
    description: str = ""
    anchor_distance_m: float | None = None

    @property
    def diverged(self) -> bool:
        return self.trajectory.diverged

    @property
    def divergence_time_s(self) -> float | None:
        return self.trajectory.divergence_time_s

    @property
    def geometric(self) -> bool:
        """True for a run of the geometric nonlinear model."""
        return self.anchor_distance_m is not None

    @property
    def amplitude_ratio(self) -> np.ndarray:
        """||z(t)|| / ||z(0)|| (scaled-state norm)."""
        return self.trajectory.amplitude / self.trajectory.amplitude0


# Peaks fitted only above this many times the integrator's absolute tolerance (or the rounding
# floor of a fixed-step run). Measured on the shipped brake-moan design (progressive drift): its
# decaying response levels off at 6-16 times the tolerance after about 2.3 s; through every peak
# the fitted growth of x is -5.78 1/s, through the peaks above 1e2 to 1e6 times the tolerance
# -13.39 to -13.33 1/s.
RESOLVED_TOLERANCES = 1e4


def resolution(trajectory: Trajectory) -> float:
    """Smallest displacement amplitude [m] of ``trajectory`` that growth-rate fits trust."""
    a0 = trajectory.amplitude0 if np.isfinite(trajectory.amplitude0) else 0.0
    return RESOLVED_TOLERANCES * max(trajectory.absolute_tolerance_m, np.finfo(float).eps * a0)


def analyse(
    scenario: str,
    design: str,
    trajectory: Trajectory,
    t_abscissa_s: np.ndarray,
    frozen_abscissa_per_s: np.ndarray,
    window_s: float | None = None,
    description: str = "",
    anchor_distance_m: float | None = None,
) -> RunResult:
    """Envelope analysis of a trajectory (dominant DOF by peak displacement)."""
    floor = resolution(trajectory)
    envs = {
        d: envelope(trajectory.t_s, np.abs(trajectory.q[:, i]), window_s, amplitude0=trajectory.amplitude0,
                    resolution=floor)
        for i, d in enumerate(trajectory.dof_names)
    }
    dom = max(envs, key=lambda d: float(np.max(np.abs(trajectory.dof(d)))))
    return RunResult(
        scenario=scenario,
        design=design,
        trajectory=trajectory,
        envelope=envs[dom],
        envelope_dof=dom,
        dof_growth_rates_per_s={d: e.growth_rate_per_s for d, e in envs.items()},
        t_abscissa_s=np.asarray(t_abscissa_s),
        frozen_abscissa_per_s=np.asarray(frozen_abscissa_per_s),
        description=description,
        anchor_distance_m=None if anchor_distance_m is None else float(anchor_distance_m),
    )


@dataclass(frozen=True)
class TimeDomainStudy:
    """Several runs (scenarios x designs), with the drift checks of the seed's robustness study.

    Parameters
    ----------
    name
        Study name (``time_domain`` for a problem's own runs, ``drift_scenarios`` for the automatic
        drift scenarios).
    runs
        Every run, in the order integrated.
    floquet
        (design name, Floquet result) of the periodic drift r = 1 + 0.3 sin(2 pi t) for each design
        checked (the verdict the ``constant_sinusoidal`` time series should agree with).
    nominal_abscissa_per_s
        (design name, spectral abscissa of the design at the nominal stiffness) for each design of
        the robustness study: a design unstable without drift diverges whatever the drift.
    """

    kind: ClassVar[str] = "time_domain"
    name: str
    runs: tuple[RunResult, ...]
    floquet: tuple[tuple[str, FloquetResult], ...] = ()
    nominal_abscissa_per_s: tuple[tuple[str, float], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "runs", tuple(self.runs))
        object.__setattr__(self, "floquet", tuple((str(d), r) for d, r in self.floquet))
        object.__setattr__(self, "nominal_abscissa_per_s",
                           tuple((str(d), float(s)) for d, s in self.nominal_abscissa_per_s))

    def scenarios(self) -> list[str]:
        return list(dict.fromkeys(r.scenario for r in self.runs))

    def designs(self) -> list[str]:
        return list(dict.fromkeys(r.design for r in self.runs))

    def run(self, scenario: str, design: str) -> RunResult:
        for r in self.runs:
            if r.scenario == scenario and r.design == design:
                return r
        raise KeyError(f"no run ({scenario!r}, {design!r}); runs: {[(r.scenario, r.design) for r in self.runs]}")

    def floquet_of(self, design: str) -> FloquetResult | None:
        """The Floquet check of ``design``, None if it has none."""
        return dict(self.floquet).get(design)
