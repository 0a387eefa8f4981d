"""The seed's checkable claims in the seed's order, every value computed with the library.

Each claim function takes a :class:`~tmd_design.seed_study.context.ClaimContext` and returns one or
more :class:`~tmd_design.seed_study.result.Claim` rows (one per host where the verdict differs
between hosts). Verdicts: ``yes`` (holds), ``no`` (contradicted), ``partly`` (the direction or part
of the statement holds, the number or the rest does not), ``depends`` (on a modelling choice the
seed does not state). The functions live in :mod:`.claims_base` (the seed's base model),
:mod:`.claims_tmd` (the TMD hosts) and :mod:`.claims_nondim` (the nondimensional form).
"""

from __future__ import annotations

from collections.abc import Callable

from .claims_base import (
    claim_asymmetric_damping,
    claim_coalescence,
    claim_damping_robust,
    claim_geometric,
    claim_kx_kc,
    claim_ky_detuning,
    claim_ky_oscillation,
    claim_ky_threshold,
    claim_mu_crit,
    claim_symmetric_damping,
    claim_td_critical,
    claim_td_stable,
    claim_td_unstable,
)
from .claims_nondim import claim_collapse, claim_k12_sign, claim_nondim_design_map, claim_pi2
from .claims_tmd import (
    claim_calibration,
    claim_conclusion_design,
    claim_conclusion_robust,
    claim_constant_sinusoidal,
    claim_drift_no_tmd,
    claim_drift_residual,
    claim_prog_reg_no_tmd,
    claim_prog_reg_tmd,
    claim_progressive_no_tmd,
    claim_progressive_tmd,
    claim_tmd_recommended,
    claim_tmd_stable_region,
    claim_tmd_unstable_region,
    claim_tmd_zero_damping,
)
from .context import ClaimContext
from .result import Claim


CATALOGUE: tuple[Callable[[ClaimContext], tuple[Claim, ...]], ...] = (
    claim_mu_crit,
    claim_coalescence,
    claim_kx_kc,
    claim_ky_detuning,
    claim_symmetric_damping,
    claim_asymmetric_damping,
    claim_damping_robust,
    claim_td_stable,
    claim_td_critical,
    claim_td_unstable,
    claim_geometric,
    claim_ky_threshold,
    claim_ky_oscillation,
    claim_calibration,
    claim_tmd_unstable_region,
    claim_tmd_stable_region,
    claim_tmd_zero_damping,
    claim_tmd_recommended,
    claim_drift_no_tmd,
    claim_drift_residual,
    claim_constant_sinusoidal,
    claim_progressive_no_tmd,
    claim_progressive_tmd,
    claim_prog_reg_no_tmd,
    claim_prog_reg_tmd,
    claim_k12_sign,
    claim_pi2,
    claim_collapse,
    claim_nondim_design_map,
    claim_conclusion_design,
    claim_conclusion_robust,
)

SECTIONS = (
    "Stability Analysis",
    "Mechanisms of Instability",
    "Stiffness Variation",
    "Impact of Viscous Damping",
    "Time-Domain Verification of Stability",
    "Analysis of Geometric Nonlinearity",
    "Analysis of Stiffness Variation",
    "Model Calibration",
    "TMD Parameter Study Results",
    "Time-Domain Verification and Robustness Study",
    "Constant sinusoidal oscillation",
    "Progressive Oscillation",
    "Progressive-Regressive Oscillation",
    "Nondimensional System Matrices",
    "Key Dimensionless Groups",
    "Pi Groups Sweep Study and the Stability Boundary",
    "Nondimensional TMD Design Space",
    "Conclusion",
)


def evaluate_catalogue(ctx: ClaimContext) -> tuple[Claim, ...]:
    """Every claim of :data:`CATALOGUE`, in the seed's order."""
    return tuple(c for fn in CATALOGUE for c in fn(ctx))
