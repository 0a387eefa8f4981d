"""Time-varying parameter scenarios: user expressions of t and the seed's three drift presets.

A :class:`ParameterVariation` makes one model parameter a function of time, either as a factor on
its nominal value (``kind="factor"``: p(t) = r(t) * p_nominal, the drift convention r on ky) or
as an absolute value (``kind="absolute"``: p(t) = expression, e.g. the seed's
ky(t) = 25 + 5 sin(2 pi t) N/m). The parameter is resolved on the model it is applied to by
:meth:`tmd_design.core.Drift.resolve`, so the virtual name ``ky_drift`` (the factor on the model
family's drift target) works on every model. Expressions are strings parsed by
:func:`tmd_design.timedomain.expressions.parse_expression`.

Seed robustness presets (drift factor r(t) on the stiffness ky, 1 Hz, 4 s; the seed text gives
the progressive range [0.95, 1.05] -> [0.7, 1.3] over 4 s, i.e. amplitude 0.05 -> 0.30, and says
the progressive-regressive disturbance "subsides after t = 3 s"; the other numbers are ours):

* ``constant_sinusoidal``: r = 1 + a sin(2 pi f t), a = 0.30;
* ``progressive``: a(t) = a0 + (a1 - a0) min(t / T_ramp, 1), a0 = 0.05, a1 = 0.30, T_ramp = 4 s;
* ``progressive_regressive``: a(t) rises linearly a0 -> a_peak until t_peak = 2 s and falls back to
  a0 at t_end = 4 s (triangle), then stays a0.
"""

from __future__ import annotations

import inspect
from collections.abc import Mapping
from dataclasses import dataclass, field
import casadi as ca

from ..core import DRIFT, Drift
from ..core.drift import Kind
from ..spec.presets import PRESET_DURATION_S, PRESETS, preset_expression, preset_options
from .expressions import parse_expression

__all__ = ["PRESETS", "PRESET_DURATION_S", "ParameterVariation", "Scenario", "preset_expression", "preset_options",
           "drift_scenarios"]


@dataclass(frozen=True)
class ParameterVariation:
    """One parameter as a function of time.

    Parameters
    ----------
    parameter
        Model parameter name, e.g. ``"ky_N_per_m"``, or ``"ky_drift"`` (the drift factor on the
        model's drift target; :class:`tmd_design.core.Drift`).
    expression
        Expression string of ``t`` [s].
    kind
        ``"factor"`` (multiplies the nominal value) or ``"absolute"`` (SI value).
    label
        Short description for plots and reports.
    """

    parameter: str
    expression: str
    kind: Kind = "factor"
    label: str = ""

    def __post_init__(self) -> None:
        # Resolving against a placeholder target checks the kind (and that ky_drift is a factor)
        # with Drift's own messages before any model is at hand.
        self.drift("drift_target")
        parse_expression(self.expression, ca.SX.sym("t"))  # fail early with the parser's message

    def drift(self, drift_target: str) -> Drift:
        """The drifting SI parameter on a model whose drift target is ``drift_target``."""
        return Drift.resolve(self.parameter, drift_target, self.kind)

    def sx(self, t: ca.SX) -> ca.SX:
        """The expression as SX of ``t``: the factor r(t) or the SI value, by ``kind``
        (:meth:`tmd_design.core.Drift.value` turns it into the parameter's value)."""
        return parse_expression(self.expression, t)


@dataclass(frozen=True)
class Scenario:
    """What to integrate: duration, fixed parameter overrides, variations, initial state.

    ``initial_displacement_m`` / ``initial_velocity_m_per_s`` map DOF names to values (missing
    DOFs start at rest at 0).
    """

    name: str
    duration_s: float
    variations: tuple[ParameterVariation, ...] = ()
    parameters: Mapping[str, float] = field(default_factory=dict)
    initial_displacement_m: Mapping[str, float] = field(default_factory=lambda: {"y": 1e-3})
    initial_velocity_m_per_s: Mapping[str, float] = field(default_factory=dict)
    description: str = ""

    def __post_init__(self) -> None:
        if not self.duration_s > 0:
            raise ValueError(f"duration_s must be > 0, got {self.duration_s}")
        object.__setattr__(self, "variations", tuple(self.variations))
        object.__setattr__(self, "parameters", dict(self.parameters))
        object.__setattr__(self, "initial_displacement_m", dict(self.initial_displacement_m))
        object.__setattr__(self, "initial_velocity_m_per_s", dict(self.initial_velocity_m_per_s))

    def with_parameters(self, values: Mapping[str, float]) -> "Scenario":
        return Scenario(
            self.name, self.duration_s, self.variations, {**self.parameters, **values},
            self.initial_displacement_m, self.initial_velocity_m_per_s, self.description,
        )


def drift_scenarios(
    parameter: str = DRIFT,
    duration_s: float = PRESET_DURATION_S,
    initial_displacement_m: Mapping[str, float] | None = None,
    **options: float,
) -> tuple[Scenario, ...]:
    """The seed's three TMD robustness scenarios as factor variations of ``parameter``
    (default ``ky_drift``: the model's drift target).

    ``options`` (e.g. ``frequency_hz``) go to every preset that accepts them.
    """
    out = []
    for name, fn in PRESETS.items():
        allowed = set(inspect.signature(fn).parameters)
        expr = preset_expression(name, **{k: v for k, v in options.items() if k in allowed})
        out.append(
            Scenario(
                name=name,
                duration_s=duration_s,
                variations=(ParameterVariation(parameter, expr, "factor", f"r(t) = {expr}"),),
                initial_displacement_m=dict(initial_displacement_m or {"y": 1e-3}),
                description=f"drift preset '{name}' on {parameter}",
            )
        )
    return tuple(out)
