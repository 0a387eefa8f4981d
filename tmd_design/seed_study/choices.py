"""The hosts and the modelling choices of the claims check, in words, with the numbers read from the
loaded problems (never restated)."""

from __future__ import annotations

import math

from ..core import REFERENCE_TMD_RATIOS
from .context import BASE, ClaimContext
from .hosts import LoadedHost


def _values(nominal) -> str:
    return ", ".join(f"{k} = {v:.10g}" for k, v in nominal.items())


def _loaded(h: LoadedHost) -> str:
    how = "calibrated by its own calibration section" if h.calibration is not None else "as written"
    return f"the host of {h.path.name}, {how}: {' '.join(h.problem.description.split())}"


def host_descriptions(ctx: ClaimContext, problem_name: str = "") -> tuple[tuple[str, str], ...]:
    """(name, description) of the base model, the main host and the variant."""
    own = f"the model section of {problem_name}" if problem_name else "the problem's own model"
    return ((BASE, f"{own} (the seed's base model): {_values(ctx.base.nominal)}"),
            (ctx.main_name, _loaded(ctx.main_host) + f" Calibrated values: {_values(ctx.main.nominal)}."),
            (ctx.variant_name, _loaded(ctx.variant_host)))


def _modal_fraction(nominal, frequency_hz: float) -> float:
    """Damping d as a fraction of 2 m omega (the modal damping ratio it amounts to at ``frequency_hz``)."""
    return nominal["dy_N_s_per_m"] / (2.0 * nominal["m_kg"] * 2.0 * math.pi * frequency_hz)


def modelling_choices(ctx: ClaimContext) -> tuple[str, ...]:
    """The choices the seed leaves open, as made here."""
    f, s = ctx.target_frequency_hz, ctx.target_growth_rate_per_s
    main, var = ctx.main.nominal, ctx.variant.nominal
    zeta = ctx.modal_damping_ratio
    damping = (f"{100 * zeta:g} % modal damping on both DOFs at {f:g} Hz (d = 2 * {zeta:g} * m * 2 pi {f:g} = "
               f"{main['dy_N_s_per_m']:.2f} N s/m)" if zeta is not None
               else f"structural damping d = {main['dy_N_s_per_m']:.2f} N s/m")
    mass, _, zt = REFERENCE_TMD_RATIOS
    return (
        f"{ctx.main_name} ({ctx.main_host.path.name}): its model section's shape with the free parameters of "
        f"its calibration section, calibrated (IPOPT, tmd_design.calibration) to {s:g} + i 2 pi {f:g} with {damping}; "
        "the seed states no damping.",
        f"{ctx.variant_name} ({ctx.variant_host.path.name}): the same mode on another model shape (d = "
        f"{var['dy_N_s_per_m']:.2f} N s/m, about {100 * _modal_fraction(var, f):.2f} % modal), the model on which a "
        f"TMD tuned to {f:g} Hz stabilises.",
        f"TMD: on y, mass ratio to the host mass ({ctx.main.nominal['m_kg']:g} kg), tuned to {f:g} Hz, i.e. the "
        "unstable frequency (tuning ratio 1); damping ratio relative to the TMD's own critical damping. The seed "
        "does not state its tuning.",
        "Drift: the factor r multiplies k_y (k_y/k_x = r); in the springs model it also scales the friction coupling "
        "mu (k_y + k/2). Time-domain presets at 1 Hz over 4 s, divergence declared at 1e6 x the initial amplitude.",
        "Friction normal stiffness: the y springs (ky + k sin^2 a; the seed's dimensional model). In the geometric "
        "model, both ky + k cos^2 beta (consistent) and the seed's ky + k sin beta cos beta are run.",
        f"Geometric model: anchor at distance L = {ctx.anchor_distance_m:g} m, x(0) = 0.01 m (the seed gives "
        f"neither). Seed TMD = {100 * mass:g} % / {100 * zt:g} %.",
    )
