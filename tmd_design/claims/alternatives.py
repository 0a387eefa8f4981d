"""Where the seed's modelling choices are unknown: how the conclusions move under the alternatives.

Each function recomputes one conclusion under the alternatives of one choice (structural damping,
TMD tuning, which stiffness the drift acts on, anchor distance of the geometric model) and returns
:class:`Alternative` rows. Cheap by construction: eigenvalue sweeps, a few calibrations and short
integrations.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..build import attach
from ..models import SymbolicModel
from ..stability import spectral_abscissa
from ..timedomain import IntegratorOptions, Scenario
from ..timedomain.nonlinear import GeometricOscillator, simulate_geometric
from ..timedomain.result import analyse
from .context import (
    MODEL_LABELS,
    SEED_DAMPING_RATIO,
    SEED_MASS_RATIO,
    TARGET_FREQUENCY_HZ,
    ClaimContext,
    calibrated_main,
    growth_rate,
    tmd_space,
    tmd_spec,
)

MAP_MASS = np.linspace(0.01, 0.15, 29)
MAP_DAMPING = np.linspace(0.01, 0.30, 30)
TUNING_SCAN = np.linspace(0.3, 1.5, 601)


@dataclass(frozen=True)
class Alternative:
    """One modelling choice set to one alternative, and what the checked conclusion becomes."""

    choice: str
    setting: str
    model: str
    result: str
    conclusion: str

    def to_summary(self) -> dict:
        return {"choice": self.choice, "setting": self.setting, "model": self.model, "result": self.result,
                "conclusion": self.conclusion}


def stable_fraction(host: SymbolicModel, tuning_ratio: float = 1.0) -> float:
    """Stable fraction of the seed's TMD map (1-15 % x 1-30 %, coarse grid) at a tuning ratio."""
    M, Z = np.meshgrid(MAP_MASS, MAP_DAMPING)
    A = tmd_space(host).state_matrices({"tmd1_mass_ratio": M.ravel(), "tmd1_damping_ratio": Z.ravel(),
                                        "tmd1_tuning_ratio": np.full(M.size, tuning_ratio)})
    return float(np.mean(spectral_abscissa(A) <= 0.0))


def best_tuning(host: SymbolicModel) -> tuple[float, float]:
    """(tuning ratio to 260 Hz, growth rate) minimising the 5 %/10 % TMD's spectral abscissa."""
    s = spectral_abscissa(tmd_space(host).state_matrices({"tmd1_tuning_ratio": TUNING_SCAN}))
    i = int(np.argmin(s))
    return float(TUNING_SCAN[i]), float(s[i])


def natural_frequencies_hz(host: SymbolicModel) -> np.ndarray:
    """Undamped natural frequencies without friction (mu = 0), ascending [Hz]."""
    A = np.array(host.state_function(host.parameter_vector({"mu": 0.0, "dx_N_s_per_m": 0.0, "dy_N_s_per_m": 0.0})))
    w = np.sort(np.abs(np.linalg.eigvals(A).imag))[::2]
    return w / (2 * math.pi)


def _seed_tmd_sigma(host: SymbolicModel, tuning_ratio: float = 1.0) -> float:
    return growth_rate(tmd_space(host), {"tmd1_tuning_ratio": tuning_ratio})


def alt_damping(ctx: ClaimContext) -> tuple[Alternative, ...]:
    out = []
    for zeta in (0.005, 0.01, 0.02):
        host, cal = (ctx.main, ctx.main_calibration) if zeta == 0.01 else calibrated_main(zeta, ctx.options)
        s = _seed_tmd_sigma(host)
        frac = stable_fraction(host)
        g, sb = best_tuning(host)
        out.append(Alternative(
            "structural damping of the main model", f"{100 * zeta:g} % modal at 260 Hz"
            + (" (chosen)" if zeta == 0.01 else ""), "main (recalibrated, seed ratios)",
            f"mu = {host.nominal['mu']:.5f}; 5 %/10 % TMD at 260 Hz: sigma = {s:+.2f} 1/s; map stable fraction "
            f"{100 * frac:.0f} %; best tuning {g:.3f} x 260 Hz gives {sb:+.2f} 1/s",
            "seed's TMD stabilises" if s < 0 else ("unstable at 260 Hz tuning; " + ("a detuned TMD stabilises"
                                                                                   if sb < 0 else "no tuning stabilises"))))
    return tuple(out)


def alt_tuning(ctx: ClaimContext) -> tuple[Alternative, ...]:
    out = []
    for key in ("main", "variant"):
        host = ctx.host(key)
        f1, f2 = natural_frequencies_hz(host)
        fy = math.sqrt(host.nominal["ky_N_per_m"] / host.nominal["m_kg"]) / (2 * math.pi)
        g, sb = best_tuning(host)
        cases = [("260 Hz, the unstable mode (chosen)", TARGET_FREQUENCY_HZ),
                 (f"lower natural frequency {f1:.1f} Hz", f1), (f"upper natural frequency {f2:.1f} Hz", f2),
                 (f"sqrt(k_y/m) = {fy:.1f} Hz", fy), (f"best for 5 %/10 %: {g * TARGET_FREQUENCY_HZ:.1f} Hz"
                  + (" (edge of the scanned 0.3-1.5 x 260 Hz)" if g in (TUNING_SCAN[0], TUNING_SCAN[-1]) else ""), None)]
        for label, f in cases:
            gamma = g if f is None else f / TARGET_FREQUENCY_HZ
            s = sb if f is None else _seed_tmd_sigma(host, gamma)
            frac = stable_fraction(host, gamma)
            out.append(Alternative("TMD tuning (seed: not stated)", label, MODEL_LABELS[key].split(":")[0],
                                   f"5 %/10 % TMD: sigma = {s:+.2f} 1/s; map stable fraction {100 * frac:.0f} %",
                                   "stabilises" if s < 0 else "does not stabilise"))
    return tuple(out)


def alt_drift_target(ctx: ClaimContext) -> tuple[Alternative, ...]:
    r = np.linspace(0.7, 1.3, 601)
    out = []
    for key in ("main", "variant"):
        host = ctx.host(key)
        for target, label, factor in (("ky_N_per_m", "k_y = r k_y0 (chosen)", r),
                                      ("kx_N_per_m", "k_x = k_x0 / r", 1.0 / r)):
            s0 = spectral_abscissa(attach(host, [], target).state_matrices({"ky_drift": factor}))
            s1 = spectral_abscissa(attach(host, [tmd_spec()], target).state_matrices({"ky_drift": factor}))
            unstable = r[s1 > 0]
            span = f"[{unstable.min():.3f}, {unstable.max():.3f}]" if unstable.size else "none"
            out.append(Alternative("stiffness the drift k_y/k_x = r acts on", label, MODEL_LABELS[key].split(":")[0],
                                   f"no TMD peak {s0.max():.2f} 1/s; with 5 %/10 % TMD unstable r in {span} "
                                   f"(grid), peak {s1.max():.2f} 1/s",
                                   "residual region above ~1.1, ~2 1/s" if unstable.size and unstable.min() > 1.0
                                   and s1.max() < 5 else "differs from the seed's robustness curve"))
    return tuple(out)


def alt_anchor(ctx: ClaimContext) -> tuple[Alternative, ...]:
    out = []
    sc = Scenario("geometric_mu_0.5", 40.0, parameters={"mu": 0.5}, initial_displacement_m={"x": 0.01})
    for L in (0.1, 1.0, 10.0):
        g = GeometricOscillator({}, L, "consistent")
        traj, ta, sig = simulate_geometric(g, sc, IntegratorOptions())
        r = analyse(sc.name, "geometric", traj, ta, sig)
        rates = r.envelope.finite_window_rates
        b = traj.extra["beta_deg"]
        saturated = bool(np.any(rates < 0))
        out.append(Alternative("anchor distance L of the geometric model (x(0) = 0.01 m, 40 s)",
                               f"L = {L:g} m" + (" (chosen)" if L == ctx.anchor_distance_m else ""),
                               MODEL_LABELS["base"].split(" (")[0],
                               f"{'diverged' if r.diverged else 'bounded'}; window growth {rates[0]:.3f} .. "
                               f"{rates[-1]:+.3f} 1/s; beta {b.min():.0f} .. {b.max():.0f} deg",
                               "saturates within 40 s" if saturated else "no saturation within 40 s (seed's reading)"))
    return tuple(out)


ALTERNATIVES: tuple[Callable[[ClaimContext], tuple[Alternative, ...]], ...] = (
    alt_damping, alt_tuning, alt_drift_target, alt_anchor)


def evaluate_alternatives(ctx: ClaimContext) -> tuple[Alternative, ...]:
    return tuple(a for fn in ALTERNATIVES for a in fn(ctx))


MODELLING_CHOICES = (
    "Main model: the seed's ratios kx:ky:kc = 11:20:10 scaled by one factor, m = 1 kg, coupling spring at 45 deg, "
    "mu free, calibrated (IPOPT, tmd_design.calibration) to 12.8 + i 2 pi 260 with 1 % modal damping on both DOFs "
    "at 260 Hz (d = 2 * 0.01 * m * 2 pi 260 = 32.67 N s/m); the seed states no damping.",
    "Variant: the low-k_y-edge calibration of problems/seed_tmd_variant.yaml (same mode, d = 26.79 N s/m, about "
    "0.82 % modal), the model on which a TMD tuned to 260 Hz stabilises.",
    "TMD: on y, mass ratio to the host mass (1 kg), tuned to 260 Hz, i.e. the unstable frequency (tuning ratio 1); "
    "damping ratio relative to the TMD's own critical damping. The seed does not state its tuning.",
    "Drift: the factor r multiplies k_y (k_y/k_x = r); in the springs model it also scales the friction coupling "
    "mu (k_y + k/2). Time-domain presets at 1 Hz over 4 s, divergence declared at 1e6 x the initial amplitude.",
    "Friction normal stiffness: the y springs (ky + k sin^2 a; the seed's dimensional model). In the geometric "
    "model, both ky + k cos^2 beta (consistent) and the seed's ky + k sin beta cos beta are run.",
    f"Geometric model: anchor at distance L = 1 m, x(0) = 0.01 m (the seed gives neither). Seed TMD = "
    f"{100 * SEED_MASS_RATIO:g} % / {100 * SEED_DAMPING_RATIO:g} %.",
)
