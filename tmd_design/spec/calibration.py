"""YAML section ``calibration``: fit the model to one measured unstable mode.

Example::

    calibration:
      target: {frequency_hz: 260.0, growth_rate_per_s: 12.8}
      free:
        - {parameterisation: stiffness_scale, bounds: [1.0e3, 1.0e7]}
        - {parameter: mu, bounds: [0.0, 1.0]}
      structural_damping: {modal_damping_ratio: 0.01}
      multistart: 8

Conventions: ``frequency_hz`` is the damped frequency Im(lambda) / (2 pi); ``growth_rate_per_s`` is
Re(lambda) (positive = unstable). A damping ratio may replace the growth rate, but only with an
explicit ``damping_convention``: ``classical`` zeta = -Re / |lambda| or ``squeal``
zeta = -2 Re / |Im| (complex eigenvalue analysis; negative means unstable).
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from .base import Finite, NonNegative, Positive, Range, Strict
from .signal import SignalSource

PARAMETERISATIONS = ("stiffness_scale", "ky_ratio")


class CalibrationTarget(Strict):
    """The measured mode: frequency plus growth rate or damping ratio, or a signal to identify it from.

    A signal target reads ``target: {signal: data/x.csv, channel: accel_m_per_s2}`` (the fields of
    :class:`tmd_design.spec.signal.SignalSource`); the pipeline identifies the mode before calibrating.
    """

    frequency_hz: Positive | None = None
    growth_rate_per_s: Finite | None = None
    damping_ratio: Finite | None = None
    damping_convention: Literal["classical", "squeal"] | None = None
    signal: str | None = None
    channel: str | None = None
    sample_rate_hz: Positive | None = None
    t_start_s: Finite | None = None
    t_end_s: Finite | None = None
    max_frequency_hz: Positive | None = None

    def signal_source(self) -> SignalSource | None:
        """The signal part as an identification request (None for explicit numbers)."""
        if self.signal is None:
            return None
        return SignalSource(signal=self.signal, channel=self.channel, sample_rate_hz=self.sample_rate_hz,
                            t_start_s=self.t_start_s, t_end_s=self.t_end_s, max_frequency_hz=self.max_frequency_hz)

    @model_validator(mode="after")
    def _one_definition(self) -> CalibrationTarget:
        numbers = (self.frequency_hz, self.growth_rate_per_s, self.damping_ratio, self.damping_convention)
        signal_only = (self.channel, self.sample_rate_hz, self.t_start_s, self.t_end_s, self.max_frequency_hz)
        if self.signal is None and any(v is not None for v in signal_only):
            raise ValueError("channel, sample_rate_hz, t_start_s, t_end_s, max_frequency_hz belong to a `signal` target")
        if self.signal is not None:
            if any(v is not None for v in numbers):
                raise ValueError("give either `signal` or explicit numbers (frequency_hz, ...), not both")
            return self
        if self.frequency_hz is None:
            raise ValueError("target needs `frequency_hz` (damped frequency, Hz) or a `signal`")
        if (self.growth_rate_per_s is None) == (self.damping_ratio is None):
            raise ValueError("target needs exactly one of `growth_rate_per_s` and `damping_ratio`")
        if self.damping_ratio is not None and self.damping_convention is None:
            raise ValueError(
                "`damping_ratio` needs `damping_convention`: classical (-Re/|lambda|) or "
                "squeal (-2 Re/|Im|); the two differ by about a factor 2"
            )
        if self.growth_rate_per_s is not None and self.damping_convention is not None:
            raise ValueError("`damping_convention` applies to `damping_ratio` only")
        if self.damping_convention == "classical" and not -1.0 < self.damping_ratio < 1.0:
            raise ValueError("a classical damping ratio of an oscillating mode lies in (-1, 1)")
        return self

    def resolved(self) -> tuple[float, float]:
        """(frequency_hz, growth_rate [1/s]) from explicit numbers; ValueError for a signal target."""
        if self.signal is not None:
            raise ValueError(
                "signal target: identify the mode first (tmd_design.identify.identify_file) and pass "
                "target_frequency_hz / target_growth_rate to calibrate()"
            )
        f = float(self.frequency_hz)
        if self.growth_rate_per_s is not None:
            return f, float(self.growth_rate_per_s)
        return f, growth_rate_from_damping(f, float(self.damping_ratio), self.damping_convention)


def growth_rate_from_damping(frequency_hz: float, damping_ratio: float, convention: str) -> float:
    """Re(lambda) of a mode with damped frequency ``frequency_hz`` and the given damping ratio.

    classical: zeta = -s / sqrt(s^2 + w^2)  =>  s = -zeta w / sqrt(1 - zeta^2);
    squeal:    zeta = -2 s / w               =>  s = -zeta w / 2.
    """
    w = 2.0 * math.pi * frequency_hz
    if convention == "classical":
        return -damping_ratio * w / math.sqrt(1.0 - damping_ratio**2)
    if convention == "squeal":
        return -0.5 * damping_ratio * w
    raise ValueError(f"unknown damping convention {convention!r}")


class FreeParameter(Strict):
    """One unknown: a named parameterisation or an individual model parameter, with bounds.

    ``stiffness_scale`` multiplies every stiffness (all parameters in N/m, or the model's own
    ``stiffness_scale``), keeping the stiffness ratios; ``ky_ratio`` multiplies ``ky_N_per_m``
    only (the k_y/k_x shape). ``nominal`` is the first start and the centre of the regulariser;
    by default the model's nominal value, or for ``stiffness_scale`` the scale that puts the
    nominal model's mean natural frequency at the target.
    """

    parameterisation: Literal["stiffness_scale", "ky_ratio"] | None = None
    parameter: str | None = None
    bounds: Range
    nominal: Finite | None = None

    @model_validator(mode="after")
    def _one_kind(self) -> FreeParameter:
        if (self.parameterisation is None) == (self.parameter is None):
            raise ValueError("each free entry needs exactly one of `parameterisation` and `parameter`")
        lo, hi = self.bounds
        if self.parameterisation is not None and lo <= 0:
            raise ValueError(f"{self.parameterisation} is a positive factor: bounds must be > 0")
        if self.nominal is not None and not lo <= self.nominal <= hi:
            raise ValueError(f"nominal {self.nominal} lies outside bounds [{lo}, {hi}]")
        return self

    @property
    def name(self) -> str:
        return self.parameterisation or self.parameter


class StructuralDamping(Strict):
    """Structural damping, always explicit: it changes the conclusions.

    Exactly one of: ``modal_damping_ratio`` (d_i = 2 zeta M_ii omega_target on every DOF),
    both ``dx_N_s_per_m`` and ``dy_N_s_per_m`` (absolute), or ``as_modelled: true`` (keep the
    model's own damping, e.g. the D matrix of a matrix model).
    """

    modal_damping_ratio: NonNegative | None = None
    dx_N_s_per_m: NonNegative | None = None
    dy_N_s_per_m: NonNegative | None = None
    as_modelled: bool = False

    @model_validator(mode="after")
    def _one_kind(self) -> StructuralDamping:
        absolute = (self.dx_N_s_per_m, self.dy_N_s_per_m)
        if any(v is not None for v in absolute) and not all(v is not None for v in absolute):
            raise ValueError("give both dx_N_s_per_m and dy_N_s_per_m (no damping is assumed)")
        kinds = [self.modal_damping_ratio is not None, absolute[0] is not None, self.as_modelled]
        if sum(kinds) != 1:
            raise ValueError(
                "structural_damping needs exactly one of: modal_damping_ratio, "
                "{dx_N_s_per_m, dy_N_s_per_m}, as_modelled: true"
            )
        return self

    def describe(self) -> str:
        if self.modal_damping_ratio is not None:
            return f"modal damping ratio {self.modal_damping_ratio:g} on every DOF at the target frequency"
        if self.as_modelled:
            return "the model's own damping (as modelled)"
        return f"dx = {self.dx_N_s_per_m:g} N s/m, dy = {self.dy_N_s_per_m:g} N s/m"


class CalibrationSpec(Strict):
    """Calibration of the host model to one measured unstable mode."""

    target: CalibrationTarget
    free: tuple[FreeParameter, ...]
    structural_damping: StructuralDamping
    multistart: int = Field(default=8, ge=1, le=1000)
    regularisation: Literal["log_deviation"] = "log_deviation"
    select: Literal["closest_to_nominal", "below_crossing", "above_crossing"] = "closest_to_nominal"
    # With several verified branches and a design section: design on every branch ("all") and
    # compare, or only on the selected one ("selected", the others are listed).
    design_branches: Literal["all", "selected"] = "all"
    max_iterations: int = Field(default=500, ge=1)
    verify_rtol: Positive = 1e-6
    random_seed: int = 0

    @model_validator(mode="after")
    def _unique_names(self) -> CalibrationSpec:
        if len(self.free) < 2:
            raise ValueError(
                "the target fixes two numbers (frequency and growth rate): free at least two parameters"
            )
        names = [f.name for f in self.free]
        if len(set(names)) != len(names):
            raise ValueError(f"free parameters repeat: {names}")
        damping = [n for n in names if n.startswith("d") and n.endswith("_N_s_per_m")]
        if damping:
            raise ValueError(f"damping {damping} is an explicit input (structural_damping), not a free parameter")
        return self
