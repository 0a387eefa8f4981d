"""Pi groups, closed-form boundaries, the Pi1-Pi2 map and the collapse check (tmd_design.nondim).

References: the biquadratic characteristic equation s^2 + tr(K) s + det(K) = 0 of the undamped
2-DOF (closed form, NOTES); the seed's mu_crit = 181/500 (contract, exact); the seed's Pi2
formula for a general angle; LAPACK eigenvalues as the independent numeric method.
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from tmd_design.core import TMD
from tmd_design.nondim import (
    ReferenceScales,
    collapse_check,
    critical_coupling_product,
    nondimensional_matrices,
    nondimensional_model,
    nondimensionalise,
    pi_groups,
    pi_map,
    realise_canonical_groups,
    realise_seed_groups,
    seed_pi2,
    undamped_divergence_pi1,
    undamped_flutter_pi1,
    undamped_growth_rate,
)
from tmd_design.models import state_matrix
from tmd_design.progress import RunOptions
from tmd_design.report.render import nondimensional as render
from tmd_design.seed_study.hosts import shipped_host

HIGH_EDGE = shipped_host("brake_moan_260hz")

QUIET = RunOptions(quiet=True)
SEED = dict(m_kg=1.0, kx_N_per_m=11.0, ky_N_per_m=20.0, kc_N_per_m=10.0, alpha_deg=45.0)
CALIBRATED = dict(HIGH_EDGE)
# Groups given directly: scales m = 1 kg, w0 = 1 rad/s, so a TMD's ratios are its nondimensional groups.
UNIT = ReferenceScales(1.0, 1.0)


def _tmd_on_calibrated() -> TMD:
    """An SI TMD on y of the calibrated host (5 % mass, about 260 Hz, 10 % damping)."""
    return TMD("t", "y", 0.05, 0.05 * 1633.6**2, 16.3, 1.0, 260.0)


@pytest.mark.parametrize("alpha", [20.0, 45.0, 70.0])
def test_pi2_general_angle_matches_seed_formula(alpha):
    # Seed: Pi2 = sqrt((Kx + Ks cos^2 a) / (1 + Ks sin^2 a + KN)) (contact model); the springs model
    # has no contact spring in K22, i.e. the same formula with KN = 0.
    c = nondimensionalise(dict(SEED, alpha_deg=alpha, kn_N_per_m=7.0), "contact")
    s = nondimensionalise(dict(SEED, alpha_deg=alpha), "springs")
    assert pi_groups(c).pi2 == pytest.approx(seed_pi2(0.55, 0.5, alpha, KN=0.35), rel=1e-14)
    assert pi_groups(s).pi2 == pytest.approx(seed_pi2(0.55, 0.5, alpha), rel=1e-14)
    assert pi_groups(c).pi1 == 0.0 and pi_groups(s).KN == pytest.approx(1 + 0.5 * np.sin(np.radians(alpha)) ** 2)


def test_seed_critical_friction_from_closed_form():
    # Contract: seed undamped 2-DOF mu_crit = 181/500 exactly; springs model KN = 1 + Ks/2 = 1.25.
    g = pi_groups(nondimensionalise(SEED, "springs"))
    assert g.pi2 == pytest.approx(0.8, rel=1e-15) and g.pi3 == pytest.approx(0.2, rel=1e-15)
    assert undamped_flutter_pi1(g.pi2, g.pi3, g.K22) / g.KN == pytest.approx(181 / 500, rel=1e-14)
    # The same onset in the complete set: kappa_c = -(Pi2^2 - 1)^2 / 4 at mu = 181/500.
    gc = pi_groups(nondimensionalise(dict(SEED, mu=181 / 500), "springs"))
    assert gc.coupling_product == pytest.approx(critical_coupling_product(0.8), rel=1e-13)


def test_undamped_growth_rate_closed_form_vs_lapack():
    # Closed form sigma/w2 (flutter and divergence branches) against LAPACK on [[P^2, a], [b, 1]]
    # with a b = kappa. Points kept 1e-3 away from the boundaries: at coalescence LAPACK carries
    # sqrt(eps) errors (NOTES), here we test the formula, 1e-9 absolute.
    rng = np.random.default_rng(1)
    checked = {"flutter": 0, "divergence": 0, "stable": 0}
    for _ in range(300):
        p2, kappa, b = rng.uniform(0.2, 1.8), rng.uniform(-0.6, 2.5), rng.uniform(0.1, 1.0)
        disc, det = (p2**2 - 1) ** 2 + 4 * kappa, p2**2 - kappa
        if min(abs(disc), abs(det)) < 1e-3:
            continue
        K = np.array([[p2**2, kappa / b], [b, 1.0]])
        sigma = np.linalg.eigvals(state_matrix(np.eye(2), np.zeros((2, 2)), K)).real.max()
        assert undamped_growth_rate(p2, kappa) == pytest.approx(max(sigma, 0.0), abs=1e-9)
        checked["flutter" if disc < 0 else "divergence" if det < 0 else "stable"] += 1
    assert min(checked.values()) > 10


def test_eigenvalues_depend_on_coupling_product_only():
    # Derivation behind the missing group: with diagonal M, D and TMDs on single DOFs, det(lambda^2
    # M + lambda D + K) contains K12 and K21 only as K12 K21. Rescale K12 by c and K21 by 1/c.
    host = dict(Kx=0.6, Ky=1.0, Ks=0.5, alpha_deg=35.0, mu=0.4, Dx=0.02, Dy=0.05)
    tmds = [UNIT.tmd("a", "y", 0.05, 0.9, 0.1), UNIT.tmd("b", "x", 0.03, 1.1, 0.05)]
    M, D, K = nondimensional_matrices("springs", host, tmds)
    lam = np.sort_complex(np.linalg.eigvals(state_matrix(M, D, K)))
    K2 = K.copy()
    K2[0, 1] *= 3.7
    K2[1, 0] /= 3.7
    lam2 = np.sort_complex(np.linalg.eigvals(state_matrix(M, D, K2)))
    np.testing.assert_allclose(lam2, lam, rtol=1e-12, atol=1e-12)


def _brakes():
    """(family, Ks, alpha, KN) brakes with Kx >= 0 at Pi2 = 0.8."""
    return [("springs", 0.5, 45.0, None), ("springs", 1.5, 25.0, None), ("contact", 0.3, 60.0, 0.8),
            ("contact", 1.0, 40.0, 2.0)]


def test_seed_groups_do_not_determine_growth_rate_but_complete_set_does():
    # The seed's claim: Pi1, Pi2 (with D_i, m_R, gamma, zeta) govern the instability. Counter-
    # example by construction; the complete set (Pi2, kappa, D/sqrt(K22), m_R, gamma/sqrt(K22),
    # zeta) reproduces sigma/w2 to rounding (1e-12).
    base = nondimensionalise(CALIBRATED, "springs", [_tmd_on_calibrated()])
    g = pi_groups(base)
    two = [realise_seed_groups(f, g.pi1, g.pi2, ks, a, kn, g.Dx, g.Dy, g.tmds_seed, base.scales)
           for f, ks, a, kn in _brakes()]
    full = [realise_canonical_groups(f, g.pi2, g.coupling_product, ks, a, kn, g.delta_x, g.delta_y,
                                     g.tmds_canonical, base.scales) for f, ks, a, kn in _brakes()]
    for p in two:
        assert pi_groups(p).pi1 == pytest.approx(g.pi1, rel=1e-13)
        assert pi_groups(p).pi2 == pytest.approx(g.pi2, rel=1e-13)
    sig_two = np.array([p.growth_rate() for p in two])
    sig_full = np.array([p.growth_rate() / pi_groups(p).frequency_scale for p in full])
    assert np.ptp(sig_two) > 1e-2  # measured 0.04: not a rounding effect
    assert np.ptp(sig_full) < 1e-12
    assert sig_full[0] == pytest.approx(base.growth_rate() / g.frequency_scale, rel=1e-10)


def test_pi_map_boundary_matches_closed_form():
    # Done criterion: the closed-form undamped boundary against brentq roots of the spectral
    # abscissa (sigma - neutral tolerance; sigma ~ sqrt(distance) past coalescence, so the located
    # root is within (tol/c)^2 ~ 1e-12) to 1e-8, on the calibrated problem's slice.
    nd = nondimensionalise(CALIBRATED, "springs")
    pm = pi_map(nd, (0.0, 1.2), (0.5, 1.5), 21, 11, 15, QUIET)
    assert pm.boundary_count_mismatches == 0 and pm.boundary_rows_compared >= 10
    assert pm.max_boundary_error < 1e-8
    g = pi_groups(nd)
    assert pm.marks[0].x == pytest.approx(g.pi1) and pm.marks[0].y == pytest.approx(0.8, rel=1e-8)
    # The calibrated brake (mu = 0.3663 > 181/500) lies just past the undamped boundary at Pi2 = 0.8.
    assert g.pi1 > undamped_flutter_pi1(g.pi2, g.pi3, g.K22)
    # 1 % damping on both DOFs barely moves the boundary (equal modal damping): within 2e-2 of it.
    row = np.argmin(np.abs(pm.boundary_pi2 - 1.0))
    assert abs(pm.onset_pi1_damped_numeric[row] - pm.flutter_pi1_closed_form[row]) < 2e-2


def test_divergence_boundary_closed_form():
    # A strongly coupled slice (Ks = 2 -> Pi3 = 0.5, K22 = 2) where Pi2 < Pi3 gives det K < 0 at
    # small Pi1: stability is gained at Pi1_div and lost at Pi1_flutter; both against brentq, 1e-8.
    nd = nondimensionalise(dict(SEED, kc_N_per_m=40.0), "springs")
    g = pi_groups(nd)
    assert g.pi3 == pytest.approx(0.5) and g.K22 == pytest.approx(2.0)
    pm = pi_map(nd, (0.0, 2.5), (0.25, 0.45), 21, 5, 5, QUIET)
    assert np.all((pm.divergence_pi1_closed_form > 0) & (pm.divergence_pi1_closed_form < 2.5))
    assert np.all(pm.flutter_pi1_closed_form < 2.5)
    assert pm.boundary_count_mismatches == 0 and pm.boundary_rows_compared == 5
    assert pm.max_boundary_error < 1e-8
    np.testing.assert_allclose(undamped_divergence_pi1(0.2, 0.5, 2.0), 2 * (0.25 - 0.04) / 0.5)


def test_collapse_check_small():
    nd = nondimensionalise(CALIBRATED, "springs", [_tmd_on_calibrated()])
    col = collapse_check(nd, 16, 3, QUIET)
    assert not col.claim_holds
    assert pickle.loads(pickle.dumps(col)).cases[0].two_groups.tolist() == col.cases[0].two_groups.tolist()
    for case in col.cases:
        s = render.collapse_case_summary(case)
        assert s["two_groups"]["growth_rate_nondim_spread"] > 1e-2
        assert s["two_groups"]["onset_pi1_spread"] > 1e-2
        assert s["canonical"]["growth_rate_w2_spread"] < 1e-12
        assert s["canonical"]["onset_kappa_spread"] < 1e-8


def test_tmds_are_core_tmds_with_the_scales_as_references():
    # One TMD type: the nondimensional groups are the TMD's own ratios to m and w0 / (2 pi).
    nd = nondimensionalise(CALIBRATED, "springs", [_tmd_on_calibrated()])
    t = nd.tmds[0]
    assert isinstance(t, TMD)
    assert t.host_mass_kg == nd.scales.m_kg
    assert t.reference_omega_rad_per_s == pytest.approx(nd.omega0_rad_per_s, rel=1e-15)
    assert (t.m_kg, t.k_N_per_m, t.d_N_s_per_m) == (0.05, 0.05 * 1633.6**2, 16.3)  # SI values kept
    w_t = np.sqrt(t.k_N_per_m / t.m_kg)
    assert t.ratios == pytest.approx((0.05 / nd.scales.m_kg, w_t / nd.omega0_rad_per_s, 16.3 / (2 * 0.05 * w_t)),
                                     rel=1e-14)
    g = pi_groups(nd)
    assert g.tmds_canonical[0].tuning_ratio == pytest.approx(t.tuning_ratio / g.frequency_scale, rel=1e-14)
    # A TMD referred to other scales is refused (its ratios would not be this problem's groups).
    with pytest.raises(ValueError, match="scales.refer"):
        nd.with_tmds([_tmd_on_calibrated()])
    assert nd.with_tmds([nd.scales.refer(_tmd_on_calibrated())]).tmds == nd.tmds
    # The symbolic nondimensional model is its own family (its parameters are groups, not SI).
    model = nondimensional_model("springs", [UNIT.tmd("a", "y", 0.05, 0.9, 0.1)])
    assert model.family == "friction_2dof_nondimensional" and model.variant == "springs"
    assert model.tmd_names == ("a",) and model.nominal["a_tuning_ratio"] == pytest.approx(0.9, rel=1e-15)
