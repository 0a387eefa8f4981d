"""The seed's claims on its nondimensional form: the matrices, the Pi groups, the collapse of the
stability boundary onto (Pi1, Pi2) and the nondimensional TMD design map."""

from __future__ import annotations

import numpy as np

from ..models import state_matrix
from ..nondim import collapse_check, design_map, nondimensionalise, pi_groups, seed_pi2, stiffness_entries
from ..nondim.result import GROWTH_RATE_W0, GROWTH_RATE_W2, ONSET
from ..stability import spectral_abscissa
from .context import BASE, ClaimContext
from .result import Claim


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
                  f"flutters at mu = 0 with sigma/w0 = {sig:.4f}", "no", BASE + ", nondimensional",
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
                  BASE + " (springs and contact normal force)",
                  "holds for a contact spring; in the springs model (the seed's dimensional one) KN must not be added"),)


def claim_collapse(ctx: ClaimContext) -> tuple[Claim, ...]:
    nd = nondimensionalise({**ctx.base.nominal, "mu": 0.5})
    col = collapse_check(nd, 12, 0, ctx.options)
    c = col.cases[0]
    lo, hi = c.extent("two_groups", ONSET)
    return (Claim("Pi Groups Sweep Study and the Stability Boundary", "two groups Pi1, Pi2 govern the instability",
                  "Pi1, Pi2 suffice", f"12 brakes with the same (Pi1, Pi2): sigma/w0 spread "
                  f"{c.spread('two_groups', GROWTH_RATE_W0):.3g}, onset Pi1 in [{lo:.3g}, {hi:.3g}], verdict flips "
                  f"{c.verdict_changes()}/12; complete set (Pi2, kappa): sigma/w2 spread "
                  f"{c.spread('canonical', GROWTH_RATE_W2):.1e}",
                  "yes" if col.claim_holds else "no",
                  BASE + " at mu = 0.5, nondimensional",
                  "a third group Pi3 = Ks sin a cos a / K22* (through kappa) and the time scale sqrt(K22*) are missing"),)


def claim_nondim_design_map(ctx: ClaimContext) -> tuple[Claim, ...]:
    out = []
    for k in ctx.tmd_hosts:
        h = ctx.host(k)
        tmds = list(ctx.seed_design(k).tmds)
        nd = nondimensionalise(dict(h.nominal), "springs", tmds)
        dm = design_map(nd, (0.01, 0.15), (0.01, 0.30), 15, ctx.options)
        dim = ctx.tmd_map(k)
        # Compare the signs on the same (m_R, zeta) points (dimensional map rows at the nondim grid).
        Mg, Zg = np.meshgrid(dm.mass_ratio, dm.damping_ratio)
        S = spectral_abscissa(ctx.tmd_space(h).state_matrices(
            {"tmd1_mass_ratio": Mg.ravel(), "tmd1_damping_ratio": Zg.ravel()})).reshape(Mg.shape)
        err = float(np.max(np.abs(nd.omega0_rad_per_s * dm.growth_rate - S)) / np.max(np.abs(S)))
        out.append(Claim("Nondimensional TMD Design Space", "the nondimensional TMD map is consistent with the "
                         "dimensional one (same stable design region)", "consistent",
                         f"stable fraction {100 * dm.stable_fraction:.1f} % (nondim, 15 x 15) vs "
                         f"{100 * dim.stable_fraction:.1f} % (dimensional, 71 x 59); w0 sigma* vs sigma: max rel. "
                         f"difference {err:.1e}", "yes" if err < 1e-8 else "no",
                         k + f"; gamma = {dm.tuning_ratio:.4f} ({ctx.target_frequency_hz:g} Hz / w0)",
                         "identical by construction (a change of units), so it confirms nothing independent"))
    return tuple(out)


