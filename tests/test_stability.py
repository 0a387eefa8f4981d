"""Mode bookkeeping and the two damping-ratio conventions."""

import numpy as np
import pytest

from tmd_design.models.base import state_matrix
from tmd_design.stability import modes, neutral_tolerance, spectral_abscissa


def single_dof(m, d, k):
    return state_matrix(np.array([[m]]), np.array([[d]]), np.array([[k]]))


def test_single_oscillator_modes_match_the_closed_form():
    # m x'' + d x' + k x = 0: lambda = -zeta wn +- i wn sqrt(1 - zeta^2).
    m, k, zeta = 2.0, 800.0, 0.05
    wn = np.sqrt(k / m)
    md = modes(single_dof(m, 2 * zeta * m * wn, k))
    assert len(md.frequency_hz) == 1
    assert md.growth_rate[0] == pytest.approx(-zeta * wn, rel=1e-12)
    assert md.frequency_hz[0] == pytest.approx(wn * np.sqrt(1 - zeta**2) / (2 * np.pi), rel=1e-12)
    assert md.damping_ratio_classical[0] == pytest.approx(zeta, rel=1e-12)
    # Squeal convention -2 sigma / omega_d = 2 zeta / sqrt(1 - zeta^2): about twice the classical.
    assert md.damping_ratio_squeal[0] == pytest.approx(2 * zeta / np.sqrt(1 - zeta**2), rel=1e-12)


def test_negative_damping_gives_negative_ratios_and_positive_growth():
    md = modes(single_dof(1.0, -0.2, 100.0))
    assert md.spectral_abscissa == pytest.approx(0.1, rel=1e-12)
    assert md.damping_ratio_classical[0] < 0 and md.damping_ratio_squeal[0] < 0


def test_spectral_abscissa_is_batched():
    A = np.stack([single_dof(1.0, d, 100.0) for d in (0.1, 0.2, -0.4)])
    np.testing.assert_allclose(spectral_abscissa(A), [-0.05, -0.1, 0.2], rtol=1e-12)


def test_neutral_tolerance_covers_the_defective_eigenvalue_error():
    # A 2x2 Jordan block at i*omega perturbed by rounding: LAPACK's error is O(sqrt(eps) |lambda|).
    omega = 1600.0
    J = np.array([[0.0, 1.0], [-omega**2, 0.0]])
    A = np.block([[J, np.eye(2)], [np.zeros((2, 2)), J]])
    assert abs(spectral_abscissa(A)) <= neutral_tolerance(A)


def test_a_stack_split_over_threads_equals_one_lapack_call():
    # Reference: one LAPACK call on the whole stack (per-matrix LAPACK is deterministic, so a
    # split answer is bit-identical): 3 matrices of 130x130, kept whole (numpy would hold the GIL in
    # each part), and 8, split over the threads where the machine has two cores.
    from tmd_design.stability import batched

    rng = np.random.default_rng(0)
    for count in (3, 8):
        A = rng.standard_normal((count, 130, 130))
        np.testing.assert_array_equal(batched(np.linalg.eigvals, A), np.linalg.eigvals(A))


def test_extremes_within_rounding_go_to_the_first_grid_point():
    # A growth-rate plateau carries rounding noise (1e-15 here): the reported minimum is the first
    # plateau point, whatever the noise; a minimum lower by more than the tolerance still wins.
    from tmd_design.stability import first_extreme

    rng = np.random.default_rng(3)
    plateau = -5.0 + 1e-15 * rng.standard_normal(50)
    assert first_extreme(plateau, 1e-9, "min") == 0 and first_extreme(-plateau, 1e-9, "max") == 0
    dip = plateau.copy()
    dip[31] -= 1e-6
    assert first_extreme(dip, 1e-9, "min") == 31
    with pytest.raises(ValueError):
        first_extreme(dip, 1e-9, "lowest")
