"""Round trip of the nondimensionalisation (tmd_design.nondim.scales).

References: the SI CasADi models (tmd_design.models) as the independent method; the seed's
"Non-dimensional TMD" section for the definitions of the scales and TMD groups.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize

from tmd_design.core import TMD, tmd_si
from tmd_design.models import friction_oscillator, with_tmds
from tmd_design.nondim import (
    ReferenceScales,
    dimensional_eigenvalues,
    dimensionalise,
    nondimensional_model,
    nondimensionalise,
    round_trip_errors,
)
from tmd_design.stability import spectral_abscissa
from tmd_design.stability import spectrum_distance
from tmd_design.seed_study.hosts import shipped_host

HIGH_EDGE = shipped_host("brake_moan_260hz")

# Calibrated brake-moan host (contract, issue 3): seed ratios 11:20:10 scaled, 1 % damping at 260 Hz.
CALIBRATED = dict(HIGH_EDGE)
W260 = 2 * np.pi * 260.0


def _tmds():
    return [TMD("a", "y", 0.05, 0.05 * W260**2, 2 * 0.1 * 0.05 * W260, 1.0, 260.0),
            TMD("b", "x", 0.02, 0.02 * (0.9 * W260) ** 2, 2 * 0.05 * 0.02 * 0.9 * W260, 1.0, 260.0)]


CASES = [
    ("springs", dict(CALIBRATED)),
    ("springs", dict(CALIBRATED, alpha_deg=30.0, m_kg=2.5, dx_N_s_per_m=80.0)),
    ("contact", dict(CALIBRATED, alpha_deg=60.0, kn_N_per_m=9.0e5, mu=0.2)),
]


@pytest.mark.parametrize("family,values", CASES)
@pytest.mark.parametrize("with_tmd", [False, True])
def test_eigenvalues_are_w0_times_nondimensional(family, values, with_tmd):
    # Independent method: LAPACK on the SI CasADi model. tau = w0 t gives lambda_SI = w0 lambda*,
    # exact up to rounding (1e-12 relative; a simple-eigenvalue problem, no coalescence here).
    tmds = _tmds() if with_tmd else []
    nd = nondimensionalise(values, family, tmds)
    model = with_tmds(friction_oscillator(values, family), tmds)
    A = model.state_matrices(model.parameter_vector()[None, :])[0]
    lam_si = np.linalg.eigvals(A)
    lam_nd = dimensional_eigenvalues(nd.eigenvalues(), nd.scales)
    assert spectrum_distance(lam_si, lam_nd) / np.max(np.abs(lam_si)) < 1e-12
    assert nd.omega0_rad_per_s == pytest.approx(np.sqrt(values["ky_N_per_m"] / values["m_kg"]), rel=1e-15)


@pytest.mark.parametrize("family,values", CASES)
def test_dimensionalise_inverts_nondimensionalise(family, values):
    eig_err, par_err = round_trip_errors(values, family, _tmds())
    assert eig_err < 1e-12
    assert par_err < 1e-14  # multiply/divide by the same scales: rounding only
    back, tmds = dimensionalise(nondimensionalise(values, family, _tmds()))
    assert set(back) >= set(values)
    assert [t.name for t in tmds] == ["a", "b"] and [t.dof for t in tmds] == ["y", "x"]


def test_reference_ky_keeps_w0_for_drift():
    # Drift convention (contract): ky = r ky_nominal. With w0 held at the nominal ky, Ky* = r.
    r = 0.8
    nd = nondimensionalise(dict(CALIBRATED, ky_N_per_m=r * CALIBRATED["ky_N_per_m"]), "springs",
                           reference_ky_N_per_m=CALIBRATED["ky_N_per_m"])
    assert nd.host["Ky"] == pytest.approx(r, rel=1e-15)
    assert nd.omega0_rad_per_s == pytest.approx(np.sqrt(CALIBRATED["ky_N_per_m"]), rel=1e-15)
    model = friction_oscillator(dict(CALIBRATED, ky_N_per_m=r * CALIBRATED["ky_N_per_m"]))
    sigma_si = spectral_abscissa(model.state_matrices(model.parameter_vector()[None, :])[0])
    assert nd.omega0_rad_per_s * nd.growth_rate() == pytest.approx(sigma_si, rel=1e-10)


def test_seed_nondimensional_matrices_with_mechanics_sign():
    # Seed matrices (alpha = 45 deg, contact model): K11* = Kx + 0.5 Ks, K22* = 1 + 0.5 Ks + KN + m_R g^2,
    # K_TMD* = m_R g^2, D_TMD* = 2 zeta g m_R, M* = diag(1, 1, m_R). K12* follows the mechanics
    # (-0.5 Ks + mu KN); the seed's +0.5 Ks would leave K* unsymmetric at mu = 0.
    Kx, Ks, KN, mu, Dx, Dy, mR, g, z = 0.55, 0.5, 0.7, 0.3, 0.02, 0.03, 0.05, 1.01, 0.1
    model = nondimensional_model("contact", [ReferenceScales(1.0, 1.0).tmd("t", "y", mR, g, z)])
    vals = dict(Kx=Kx, Ks=Ks, KN=KN, mu=mu, Dx=Dx, Dy=Dy, alpha_deg=45.0)
    M, D, K = model.evaluate(vals)
    expect_K = np.array([[Kx + 0.5 * Ks, -0.5 * Ks + mu * KN, 0.0],
                         [-0.5 * Ks, 1 + 0.5 * Ks + KN + mR * g**2, -mR * g**2],
                         [0.0, -mR * g**2, mR * g**2]])
    dt = 2 * z * g * mR
    expect_D = np.array([[Dx, 0, 0], [0, Dy + dt, -dt], [0, -dt, dt]])
    np.testing.assert_allclose(K, expect_K, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(D, expect_D, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(M, np.diag([1.0, 1.0, mR]), rtol=0, atol=0)
    _, _, K0 = model.evaluate(dict(vals, mu=0.0))
    np.testing.assert_allclose(K0, K0.T, atol=1e-15)
    assert K[0, 1] - K[1, 0] == pytest.approx(mu * KN, abs=1e-15)  # seed claims Ks + mu KN


def test_symbolic_model_matches_numeric_matrices():
    nd = nondimensionalise(CASES[2][1], "contact", _tmds())
    M, D, K = nd.symbolic_model().evaluate(nd.parameter_values())
    for X, Y in zip((M, D, K), nd.matrices()):
        np.testing.assert_allclose(X, Y, rtol=1e-14, atol=1e-15)


def test_damping_group_matches_seed_relation():
    # Seed: D_i = d_i / (m w0) = 2 zeta_i sqrt(K_i) for d_i = 2 zeta_i sqrt(k_i m).
    zeta, m, kx, ky = 0.03, 2.0, 5.0e5, 8.0e5
    vals = dict(m_kg=m, kx_N_per_m=kx, ky_N_per_m=ky, kc_N_per_m=0.0,
                dx_N_s_per_m=2 * zeta * np.sqrt(kx * m), dy_N_s_per_m=2 * zeta * np.sqrt(ky * m))
    nd = nondimensionalise(vals, "springs")
    assert nd.host["Dx"] == pytest.approx(2 * zeta * np.sqrt(kx / ky), rel=1e-14)
    assert nd.host["Dy"] == pytest.approx(2 * zeta, rel=1e-14)


def test_design_in_nondimensional_variables_inverts_to_si_design():
    # The same Nelder-Mead minimisation of the spectral abscissa (TMD on y, calibrated host at
    # drift r = 0.9) run (i) on the nondimensional model over (m_R, gamma, zeta) and (ii) on the SI
    # CasADi model over the SI design variables (m_t [kg], w_t [rad/s], zeta) from the SI-converted
    # start. scipy's initial simplex is relative (5 % per coordinate), so (ii) is (i) in other
    # units: the SI TMDs must agree to ~1e-6 relative (measured 3e-9) if the transform is exact.
    r = 0.9
    si_values = dict(CALIBRATED, ky_N_per_m=r * CALIBRATED["ky_N_per_m"])
    nd = nondimensionalise(si_values, "springs", reference_ky_N_per_m=CALIBRATED["ky_N_per_m"])
    w0, m_host = nd.omega0_rad_per_s, nd.scales.m_kg
    # The optimum is flat near convergence (equal simplex values), so rounding may stop one run a
    # few evaluations before the other: compare where they end, not how they stopped.
    opts = dict(xatol=1e-10, fatol=1e-14, maxiter=5000, maxfev=5000)
    x0 = np.array([0.05, 1.0, 0.1])

    def f_nd(x):
        return nd.with_tmds([nd.scales.tmd("t", "y", *x)]).growth_rate()

    res_nd = minimize(f_nd, x0, method="Nelder-Mead", options=opts)
    tmd_nd = dimensionalise(nd.with_tmds([nd.scales.tmd("t", "y", *res_nd.x)]))[1][0]

    model = with_tmds(friction_oscillator(si_values), [TMD("t", "y", 1.0, 1.0, 1.0, 1.0, 1.0)])
    m0, k0, d0 = tmd_si(*x0, m_host, w0)
    s0 = np.array([m0, np.sqrt(k0 / m0), x0[2]])

    def si_tmd(y):
        m, om, z = y * s0
        return m, m * om**2, 2 * z * m * om

    def f_si(y):
        m, k, d = si_tmd(y)
        P = model.parameter_vector({"t_m_kg": m, "t_k_N_per_m": k, "t_d_N_s_per_m": d})
        return spectral_abscissa(np.array(model.state_function(P))) / w0

    res_si = minimize(f_si, np.ones(3), method="Nelder-Mead", options=opts)
    assert res_nd.fun < 0  # a stabilising design: the comparison is not of a trivial point
    got = np.array(si_tmd(res_si.x))
    want = np.array([tmd_nd.m_kg, tmd_nd.k_N_per_m, tmd_nd.d_N_s_per_m])
    np.testing.assert_allclose(got, want, rtol=1e-6)
    assert res_si.fun * w0 == pytest.approx(res_nd.fun * w0, rel=1e-6)
