"""Robust min-max TMD design: formulation identities, verification, optimality, infeasibility.

Hosts: the calibrated brake-moan host (contract: seed ratios 11:20:10 scaled by s = 130154.097,
mu = 0.366279657, 1 % damping at 260 Hz; unstable 12.8 1/s at 260 Hz) and the low-k_y-edge variant
(contract, issue 10). Reference values are closed forms, LAPACK eigenvalues (an independent method
from the optimiser's polynomial factors) or the contract's calibration numbers.
"""

from __future__ import annotations

import json

import casadi as ca
import numpy as np
import pydantic
import pytest

from tmd_design.design import design_tmd
from tmd_design.design.baselines import den_hartog_ratios
from tmd_design.design.formulation import (
    _product_coefficients,
    char_poly_function,
    host_minor_polynomials,
    pair_factors,
    scenario_char_poly,
)
from tmd_design.design.scenarios import point_scenarios, sample_axis, scenario_product, tolerance_corners, UncertainAxis
from tmd_design.design.solve import setup
from tmd_design.design.space import DesignSpace
from tmd_design.report.render import design as render
from tmd_design.design.verify import Evaluator, dense_worst, local_perturbations
from tmd_design.models import friction_oscillator
from tmd_design.progress import RunOptions
from tmd_design.spec.design import DesignSpec
from tmd_design.stability import spectral_abscissa
from tmd_design.seed_study.hosts import shipped_host

HIGH_EDGE = shipped_host("brake_moan_260hz")
LOW_EDGE = shipped_host("seed_tmd_variant")

S = 130154.097
D_CAL = 2 * 0.01 * 1.0 * 2 * np.pi * 260  # 1 % modal damping at 260 Hz, m = 1 kg
HIGH = dict(HIGH_EDGE)
LOW = dict(LOW_EDGE)
QUIET = RunOptions(quiet=True)
BOX = dict(mass_ratio=(0.01, 0.15), tuning_ratio=(0.5, 2.0), damping_ratio=(0.01, 0.30))


@pytest.fixture(scope="module")
def high():
    return friction_oscillator(HIGH)


@pytest.fixture(scope="module")
def low():
    return friction_oscillator(LOW)


def fast_spec(**kw) -> DesignSpec:
    """The shipped problem with 11 drift samples and 3 starts (the dense check is unchanged)."""
    base = dict(uncertain=[{"range": (0.7, 1.3), "samples": 11}], multistart=3, baselines={"enabled": False})
    base.update(kw)
    return DesignSpec(**base)


def tmd_bounds(name: str, dof: str, **bounds) -> tuple:
    """(name, dof, mass, tuning, damping bounds) of one designed TMD, the box BOX by default."""
    b = {**BOX, **bounds}
    return (name, dof, b["mass_ratio"], b["tuning_ratio"], b["damping_ratio"])


def space1(host, **bounds) -> DesignSpace:
    return DesignSpace.build(host, [tmd_bounds("tmd1", "y", **bounds)], 260.0)


# ----------------------------------------------------------------------------------------------
# scenarios and spec


def test_chebyshev_samples_include_ends_and_cluster():
    # Chebyshev-Lobatto points: ends included, spacing at the end smaller than uniform.
    r = sample_axis(0.7, 1.3, 21, "chebyshev")
    assert r[0] == pytest.approx(0.7, abs=1e-15) and r[-1] == pytest.approx(1.3, abs=1e-15)
    assert r[1] - r[0] < 0.6 / 20
    assert np.all(np.diff(r) > 0)


def test_tolerance_corners_count_and_values():
    # 2 toleranced variables -> 4 corners + nominal; multipliers 1 +- tol exactly.
    c = tolerance_corners({"tuning_ratio": 0.02, "damping_ratio": 0.2}, 1)
    assert c.shape == (5, 3)
    assert np.allclose(c[0], 1.0)
    assert set(np.round(c[1:, 1], 12)) == {0.98, 1.02} and set(np.round(c[1:, 2], 12)) == {0.8, 1.2}
    assert np.all(c[:, 0] == 1.0)


def test_drift_scales_ky(high):
    sc = scenario_product(high, [UncertainAxis("ky_drift", 0.7, 1.3, 3, "uniform")], np.ones((1, 3)))
    assert np.allclose(sc.host_parameters[:, high.index("ky_N_per_m")], np.array([0.7, 1.0, 1.3]) * 20 * S)


def test_spec_forbids_unknown_keys_and_fixes_numbers():
    with pytest.raises(pydantic.ValidationError):
        DesignSpec(objectiv="min_mass")
    s = DesignSpec(tmds=[{"name": "a", "damping_ratio": 0.1}], objective=["min_max_growth", "min_mass"])
    assert s.tmds[0].bounds("damping_ratio") == (0.1, 0.1)
    assert s.objectives == ("min_max_growth", "min_mass")


# ----------------------------------------------------------------------------------------------
# formulation identities


def test_numeric_assembly_matches_with_tmds(high):
    # Independent path: the SymbolicModel from with_tmds evaluated by CasADi.
    sp = DesignSpace.build(high, [tmd_bounds("a", "y"), tmd_bounds("b", "x")], 260.0)
    x = np.array([0.05, 0.9, 0.1, 0.03, 1.2, 0.2])
    sc = point_scenarios(high, ("ky_drift",), np.array([[0.8], [1.2]]), np.ones((2, 6)))
    M, D, K = Evaluator(high, sp).matrices(x, sc)
    model = sp.model(high, x)
    for s in range(2):
        Mr, Dr, Kr = model.evaluate({"ky_N_per_m": sc.host_parameters[s, high.index("ky_N_per_m")]})
        for A, B in ((M[0, s], Mr), (D[0, s], Dr), (K[0, s], Kr)):
            assert np.allclose(A, B, rtol=1e-13, atol=1e-9)


@pytest.mark.parametrize("dofs", [("y",), ("y", "x"), ("y", "y")])
def test_minor_expansion_equals_symbolic_det_and_lapack(high, dofs):
    # The Schur/multilinear expansion vs ca.det + poly_coeff vs np.poly(LAPACK eigenvalues / w).
    tm = [tmd_bounds(f"t{i}", d) for i, d in enumerate(dofs)]
    sp = DesignSpace.build(high, tm, 260.0)
    ev = Evaluator(high, sp)
    rng = np.random.default_rng(1)
    x = np.concatenate([[rng.uniform(0.01, 0.15), rng.uniform(0.5, 2), rng.uniform(0.01, 0.3)] for _ in dofs])
    sc = point_scenarios(high, ("ky_drift",), np.array([[0.9]]), np.ones((1, x.size)))
    minors = {k: list(v[0]) for k, v in host_minor_polynomials(ev, sc).items()}
    det_mh = float(np.linalg.det(high.matrices_batch(sc.host_parameters)[0][0]))
    a_fast = np.array(ca.evalf(scenario_char_poly(sp, ev._host_dof, minors, ca.DM(x), det_mh))).ravel()
    a_det = np.array(char_poly_function(high, sp)(x, sc.host_parameters[0])).ravel()
    lam = ev.eigenvalues(x, sc)[0, 0] / sp.omega_ref_rad_per_s
    a_lapack = np.poly(lam).real[::-1][:-1]
    assert np.allclose(a_fast, a_det, rtol=1e-10, atol=1e-12)
    assert np.allclose(a_fast, a_lapack, rtol=1e-8, atol=1e-10)


def test_pair_factors_reconstruct_polynomial():
    # Two real roots (paired), one conjugate pair: the product of factors has those roots.
    lam = np.array([-0.5, -0.1, -0.01 + 1.0j, -0.01 - 1.0j])
    b, c = pair_factors(lam)
    prod = np.array(_product_coefficients(list(b), list(c)), dtype=float)[::-1]
    assert np.allclose(np.sort_complex(np.roots(prod)), np.sort_complex(lam), atol=1e-12)


def test_den_hartog_closed_form():
    # Den Hartog: f = 1/(1+mu), zeta = sqrt(3 mu / (8 (1+mu)^3)); mu = 0.05 by hand.
    m, f, z = den_hartog_ratios(0.05)
    assert f == pytest.approx(1 / 1.05, rel=1e-14)
    assert z == pytest.approx(np.sqrt(0.15 / (8 * 1.05**3)), rel=1e-14)


# ----------------------------------------------------------------------------------------------
# physics of the two hosts (issue 10)


def test_hosts_are_calibrated_and_seed_tmd_effect(high, low):
    # Contract: both hosts have 12.8 1/s at 260 Hz at r = 1; issue 10: a TMD tuned to 260 Hz
    # (seed: 5 % mass, 10 % damping) stabilises the low-edge host but not the high-edge one.
    for h in (high, low):
        A = np.array(h.state_function(h.parameter_vector()))
        assert spectral_abscissa(A) == pytest.approx(12.8, abs=1e-3)
    sc = point_scenarios(high, ("ky_drift",), np.array([[1.0]]), np.ones((1, 3)))
    x_seed = np.array([0.05, 1.0, 0.1])
    g_high = Evaluator(high, space1(high)).growth(x_seed, sc)[0, 0]
    g_low = Evaluator(low, space1(low)).growth(x_seed, point_scenarios(low, ("ky_drift",), [[1.0]], np.ones((1, 3))))[0, 0]
    assert g_high > 12.8  # worse than no TMD on the high-edge host
    assert g_low < 0.0


# ----------------------------------------------------------------------------------------------
# the optimiser


def _check_optimum(host, r, spec):
    """Every scenario and the dense grid satisfy the verified bound; no local move improves it."""
    sp = r.space
    ev = Evaluator(host, sp)
    s = setup(host, spec)
    dense_w = dense_worst(ev, r.x, s.axes, s.corners, s.counts)[0]
    sc = scenario_product(host, s.axes, s.corners)
    assert ev.worst(r.x, sc)[0] <= r.worst_case_growth_rate + 1e-9
    assert dense_w <= r.worst_case_growth_rate + 1e-9
    return ev, dense_w


@pytest.mark.parametrize("which", ["high", "low"])
def test_min_max_growth_optimum_is_verified_and_locally_optimal(which, high, low):
    host = high if which == "high" else low
    spec = fast_spec()
    r = design_tmd(host, spec, QUIET)
    assert r.verified and r.feasible and r.solver_status in ("Solve_Succeeded", "Solved_To_Acceptable_Level")
    assert r.worst_case_growth_rate < 0.0  # both hosts are stabilised over r in [0.7, 1.3]
    ev, w = _check_optimum(host, r, spec)
    # local perturbations of 1 % of the box width, clipped: none lowers the verified worst case by
    # more than 1e-5 1/s (the tie-break weighs at most 1e-4 1/s per full box width).
    P = local_perturbations(r.space, r.x, 0.01)
    su = setup(host, spec)
    wp = dense_worst(ev, P, su.axes, su.corners, su.counts)
    assert np.min(wp) >= w - 1e-5
    s = render.objective_summary(r)
    json.dumps(s, allow_nan=False)
    for key in ("objective", "variables", "worst_case_growth_rate_per_s", "worst_case_at", "solver_status", "iterations",
                "verified", "feasible", "knife_edge", "sensitivity", "exchange_rounds", "baselines"):
        assert key in s
    v = s["variables"][0]
    assert v["k_N_per_m"] == pytest.approx(v["m_kg"] * (v["tuning_ratio"] * 2 * np.pi * 260) ** 2, rel=1e-12)
    assert v["frequency_hz"] == pytest.approx(260 * v["tuning_ratio"], rel=1e-12)


def test_min_max_beats_grid_and_matches_de(high):
    spec = fast_spec(baselines={"grid_resolution": 9, "differential_evolution": True})
    r = design_tmd(high, spec, QUIET)
    g, de = r.baseline("grid_9"), r.baseline("differential_evolution")
    assert r.worst_case_growth_rate <= g.worst_case_growth_rate + 1e-9
    assert r.worst_case_growth_rate <= de.worst_case_growth_rate + 1e-3
    # the bare host is unstable (101.9 1/s at r ~ 0.71 by LAPACK) and the seed TMD does not fix it
    assert r.baseline("no_tmd").worst_case_growth_rate > 100.0
    assert r.baseline("reference_tmd").worst_case_growth_rate > 0.0


def test_min_mass_feasible_and_locally_minimal(low):
    margin = 1.0
    spec = fast_spec(objective="min_mass", margin_per_s=margin, tmds=[{"mass_ratio": (0.005, 0.15)}])
    r = design_tmd(low, spec, QUIET)
    assert r.verified and r.feasible
    ev, w = _check_optimum(low, r, spec)
    assert w <= -margin
    # any lighter neighbour (1 % box width) violates the margin on the dense grid
    P = local_perturbations(r.space, r.x, 0.01)
    su = setup(low, spec)
    wp = dense_worst(ev, P, su.axes, su.corners, su.counts)
    lighter = P[:, 0] < r.x[0] - 1e-12
    assert lighter.any() and np.all(wp[lighter] > -margin)


def test_infeasible_box_is_reported(high):
    spec = fast_spec(objective="min_mass", margin_per_s=1.0, tmds=[{"mass_ratio": (0.0005, 0.001)}])
    r = design_tmd(high, spec, QUIET)
    assert not r.feasible and not r.verified
    assert r.worst_case_growth_rate > -1.0
    assert any("infeasible" in n for n in r.notes)


def test_knife_edge_flagged_without_tolerance_scenarios(high):
    # Without the tolerance corners the optimum sits where +-20 % damping costs > 1 1/s.
    r = design_tmd(high, fast_spec(tolerances={"as_scenarios": False}), QUIET)
    assert r.knife_edge
    assert max(v["degradation_per_s"] for v in r.sensitivity.values() if v["from_tolerance"]) > 1.0
    r2 = design_tmd(high, fast_spec(), QUIET)
    assert not r2.knife_edge


def test_iteration_cap_is_not_verified(high):
    r = design_tmd(high, fast_spec(solver={"max_iter": 2}, verification={"max_exchange_rounds": 0}, multistart=1), QUIET)
    assert r.solver_status == "Maximum_Iterations_Exceeded"
    assert not r.verified


# ----------------------------------------------------------------------------------------------
# the shipped problem, full settings (about a minute per host: grid 21^3 and DE included)


@pytest.mark.slow
@pytest.mark.parametrize("which", ["high", "low"])
def test_shipped_problem_done_when(which, high, low):
    from tmd_design.design import design_tmd_all

    host = high if which == "high" else low
    spec = DesignSpec(objective=["min_max_growth", "min_mass"])
    for r in design_tmd_all(host, spec, QUIET):
        assert r.verified and r.feasible
        _check_optimum(host, r, spec)
        g, de = r.baseline("grid_21"), r.baseline("differential_evolution")
        if r.objective == "min_max_growth":
            assert r.worst_case_growth_rate <= g.worst_case_growth_rate + 1e-9
            assert r.worst_case_growth_rate <= de.worst_case_growth_rate + 1e-3
        else:
            feasible_grid = g.worst_case_growth_rate <= 0.0
            assert (not feasible_grid) or r.total_mass_ratio <= g.x[0] + 1e-12
            assert r.total_mass_ratio <= de.x[0] + 1e-3 or de.worst_case_growth_rate > 0.0


# ----------------------------------------------------------------------------------------------
# the speed machinery must not change answers: NLP reuse, skipped dense checks, timing parts


def test_designer_reuse_gives_the_same_verified_answer(high):
    # Reference: a fresh call (builds its own NLP). The reused Designer must reproduce it bit for
    # bit (same NLP, same data, deterministic IPOPT) and report no build time.
    from tmd_design.design import Designer

    spec = fast_spec()
    fresh = design_tmd(high, spec, QUIET)
    d = Designer(high, spec)
    warm = [design_tmd(high, spec, QUIET, designer=d) for _ in range(2)]
    for r in warm:
        assert np.array_equal(r.x, fresh.x) and r.worst_case_growth_rate == fresh.worst_case_growth_rate
        assert r.setup_time_s == 0.0 and r.verified
    assert fresh.setup_time_s > 0.0
    # parts of the timed optimiser; the sensitivity report is computed but timed separately
    assert fresh.solver_time_s + fresh.verification_time_s <= fresh.total_time_s
    assert fresh.sensitivity and fresh.sensitivity_time_s > 0.0
    with pytest.raises(ValueError):
        design_tmd(high, fast_spec(multistart=2), QUIET, designer=d)


def test_no_multistart_candidate_beats_the_reported_design(high, low):
    # Every multi-start candidate, checked here on the full dense grid (LAPACK), is no better than
    # the reported (fully verified) design by more than the documented selection resolution, and
    # every screening the selection used is a lower bound of that candidate's full check.
    from tmd_design.design.optimise import SELECTION_RESOLUTION_PER_S

    for host in (high, low):
        spec = fast_spec()
        r = design_tmd(host, spec, QUIET)
        ev = Evaluator(host, r.space)
        su = setup(host, spec)
        sc = scenario_product(host, su.axes, su.corners)
        screened = [m["screened_worst_per_s"] for m in r.multistart if m["screened_worst_per_s"] is not None]
        assert screened  # the winner is always screened
        for m in r.multistart:
            x = np.array(m["x"])
            full = max(ev.worst(x, sc)[0], dense_worst(ev, x, su.axes, su.corners, su.counts)[0])
            assert full >= r.worst_case_growth_rate - SELECTION_RESOLUTION_PER_S
            if m["screened_worst_per_s"] is not None:
                # same LAPACK values up to rounding (|lambda| ~ 1.6e3 1/s: 1e-9 is ~3000 ulp)
                assert m["screened_worst_per_s"] <= full + 1e-9


# ----------------------------------------------------------------------------------------------
# Equivalent NLP constructions and the screening check


@pytest.mark.parametrize("which", ["high", "low"])
def test_nlp_variants_reach_the_same_optimum(which, high, low):
    # Blockwise derivatives (one scenario differentiated, then mapped) against CasADi's own
    # derivatives of the whole NLP: the same Jacobian and Hessian up to rounding, so the same
    # optimum; IPOPT's path may differ in the last iterations (measured here: 43 and 50 iterations
    # for min_mass on the high-k_y host), so the iteration counts agree only to 20 %. Shifted factor
    # unknowns (root conditions as bounds) against the plain ones (root conditions as constraints):
    # a change of variables, so the same optimum.
    from tmd_design.design.formulation import EpigraphProblem, FormulationOptions

    host = {"high": high, "low": low}[which]
    s = setup(host, fast_spec())
    x0 = s.space.center()
    runs = {}
    for name, opts in {
        "blockwise_mx_shifted": FormulationOptions(),
        "casadi_sx_shifted": FormulationOptions(derivatives="casadi", graph="SX"),
        "blockwise_sx_plain": FormulationOptions(graph="SX", factor_variables="plain"),
    }.items():
        p = EpigraphProblem(s.ev, len(s.scenarios) + 2, opts)
        runs[name] = (p.solve(s.scenarios, "min_max_growth", x0), p.solve(s.scenarios, "min_mass", x0, margin_per_s=1.0))
    ref_mm, ref_mass = runs["blockwise_mx_shifted"]
    assert ref_mm.success and ref_mass.success
    other_mm, other_mass = runs["casadi_sx_shifted"]
    for a, b in ((other_mm, ref_mm), (other_mass, ref_mass)):
        assert abs(a.iterations - b.iterations) <= max(1, 0.2 * b.iterations)
    np.testing.assert_allclose(other_mm.w, ref_mm.w, rtol=0, atol=1e-8)
    np.testing.assert_allclose(other_mass.w, ref_mass.w, rtol=0, atol=1e-8)
    plain_mm, plain_mass = runs["blockwise_sx_plain"]
    assert plain_mm.success and plain_mass.success
    # the min-max optimum sits on the mass bound with a unique tuning/damping; min_mass is unique
    np.testing.assert_allclose(plain_mm.x, ref_mm.x, rtol=0, atol=1e-6)
    assert plain_mm.growth_bound_per_s == pytest.approx(ref_mm.growth_bound_per_s, abs=1e-7)
    np.testing.assert_allclose(plain_mass.x, ref_mass.x, rtol=0, atol=1e-6)


def test_screening_is_a_lower_bound_and_finds_a_smooth_maximum(high):
    # At the optimum the dense growth curve is resolved at 10-point spacing: the screening finds
    # the exact dense maximum (same point) from about 1/8 of the points; with a coarse stride and
    # no refinement it can only under-estimate, and says it is incomplete.
    from tmd_design.design.verify import screen_design, verify_design

    s = setup(high, fast_spec())
    x = np.array([0.15, 0.8141, 0.0153])  # the shipped min-max optimum, rounded (results/brake_moan_260hz)
    full = verify_design(s.ev, x, s.scenarios, s.axes, s.corners, s.counts, s.dense)
    scr = screen_design(s.ev, x, s.scenarios, s.dense, s.counts)
    assert full.complete and not scr.complete
    assert scr.n_dense < full.n_dense / 7
    assert scr.worst_case_growth_rate == pytest.approx(full.worst_case_growth_rate, abs=1e-9)
    assert scr.worst_case_at == full.worst_case_at
    blunt = screen_design(s.ev, x, s.scenarios, s.dense, s.counts, stride=500, refine=0)
    assert blunt.n_dense == 5 * len(s.corners) and blunt.worst_case_growth_rate <= full.worst_case_growth_rate + 1e-9


def test_screened_points_move_to_the_local_worst_within_a_stride(high):
    # The exchange loop adds a screening's worst points only after moving each to the worst growth
    # rate within one screening stride: the moved point is never better than the coarse one, stays
    # within the stride, its growth is the exact LAPACK value there, and it matches the full
    # check's refined worst case (2001 points, its refinement between grid points) to 1e-9 1/s.
    from tmd_design.design.refine import refine_points
    from tmd_design.design.verify import screen_design, verify_design

    s = setup(high, fast_spec())
    x = np.array([0.15, 0.8141, 0.0153])  # the shipped min-max optimum, rounded (results/brake_moan_260hz)
    blunt = screen_design(s.ev, x, s.scenarios, s.dense, s.counts, stride=10, refine=0)
    i = np.array([blunt.dense_index])
    moved, g = refine_points(s.ev, x, blunt.dense.subset(i), blunt.dense_growth[i], s.axes, s.screen_halfwidth)
    r0, r1 = blunt.dense.uncertain[i[0], 0], moved.uncertain[0, 0]
    assert g[0] >= blunt.dense_growth[i[0]] and abs(r1 - r0) <= s.screen_halfwidth[0] + 1e-15
    assert g[0] == pytest.approx(s.ev.growth(x, moved)[0][0], abs=1e-12)
    full = verify_design(s.ev, x, s.scenarios, s.axes, s.corners, s.counts, s.dense)
    assert g[0] == pytest.approx(full.dense_worst_growth_rate, abs=1e-9)


def test_full_check_after_a_screening_reuses_its_points_and_matches_a_fresh_one(high):
    # The full check of a screened design takes the screening's LAPACK values instead of computing
    # them again: the same worst case, point and per-point growth rates as a check from scratch
    # (the same LAPACK routine on the same matrices, so equal to the last bit), and only the
    # points the screening did not hold are computed.
    from tmd_design.design.verify import screen_design, verify_design

    s = setup(high, fast_spec())
    x = np.array([0.15, 0.8141, 0.0153])  # the shipped min-max optimum, rounded (results/brake_moan_260hz)
    scr = screen_design(s.ev, x, s.scenarios, s.dense, s.counts)
    fresh = verify_design(s.ev, x, s.scenarios, s.axes, s.corners, s.counts, s.dense)
    calls = []

    class Counting:
        def __getattr__(self, name):
            return getattr(s.ev, name)

        def growth(self, X, scen):
            calls.append(len(scen))
            return s.ev.growth(X, scen)

    reused = verify_design(Counting(), x, s.scenarios, s.axes, s.corners, s.counts, s.dense, screened=scr)
    assert reused.worst_case_growth_rate == fresh.worst_case_growth_rate
    assert reused.worst_case_at == fresh.worst_case_at and reused.n_dense == fresh.n_dense
    np.testing.assert_array_equal(reused.dense_growth, fresh.dense_growth)
    assert scr.grid_index is not None and len(scr.grid_index) == scr.n_dense
    assert calls[1] == len(s.dense) - scr.n_dense  # after the scenarios: the unscreened points only


def test_reported_design_always_has_the_full_dense_check(high):
    # The exchange loop stops only on a full check, whatever the screening said.
    spec = fast_spec()
    for objective in ("min_max_growth", "min_mass"):
        r = design_tmd(high, spec, QUIET, objective=objective)
        assert r.n_dense == 2001 * 5  # auto on a 3-DOF model: 2001 drift points x 5 tolerance corners


def test_two_tmds_design_is_verified_and_screened_without_a_full_grid(high):
    # Two TMDs (on y and x): six free variables, so the start screening uses Halton points (a 5^6
    # grid would be 15625 designs); the design still ends verified on the full dense grid, and
    # with twice the mass allowance it beats the best single TMD's verified worst case.
    from tmd_design.design.starts import SCREEN_HALTON, screened_starts

    one = fast_spec(tolerances={"as_scenarios": False})
    t = one.tmds[0]
    two = one.model_copy(update={"tmds": (t, t.model_copy(update={"name": "tmd2", "dof": "x"})), "multistart": 2})
    s = setup(high, two)
    assert 5 ** 6 > SCREEN_HALTON and screened_starts(s, 2, "min_max_growth").shape == (2, 6)
    r2, r1 = design_tmd(high, two, QUIET), design_tmd(high, one, QUIET)
    assert r2.verified and r2.feasible and r2.n_dense == 2001  # auto on 4 DOFs; no tolerance corners
    _check_optimum(high, r2, two)
    assert r2.worst_case_growth_rate < r1.worst_case_growth_rate - 1.0


def test_design_study_is_plain_data_and_its_report_draws_only(high, tmp_path):
    # The stage result carries its curves and maps (computed once, in the analysis), pickles, and
    # the renderer writes the three figures per objective and a JSON-safe summary.
    import pickle

    from tmd_design.design import DesignStudy
    from tmd_design.design.solve import design_tmd_all
    from tmd_design.report.figures import Figures

    spec = fast_spec(objective=["min_max_growth", "min_mass"], margin_per_s=1.0)
    study = DesignStudy(design_tmd_all(high, spec, QUIET, with_curves=True))
    back = pickle.loads(pickle.dumps(study))
    r = back.primary
    assert r.worst_case_growth_rate == study.primary.worst_case_growth_rate
    c = r.curves
    assert c.axis == "ky_drift" and len(c.drift[0].r) == 601 and c.root_locus.shape == (301, 3)
    # the optimum's drift curve is its verified worst case along the axis: never above it
    assert c.drift[0].growth_rate_per_s.max() <= r.worst_case_growth_rate + 1e-9
    assert [m.tuning_ratio for m in c.maps] == [pytest.approx(r.x[1]), 1.0]
    text = render.markdown(study, Figures(tmp_path))
    s = json.loads(json.dumps(render.summary(study), allow_nan=False))
    assert set(s["objectives"]) == {"min_max_growth", "min_mass"}
    for obj in ("min_max_growth", "min_mass"):
        for fig in ("drift", "root_locus", "map"):
            name = f"design_{obj}_{fig}.png"
            assert (tmp_path / name).stat().st_size > 10_000
            assert f"(figures/{name})" in text


def test_verified_worst_case_is_refined_between_grid_points_and_the_certificate_brackets_it(high):
    # Seed-ratio calibration, no tolerance corners, min_mass at margin 0 (issue 16 item 6): on the
    # 2001-point grid alone the worst case read -0.0019815 1/s at r = 0.732698, while the growth
    # curve peaks at -0.0019520 1/s near r = 0.732631 between two grid points. The refined value
    # is a LAPACK value at the refined r; the frozen-time certificate's bracket must contain it.
    import math

    from tmd_design.certificates.study import run_certificates
    from tmd_design.models import with_tmds
    from tmd_design.spec.certificates import CertificatesSpec

    spec = DesignSpec(objective="min_mass", margin_per_s=0.0, tolerances={"as_scenarios": False},
                      baselines={"enabled": False})
    r = design_tmd(high, spec, QUIET)
    assert r.worst_case_growth_rate == pytest.approx(-0.0019520, abs=2e-7)
    assert r.worst_case_at["ky_drift"] == pytest.approx(0.732631, abs=2e-6)
    c = run_certificates(with_tmds(high, list(r.tmds)), CertificatesSpec(lmi={"enabled": False}), None,
                         2 * math.pi * 260.0, QUIET).frozen
    # (1e-9 1/s: two LAPACK evaluations of the same point, SI against nondimensional, differ by 2e-12)
    assert c.certified and c.decay_rate_per_s <= -r.worst_case_growth_rate <= c.upper_bound_per_s + 1e-9
    assert c.upper_bound_at_r == pytest.approx(0.732631, abs=2e-6)


def test_forked_refinement_equals_the_refinement_in_line(high, monkeypatch):
    # Large hosts fork the refinement's searches (numpy holds the GIL for one matrix); the answers
    # must be those of the searches in this process, to the last bit (each search is deterministic).
    from tmd_design.design import refine

    s = setup(high, DesignSpec(baselines={"enabled": False}))
    x = s.space.center()
    g = s.ev.growth(x, s.dense)[0]
    monkeypatch.setattr(refine, "FORK_MIN_STATE_SIZE", 10**9)
    in_line = refine.refine_worst(s.ev, x, s.dense, g, s.counts, s.axes)
    monkeypatch.setattr(refine, "FORK_MIN_STATE_SIZE", 0)
    forked = refine.refine_worst(s.ev, x, s.dense, g, s.counts, s.axes)
    assert len(in_line[1]) == refine.TOP
    np.testing.assert_array_equal(forked[1], in_line[1])
    np.testing.assert_array_equal(forked[0].uncertain, in_line[0].uncertain)
    assert in_line[1].max() >= g.max()  # the grid's worst point is among those refined, never lowered
