"""The seed's TMD claims, each checked on both TMD hosts (the calibrated main host and the variant):
calibration, TMD maps, drift robustness, the three drift presets and the conclusion."""

from __future__ import annotations

import math

import numpy as np

from ..core import REFERENCE_TMD_RATIOS
from ..report.render.time_domain import headline
from .context import ClaimContext
from .mechanics import divergence_time_at_constant_rate, nominal_eigenvalue, stable_from
from .result import Claim
from .words import intervals as _intervals
from .words import pct as _pct

SEED_MASS_RATIO, _, SEED_DAMPING_RATIO = REFERENCE_TMD_RATIOS


def tuned(ctx: ClaimContext, on_y: bool = False) -> str:
    """The TMD condition of a row's model, e.g. "TMD on y tuned to 260 Hz"."""
    return f"TMD {'on y ' if on_y else ''}tuned to {ctx.target_frequency_hz:g} Hz"


# ------------------------------------------------------------------------------------------------
# TMD: calibration, maps, robustness (main and variant)
# ------------------------------------------------------------------------------------------------

def claim_calibration(ctx: ClaimContext) -> tuple[Claim, ...]:
    vals = []
    ok = True
    for k in ctx.tmd_hosts:
        lam = nominal_eigenvalue(ctx.host(k))
        f = lam.imag / (2 * math.pi)
        vals.append(f"{k}: {f:.4f} Hz, {lam.real:+.4f} 1/s")
        ok &= abs(f - ctx.target_frequency_hz) < 1e-3 and abs(lam.real - ctx.target_growth_rate_per_s) < 1e-3
    cal = ctx.main_calibration
    mu = cal.calibrated_nominal["mu"]
    s = cal.solution.free_values.get("stiffness_scale", float("nan"))
    return (Claim("Model Calibration", "the model reproduces the measured 260 Hz / +12.8 1/s mode",
                  "260 Hz, +12.8 1/s", "; ".join(vals), "yes" if ok else "no",
                  ctx.main_name + "; " + ctx.variant_name,
                  f"{ctx.main_name} calibrated here (IPOPT): stiffness scale {s:.6g}, mu = {mu:.6f}; the seed gives neither its "
                  "damping nor its parameters, so the calibration is not unique across model shapes"),)


def _boundaries(ctx: ClaimContext, key: str, zetas) -> dict[float, float]:
    return {z: stable_from(ctx.mass_ratio_sweep(key, z)) for z in zetas}


def claim_tmd_unstable_region(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        b = _boundaries(ctx, k, (0.12, 0.2, 0.3))
        worst = max(b.values())
        ok = all(math.isfinite(v) for v in b.values()) and 0.005 < worst <= 0.025
        out.append(Claim("TMD Parameter Study Results", "unstable region only for mass ratio <~ 2 % "
                         "(at damping >= 0.12)", "<~ 2 %",
                         "stable from mass ratio " + ", ".join(f"{_pct(v)} (zeta {z:g})" for z, v in b.items()),
                         "yes" if ok else "no", k + "; " + tuned(ctx, on_y=True),
                         "" if ok else "no mass ratio up to 15 % stabilises at tuning ratio 1"))
    return tuple(out)


def claim_tmd_stable_region(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        m = ctx.tmd_map(k)
        b = _boundaries(ctx, k, (0.1, 0.2, 0.3))
        ok = all(math.isfinite(v) and v <= 0.025 for v in b.values())
        out.append(Claim("TMD Parameter Study Results", "stable beyond a mass ratio of ~2.5 %; most of the design "
                         "space (1-15 % x 1-30 %) is stable", "~2.5 %; majority stable",
                         f"stable fraction {100 * m.stable_fraction:.1f} %; boundary "
                         + ", ".join(f"{_pct(v)} (zeta {z:g})" for z, v in b.items()),
                         "yes" if ok and m.stable_fraction > 0.5 else "no",
                         k + "; " + tuned(ctx, on_y=True), ""))
    return tuple(out)


def claim_tmd_zero_damping(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        res = ctx.mass_ratio_sweep(k, 0.0)
        frac = float(np.mean(res.main.spectral_abscissa > res.main.tolerance))
        sfrom = stable_from(res)
        out.append(Claim("TMD Parameter Study Results", "zeta_TMD = 0 is entirely unstable (no dissipation)",
                         "entirely unstable", f"unstable on {100 * frac:.0f} % of mass ratios 0.1-15 %"
                         + (f"; stable from {_pct(sfrom)}" if math.isfinite(sfrom) else ""),
                         "yes" if frac == 1.0 else "no", k + "; " + tuned(ctx),
                         "the host has its own structural damping and an undamped TMD detunes the coalesced pair; "
                         "the energy argument ignores both" if frac < 1.0 else "but so is every damping ratio"))
    return tuple(out)


def claim_tmd_recommended(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        s10 = ctx.tmd_growth_rate(k, SEED_MASS_RATIO, 0.10)
        s15 = ctx.tmd_growth_rate(k, SEED_MASS_RATIO, 0.15)
        lo, lo_x, lo_y = ctx.tmd_map(k).extreme("min")
        ok = s10 < 0 and s15 < 0
        out.append(Claim("TMD Parameter Study Results", "5 % mass / 10-15 % damping lies deep in the stable zone",
                         "deep stable", f"sigma = {s10:+.3f} (10 %), {s15:+.3f} (15 %) 1/s; map minimum "
                         f"{lo:+.3f} 1/s at ({lo_x:.3g}, {lo_y:.3g})", "yes" if ok else "no",
                         k + "; " + tuned(ctx),
                         "stable, not optimal: less TMD damping decays faster here" if ok else
                         "the seed's TMD leaves the host unstable (and faster growing than without it)"))
    return tuple(out)


def claim_drift_no_tmd(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        r = ctx.drift_sweep(k, False)
        i = int(np.argmax(r.main.spectral_abscissa))
        peak = float(r.main.spectral_abscissa[i])
        out.append(Claim("Time-Domain Verification and Robustness Study", "without TMD the drift k_y/k_x in "
                         "[0.7, 1.3] x nominal has peak growth ~35 1/s", "~35 1/s",
                         f"peak {peak:.2f} 1/s at r = {r.grid[i]:.3f}; unstable for r in {_intervals(r)}",
                         "yes" if abs(peak - 35) < 5 else "no", k + "; drift factor r on k_y", ""))
    return tuple(out)


def claim_drift_residual(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        r = ctx.drift_sweep(k, True)
        ivs = r.unstable_intervals
        peak = float(np.max(r.main.spectral_abscissa))
        ok = len(ivs) == 1 and 1.0 < ivs[0][0] < 1.2 and ivs[0][1] >= 1.3 - 1e-12 and peak < 5
        out.append(Claim("Time-Domain Verification and Robustness Study", "with the 5 %/10 % TMD a residual "
                         "unstable region remains above k_y/k_x ~ 1.1, growth ~2 1/s", "r > 1.1, ~2 1/s",
                         f"unstable for r in {_intervals(r)}; peak {peak:.3f} 1/s", "yes" if ok else "no",
                         k + "; " + tuned(ctx), ""))
    return tuple(out)


def claim_constant_sinusoidal(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        f0, f1 = ctx.drift_floquet(k, False), ctx.drift_floquet(k, True)
        run = ctx.robustness(k).run("constant_sinusoidal", "reference_tmd")
        td = headline(run)
        ok = f1.stable and not run.diverged
        out.append(Claim("Constant sinusoidal oscillation", "r = 1 + 0.3 sin(2 pi t): no vibration growth with the "
                         "TMD although statically unstable for r > 1.1 ('dynamic stabilisation')", "no growth",
                         f"Floquet exponent with TMD {f1.exponent_per_s:+.3f} 1/s (frozen max {f1.frozen_max_per_s:+.3f}, "
                         f"mean {f1.frozen_mean_per_s:+.3f}), without {f0.exponent_per_s:+.3f} 1/s; time series with "
                         f"TMD: {td}", "yes" if ok else "no", k + "; drift on k_y, 1 Hz",
                         "the exponent equals the frozen-time mean: cycle averaging, the unstable third of the period is "
                         "outweighed" if ok else "the TMD makes the periodic drift worse than no TMD"))
    return tuple(out)


def claim_progressive_no_tmd(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        r = ctx.robustness(k).run("progressive", "no_tmd")
        sig0 = nominal_eigenvalue(ctx.host(k)).real
        t_pred = divergence_time_at_constant_rate(sig0, r.trajectory.divergence_factor)
        a = 0.05 + 0.25 * min((r.divergence_time_s or 0.0) / 4.0, 1.0)
        out.append(Claim("Progressive Oscillation", "without TMD: tolerates small fluctuations, fails once the drift "
                         "exceeds +-10 % (around t = 1 s)", "fails at t ~ 1 s because drift > 10 %",
                         (f"diverged (x1e6) at {r.divergence_time_s:.3f} s (drift amplitude then {100 * a:.1f} %); "
                          if r.diverged else "did not diverge; ")
                         + f"nominal sigma {sig0:.2f} 1/s alone gives ln(1e6)/sigma = {t_pred:.2f} s",
                         "partly", k,
                         "the no-TMD host is already unstable at nominal: it never tolerates any fluctuation; the "
                         "failure time follows from 12.8 1/s, not from the drift"))
    return tuple(out)


def claim_progressive_tmd(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        r = ctx.robustness(k).run("progressive", "reference_tmd")
        out.append(Claim("Progressive Oscillation", "with TMD: withstands the whole 4 s test (drift to +-30 %)",
                         "withstands", headline(r), "yes" if not r.diverged else "no", k, ""))
    return tuple(out)


def claim_prog_reg_no_tmd(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        r = ctx.robustness(k).run("progressive_regressive", "no_tmd")
        sig0 = nominal_eigenvalue(ctx.host(k)).real
        t_pred = divergence_time_at_constant_rate(sig0, r.trajectory.divergence_factor)
        out.append(Claim("Progressive-Regressive Oscillation", "without TMD: fails as soon as the disturbance crosses "
                         "the stability threshold (t ~ 1 s)", "fails at t ~ 1 s", headline(r)
                         + f"; nominal sigma alone: {t_pred:.2f} s", "partly" if r.diverged else "no", k,
                         "fails, but there is no threshold to cross: the nominal host is unstable"))
    return tuple(out)


def claim_prog_reg_tmd(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        r = ctx.robustness(k).run("progressive_regressive", "reference_tmd")
        out.append(Claim("Progressive-Regressive Oscillation", "with TMD: zero response through the whole excursion "
                         "(peak k_y/k_x 1.3)", "zero response", headline(r)
                         + f", final/initial {r.amplitude_ratio[-1]:.2g}", "yes" if not r.diverged else "no",
                         k, "'zero response' = the initial disturbance decays (peak ratio ~2.5 from the "
                         "TMD's energy exchange)" if not r.diverged else "the TMD diverges faster than no TMD"))
    return tuple(out)


# ------------------------------------------------------------------------------------------------
# Conclusion
# ------------------------------------------------------------------------------------------------

def claim_conclusion_design(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        s0 = nominal_eigenvalue(ctx.host(k)).real
        s = ctx.tmd_growth_rate(k, SEED_MASS_RATIO, SEED_DAMPING_RATIO)
        out.append(Claim("Conclusion", "a TMD with 5 % mass ratio and 10 % damping ratio effectively stabilises the "
                         "system", "stabilises", f"sigma {s0:+.2f} -> {s:+.2f} 1/s", "yes" if s < 0 else "no",
                         k + "; " + tuned(ctx), ""))
    return tuple(out)


def claim_conclusion_robust(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        r = ctx.drift_sweep(k, True)
        fl = ctx.drift_floquet(k, True)
        runs = [ctx.robustness(k).run(s, "reference_tmd") for s in ("constant_sinusoidal", "progressive",
                                                               "progressive_regressive")]
        td_ok = not any(x.diverged for x in runs)
        static_ok = not r.unstable_intervals
        verdict = "yes" if static_ok and td_ok else ("partly" if td_ok and fl.stable else "no")
        out.append(Claim("Conclusion", "robust against stiffness fluctuations of +-30 %", "robust",
                         f"static: unstable for r in {_intervals(r)}; periodic drift Floquet {fl.exponent_per_s:+.3f} "
                         f"1/s; time-domain presets: {sum(not x.diverged for x in runs)}/3 bounded", verdict,
                         k + "; " + tuned(ctx),
                         "robust to 1 Hz fluctuations, not to a slow (quasi-static) drift beyond r ~ 1.16"
                         if verdict == "partly" else ""))
    return tuple(out)


