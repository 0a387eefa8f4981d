"""The band formulation: eigenvalue derivatives, the lifted band polynomial, an optimum at a
coalescence, and the band designer against the factor designer."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import krenk_problem

from tmd_design.design import design_tmd
from tmd_design.design.eigen_band import band
from tmd_design.design.formulation import char_poly_function
from tmd_design.design.lifted_band import band_coefficients
from tmd_design.design.setup import setup
from tmd_design.models import matrix_model
from tmd_design.progress import RunOptions
from tmd_design.seed_study.hosts import shipped_model
from tmd_design.spec.design import DesignSpec

QUIET = RunOptions(quiet=True)


@pytest.fixture(scope="module")
def moan():
    """The calibrated 260 Hz host with one TMD on y, 5 drift samples x 5 tolerance corners."""
    return setup(shipped_model("brake_moan_260hz"), DesignSpec(uncertain=[{"range": (0.7, 1.3), "samples": 5}]))


def _fd(fun, x: np.ndarray, h: float = 1e-7) -> np.ndarray:
    cols = []
    for k in range(x.size):
        e = np.zeros_like(x)
        e[k] = h
        cols.append((fun(x + e) - fun(x - e)) / (2 * h))
    return np.stack(cols, axis=-1)


def test_eigenvalue_derivatives_from_left_and_right_vectors_match_finite_differences(moan):
    # d lambda = -z (lambda^2 dM + lambda dD + dK) q against central differences (h = 1e-7 in the
    # ratios): agreement to 1e-6 relative, far below the 1e-4 that would hurt IPOPT.
    x = np.array([0.07, 0.9, 0.1])
    b = band(moan.ev, x, moan.scenarios, 3)
    fd = _fd(lambda y: band(moan.ev, y, moan.scenarios, 3).eigenvalues, x)
    np.testing.assert_allclose(b.derivatives, fd, rtol=1e-6, atol=1e-6 * np.abs(fd).max())


def test_band_polynomial_of_the_whole_spectrum_is_the_characteristic_polynomial(moan):
    # With the band the whole spectrum (3 pairs for 2 host DOFs + 1 TMD) the band polynomial is the
    # characteristic polynomial the factor form builds symbolically (independent path, CasADi det).
    x = np.array([0.07, 0.9, 0.1])
    b = band(moan.ev, x, moan.scenarios, 3)
    a, _ = band_coefficients(b.eigenvalues, b.derivatives, moan.space.omega_ref_rad_per_s)
    f = char_poly_function(moan.host, moan.space)
    for s in range(len(moan.scenarios)):
        xe = x * moan.scenarios.tolerance_factors[s]
        exact = np.array(f(xe, moan.scenarios.host_parameters[s])).ravel()
        np.testing.assert_allclose(a[s], exact, rtol=1e-9, atol=1e-12)


def test_band_coefficient_derivatives_match_finite_differences(moan):
    x = np.array([0.07, 0.9, 0.1])
    w = moan.space.omega_ref_rad_per_s

    def coefficients(y):
        b = band(moan.ev, y, moan.scenarios, 3)
        return band_coefficients(b.eigenvalues, b.derivatives, w)[0]

    b = band(moan.ev, x, moan.scenarios, 3)
    _, da = band_coefficients(b.eigenvalues, b.derivatives, w)
    np.testing.assert_allclose(da, _fd(coefficients, x), rtol=1e-6, atol=1e-7)


def test_the_optimum_at_a_coalescence_is_found_by_the_band_designer():
    # An undamped 1-DOF host (omega0 = 2 pi 10 rad/s) with a TMD of mass ratio mu: max Re lambda is
    # minimised at the exceptional point, where the two pairs coalesce into a double pair: tuning
    # 1 / (1 + mu), damping sqrt(mu / (1 + mu)), max Re lambda = -sqrt(mu / (1 + mu)) omega0 / 2
    # (Krenk, J. Appl. Mech. 72 (2005) 936; there the characteristic polynomial is a perfect square).
    # The epigraph on the eigenvalues has a cusp there; the lifted polish must reach it.
    w0, mu = 2 * np.pi * 10.0, 0.05
    host, spec = krenk_problem(w0, mu, solver={"formulation": "band"})
    r = design_tmd(host, spec, QUIET)
    exact = -0.5 * np.sqrt(mu / (1 + mu)) * w0
    assert r.verified and r.worst_case_growth_rate == pytest.approx(exact, rel=1e-6)
    # the optimum is a coalescence: the two band eigenvalues of the design are (nearly) equal
    b = band(setup(host, spec).ev, r.x, setup(host, spec).scenarios, 2)
    assert abs(b.eigenvalues[0, 0] - b.eigenvalues[0, 1]) < 1e-3 * w0
    np.testing.assert_allclose(r.x[1:], [1 / (1 + mu), np.sqrt(mu / (1 + mu))], rtol=1e-3)


def test_coalescence_is_recognised_from_the_eigenvalues_alone():
    # A band solve decides whether to polish from the LAPACK eigenvalues it already holds (no
    # eigenvectors): the band they give is the eigenvector band's (1e-12 relative, same LAPACK
    # Hessenberg-QR), and the pair at Krenk's exceptional point is a cluster there, while a detuned
    # design (tuning 0.8) is none.
    from tmd_design.design.band import BandProblem
    from tmd_design.design.eigen_band import band_eigenvalues

    w0, mu = 2 * np.pi * 10.0, 0.05
    host, spec = krenk_problem(w0, mu, solver={"formulation": "band"})
    s = setup(host, spec)
    problem = BandProblem(s.ev, band_size=2)
    at = np.array([mu, 1 / (1 + mu), np.sqrt(mu / (1 + mu))])  # the exceptional point (closed form)
    for x, coalescing in ((at, True), (np.array([mu, 0.8, 0.1]), False)):
        lam = s.ev.spectra(x, s.scenarios)
        lb = band_eigenvalues(lam, host.n_dof + 1, 2)
        np.testing.assert_allclose(lb, band(s.ev, x, s.scenarios, 2).eigenvalues, rtol=1e-12)
        assert problem._coalescing(lam) is coalescing


@pytest.mark.parametrize("objective", ["min_max_growth", "min_mass"])
def test_band_and_factor_designers_agree_on_the_shipped_host(objective):
    # Same problem, two formulations: the same verified optimum (the factor form is the reference
    # on this 2-DOF host: exact Hessian, tested against differential evolution in test_design.py).
    host = shipped_model("brake_moan_260hz")
    base = dict(objective=objective, margin_per_s=1.0, multistart=2, baselines={"enabled": False},
                uncertain=[{"range": (0.7, 1.3), "samples": 11}])
    rf = design_tmd(host, DesignSpec(**base, solver={"formulation": "factor"}), QUIET)
    rb = design_tmd(host, DesignSpec(**base, solver={"formulation": "band"}), QUIET)
    assert rf.verified and rb.verified
    assert rb.worst_case_growth_rate == pytest.approx(rf.worst_case_growth_rate, abs=1e-4)
    np.testing.assert_allclose(rb.x, rf.x, rtol=1e-3)


def test_auto_formulation_follows_the_host_size():
    from tmd_design.design.band import BandProblem
    from tmd_design.design.formulation import EpigraphProblem

    small = setup(shipped_model("brake_moan_260hz"), DesignSpec(uncertain=[{"range": (0.7, 1.3), "samples": 3}]))
    n = 6
    K = np.diag(np.full(n, 1e6)) + np.diag(np.full(n - 1, -1e5), 1) + np.diag(np.full(n - 1, -1e5), -1)
    large = setup(matrix_model(np.eye(n), np.eye(n), K, np.zeros((n, n))),
                  DesignSpec(reference_frequency_hz=160.0, tmds=[{"dof": "q1"}],
                             uncertain=[{"range": (0.9, 1.1), "samples": 3}]))
    assert isinstance(small.problem, EpigraphProblem) and isinstance(large.problem, BandProblem)


def test_a_stalled_band_solve_gets_a_polish_with_the_bands_iteration_cap(moan, monkeypatch):
    # A band solve that ends at its iteration cap is polished by the lifted band; after a stall
    # the polish gets the same cap (long polishes after a stall were measured to end no better);
    # a converged solve ending at a coalescence keeps IPOPT's full budget (the coalescence test).
    from tmd_design.design import band as band_module
    from tmd_design.design.formulation import FormulationOptions

    seen = []

    class Spy(band_module.LiftedBandProblem):
        def __init__(self, ev, options, band_size):
            seen.append(options.max_iter)
            super().__init__(ev, options, band_size)

    problem = band_module.BandProblem(moan.ev, FormulationOptions(), 2)
    monkeypatch.setattr(band_module, "LiftedBandProblem", Spy)
    monkeypatch.setattr(band_module, "BAND_MAX_ITER", 2)  # every band solve stalls
    sol = problem.solve(moan.scenarios, "min_max_growth", moan.space.center())
    assert seen and all(m == 2 for m in seen)
    assert sol.iterations <= 2 * (band_module.ACTIVE_ROUNDS + 1) + 2  # band rounds plus one capped polish


def test_multipliers_carry_to_their_scenarios_when_the_active_set_grows():
    # Rows of scenarios 2 and 7 (band of 2) keep their multipliers in the grown set [1, 2, 5, 7];
    # the added scenarios 1 and 5 start at zero; the bound multipliers are kept as they are.
    from tmd_design.design.band import carry_multipliers
    from tmd_design.design.formulation import NLPSolution

    lam_g = np.array([1.0, 2.0, 3.0, 4.0])
    sol = NLPSolution(np.zeros(3), 0.0, 0.0, "Solve_Succeeded", True, 1, 0.0, 0.0, 0.0, 2, np.zeros(4),
                      multipliers=(np.array([0.5, -0.5]), lam_g))
    lam_x, out = carry_multipliers(np.array([2, 7]), sol, np.array([1, 2, 5, 7]), 2)
    assert np.array_equal(out, [0.0, 0.0, 1.0, 2.0, 0.0, 0.0, 3.0, 4.0])
    assert np.array_equal(lam_x, [0.5, -0.5])


def test_active_set_rounds_warm_start_from_the_last_rounds_multipliers_and_reach_the_full_optimum(moan, monkeypatch):
    # A first subset of 8 scenarios grows over the rounds; every round after the first starts from
    # the last one's multipliers (laid out for its scenarios), and the answer is the min-max over
    # every scenario: the same worst case, to 1e-4 1/s, as one band solve carrying all of them.
    from tmd_design.design import band as band_module
    from tmd_design.design.formulation import FormulationOptions

    problem = band_module.BandProblem(moan.ev, FormulationOptions(), 2, tracking=False)
    calls = []
    solve_band = band_module.BandProblem.solve_band

    def spy(self, scen, *args, **kw):
        sol = solve_band(self, scen, *args, **kw)
        calls.append((len(scen), kw.get("multipliers"), sol))
        return sol

    monkeypatch.setattr(band_module, "ACTIVE_MAX_FIRST", 1)
    monkeypatch.setattr(band_module.BandProblem, "solve_band", spy)
    x0 = moan.space.center()
    sol = problem.solve_active(moan.scenarios, "min_max_growth", x0)
    assert len(calls) >= 2, "the active set never grew: the test does not exercise the warm start"
    assert calls[0][1] is None
    for (n_prev, _, prev), (n, carried, _) in zip(calls, calls[1:]):
        assert carried is not None and carried[1].size == n * problem.band_size
        assert np.count_nonzero(carried[1]) == np.count_nonzero(prev.multipliers[1])  # moved, none lost
    monkeypatch.setattr(band_module.BandProblem, "solve_band", solve_band)
    full = problem.solve_band(moan.scenarios, "min_max_growth", x0)
    worst = moan.ev.growth(sol.x, moan.scenarios)[0].max()
    assert worst == pytest.approx(moan.ev.growth(full.x, moan.scenarios)[0].max(), abs=1e-4)


def test_a_re_solve_on_appended_scenarios_starts_from_the_last_answers_multipliers(moan, monkeypatch):
    # The exchange loop appends scenarios and re-solves warm: the first round then already carries
    # the last answer's active scenarios with their multipliers (and the answer is the min-max of
    # the grown set, as a cold solve finds it, to 1e-4 1/s).
    from tmd_design.design import band as band_module
    from tmd_design.design.formulation import FormulationOptions

    problem = band_module.BandProblem(moan.ev, FormulationOptions(), 2, tracking=False)
    first, extra = moan.scenarios.subset(np.arange(0, 25, 2)), moan.scenarios.subset(np.arange(1, 25, 2))
    x0 = moan.space.center()
    sol = problem.solve_active(first, "min_max_growth", x0)
    assert sol.active is not None and sol.multipliers[1].size == sol.active.size * problem.band_size
    grown = first.concat(extra)
    calls = []
    solve_band = band_module.BandProblem.solve_band

    def spy(self, scen, *args, **kw):
        calls.append(kw.get("multipliers"))
        return solve_band(self, scen, *args, **kw)

    monkeypatch.setattr(band_module.BandProblem, "solve_band", spy)
    again = problem.solve_active(grown, "min_max_growth", sol.x, warm=sol)
    assert calls[0] is not None and np.count_nonzero(calls[0][1]) == np.count_nonzero(sol.multipliers[1])
    monkeypatch.setattr(band_module.BandProblem, "solve_band", solve_band)
    cold = problem.solve_active(grown, "min_max_growth", x0)
    worst = [moan.ev.growth(s.x, grown)[0].max() for s in (again, cold)]
    assert worst[0] == pytest.approx(worst[1], abs=1e-4)
