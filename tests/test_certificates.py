"""Frozen-time interval certificate: polynomial algebra, closed forms, grid agreement, rejection."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest
from numpy.polynomial import chebyshev as C
from scipy.optimize import minimize_scalar

from tmd_design.certificates import (
    certified_decay_rate,
    certify_interval,
    decay_rate_bisection,
    drift_family,
    drift_polynomial,
    grid_decay_rate,
    hurwitz_matrices,
    hurwitz_minors,
    numeric_coefficients,
    prepare_interval,
    shift_matrix,
    widest_stable_half_width,
)
from tmd_design.certificates.polynomial import chebyshev_nodes, check_root_free, hurwitz_degree_bound
from tmd_design.core import TMD
from tmd_design.models import friction_oscillator, with_tmds
from tmd_design.report.render import certificates as render
from tmd_design.seed_study.hosts import shipped_host

HIGH_EDGE = shipped_host("brake_moan_260hz")
LOW_EDGE = shipped_host("seed_tmd_variant")

W_REF = 2 * np.pi * 260.0
KY = "ky_N_per_m"

# Calibrated brake-moan host (contract, "calibrated brake-moan host"): growth 12.8 1/s at 260 Hz.
CALIBRATED = dict(HIGH_EDGE)
# Low-k_y-edge variant (contract, issue 10).
LOW_EDGE = dict(LOW_EDGE)


def tmd_model(host_values: dict, dof: str = "y", ratios: tuple[float, float, float] = (0.05, 1.0, 0.1)):
    tmd = TMD.from_ratios("t", dof, *ratios, 1.0, 260.0)  # host mass 1 kg, tuned against 260 Hz (W_REF)
    return with_tmds(friction_oscillator(host_values), [tmd])


def between_samples_design(d: float = 0.1, r_star: float = 1.015, delta: float = 0.01) -> tuple[dict, float]:
    """Seed 2-DOF (m = 1, kc = 10, alpha = 45, ky = 20) with D = d I, unstable only near r_star.

    Closed form (M = I, D = d I): lambda^2 + d lambda + kappa = 0 per eigenvalue kappa = a +- i b
    of K, unstable iff b^2 > a d^2, i.e. g(ky) = 2 mu kc (ky + kc/2) - (kx - ky)^2 - kc^2
    - 2 d^2 (kx + ky + kc) > 0. g is a downward parabola in ky with apex ky* = kx + mu kc - d^2;
    choosing kx, mu with ky* = 20 r_star and g(ky*) = delta makes the window
    ky in (ky* - sqrt(delta), ky* + sqrt(delta)), r in (1.010, 1.020) for the defaults, which
    lies between the samples 1.00 and 1.03 of a 21-point grid on [0.7, 1.3].
    """
    kc, ky_star = 10.0, 20.0 * r_star
    # kx = ky* - 10 mu + d^2; g(ky*) = delta is a quadratic in mu:
    # 20 mu (ky* + 5) - (d^2 - 10 mu)^2 - 100 - 2 d^2 (2 ky* - 10 mu + d^2 + 10) = delta
    a2 = -100.0
    a1 = 20.0 * (ky_star + 5.0) + 20.0 * d**2 + 20.0 * d**2
    a0 = -(d**4) - 100.0 - 2 * d**2 * (2 * ky_star + d**2 + 10.0) - delta
    mu = min(r.real for r in np.roots([a2, a1, a0]) if r.real > 0)
    kx = ky_star - kc * mu + d**2
    vals = {"kx_N_per_m": kx, "kc_N_per_m": kc, "mu": mu, "dx_N_s_per_m": d, "dy_N_s_per_m": d}
    g = lambda ky: 2 * mu * kc * (ky + kc / 2) - (kx - ky) ** 2 - kc**2 - 2 * d**2 * (kx + ky + kc)  # noqa: E731
    assert g(ky_star) == pytest.approx(delta, rel=1e-9)  # construction check
    return vals, mu


# ---------------------------------------------------------------- polynomial algebra


def test_coefficients_match_closed_form_2dof():
    """2-DOF, M = I: p = l^4 + (dx+dy) l^3 + (tr K + dx dy) l^2 + (dx k22 + dy k11) l + det K."""
    vals = {"mu": 0.3, "dx_N_s_per_m": 0.2, "dy_N_s_per_m": 0.05}
    model = friction_oscillator(vals)
    w = 3.0
    fam = drift_family(model, KY, {}, w)
    poly = drift_polynomial(fam)
    for r in (0.7, 1.0, 1.3):
        _, D, K = model.evaluate({KY: 20.0 * r})
        dx, dy = D[0, 0], D[1, 1]
        ref = np.array([1.0, dx + dy, np.trace(K) + dx * dy, dx * K[1, 1] + dy * K[0, 0], np.linalg.det(K)])
        ref = ref / w ** np.arange(5)  # l = w lhat, divided by w^4
        np.testing.assert_allclose(poly.coefficients(np.array([r]))[0], ref, rtol=1e-13, atol=1e-15)


def test_symbolic_coefficients_match_fft_on_tmd_host():
    """CasADi det/poly_coeff against an independent FFT of det values on the unit circle."""
    fam = drift_family(tmd_model(CALIBRATED), KY, {}, W_REF)
    poly = drift_polynomial(fam)
    r = np.linspace(0.7, 1.3, 7)
    Dh, Kh = fam.scaled_matrices(r)
    np.testing.assert_allclose(poly.coefficients(r), numeric_coefficients(Dh, Kh), rtol=0, atol=1e-12)
    # and the roots are the LAPACK eigenvalues / omega_ref (eigenvalues are well separated here)
    ev = np.sort_complex(np.linalg.eigvals(fam.state_matrices(r[:1])[0]))
    np.testing.assert_allclose(np.sort_complex(np.roots(poly.coefficients(r[:1])[0])), ev, atol=1e-9)


def test_orlando_formula_and_routh_hurwitz():
    """Delta_{N-1} = (-1)^(N(N-1)/2) prod_{i<j} (l_i + l_j) for a monic polynomial (Orlando)."""
    roots = np.array([-0.1 + 1j, -0.1 - 1j, -0.3 + 0.5j, -0.3 - 0.5j, -2.0, -0.7])
    a = np.real(np.poly(roots))
    N = a.size - 1
    H = np.linalg.det(hurwitz_matrices(a, N - 1))
    prod = np.prod([roots[i] + roots[j] for i in range(N) for j in range(i + 1, N)])
    assert H == pytest.approx((-1) ** (N * (N - 1) // 2) * prod.real, rel=1e-10)
    assert np.all(hurwitz_minors(a) > 0)  # stable
    b = np.real(np.poly(roots + 0.2))  # the pair at -0.1 +- i moves to Re = +0.1
    assert not np.all(hurwitz_minors(b) > 0)


def test_shift_moves_roots():
    """coeffs(p(l - beta)) = coeffs(p) @ T: every root moves by +beta."""
    roots = np.array([-0.1 + 1j, -0.1 - 1j, -0.4, -1.5])
    a = np.real(np.poly(roots))
    q = a @ shift_matrix(4, 0.25)
    np.testing.assert_allclose(np.sort_complex(np.roots(q)), np.sort_complex(roots + 0.25), atol=1e-12)


def test_hurwitz_degree_bound_holds():
    """A high-degree Chebyshev fit of Delta_(N-1) has no content above the bound (independent check)."""
    fam = drift_family(tmd_model(LOW_EDGE), KY, {}, W_REF)
    poly = drift_polynomial(fam)
    bound = hurwitz_degree_bound(poly.r_degrees)
    for beta in (0.0, 0.003):
        r = chebyshev_nodes((0.5, 1.5), 40)
        H = np.linalg.det(hurwitz_matrices(poly.coefficients(r) @ shift_matrix(poly.degree, beta), poly.degree - 1))
        c = C.chebfit(chebyshev_nodes((-1.0, 1.0), 40), H, 30)
        assert np.abs(c[bound + 1:]).max() < 1e-10 * np.abs(c).max()


def test_root_check_finds_close_pair_and_tangency():
    """Two roots 1e-4 apart in [0.7, 1.3] are found; a positive polynomial is root-free."""
    iv = (0.7, 1.3)
    r = chebyshev_nodes(iv, 12)
    vals = (r - 1.0) * (r - 1.0001) * (r + 3.0)  # both roots between two Chebyshev nodes
    chk = check_root_free(vals, 3, iv)
    assert not chk.root_free
    np.testing.assert_allclose(chk.roots, [1.0, 1.0001], atol=1e-9)
    assert check_root_free((r - 1.0) ** 2 + 1e-6, 2, iv).root_free


# ---------------------------------------------------------------- certificates


def test_rejects_design_unstable_only_between_samples():
    """The constructed window r in (1.010, 1.020) is missed by 21 samples but not by the certificate."""
    vals, _ = between_samples_design()
    model = friction_oscillator(vals)
    fam = drift_family(model, KY, {}, 5.0)
    coarse = fam.spectral_abscissa(np.linspace(0.7, 1.3, 21))
    assert coarse.max() < 0  # sampling says "stable"
    cert = certify_interval(model, KY, (0.7, 1.3), {}, 5.0)
    assert not cert.certified
    assert "Delta_(N-1)" in cert.reason
    # Delta_3 vanishes exactly at the closed-form window ends (ky* +- sqrt(delta)) / 20.
    np.testing.assert_allclose(cert.hurwitz_determinant.roots, [1.010, 1.020], atol=1e-9)
    assert fam.spectral_abscissa(np.array([1.015]))[0] > 0  # really unstable inside
    dec = certified_decay_rate(model, KY, (0.7, 1.3), {}, 5.0)
    assert not dec.certified and dec.decay_rate_per_s is None


def test_decay_rate_matches_closed_form_proportional_damping():
    """D = d I: growth(ky) = -d/2 + max Re sqrt(d^2/4 - kappa(ky)); maximised by scipy (independent)."""
    vals, _ = between_samples_design()
    model = friction_oscillator(vals)
    d = 0.1

    def growth(ky: float) -> float:
        K = model.evaluate({KY: ky})[2]
        return -d / 2 + max(np.sqrt(d**2 / 4 - k + 0j).real for k in np.linalg.eigvals(K))

    iv = (0.8, 1.0)  # window-free, coupled (complex kappa) near r = 1
    opt = minimize_scalar(lambda r: -growth(20 * r), bounds=iv, method="bounded", options={"xatol": 1e-10})
    ref = max(-opt.fun, growth(20 * iv[0]), growth(20 * iv[1]))
    dec = certified_decay_rate(model, KY, iv, {}, 5.0)
    assert dec.certified
    assert dec.decay_rate_per_s == pytest.approx(-ref, rel=1e-6)


@pytest.mark.parametrize("dof,interval", [("y", (0.7, 1.1)), ("x", (0.7, 1.1)), ("y", (0.9, 1.1))])
def test_decay_rate_matches_20001_grid_on_tmd_design(dof, interval):
    """Low-edge host + TMD (mu_m 0.05, tuned to 260 Hz, zeta 0.1): certificate vs 20001-point LAPACK grid.

    Tolerance 1e-4 relative (issue 5); the grid can only overestimate the decay rate.
    """
    dec = certified_decay_rate(tmd_model(LOW_EDGE, dof), KY, interval, {}, W_REF, grid_points=20001)
    assert dec.certified
    rel = dec.grid_relative_difference
    assert abs(rel) < 1e-4
    assert rel > -1e-9
    assert dec.decay_rate_per_s <= dec.upper_bound_per_s
    json.dumps(render.summary_decay_rate(dec), allow_nan=False)


def test_decay_rate_matches_grid_on_minimax_design_of_calibrated_host():
    """A TMD (mass ratio 0.1, tuning 0.845, zeta 0.0131 on y) found by a Nelder-Mead minimax over
    121 samples stabilises the calibrated host on all of [0.7, 1.3]; its worst case is interior
    (r ~ 0.843, two modes trade dominance). 20001-point grid reference, 1e-4 relative (issue 5)."""
    dec = certified_decay_rate(tmd_model(CALIBRATED, "y", (0.1, 0.845, 0.0131)), KY, (0.7, 1.3), {}, W_REF,
                               grid_points=20001)
    assert dec.certified
    assert 0.7 < dec.grid.worst_r < 1.3 and dec.grid.worst_r not in (0.7, 1.3)
    assert -1e-9 < dec.grid_relative_difference < 1e-4


def test_unstable_and_neutral_designs_not_certified():
    # Calibrated host + the same TMD on y: spectral abscissa up to ~87 1/s inside [0.7, 1.3]
    # (20001-point grid), so nothing >= 0 can be certified.
    dec = certified_decay_rate(tmd_model(CALIBRATED), KY, (0.7, 1.3), {}, W_REF)
    assert not dec.certified
    # Undamped, frictionless seed: neutrally stable (all Re = 0): not certified, no exception.
    neutral = friction_oscillator({})
    cert = certify_interval(neutral, KY, (0.7, 1.3), {}, 5.0)
    assert not cert.certified
    dec = certified_decay_rate(neutral, KY, (0.7, 1.3), {}, 5.0)
    assert not dec.certified and dec.decay_rate_per_s is None


def test_low_edge_stable_interval_ends_where_grid_crosses_zero():
    """Widest frozen-stable [1 - w, 1 + w] vs the zero crossing of the grid abscissa above r = 1."""
    fam = drift_family(tmd_model(LOW_EDGE), KY, {}, W_REF)
    w = widest_stable_half_width(fam, tolerance=1e-6)
    r = np.linspace(1.0, 1.3, 30001)
    alpha = fam.spectral_abscissa(r)
    crossing = r[np.argmax(alpha > 0)]
    assert 1 + w == pytest.approx(crossing, abs=2e-5)  # grid spacing 1e-5 + bisection 1e-6


def test_refuses_non_affine_parameters():
    model = friction_oscillator({"mu": 0.2, "dx_N_s_per_m": 0.1, "dy_N_s_per_m": 0.1})
    with pytest.raises(ValueError, match="mass matrix"):
        certify_interval(model, "m_kg", (0.9, 1.1), {}, 5.0)
    with pytest.raises(ValueError, match="not affine"):
        certify_interval(model, "alpha_deg", (0.9, 1.1), {}, 5.0)
    with pytest.raises(KeyError):
        certify_interval(model, "nope", (0.9, 1.1), {}, 5.0)
    with pytest.raises(ValueError):
        certify_interval(model, KY, (1.1, 0.9), {}, 5.0)


def test_overrides_define_base_value():
    """The interval is in factors of the overridden value: r = 0.5 with ky = 40 is ky = 20."""
    vals = {"mu": 0.2, "dx_N_s_per_m": 0.1, "dy_N_s_per_m": 0.1}
    model = friction_oscillator(vals)
    fam_a = drift_family(model, KY, {KY: 40.0}, 5.0)
    fam_b = drift_family(model, KY, {}, 5.0)
    np.testing.assert_allclose(fam_a.state_matrices(np.array([0.5])), fam_b.state_matrices(np.array([1.0])))


def test_certificate_is_fast_and_beats_grid():
    """Milliseconds per check once prepared; whole bisection faster than the 20001-point grid."""
    fam = drift_family(tmd_model(LOW_EDGE), KY, {}, W_REF)
    prep = prepare_interval(fam, (0.7, 1.1))
    prep.check(0.0)
    t0 = time.perf_counter()
    for _ in range(20):
        prep.check(0.001)
    per_check = (time.perf_counter() - t0) / 20
    assert per_check < 5e-3
    t0 = time.perf_counter()
    decay_rate_bisection(prep)
    t_cert = time.perf_counter() - t0
    t0 = time.perf_counter()
    grid_decay_rate(fam, (0.7, 1.1), 20001)
    t_grid = time.perf_counter() - t0
    assert t_cert < t_grid


def test_drift_named_or_given_as_drift():
    """``ky_drift`` resolves to the model's drift target; a Drift is taken as is; only factors are allowed."""
    from tmd_design.core import Drift

    model = tmd_model(LOW_EDGE)
    by_name = drift_family(model, KY, {}, W_REF)
    for p in ("ky_drift", Drift(KY)):
        fam = drift_family(model, p, {}, W_REF)
        assert fam.parameter == KY and fam.drift == Drift(KY)
        r = np.array([0.8, 1.2])
        np.testing.assert_array_equal(fam.state_matrices(r), by_name.state_matrices(r))
    assert certify_interval(model, "ky_drift", (0.7, 1.1), {}, W_REF).parameter == KY
    with pytest.raises(ValueError, match="factor"):
        drift_family(model, Drift(KY, "absolute"), {}, W_REF)
