"""The ``time_domain`` section: integrations of named scenarios for named designs.

Example::

    time_domain:
      designs:
        - name: reference_tmd
          tmds: [{name: tmd1, dof: y, mass_ratio: 0.05, tuning_ratio: 1.0, damping_ratio: 0.1,
                  reference_frequency_hz: 260}]
      runs:
        - name: progressive
          duration_s: 4
          variations: [{parameter: ky_N_per_m, preset: progressive}]
          designs: [no_tmd, reference_tmd]
        - name: ky_across_boundary
          duration_s: 30
          set: {mu: 0.5}
          variations: [{parameter: ky_N_per_m, kind: absolute, expression: "25 + 5*sin(2*pi*t)"}]
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from .base import Finite, Name, Positive, Strict
from .expressions import check_expression
from .presets import preset_expression
from .model import TMDSpec

PresetName = Literal["constant_sinusoidal", "progressive", "progressive_regressive"]


class VariationSpec(Strict):
    """One parameter as a function of time: an ``expression`` of t or a named ``preset``.

    ``kind: factor`` multiplies the nominal value (the drift convention r(t)); ``kind: absolute``
    gives the SI value. Presets (factor only) take ``preset_options`` such as ``amplitude``,
    ``frequency_hz``, ``amplitude_start``, ``amplitude_end``, ``ramp_s``, ``amplitude_peak``,
    ``peak_s``, ``end_s`` (see tmd_design.timedomain.scenarios for the defaults).
    """

    parameter: Annotated[str, Field(min_length=1)]
    kind: Literal["factor", "absolute"] = "factor"
    expression: str | None = None
    preset: PresetName | None = None
    preset_options: dict[str, Finite] = {}

    @model_validator(mode="after")
    def _one_source(self) -> "VariationSpec":
        if (self.expression is None) == (self.preset is None):
            raise ValueError("give exactly one of 'expression' (a function of t) or 'preset'")
        if self.preset is not None:
            if self.kind != "factor":
                raise ValueError("presets define a drift factor r(t): use kind: factor")
            try:
                preset_expression(self.preset, **self.preset_options)
            except (KeyError, ValueError) as exc:
                raise ValueError(str(exc).strip("'\"")) from None
        else:
            if self.preset_options:
                raise ValueError("preset_options only apply with 'preset'")
            check_expression(self.expression)
        return self

    def expression_text(self) -> str:
        return self.expression if self.expression is not None else preset_expression(self.preset, **self.preset_options)


class DesignSpec(Strict):
    """A named TMD configuration (empty ``tmds``: the bare host). ``no_tmd`` always exists."""

    name: Name
    tmds: list[TMDSpec] = []


class TimeDomainRunSpec(Strict):
    """One scenario, integrated for each of ``designs``."""

    name: Name
    model: Literal["linear", "geometric_nonlinear"] = "linear"
    duration_s: Positive
    samples_per_period: Annotated[int, Field(ge=4, le=2000)] = 30
    output_points: Annotated[int, Field(ge=3, le=5_000_000)] | None = None
    initial_displacement_m: dict[str, Finite] = {"x": 1e-3}
    initial_velocity_m_per_s: dict[str, Finite] = {}
    set: dict[str, Finite] = {}
    variations: list[VariationSpec] = []
    designs: list[Name] = ["no_tmd"]
    divergence_factor: Annotated[float, Field(gt=1.0, le=1e12)] = 1e6
    anchor_distance_m: Positive = 1.0
    friction_normal: Literal["consistent", "seed"] = "consistent"
    growth_window_s: Positive | None = None
    description: str = ""

    @model_validator(mode="after")
    def _checks(self) -> "TimeDomainRunSpec":
        if not self.designs:
            raise ValueError("designs must name at least one design (e.g. no_tmd)")
        if len(set(self.designs)) != len(self.designs):
            raise ValueError(f"designs listed twice: {self.designs}")
        if self.model == "geometric_nonlinear" and self.designs != ["no_tmd"]:
            raise ValueError("the geometric nonlinear model has no TMD variant: use designs: [no_tmd]")
        if not any(abs(v) > 0 for v in [*self.initial_displacement_m.values(), *self.initial_velocity_m_per_s.values()]):
            raise ValueError("the initial perturbation is zero: give a nonzero initial_displacement_m or velocity")
        params = [v.parameter for v in self.variations]
        if len(set(params)) != len(params):
            raise ValueError(f"a parameter varies twice: {params}")
        return self


class TimeDomainSpec(Strict):
    """Integrator settings, extra designs and the runs."""

    method: Literal["adams", "bdf", "rk"] = "adams"
    rtol: Annotated[float, Field(gt=0, le=1e-3)] = 1e-10
    designs: list[DesignSpec] = []
    runs: list[TimeDomainRunSpec]

    @model_validator(mode="after")
    def _unique(self) -> "TimeDomainSpec":
        names = [d.name for d in self.designs]
        if "no_tmd" in names:
            raise ValueError("'no_tmd' is predefined (the bare host); do not redefine it")
        if len(set(names)) != len(names):
            raise ValueError(f"design names must be unique: {names}")
        runs = [r.name for r in self.runs]
        if len(set(runs)) != len(runs):
            raise ValueError(f"run names must be unique: {runs}")
        return self
