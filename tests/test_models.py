"""The symbolic models against the mechanics and the seed's printed matrices."""

import numpy as np
import pytest

from tmd_design.core import TMD, Design, DesignCatalogue, Drift, tmd_ratios, tmd_si
from tmd_design.models import friction_oscillator, matrix_model, with_tmds
from tmd_design.stability import spectral_abscissa


def test_45_degrees_reproduces_the_seed_stiffness_matrix():
    # Seed, "Mathematical Formulation": K = [[kx + k/2, -k/2 + mu (ky + k/2)], [-k/2, ky + k/2]].
    kx, ky, k, mu = 11.0, 20.0, 10.0, 0.3
    _, _, K = friction_oscillator({"mu": mu}).evaluate()
    expected = np.array([[kx + k / 2, -k / 2 + mu * (ky + k / 2)], [-k / 2, ky + k / 2]])
    np.testing.assert_allclose(K, expected, rtol=1e-15, atol=1e-14)


@pytest.mark.parametrize("normal_force", ["springs", "contact"])
@pytest.mark.parametrize("alpha", [10.0, 45.0, 70.0])
def test_without_friction_the_stiffness_matrix_is_symmetric(normal_force, alpha):
    nominal = {"alpha_deg": alpha, "mu": 0.0}
    if normal_force == "contact":
        nominal["kn_N_per_m"] = 7.0
    _, _, K = friction_oscillator(nominal, normal_force).evaluate()
    assert K[0, 1] == pytest.approx(K[1, 0], abs=1e-14)


def test_without_friction_the_undamped_spectrum_is_neutral():
    # Symmetric positive definite K and no damping: purely imaginary eigenvalues.
    model = friction_oscillator({"mu": 0.0})
    A = model.state_matrices(model.parameter_vector())[0]
    ev = np.linalg.eigvals(A)
    assert np.max(np.abs(ev.real)) < 1e-12 * np.max(np.abs(ev))
    # Natural frequencies squared are the eigenvalues of K/m = [[16, -5], [-5, 25]].
    np.testing.assert_allclose(np.sort(np.abs(ev.imag))[::2] ** 2, np.linalg.eigvalsh([[16, -5], [-5, 25]]), rtol=1e-12)


def test_contact_model_puts_kn_on_the_normal_diagonal_and_friction_row():
    # Seed's nondimensional section: K22 gains KN and K12 gains mu KN.
    _, _, K = friction_oscillator({"mu": 0.4, "kn_N_per_m": 8.0}, "contact").evaluate()
    np.testing.assert_allclose(K, [[16.0, -5.0 + 0.4 * 8.0], [-5.0, 25.0 + 8.0]], rtol=1e-14)


def test_tmd_of_vanishing_mass_leaves_the_host_spectrum():
    host = friction_oscillator({"mu": 0.5, "dx_N_s_per_m": 0.1, "dy_N_s_per_m": 0.1})
    tmd = TMD.from_ratios("tmd1", "y", 1e-9, 1.0, 0.1, 1.0, 4.5 / (2 * np.pi))
    both = with_tmds(host, [tmd])
    host_ev = np.sort_complex(np.linalg.eigvals(host.state_matrices(host.parameter_vector())[0]))
    ev = np.linalg.eigvals(both.state_matrices(both.parameter_vector())[0])
    # The host's four eigenvalues survive to O(mass ratio); the TMD adds its own pair.
    for lam in host_ev:
        assert np.min(np.abs(ev - lam)) < 1e-6 * abs(lam)


def test_tmd_ratios_round_trip_and_den_hartog_form():
    m, k, d = tmd_si(0.05, 0.95, 0.1, 2.0, 1600.0)
    assert m == pytest.approx(0.1)
    assert k == pytest.approx(0.1 * (0.95 * 1600.0) ** 2)
    assert d == pytest.approx(2 * 0.1 * 0.1 * 0.95 * 1600.0)
    np.testing.assert_allclose(tmd_ratios(m, k, d, 2.0, 1600.0), (0.05, 0.95, 0.1), rtol=1e-14)


def test_tmd_couples_to_its_host_dof_only():
    host = friction_oscillator()
    both = with_tmds(host, [TMD("a", "y", 0.1, 3.0, 0.2, 1.0, 1.0)])
    M, D, K = both.evaluate()
    assert both.dof_names == ("x", "y", "a")
    np.testing.assert_allclose(K[1:, 1:], [[25 + 3.0, -3.0], [-3.0, 3.0]])
    np.testing.assert_allclose(D[1:, 1:], [[0.2, -0.2], [-0.2, 0.2]])
    assert K[0, 2] == 0 and M[2, 2] == pytest.approx(0.1)


def test_matrix_model_equals_friction_model_given_its_matrices():
    fm = friction_oscillator({"mu": 0.45, "dx_N_s_per_m": 0.2})
    M, D, K0 = friction_oscillator({"mu": 0.0, "dx_N_s_per_m": 0.2}).evaluate()
    _, _, K1 = friction_oscillator({"mu": 1.0, "dx_N_s_per_m": 0.2}).evaluate()
    mm = matrix_model(M, D, K0, K1 - K0, mu=0.45)
    a = spectral_abscissa(fm.state_matrices(fm.parameter_vector()))
    b = spectral_abscissa(mm.state_matrices(mm.parameter_vector()))
    np.testing.assert_allclose(a, b, rtol=1e-12)


def test_batched_state_matrices_equal_one_by_one():
    model = friction_oscillator({"dx_N_s_per_m": 0.3})
    P = model.parameter_batch({"mu": np.linspace(0, 0.6, 7), "ky_N_per_m": np.linspace(10, 30, 7)})
    batch = model.state_matrices(P)
    for i in range(7):
        single = np.array(model.state_function(P[i]))
        np.testing.assert_array_equal(batch[i], single)


def test_unknown_parameter_names_the_known_ones():
    with pytest.raises(KeyError, match="kx_N_per_m"):
        friction_oscillator().index("kx")


def test_tmd_ratios_of_the_tmd_type_round_trip():
    # m = 0.05 * 2 kg, omega = 0.95 * 2 pi 260 rad/s, d = 2 * 0.1 * m * omega (module docstring).
    t = TMD.from_ratios("t", "y", 0.05, 0.95, 0.1, 2.0, 260.0)
    w = 0.95 * 2 * np.pi * 260.0
    assert t.si == pytest.approx((0.1, 0.1 * w**2, 2 * 0.1 * 0.1 * w), rel=1e-15)
    np.testing.assert_allclose(t.ratios, (0.05, 0.95, 0.1), rtol=1e-14)
    assert t.frequency_hz == pytest.approx(0.95 * 260.0, rel=1e-14)
    assert t.with_ratios(damping_ratio=0.2).ratios == pytest.approx((0.05, 0.95, 0.2), rel=1e-14)


def test_model_family_is_a_field_and_fixes_the_drift_target():
    f = friction_oscillator({"kn_N_per_m": 1.0}, "contact")
    M, D, K = f.evaluate()
    m = matrix_model(M, D, K, np.zeros((2, 2)))
    assert (f.family, f.variant, f.drift_target) == ("friction_2dof", "contact", "ky_N_per_m")
    assert (m.family, m.drift_target) == ("matrix", "stiffness_scale")
    both = with_tmds(f, [TMD("a", "y", 0.1, 3.0, 0.2, 1.0, 1.0)])
    assert both.family == "friction_2dof" and both.tmd_names == ("a",) and both.host_dof_names == ("x", "y")
    assert Drift.resolve("ky_drift", m.drift_target) == Drift("stiffness_scale", "factor")
    assert Drift.resolve("mu", m.drift_target, "absolute").value(0.3, 9.0) == 0.3


def test_design_catalogue_knows_declared_names_and_suggests_near_misses():
    cat = DesignCatalogue(("no_tmd", "min_max_growth", "reference_tmd"),
                          aliases={"optimised": "min_max_growth", "seed_tmd": "reference_tmd"})
    cat = cat.with_designs([Design("reference_tmd", (TMD("t", "y", 0.1, 3.0, 0.2, 1.0, 1.0),))])
    assert list(cat) == ["no_tmd", "reference_tmd"] and cat.get("no_tmd").tmds == ()
    # an alias resolves to the design's one name (the one the results carry)
    assert cat.get("seed_tmd").name == "reference_tmd" and cat.resolve("optimised") == "min_max_growth"
    with pytest.raises(KeyError, match="'min_max_growth' is declared but was not produced"):
        cat.get("optimised")
    with pytest.raises(KeyError, match="did you mean 'min_max_growth'"):
        cat.get("min_max_grwth")
    with pytest.raises(KeyError, match="not declared"):
        cat.with_designs([Design("other")])
