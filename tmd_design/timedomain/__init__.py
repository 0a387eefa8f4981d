"""Time-domain verification with CasADi integrators (CVODES): linear models with time-varying
parameters from expressions of t, the geometric nonlinear 2-DOF model, envelopes and divergence.

Results (:class:`Trajectory`, :class:`Envelope`, :class:`RunResult`, :class:`TimeDomainStudy`) are
plain frozen data; their summaries, tables and figures are :mod:`tmd_design.report.render.time_domain`.
"""

from .envelope import Envelope, crossing_time, envelope, fit_growth_rate, peaks
from .expressions import ExpressionError, expression_function, parse_expression
from .integrate import (
    IntegratorOptions,
    Trajectory,
    frozen_abscissa,
    integrate_second_order,
    parameter_history,
    simulate,
)
from .nonlinear import GeometricOscillator, simulate_geometric
from .result import RunResult, TimeDomainStudy, analyse
from .scenarios import (
    PRESETS,
    ParameterVariation,
    Scenario,
    preset_expression,
    preset_options,
    drift_scenarios,
)
from .study import (
    NO_TMD,
    design_from_spec,
    run_designs,
    run_spec,
    scenario_from_spec,
    drift_scenarios_study,
    reference_tmd_design,
)

__all__ = [
    "NO_TMD",
    "PRESETS",
    "Envelope",
    "ExpressionError",
    "GeometricOscillator",
    "IntegratorOptions",
    "ParameterVariation",
    "RunResult",
    "Scenario",
    "TimeDomainStudy",
    "Trajectory",
    "analyse",
    "crossing_time",
    "design_from_spec",
    "envelope",
    "expression_function",
    "fit_growth_rate",
    "frozen_abscissa",
    "integrate_second_order",
    "parameter_history",
    "parse_expression",
    "peaks",
    "preset_expression",
    "preset_options",
    "run_designs",
    "run_spec",
    "scenario_from_spec",
    "drift_scenarios",
    "drift_scenarios_study",
    "reference_tmd_design",
    "simulate",
    "simulate_geometric",
]

