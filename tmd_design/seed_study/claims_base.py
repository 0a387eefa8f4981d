"""The seed's claims on its base model: stability, mechanisms, stiffness and damping variation,
time-domain regimes, geometric nonlinearity and the oscillating k_y (one function per claim)."""

from __future__ import annotations

import math

import numpy as np

from ..stability import modes
from ..report.render.time_domain import headline
from .context import BASE, ClaimContext
from .mechanics import dominant_mode_phase_deg, mu_crit, state_matrix_at
from .result import Claim
from .words import g as _g
from .words import intervals as _intervals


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
                  "yes" if ok else "no", BASE,
                  "exact 181/500"),)


def claim_coalescence(ctx: ClaimContext) -> tuple[Claim, ...]:
    co = ctx.mu_sweep.main.coalescence
    mc = mu_crit(ctx.base)
    md = modes(state_matrix_at(ctx.base, {"mu": 0.5}))
    merge = co["merge"][0] if co["merge"] else float("nan")
    sym = abs(md.growth_rate.max() + md.growth_rate.min()) < 1e-9 and abs(np.ptp(md.frequency_hz)) < 1e-9
    ok = abs(merge - mc) < 1e-6 and sym
    return (Claim("Mechanisms of Instability", "frequencies coalesce at mu_crit, then split into a +-sigma pair",
                  "merge at mu_crit, then sigma > 0 and sigma < 0",
                  f"merge at mu = {merge:.6f}; at mu = 0.5 one frequency {md.frequency_hz[0]:.5f} Hz with "
                  f"sigma = {md.growth_rate.max():+.5f} / {md.growth_rate.min():+.5f} 1/s",
                  "yes" if ok else "no", BASE,
                  "undamped: the pair is exactly +-sigma (Hamiltonian-like symmetry of the biquadratic)"),)


# ------------------------------------------------------------------------------------------------
# Parameter variation studies (seed base model, mu = 0.5)
# ------------------------------------------------------------------------------------------------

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
                  verdict, BASE + ", mu = 0.5",
                  "instability is entered from below; " + ("it persists to 30 N/m" if open_top else
                  "it is a window: increasing further restores stability")),)


def claim_ky_detuning(ctx: ClaimContext) -> tuple[Claim, ...]:
    ky = ctx.stiffness_sweep("ky_N_per_m")
    iv = ky.unstable_intervals
    both = len(iv) == 1 and iv[0][0] > 0.0 and iv[0][1] < 30.0
    return (Claim("Stiffness Variation", "increasing or decreasing k_y restores stability (detuning)",
                  "both directions", f"unstable only for k_y in {_intervals(ky)} N/m "
                  f"(closed form 16 -+ sqrt(85) = {16 - math.sqrt(85):.4f}, {16 + math.sqrt(85):.4f})",
                  "yes" if both else "no", BASE + ", mu = 0.5", ""),)


def claim_symmetric_damping(ctx: ClaimContext) -> tuple[Claim, ...]:
    exact = mu_crit(ctx.base, 0.7, 0.7)
    res = ctx.damped_mu_sweep(0.7, 0.7)
    merge = res.main.coalescence["merge"]
    return (Claim("Impact of Viscous Damping", "symmetric damping dx = dy = 0.7 raises mu_crit from 0.362",
                  "~0.4", f"{exact:.5f} (Routh-Hurwitz H3 = 0); sweep: {_g(res.critical_values[0], 6)}",
                  "partly", BASE,
                  f"direction right, value read off a plot is {100 * (0.4 / exact - 1):+.0f} % off"),
            Claim("Impact of Viscous Damping", "with symmetric damping the eigenvalues split at about the undamped "
                  "friction", "~0.36", f"frequencies merge at mu = {merge[0]:.5f}" if merge else "no merge",
                  "yes" if merge and abs(merge[0] - mu_crit(ctx.base)) < 1e-3 else "no", BASE,
                  "D = d I shifts every eigenvalue pair by -d/2m: the splitting point is exactly the undamped one"))


def claim_asymmetric_damping(ctx: ClaimContext) -> tuple[Claim, ...]:
    exact = mu_crit(ctx.base, 0.5, 1.0)
    undamped = mu_crit(ctx.base)
    return (Claim("Impact of Viscous Damping", "asymmetric damping dx = 0.5, dy = 1 also delays the onset",
                  "delayed (> 0.362)", f"mu_crit = {exact:.5f} (Routh-Hurwitz)", "yes" if exact > undamped else "no",
                  BASE, ""),)


def claim_damping_robust(ctx: ClaimContext) -> tuple[Claim, ...]:
    undamped = mu_crit(ctx.base)
    ziegler = {(dx, dy): mu_crit(ctx.base, dx, dy) for dx, dy in ((0.01, 1.0), (1.0, 0.01))}
    worst = min(ziegler.values())
    txt = "; ".join(f"dx = {dx:g}, dy = {dy:g}: {v:.5f}" for (dx, dy), v in ziegler.items())
    return (Claim("Impact of Viscous Damping", "adding viscous damping is a robust strategy (always raises mu_crit)",
                  "robust", f"{txt} (undamped {undamped:.4f})", "no" if worst < undamped else "yes",
                  BASE, "Ziegler's paradox: small, strongly unequal damping lowers the critical "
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
                  f"{r.trajectory.t_s[-1]:g} s", "yes" if ok else "no", BASE,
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
                  f"phase {phase:.1f} deg", "yes" if ok else "no", BASE,
                  "growth is linear in t (Jordan block), not exponential"),)


def claim_td_unstable(ctx: ClaimContext) -> tuple[Claim, ...]:
    r = ctx.baselines.run("mu_0.4", "no_tmd")
    lam, phase = dominant_mode_phase_deg(ctx.base, {"mu": 0.4})
    rates = r.envelope.finite_window_rates_per_s
    late = float(np.mean(rates[len(rates) // 2:]))
    periods = lam.imag / (2 * math.pi) / lam.real
    return (Claim("Time-Domain Verification of Stability", "mu = 0.4: explosive exponential growth within a short "
                  "interval", "explosive", f"sigma = {lam.real:.4f} 1/s (envelope fit {late:.4f}); e-folding "
                  f"{1 / lam.real:.2f} s = {periods:.1f} periods", "partly", BASE,
                  "exponential at the eigenvalue's rate, but slow: x e every 3 periods"),
            Claim("Time-Domain Verification of Stability", "mu = 0.4: phase portrait a straight diagonal spiral "
                  "(frequencies remain merged)", "straight line", f"unstable mode y/x phase {phase:.1f} deg",
                  "no" if min(abs(phase), abs(abs(phase) - 180)) > 5 else "yes", BASE,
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
        rates = r.envelope.finite_window_rates_per_s
        peak = float(np.max(np.abs(r.trajectory.q))) / L
        b = r.trajectory.extra["beta_deg"]
        beta_txt.append(f"{variant}: {b.min():.0f} .. {b.max():.0f} deg")
        rows.append(f"{variant} friction normal: first-window growth {rates[0]:.3f} 1/s, last {rates[-1]:+.3f} 1/s, "
                    f"peak |q| = {peak:.2f} L, {'diverged' if r.diverged else 'bounded'}")
    lam, _ = dominant_mode_phase_deg(ctx.base, {"mu": 0.5})
    return (Claim("Analysis of Geometric Nonlinearity", "the geometric nonlinearity does not suppress the "
                  "instability at mu = 0.5 (no saturation in the time window)", "no suppression",
                  "; ".join(rows) + f"; linear sigma {lam.real:.3f} 1/s, linear run {headline(lin)}", "depends",
                  BASE + f", anchor L = {L:g} m, x(0) = 0.01 m",
                  "holds while the amplitude << L (linear rate); once |q| ~ L the growth stops (window rates change "
                  "sign): saturation over a longer window; the seed gives neither L nor its window"),
            Claim("Analysis of Geometric Nonlinearity", "beta oscillates between -40 and +60 deg", "-40 .. +60 deg",
                  "; ".join(beta_txt), "depends", BASE + f", anchor L = {L:g} m",
                  "set by amplitude / anchor distance, which the seed does not give"))


def claim_ky_threshold(ctx: ClaimContext) -> tuple[Claim, ...]:
    res = ctx.stiffness_sweep("ky_N_per_m")
    cf = res.main.closed_form["critical_values"] if res.main.closed_form else []
    upper = max(cf) if cf else float("nan")
    rel = 25.15 / upper - 1
    return (Claim("Analysis of Stiffness Variation", "k_y threshold at mu = 0.5 (unstable below, stable above)",
                  "25.15 N/m", f"{upper:.5f} N/m (= 16 + sqrt(85), discriminant); lower edge {min(cf):.4f} N/m",
                  "yes" if abs(rel) < 0.005 else "partly", BASE + ", mu = 0.5",
                  f"seed value {100 * rel:+.2f} % (read off a plot); 'unstable below' only down to the lower edge"),)


def claim_ky_oscillation(ctx: ClaimContext) -> tuple[Claim, ...]:
    fr = ctx.ky_oscillation_floquet
    r = ctx.ky_oscillation_run
    return (Claim("Analysis of Stiffness Variation", "k_y(t) oscillating across the boundary diverges overall",
                  "divergent", f"Floquet exponent {fr.exponent_per_s:.4f} 1/s (frozen mean {fr.frozen_mean_per_s:.4f}, "
                  f"max {fr.frozen_max_per_s:.4f}, frozen-unstable {100 * fr.frozen_unstable_fraction:.0f} % of the "
                  f"period); time series fitted growth {r.envelope.growth_rate_per_s:.4f} 1/s",
                  "yes" if not fr.stable else "no", BASE + ", k_y = 25 + 5 sin(2 pi t) N/m, mu = 0.5",
                  "decided by the Floquet multipliers, not by the time fraction spent unstable"),)


