"""The seed's checkable claims, one function each, every value computed with the library.

Each function takes a :class:`~tmd_design.claims.context.ClaimContext` and returns one or more
:class:`Claim` rows (one per model where the verdict differs between models). Verdicts:
``yes`` (holds), ``no`` (contradicted), ``partly`` (the direction or part of the statement holds,
the number or the rest does not), ``depends`` (on a modelling choice the seed does not state).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..models import SymbolicModel, state_matrix
from ..nondim import collapse_check, design_map, nondimensionalise, pi_groups, seed_pi2, stiffness_entries
from ..stability import modes, spectral_abscissa
from ..studies.closed_form import critical_friction
from ..timedomain.study import seed_tmd_design
from .context import (
    MODEL_LABELS,
    SEED_DAMPING_RATIO,
    SEED_MASS_RATIO,
    TARGET_FREQUENCY_HZ,
    TARGET_GROWTH_RATE,
    ClaimContext,
    divergence_time_at_constant_rate,
    stable_from,
    tmd_space,
)

Verdict = Literal["yes", "no", "partly", "depends"]
TMD_MODELS = ("main", "variant")


@dataclass(frozen=True)
class Claim:
    """One claim of the seed beside tmd_design's computed value."""

    section: str
    claim_text: str
    seed_value: str
    tmd_value: str
    holds: Verdict
    model: str
    note: str = ""

    def to_summary(self) -> dict:
        return {"section": self.section, "claim": self.claim_text, "seed_value": self.seed_value,
                "tmd_value": self.tmd_value, "holds": self.holds, "model": self.model, "note": self.note}


def _g(x: float, digits: int = 5) -> str:
    return "nan" if x is None or not math.isfinite(x) else f"{x:.{digits}g}"


def _pct(x: float) -> str:
    return "none" if not math.isfinite(x) else f"{100 * x:.3g} %"


def friction_terms(model: SymbolicModel, values: dict | None = None) -> dict[str, float]:
    """Entries of the 2-DOF stiffness matrix split as K12 = K12_0 + mu N (for critical_friction)."""
    values = dict(values or {})
    M, D, K0 = model.evaluate({**values, "mu": 0.0})
    _, _, K1 = model.evaluate({**values, "mu": 1.0})
    return {"m": float(M[0, 0]), "K11": float(K0[0, 0]), "K22": float(K0[1, 1]), "K12_0": float(K0[0, 1]),
            "K21": float(K0[1, 0]), "N_stiffness": float(K1[0, 1] - K0[0, 1]),
            "dx": float(D[0, 0]), "dy": float(D[1, 1])}


def mu_crit(model: SymbolicModel, dx: float = 0.0, dy: float = 0.0) -> float:
    """Closed-form critical friction (discriminant undamped, Hurwitz H3 damped)."""
    t = friction_terms(model)
    return critical_friction(t["m"], t["K11"], t["K22"], t["K12_0"], t["K21"], t["N_stiffness"], dx, dy)


def dominant_mode_phase_deg(model: SymbolicModel, values: dict) -> tuple[complex, float]:
    """Dominant eigenvalue and the phase of y relative to x in its mode shape [deg]."""
    A = np.array(model.state_function(model.parameter_vector(values)))
    ev, V = np.linalg.eig(A)
    i = int(np.argmax(ev.real + 1e-12 * ev.imag))
    return complex(ev[i]), float(np.degrees(np.angle(V[1, i] / V[0, i])))


# ------------------------------------------------------------------------------------------------
# Stability analysis / mechanisms of instability (seed base model)
# ------------------------------------------------------------------------------------------------

def claim_mu_crit(ctx: ClaimContext) -> tuple[Claim, ...]:
    exact = mu_crit(ctx.base)
    grid = ctx.mu_sweep.critical_values
    ok = abs(exact - 0.3620) < 5e-4
    located = f"{grid[0]:.7f}" if grid else "none"
    return (Claim("Stability Analysis", "critical friction of the undamped base model (discriminant)", "0.3620",
                  f"{exact:.6f} (discriminant); {located} located on the seed's 100-point grid",
                  "yes" if ok else "no", MODEL_LABELS["base"],
                  "exact 181/500"),)


def claim_coalescence(ctx: ClaimContext) -> tuple[Claim, ...]:
    co = ctx.mu_sweep.main.coalescence
    mc = mu_crit(ctx.base)
    md = modes(np.array(ctx.base.state_function(ctx.base.parameter_vector({"mu": 0.5}))))
    merge = co["merge"][0] if co["merge"] else float("nan")
    sym = abs(md.growth_rate.max() + md.growth_rate.min()) < 1e-9 and abs(np.ptp(md.frequency_hz)) < 1e-9
    ok = abs(merge - mc) < 1e-6 and sym
    return (Claim("Mechanisms of Instability", "frequencies coalesce at mu_crit, then split into a +-sigma pair",
                  "merge at mu_crit, then sigma > 0 and sigma < 0",
                  f"merge at mu = {merge:.6f}; at mu = 0.5 one frequency {md.frequency_hz[0]:.5f} Hz with "
                  f"sigma = {md.growth_rate.max():+.5f} / {md.growth_rate.min():+.5f} 1/s",
                  "yes" if ok else "no", MODEL_LABELS["base"],
                  "undamped: the pair is exactly +-sigma (Hamiltonian-like symmetry of the biquadratic)"),)


# ------------------------------------------------------------------------------------------------
# Parameter variation studies (seed base model, mu = 0.5)
# ------------------------------------------------------------------------------------------------

def _intervals(res) -> str:
    return ", ".join(f"[{a:.4g}, {b:.4g}]" for a, b in res.unstable_intervals) or "none"


def claim_kx_kc(ctx: ClaimContext) -> tuple[Claim, ...]:
    kx, kc = ctx.stiffness_sweep("kx_N_per_m"), ctx.stiffness_sweep("kc_N_per_m")
    windows = [(r, r.unstable_intervals) for r in (kx, kc)]
    # "increasing drives into instability": an unstable interval reached from below; it holds
    # fully only if the interval stays open to the upper end of the range.
    open_top = all(iv and iv[-1][1] >= float(r.grid[-1]) for r, iv in windows)
    entered = all(iv and iv[0][0] > float(r.grid[0]) for r, iv in windows)
    verdict = "yes" if entered and open_top else ("partly" if entered else "no")
    return (Claim("Stiffness Variation", "increasing k or k_x drives the system into the coalesced unstable state",
                  "qualitative (plots over [0, 30] N/m)",
                  f"unstable k_x in {_intervals(kx)} N/m; unstable k in {_intervals(kc)} N/m",
                  verdict, MODEL_LABELS["base"] + ", mu = 0.5",
                  "instability is entered from below; " + ("it persists to 30 N/m" if open_top else
                  "it is a window: increasing further restores stability")),)


def claim_ky_detuning(ctx: ClaimContext) -> tuple[Claim, ...]:
    ky = ctx.stiffness_sweep("ky_N_per_m")
    iv = ky.unstable_intervals
    both = len(iv) == 1 and iv[0][0] > 0.0 and iv[0][1] < 30.0
    return (Claim("Stiffness Variation", "increasing or decreasing k_y restores stability (detuning)",
                  "both directions", f"unstable only for k_y in {_intervals(ky)} N/m "
                  f"(closed form 16 -+ sqrt(85) = {16 - math.sqrt(85):.4f}, {16 + math.sqrt(85):.4f})",
                  "yes" if both else "no", MODEL_LABELS["base"] + ", mu = 0.5", ""),)


def claim_symmetric_damping(ctx: ClaimContext) -> tuple[Claim, ...]:
    exact = mu_crit(ctx.base, 0.7, 0.7)
    res = ctx.damped_mu_sweep(0.7, 0.7)
    merge = res.main.coalescence["merge"]
    return (Claim("Impact of Viscous Damping", "symmetric damping dx = dy = 0.7 raises mu_crit from 0.362",
                  "~0.4", f"{exact:.5f} (Routh-Hurwitz H3 = 0); sweep: {_g(res.critical_values[0], 6)}",
                  "partly", MODEL_LABELS["base"],
                  f"direction right, value read off a plot is {100 * (0.4 / exact - 1):+.0f} % off"),
            Claim("Impact of Viscous Damping", "with symmetric damping the eigenvalues split at about the undamped "
                  "friction", "~0.36", f"frequencies merge at mu = {merge[0]:.5f}" if merge else "no merge",
                  "yes" if merge and abs(merge[0] - mu_crit(ctx.base)) < 1e-3 else "no", MODEL_LABELS["base"],
                  "D = d I shifts every eigenvalue pair by -d/2m: the splitting point is exactly the undamped one"))


def claim_asymmetric_damping(ctx: ClaimContext) -> tuple[Claim, ...]:
    exact = mu_crit(ctx.base, 0.5, 1.0)
    undamped = mu_crit(ctx.base)
    return (Claim("Impact of Viscous Damping", "asymmetric damping dx = 0.5, dy = 1 also delays the onset",
                  "delayed (> 0.362)", f"mu_crit = {exact:.5f} (Routh-Hurwitz)", "yes" if exact > undamped else "no",
                  MODEL_LABELS["base"], ""),)


def claim_damping_robust(ctx: ClaimContext) -> tuple[Claim, ...]:
    undamped = mu_crit(ctx.base)
    ziegler = {(dx, dy): mu_crit(ctx.base, dx, dy) for dx, dy in ((0.01, 1.0), (1.0, 0.01))}
    worst = min(ziegler.values())
    txt = "; ".join(f"dx = {dx:g}, dy = {dy:g}: {v:.5f}" for (dx, dy), v in ziegler.items())
    return (Claim("Impact of Viscous Damping", "adding viscous damping is a robust strategy (always raises mu_crit)",
                  "robust", f"{txt} (undamped {undamped:.4f})", "no" if worst < undamped else "yes",
                  MODEL_LABELS["base"], "Ziegler's paradox: small, strongly unequal damping lowers the critical "
                  "friction below the undamped value"),)


# ------------------------------------------------------------------------------------------------
# Time-domain verification (seed base model)
# ------------------------------------------------------------------------------------------------

def claim_td_stable(ctx: ClaimContext) -> tuple[Claim, ...]:
    r = ctx.baselines.run("mu_0.2", "no_tmd")
    lam, _ = dominant_mode_phase_deg(ctx.base, {"mu": 0.2})
    ok = (not r.diverged) and r.amplitude_ratio.max() < 3.0
    return (Claim("Time-Domain Verification of Stability", "mu = 0.2: bounded oscillation, no growth", "bounded",
                  f"sigma = {lam.real:.1e} 1/s; peak amplitude ratio {r.amplitude_ratio.max():.3f} over "
                  f"{r.trajectory.t_s[-1]:g} s", "yes" if ok else "no", MODEL_LABELS["base"],
                  "two-mode beating"),)


def claim_td_critical(ctx: ClaimContext) -> tuple[Claim, ...]:
    r = ctx.baselines.run("mu_0.362", "no_tmd")
    T = r.trajectory.t_s[-1] / 4
    ratio = r.envelope.at(2 * T) / r.envelope.at(T)
    _, phase = dominant_mode_phase_deg(ctx.base, {"mu": 0.362})
    ok = abs(ratio - 2.0) < 0.05 and min(abs(phase), abs(abs(phase) - 180)) < 1.0
    return (Claim("Time-Domain Verification of Stability", "mu = 0.362: beginning of amplitude growth; "
                  "phase portrait a narrow diagonal loop (x, y locked in phase)", "growth begins; diagonal line",
                  f"envelope({2 * T:g} s)/envelope({T:g} s) = {ratio:.4f} (linear growth: 2); coalesced mode y/x "
                  f"phase {phase:.1f} deg", "yes" if ok else "no", MODEL_LABELS["base"],
                  "growth is linear in t (Jordan block), not exponential"),)


def claim_td_unstable(ctx: ClaimContext) -> tuple[Claim, ...]:
    r = ctx.baselines.run("mu_0.4", "no_tmd")
    lam, phase = dominant_mode_phase_deg(ctx.base, {"mu": 0.4})
    rates = r.envelope.finite_window_rates
    late = float(np.mean(rates[len(rates) // 2:]))
    periods = lam.imag / (2 * math.pi) / lam.real
    return (Claim("Time-Domain Verification of Stability", "mu = 0.4: explosive exponential growth within a short "
                  "interval", "explosive", f"sigma = {lam.real:.4f} 1/s (envelope fit {late:.4f}); e-folding "
                  f"{1 / lam.real:.2f} s = {periods:.1f} periods", "partly", MODEL_LABELS["base"],
                  "exponential at the eigenvalue's rate, but slow: x e every 3 periods"),
            Claim("Time-Domain Verification of Stability", "mu = 0.4: phase portrait a straight diagonal spiral "
                  "(frequencies remain merged)", "straight line", f"unstable mode y/x phase {phase:.1f} deg",
                  "no" if min(abs(phase), abs(abs(phase) - 180)) > 5 else "yes", MODEL_LABELS["base"],
                  "beyond mu_crit the mode shape is complex: an elliptic spiral, not a line"))


# ------------------------------------------------------------------------------------------------
# Nonlinear and time-variant analysis (seed base model)
# ------------------------------------------------------------------------------------------------

def claim_geometric(ctx: ClaimContext) -> tuple[Claim, ...]:
    L = ctx.anchor_distance_m
    lin = ctx.baselines.run("geometric_mu_0.5", "linear")
    rows = []
    beta_txt = []
    for variant in ("consistent", "seed"):
        r = ctx.baselines.run("geometric_mu_0.5", f"geometric_{variant}")
        rates = r.envelope.finite_window_rates
        peak = float(np.max(np.abs(r.trajectory.q))) / L
        b = r.trajectory.extra["beta_deg"]
        beta_txt.append(f"{variant}: {b.min():.0f} .. {b.max():.0f} deg")
        rows.append(f"{variant} friction normal: first-window growth {rates[0]:.3f} 1/s, last {rates[-1]:+.3f} 1/s, "
                    f"peak |q| = {peak:.2f} L, {'diverged' if r.diverged else 'bounded'}")
    lam, _ = dominant_mode_phase_deg(ctx.base, {"mu": 0.5})
    return (Claim("Analysis of Geometric Nonlinearity", "the geometric nonlinearity does not suppress the "
                  "instability at mu = 0.5 (no saturation in the time window)", "no suppression",
                  "; ".join(rows) + f"; linear sigma {lam.real:.3f} 1/s, linear run {lin.headline()}", "depends",
                  MODEL_LABELS["base"] + f", anchor L = {L:g} m, x(0) = 0.01 m",
                  "holds while the amplitude << L (linear rate); once |q| ~ L the growth stops (window rates change "
                  "sign): saturation over a longer window; the seed gives neither L nor its window"),
            Claim("Analysis of Geometric Nonlinearity", "beta oscillates between -40 and +60 deg", "-40 .. +60 deg",
                  "; ".join(beta_txt), "depends", MODEL_LABELS["base"] + f", anchor L = {L:g} m",
                  "set by amplitude / anchor distance, which the seed does not give"))


def claim_ky_threshold(ctx: ClaimContext) -> tuple[Claim, ...]:
    res = ctx.stiffness_sweep("ky_N_per_m")
    cf = res.main.closed_form["critical_values"] if res.main.closed_form else []
    upper = max(cf) if cf else float("nan")
    rel = 25.15 / upper - 1
    return (Claim("Analysis of Stiffness Variation", "k_y threshold at mu = 0.5 (unstable below, stable above)",
                  "25.15 N/m", f"{upper:.5f} N/m (= 16 + sqrt(85), discriminant); lower edge {min(cf):.4f} N/m",
                  "yes" if abs(rel) < 0.005 else "partly", MODEL_LABELS["base"] + ", mu = 0.5",
                  f"seed value {100 * rel:+.2f} % (read off a plot); 'unstable below' only down to the lower edge"),)


def claim_ky_oscillation(ctx: ClaimContext) -> tuple[Claim, ...]:
    fr = ctx.ky_oscillation_floquet
    r = ctx.ky_oscillation_run.runs[0]
    return (Claim("Analysis of Stiffness Variation", "k_y(t) oscillating across the boundary diverges overall",
                  "divergent", f"Floquet exponent {fr.exponent_per_s:.4f} 1/s (frozen mean {fr.frozen_mean_per_s:.4f}, "
                  f"max {fr.frozen_max_per_s:.4f}, frozen-unstable {100 * fr.frozen_unstable_fraction:.0f} % of the "
                  f"period); time series fitted growth {r.envelope.growth_rate:.4f} 1/s",
                  "yes" if not fr.stable else "no", MODEL_LABELS["base"] + ", k_y = 25 + 5 sin(2 pi t) N/m, mu = 0.5",
                  "decided by the Floquet multipliers, not by the time fraction spent unstable"),)


# ------------------------------------------------------------------------------------------------
# TMD: calibration, maps, robustness (main and variant)
# ------------------------------------------------------------------------------------------------

def claim_calibration(ctx: ClaimContext) -> tuple[Claim, ...]:
    vals = []
    ok = True
    for k in TMD_MODELS:
        lam = ctx.nominal_eigenvalue(k)
        f = lam.imag / (2 * math.pi)
        vals.append(f"{k}: {f:.4f} Hz, {lam.real:+.4f} 1/s")
        ok &= abs(f - TARGET_FREQUENCY_HZ) < 1e-3 and abs(lam.real - TARGET_GROWTH_RATE) < 1e-3
    cal = ctx.main_calibration
    mu = cal.calibrated_nominal["mu"]
    s = cal.solution.free_values.get("stiffness_scale", float("nan"))
    return (Claim("Model Calibration", "the model reproduces the measured 260 Hz / +12.8 1/s mode",
                  "260 Hz, +12.8 1/s", "; ".join(vals), "yes" if ok else "no",
                  MODEL_LABELS["main"] + "; " + MODEL_LABELS["variant"],
                  f"main calibrated here (IPOPT): stiffness scale {s:.6g}, mu = {mu:.6f}; the seed gives neither its "
                  "damping nor its parameters, so the calibration is not unique across model shapes"),)


def _boundaries(ctx: ClaimContext, key: str, zetas) -> dict[float, float]:
    return {z: stable_from(ctx.mass_ratio_sweep(key, z)) for z in zetas}


def claim_tmd_unstable_region(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        b = _boundaries(ctx, k, (0.12, 0.2, 0.3))
        worst = max(b.values())
        ok = all(math.isfinite(v) for v in b.values()) and 0.005 < worst <= 0.025
        out.append(Claim("TMD Parameter Study Results", "unstable region only for mass ratio <~ 2 % "
                         "(at damping >= 0.12)", "<~ 2 %",
                         "stable from mass ratio " + ", ".join(f"{_pct(v)} (zeta {z:g})" for z, v in b.items()),
                         "yes" if ok else "no", MODEL_LABELS[k] + "; TMD on y tuned to 260 Hz",
                         "" if ok else "no mass ratio up to 15 % stabilises at tuning ratio 1"))
    return tuple(out)


def claim_tmd_stable_region(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        m = ctx.tmd_map(k)
        b = _boundaries(ctx, k, (0.1, 0.2, 0.3))
        ok = all(math.isfinite(v) and v <= 0.025 for v in b.values())
        out.append(Claim("TMD Parameter Study Results", "stable beyond a mass ratio of ~2.5 %; most of the design "
                         "space (1-15 % x 1-30 %) is stable", "~2.5 %; majority stable",
                         f"stable fraction {100 * m.stable_fraction:.1f} %; boundary "
                         + ", ".join(f"{_pct(v)} (zeta {z:g})" for z, v in b.items()),
                         "yes" if ok and m.stable_fraction > 0.5 else "no",
                         MODEL_LABELS[k] + "; TMD on y tuned to 260 Hz", ""))
    return tuple(out)


def claim_tmd_zero_damping(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        res = ctx.mass_ratio_sweep(k, 0.0)
        frac = float(np.mean(res.main.spectral_abscissa > res.main.tolerance))
        sfrom = stable_from(res)
        out.append(Claim("TMD Parameter Study Results", "zeta_TMD = 0 is entirely unstable (no dissipation)",
                         "entirely unstable", f"unstable on {100 * frac:.0f} % of mass ratios 0.1-15 %"
                         + (f"; stable from {_pct(sfrom)}" if math.isfinite(sfrom) else ""),
                         "yes" if frac == 1.0 else "no", MODEL_LABELS[k] + "; TMD tuned to 260 Hz",
                         "the host has its own structural damping and an undamped TMD detunes the coalesced pair; "
                         "the energy argument ignores both" if frac < 1.0 else "but so is every damping ratio"))
    return tuple(out)


def claim_tmd_recommended(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        s10 = ctx.tmd_growth_rate(k, SEED_MASS_RATIO, 0.10)
        s15 = ctx.tmd_growth_rate(k, SEED_MASS_RATIO, 0.15)
        m = ctx.tmd_map(k).to_summary()
        ok = s10 < 0 and s15 < 0
        out.append(Claim("TMD Parameter Study Results", "5 % mass / 10-15 % damping lies deep in the stable zone",
                         "deep stable", f"sigma = {s10:+.3f} (10 %), {s15:+.3f} (15 %) 1/s; map minimum "
                         f"{m['min_growth_rate']:+.3f} 1/s at ({m['min_growth_rate_at'][0]:.3g}, "
                         f"{m['min_growth_rate_at'][1]:.3g})", "yes" if ok else "no",
                         MODEL_LABELS[k] + "; TMD tuned to 260 Hz",
                         "stable, not optimal: less TMD damping decays faster here" if ok else
                         "the seed's TMD leaves the main model unstable (and faster growing than without it)"))
    return tuple(out)


def claim_drift_no_tmd(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        r = ctx.drift_sweep(k, False)
        i = int(np.argmax(r.main.spectral_abscissa))
        peak = float(r.main.spectral_abscissa[i])
        out.append(Claim("Time-Domain Verification and Robustness Study", "without TMD the drift k_y/k_x in "
                         "[0.7, 1.3] x nominal has peak growth ~35 1/s", "~35 1/s",
                         f"peak {peak:.2f} 1/s at r = {r.grid[i]:.3f}; unstable for r in {_intervals(r)}",
                         "yes" if abs(peak - 35) < 5 else "no", MODEL_LABELS[k] + "; drift factor r on k_y", ""))
    return tuple(out)


def claim_drift_residual(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        r = ctx.drift_sweep(k, True)
        ivs = r.unstable_intervals
        peak = float(np.max(r.main.spectral_abscissa))
        ok = len(ivs) == 1 and 1.0 < ivs[0][0] < 1.2 and ivs[0][1] >= 1.3 - 1e-12 and peak < 5
        out.append(Claim("Time-Domain Verification and Robustness Study", "with the 5 %/10 % TMD a residual "
                         "unstable region remains above k_y/k_x ~ 1.1, growth ~2 1/s", "r > 1.1, ~2 1/s",
                         f"unstable for r in {_intervals(r)}; peak {peak:.3f} 1/s", "yes" if ok else "no",
                         MODEL_LABELS[k] + "; TMD tuned to 260 Hz", ""))
    return tuple(out)


def claim_constant_sinusoidal(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        f0, f1 = ctx.drift_floquet(k, False), ctx.drift_floquet(k, True)
        run = ctx.robustness(k).run("constant_sinusoidal", "seed_tmd")
        td = run.headline()
        ok = f1.stable and not run.diverged
        out.append(Claim("Constant sinusoidal oscillation", "r = 1 + 0.3 sin(2 pi t): no vibration growth with the "
                         "TMD although statically unstable for r > 1.1 ('dynamic stabilisation')", "no growth",
                         f"Floquet exponent with TMD {f1.exponent_per_s:+.3f} 1/s (frozen max {f1.frozen_max_per_s:+.3f}, "
                         f"mean {f1.frozen_mean_per_s:+.3f}), without {f0.exponent_per_s:+.3f} 1/s; time series with "
                         f"TMD: {td}", "yes" if ok else "no", MODEL_LABELS[k] + "; drift on k_y, 1 Hz",
                         "the exponent equals the frozen-time mean: cycle averaging, the unstable third of the period is "
                         "outweighed" if ok else "the TMD makes the periodic drift worse than no TMD"))
    return tuple(out)


def claim_progressive_no_tmd(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        r = ctx.robustness(k).run("progressive", "no_tmd")
        sig0 = ctx.nominal_eigenvalue(k).real
        t_pred = divergence_time_at_constant_rate(sig0, r.trajectory.divergence_factor)
        a = 0.05 + 0.25 * min((r.divergence_time_s or 0.0) / 4.0, 1.0)
        out.append(Claim("Progressive Oscillation", "without TMD: tolerates small fluctuations, fails once the drift "
                         "exceeds +-10 % (around t = 1 s)", "fails at t ~ 1 s because drift > 10 %",
                         (f"diverged (x1e6) at {r.divergence_time_s:.3f} s (drift amplitude then {100 * a:.1f} %); "
                          if r.diverged else "did not diverge; ")
                         + f"nominal sigma {sig0:.2f} 1/s alone gives ln(1e6)/sigma = {t_pred:.2f} s",
                         "partly", MODEL_LABELS[k],
                         "the no-TMD host is already unstable at nominal: it never tolerates any fluctuation; the "
                         "failure time follows from 12.8 1/s, not from the drift"))
    return tuple(out)


def claim_progressive_tmd(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        r = ctx.robustness(k).run("progressive", "seed_tmd")
        out.append(Claim("Progressive Oscillation", "with TMD: withstands the whole 4 s test (drift to +-30 %)",
                         "withstands", r.headline(), "yes" if not r.diverged else "no", MODEL_LABELS[k], ""))
    return tuple(out)


def claim_prog_reg_no_tmd(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        r = ctx.robustness(k).run("progressive_regressive", "no_tmd")
        sig0 = ctx.nominal_eigenvalue(k).real
        t_pred = divergence_time_at_constant_rate(sig0, r.trajectory.divergence_factor)
        out.append(Claim("Progressive-Regressive Oscillation", "without TMD: fails as soon as the disturbance crosses "
                         "the stability threshold (t ~ 1 s)", "fails at t ~ 1 s", r.headline()
                         + f"; nominal sigma alone: {t_pred:.2f} s", "partly" if r.diverged else "no", MODEL_LABELS[k],
                         "fails, but there is no threshold to cross: the nominal host is unstable"))
    return tuple(out)


def claim_prog_reg_tmd(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        r = ctx.robustness(k).run("progressive_regressive", "seed_tmd")
        out.append(Claim("Progressive-Regressive Oscillation", "with TMD: zero response through the whole excursion "
                         "(peak k_y/k_x 1.3)", "zero response", r.headline()
                         + f", final/initial {r.amplitude_ratio[-1]:.2g}", "yes" if not r.diverged else "no",
                         MODEL_LABELS[k], "'zero response' = the initial disturbance decays (peak ratio ~2.5 from the "
                         "TMD's energy exchange)" if not r.diverged else "the TMD diverges faster than no TMD"))
    return tuple(out)


# ------------------------------------------------------------------------------------------------
# Nondimensional TMD
# ------------------------------------------------------------------------------------------------

def claim_k12_sign(ctx: ClaimContext) -> tuple[Claim, ...]:
    nd = nondimensionalise(dict(ctx.base.nominal))
    k11, k12, k21, k22 = stiffness_entries("springs", {**nd.host, "mu": 0.0})
    Ks = nd.host["Ks"]
    # The seed's printed matrix at mu = 0 (K12* = +0.5 Ks): does it flutter without friction?
    K = np.array([[k11, 0.5 * Ks], [-0.5 * Ks, k22]])
    sig = float(spectral_abscissa(state_matrix(np.eye(2), np.zeros((2, 2)), K)))
    return (Claim("Nondimensional System Matrices", "K12* = +0.5 Ks + mu KN (K21* = -0.5 Ks)", "+0.5 Ks",
                  f"K12*(mu = 0) = {k12:+.4f} = -0.5 Ks (symmetric with K21* = {k21:+.4f}); the printed matrix "
                  f"flutters at mu = 0 with sigma/w0 = {sig:.4f}", "no", MODEL_LABELS["base"] + ", nondimensional",
                  "sign error: the seed's own dimensional K12 = -k/2 + mu (ky + k/2); so K12* - K21* = mu KN, not "
                  "Ks + mu KN"),)


def claim_pi2(ctx: ClaimContext) -> tuple[Claim, ...]:
    nd = nondimensionalise(dict(ctx.base.nominal))
    g = pi_groups(nd)
    h = nd.host
    formula = float(seed_pi2(h["Kx"], h["Ks"], h["alpha_deg"], h["Ky"], g.KN))
    contact = nondimensionalise({**ctx.base.nominal, "kn_N_per_m": 10.0}, "contact")
    gc = pi_groups(contact)
    fc = float(seed_pi2(contact.host["Kx"], contact.host["Ks"], contact.host["alpha_deg"], contact.host["Ky"],
                        contact.host["KN"]))
    return (Claim("Key Dimensionless Groups", "Pi2 = sqrt((Kx + Ks cos^2 a)/(1 + Ks sin^2 a + KN)) for any angle",
                  "formula", f"springs model: w1/w2 = {g.pi2:.4f}, formula with KN = {g.KN:g} gives {formula:.4f}; "
                  f"contact model (kn = 10 N/m): {gc.pi2:.4f} vs formula {fc:.4f}", "depends",
                  MODEL_LABELS["base"] + " (springs and contact normal force)",
                  "holds for a contact spring; in the springs model (the seed's dimensional one) KN must not be added"),)


def claim_collapse(ctx: ClaimContext) -> tuple[Claim, ...]:
    nd = nondimensionalise({**ctx.base.nominal, "mu": 0.5})
    col = collapse_check(nd, 12, 0, ctx.options).to_summary()
    c = col["cases"][0]
    t, k = c["two_groups"], c["canonical"]
    return (Claim("Pi Groups Sweep Study and the Stability Boundary", "two groups Pi1, Pi2 govern the instability",
                  "Pi1, Pi2 suffice", f"12 brakes with the same (Pi1, Pi2): sigma/w0 spread {t['growth_rate_nondim_spread']:.3g}, "
                  f"onset Pi1 in [{t['onset_pi1_range'][0]:.3g}, {t['onset_pi1_range'][1]:.3g}], verdict flips "
                  f"{t['verdict_changes']}/12; complete set (Pi2, kappa): sigma/w2 spread {k['growth_rate_w2_spread']:.1e}",
                  "yes" if col["two_groups_determine_stability"] else "no",
                  MODEL_LABELS["base"] + " at mu = 0.5, nondimensional",
                  "a third group Pi3 = Ks sin a cos a / K22* (through kappa) and the time scale sqrt(K22*) are missing"),)


def claim_nondim_design_map(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        h = ctx.host(k)
        tmds = list(seed_tmd_design(h).tmds)
        nd = nondimensionalise(dict(h.nominal), "springs", tmds)
        dm = design_map(nd, (0.01, 0.15), (0.01, 0.30), 15, ctx.options)
        dim = ctx.tmd_map(k)
        # Compare the signs on the same (m_R, zeta) points (dimensional map rows at the nondim grid).
        Mg, Zg = np.meshgrid(dm.mass_ratio, dm.damping_ratio)
        S = spectral_abscissa(tmd_space(h).state_matrices(
            {"tmd1_mass_ratio": Mg.ravel(), "tmd1_damping_ratio": Zg.ravel()})).reshape(Mg.shape)
        err = float(np.max(np.abs(nd.omega0_rad_per_s * dm.growth_rate - S)) / np.max(np.abs(S)))
        out.append(Claim("Nondimensional TMD Design Space", "the nondimensional TMD map is consistent with the "
                         "dimensional one (same stable design region)", "consistent",
                         f"stable fraction {100 * dm.stable_fraction:.1f} % (nondim, 15 x 15) vs "
                         f"{100 * dim.stable_fraction:.1f} % (dimensional, 71 x 59); w0 sigma* vs sigma: max rel. "
                         f"difference {err:.1e}", "yes" if err < 1e-8 else "no",
                         MODEL_LABELS[k] + f"; gamma = {dm.tuning_ratio:.4f} (260 Hz / w0)",
                         "identical by construction (a change of units), so it confirms nothing independent"))
    return tuple(out)


# ------------------------------------------------------------------------------------------------
# Conclusion
# ------------------------------------------------------------------------------------------------

def claim_conclusion_design(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        s0 = ctx.nominal_eigenvalue(k).real
        s = ctx.tmd_growth_rate(k, SEED_MASS_RATIO, SEED_DAMPING_RATIO)
        out.append(Claim("Conclusion", "a TMD with 5 % mass ratio and 10 % damping ratio effectively stabilises the "
                         "system", "stabilises", f"sigma {s0:+.2f} -> {s:+.2f} 1/s", "yes" if s < 0 else "no",
                         MODEL_LABELS[k] + "; TMD tuned to 260 Hz", ""))
    return tuple(out)


def claim_conclusion_robust(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in TMD_MODELS:
        r = ctx.drift_sweep(k, True)
        fl = ctx.drift_floquet(k, True)
        runs = [ctx.robustness(k).run(s, "seed_tmd") for s in ("constant_sinusoidal", "progressive",
                                                               "progressive_regressive")]
        td_ok = not any(x.diverged for x in runs)
        static_ok = not r.unstable_intervals
        verdict = "yes" if static_ok and td_ok else ("partly" if td_ok and fl.stable else "no")
        out.append(Claim("Conclusion", "robust against stiffness fluctuations of +-30 %", "robust",
                         f"static: unstable for r in {_intervals(r)}; periodic drift Floquet {fl.exponent_per_s:+.3f} "
                         f"1/s; time-domain presets: {sum(not x.diverged for x in runs)}/3 bounded", verdict,
                         MODEL_LABELS[k] + "; TMD tuned to 260 Hz",
                         "robust to 1 Hz fluctuations, not to a slow (quasi-static) drift beyond r ~ 1.16"
                         if verdict == "partly" else ""))
    return tuple(out)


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
