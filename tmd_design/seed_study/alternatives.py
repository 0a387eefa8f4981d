"""Where the seed's modelling choices are unknown: how the conclusions move under the alternatives.

Each function recomputes one conclusion under the alternatives of one choice (structural damping,
TMD tuning, which stiffness the drift acts on, anchor distance of the geometric model) and returns
:class:`~tmd_design.seed_study.result.Alternative` rows. Cheap by construction: eigenvalue sweeps,
a few calibrations (the main problem's own calibration section with another structural damping)
and short integrations.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..models import SymbolicModel
from ..stability import spectral_abscissa
from ..timedomain import GeometricOscillator, IntegratorOptions, Scenario, analyse, simulate_geometric
from .context import BASE, ClaimContext, host_space
from .mechanics import growth_rate, natural_frequencies_hz
from .result import Alternative

MAP_MASS = np.linspace(0.01, 0.15, 29)
MAP_DAMPING = np.linspace(0.01, 0.30, 30)
TUNING_SCAN = np.linspace(0.3, 1.5, 601)
DAMPING_ALTERNATIVES = (0.005, 0.01, 0.02)  # modal damping ratios of the main host
ANCHOR_ALTERNATIVES_M = (0.1, 1.0, 10.0)


def stable_fraction(ctx: ClaimContext, host: SymbolicModel, tuning_ratio: float = 1.0) -> float:
    """Stable fraction of the seed's TMD map (1-15 % x 1-30 %, coarse grid) at a tuning ratio."""
    M, Z = np.meshgrid(MAP_MASS, MAP_DAMPING)
    A = ctx.tmd_space(host).state_matrices({"tmd1_mass_ratio": M.ravel(), "tmd1_damping_ratio": Z.ravel(),
                                            "tmd1_tuning_ratio": np.full(M.size, tuning_ratio)})
    return float(np.mean(spectral_abscissa(A) <= 0.0))


def best_tuning(ctx: ClaimContext, host: SymbolicModel) -> tuple[float, float]:
    """(tuning ratio to the target frequency, growth rate) minimising the 5 %/10 % TMD's spectral abscissa."""
    s = spectral_abscissa(ctx.tmd_space(host).state_matrices({"tmd1_tuning_ratio": TUNING_SCAN}))
    i = int(np.argmin(s))
    return float(TUNING_SCAN[i]), float(s[i])


def _seed_tmd_sigma(ctx: ClaimContext, host: SymbolicModel, tuning_ratio: float = 1.0) -> float:
    return growth_rate(ctx.tmd_space(host), {"tmd1_tuning_ratio": tuning_ratio})


def alt_damping(ctx: ClaimContext) -> tuple[Alternative, ...]:
    out = []
    f = ctx.target_frequency_hz
    for zeta in DAMPING_ALTERNATIVES:
        host, _ = ctx.recalibrated_main(zeta)
        chosen = zeta == ctx.modal_damping_ratio
        s = _seed_tmd_sigma(ctx, host)
        frac = stable_fraction(ctx, host)
        g, sb = best_tuning(ctx, host)
        out.append(Alternative(
            f"structural damping of {ctx.main_name}", f"{100 * zeta:g} % modal at {f:g} Hz"
            + (" (chosen)" if chosen else ""), ctx.main_name + " (recalibrated, seed ratios)",
            f"mu = {host.nominal['mu']:.5f}; 5 %/10 % TMD at {f:g} Hz: sigma = {s:+.2f} 1/s; map stable fraction "
            f"{100 * frac:.0f} %; best tuning {g:.3f} x {f:g} Hz gives {sb:+.2f} 1/s",
            "seed's TMD stabilises" if s < 0 else (f"unstable at {f:g} Hz tuning; " + ("a detuned TMD stabilises"
                                                                                    if sb < 0 else "no tuning stabilises"))))
    return tuple(out)


def _tuning_cases(ctx: ClaimContext, host: SymbolicModel, g: float) -> list[tuple[str, float | None]]:
    """(label, TMD frequency [Hz], None for the best tuning) of the tunings compared."""
    f0 = ctx.target_frequency_hz
    f1, f2 = natural_frequencies_hz(host)
    fy = math.sqrt(host.nominal["ky_N_per_m"] / host.nominal["m_kg"]) / (2 * math.pi)
    edge = f" (edge of the scanned 0.3-1.5 x {f0:g} Hz)" if g in (TUNING_SCAN[0], TUNING_SCAN[-1]) else ""
    return [(f"{f0:g} Hz, the unstable mode (chosen)", f0),
            (f"lower natural frequency {f1:.1f} Hz", f1), (f"upper natural frequency {f2:.1f} Hz", f2),
            (f"sqrt(k_y/m) = {fy:.1f} Hz", fy), (f"best for 5 %/10 %: {g * f0:.1f} Hz" + edge, None)]


def alt_tuning(ctx: ClaimContext) -> tuple[Alternative, ...]:
    out = []
    for name in ctx.tmd_hosts:
        host = ctx.host(name)
        g, sb = best_tuning(ctx, host)
        for label, f in _tuning_cases(ctx, host, g):
            gamma = g if f is None else f / ctx.target_frequency_hz
            s = sb if f is None else _seed_tmd_sigma(ctx, host, gamma)
            frac = stable_fraction(ctx, host, gamma)
            out.append(Alternative("TMD tuning (seed: not stated)", label, name,
                                   f"5 %/10 % TMD: sigma = {s:+.2f} 1/s; map stable fraction {100 * frac:.0f} %",
                                   "stabilises" if s < 0 else "does not stabilise"))
    return tuple(out)


def alt_drift_target(ctx: ClaimContext) -> tuple[Alternative, ...]:
    r = np.linspace(0.7, 1.3, 601)
    out = []
    for name in ctx.tmd_hosts:
        host = ctx.host(name)
        # The drift as the seed states it (k_y = r k_y0) or as k_y/k_x = r through k_x = k_x0 / r.
        for label, columns in (("k_y = r k_y0 (chosen)", {"ky_drift": r}),
                               ("k_x = k_x0 / r", {"kx_N_per_m": (1.0 / r) * host.nominal["kx_N_per_m"]})):
            s0 = spectral_abscissa(host_space(host).state_matrices(columns))
            s1 = spectral_abscissa(ctx.tmd_space(host).state_matrices(columns))
            unstable = r[s1 > 0]
            span = f"[{unstable.min():.3f}, {unstable.max():.3f}]" if unstable.size else "none"
            out.append(Alternative("stiffness the drift k_y/k_x = r acts on", label, name,
                                   f"no TMD peak {s0.max():.2f} 1/s; with 5 %/10 % TMD unstable r in {span} "
                                   f"(grid), peak {s1.max():.2f} 1/s",
                                   "residual region above ~1.1, ~2 1/s" if unstable.size and unstable.min() > 1.0
                                   and s1.max() < 5 else "differs from the seed's robustness curve"))
    return tuple(out)


def alt_anchor(ctx: ClaimContext) -> tuple[Alternative, ...]:
    out = []
    sc = Scenario("geometric_mu_0.5", 40.0, parameters={"mu": 0.5}, initial_displacement_m={"x": 0.01})
    for L in ANCHOR_ALTERNATIVES_M:
        g = GeometricOscillator(dict(ctx.base.nominal), L, "consistent")
        traj, ta, sig = simulate_geometric(g, sc, IntegratorOptions())
        r = analyse(sc.name, "geometric", traj, ta, sig, anchor_distance_m=L)
        rates = r.envelope.finite_window_rates_per_s
        b = traj.extra["beta_deg"]
        saturated = bool(np.any(rates < 0))
        out.append(Alternative("anchor distance L of the geometric model (x(0) = 0.01 m, 40 s)",
                               f"L = {L:g} m" + (" (chosen)" if L == ctx.anchor_distance_m else ""), BASE,
                               f"{'diverged' if r.diverged else 'bounded'}; window growth {rates[0]:.3f} .. "
                               f"{rates[-1]:+.3f} 1/s; beta {b.min():.0f} .. {b.max():.0f} deg",
                               "saturates within 40 s" if saturated else "no saturation within 40 s (seed's reading)"))
    return tuple(out)


ALTERNATIVES: tuple[Callable[[ClaimContext], tuple[Alternative, ...]], ...] = (
    alt_damping, alt_tuning, alt_drift_target, alt_anchor)


def evaluate_alternatives(ctx: ClaimContext) -> tuple[Alternative, ...]:
    return tuple(a for fn in ALTERNATIVES for a in fn(ctx))
