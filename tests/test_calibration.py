"""Calibration to a measured unstable mode (issue 3) and all calibration branches (issue 10).

References: the contract's fsolve numbers for the brake-moan calibration, independent scipy
root finding on LAPACK eigenvalues (no CasADi), and closed forms of the 2-DOF model with equal
damping on both DOFs (lambda = -d/(2m) + mu', mu'^2 = -eig(K - d^2/(4m) I)/m).
"""

from __future__ import annotations

import json
import math
import pickle

import numpy as np
import pytest
from pydantic import ValidationError
from scipy.optimize import brentq, fsolve

from tmd_design.calibration import calibrate
from tmd_design.models import friction_oscillator
from tmd_design.models.base import state_matrix
from tmd_design.progress import RunOptions
from tmd_design.report.figures import Figures, figure
from tmd_design.report.render import calibration as render
from tmd_design.seed_study.hosts import shipped_host
from tmd_design.spec.calibration import CalibrationSpec, growth_rate_from_damping

QUIET = RunOptions(quiet=True)
F_T, SIGMA_T = 260.0, 12.8
W_T = 2 * math.pi * F_T
D_MODAL = 2 * 0.01 * 1.0 * W_T  # 1 % modal damping at 260 Hz, m = 1 kg: 32.6725636 N s/m
SHIPPED = {
    "target": {"frequency_hz": F_T, "growth_rate_per_s": SIGMA_T},
    "free": [
        {"parameterisation": "stiffness_scale", "bounds": [1.0e3, 1.0e7]},
        {"parameter": "mu", "bounds": [0.0, 1.0]},
    ],
    "structural_damping": {"modal_damping_ratio": 0.01},
    "multistart": 8,
}


def _spec(**changes) -> CalibrationSpec:
    return CalibrationSpec.model_validate({**SHIPPED, **changes})


def _lapack(values: dict) -> np.ndarray:
    return np.linalg.eigvals(state_matrix(*friction_oscillator(values).evaluate()))


@pytest.fixture(scope="module")
def shipped():
    return calibrate(friction_oscillator(), _spec(), QUIET)


def test_shipped_problem_matches_fsolve_and_lapack(shipped):
    r = shipped
    assert r.status == "ok", r.message
    s = r.solution
    # Contract fsolve values, printed to 9-10 significant digits.
    assert s.free_values["stiffness_scale"] == pytest.approx(130154.097, rel=1e-8)
    assert s.free_values["mu"] == pytest.approx(0.366279657, rel=1e-8)
    p = r.calibrated_nominal
    assert p["kx_N_per_m"] == pytest.approx(1431695.07, rel=1e-8)
    assert p["ky_N_per_m"] == pytest.approx(2603081.94, rel=1e-8)
    assert p["kc_N_per_m"] == pytest.approx(1301540.97, rel=1e-8)
    # Closed form d = 2 zeta m omega_t.
    assert p["dx_N_s_per_m"] == pytest.approx(D_MODAL, rel=1e-12)
    assert p["dy_N_s_per_m"] == pytest.approx(D_MODAL, rel=1e-12)
    # Independent LAPACK check in the test: dominant eigenvalue 12.8 + i 2 pi 260 to 1e-6.
    ev = _lapack(p)
    dom = ev[np.argmax(ev.real)]
    assert dom.real == pytest.approx(SIGMA_T, rel=1e-6)
    assert dom.imag / (2 * math.pi) == pytest.approx(F_T, rel=1e-6)
    assert s.solver_status in ("Solve_Succeeded", "Solved_To_Acceptable_Level")
    # Unique for (scale, mu) free (contract): every start lands on the same point.
    assert r.unique and len(r.solutions) == 1 and s.n_starts == 8


def test_shipped_summary_is_json_and_complete(shipped, tmp_path):
    summary = render.summary(shipped)
    json.dumps(summary, allow_nan=False)
    for key in ("status", "parameters", "dominant_eigenvalue_per_s", "frequency_hz", "growth_rate_per_s", "iterations",
                "solver_status", "residuals", "solve_time_s", "moved_parameters"):
        assert key in summary
    assert summary["dominant_eigenvalue_per_s"]["real"] == pytest.approx(SIGMA_T, rel=1e-6)
    assert summary["moved_parameters"]["mu"]["moved"] is True
    md = render.markdown(shipped, Figures(tmp_path, "fig"))
    assert "fig/calibration_windows.png" in md and (tmp_path / "calibration_windows.png").exists()


def _edge_closed_form(values: dict, r: float) -> float:
    """Growth rate of the flutter mode minus 0 for equal damping d on both DOFs (m = 1):
    lambda = -d/2 + sqrt(d^2/4 - kappa), kappa = complex eigenvalue of K (ky -> r ky)."""
    v = dict(values, ky_N_per_m=r * values["ky_N_per_m"], dx_N_s_per_m=0.0, dy_N_s_per_m=0.0)
    _, _, K = friction_oscillator(v).evaluate()
    d = values["dx_N_s_per_m"]
    kappa = np.linalg.eigvals(K).astype(complex)
    return float(max((-d / 2 + np.sqrt(d**2 / 4 - k)).real for k in kappa))


def test_shipped_ky_window_edges_closed_form(shipped):
    p, w = shipped.calibrated_nominal, shipped.solution.window
    lo = brentq(lambda r: _edge_closed_form(p, r), 0.3, 0.99, xtol=1e-12)
    hi = brentq(lambda r: _edge_closed_form(p, r), 1.0, 1.5, xtol=1e-12)
    # LAPACK near a defective matrix carries sqrt(eps)-level errors: 1e-6 is meaningful here.
    assert w.lower_edge == pytest.approx(lo, rel=1e-6)
    assert w.upper_edge == pytest.approx(hi, rel=1e-6)
    # Crossing at 45 deg: kx + kc/2 = r ky + kc/2  =>  r = kx / ky = 11/20.
    assert w.crossing == pytest.approx(11 / 20, rel=1e-12)
    assert w.side_of_crossing == "above_crossing" and w.nearest_edge == "upper"


def test_unreachable_target_is_reported_not_produced():
    spec = _spec(
        target={"frequency_hz": F_T, "growth_rate_per_s": 500.0},
        free=[{"parameterisation": "stiffness_scale", "bounds": [1e3, 1e7]}, {"parameter": "mu", "bounds": [0.0, 0.4]}],
    )
    r = calibrate(friction_oscillator(), spec, QUIET)
    assert r.status == "infeasible" and not r.ok
    assert r.calibrated_nominal is None and render.summary(r)["parameters"] is None
    assert "not reachable" in r.message
    # Independent: at mu = 0.4 (the bound) with the scale putting the flutter mode at 260 Hz,
    # LAPACK gives 70.2676 1/s; growth rises with mu, so this is the largest reachable.
    def dom(s):
        ev = _lapack({"kx_N_per_m": 11 * s, "ky_N_per_m": 20 * s, "kc_N_per_m": 10 * s, "mu": 0.4,
                      "dx_N_s_per_m": D_MODAL, "dy_N_s_per_m": D_MODAL})
        return ev[np.argmax(ev.real)]
    s = brentq(lambda s: dom(s).imag - W_T, 1e5, 2e5, xtol=1e-10)
    assert r.best_reachable_growth_rate_per_s == pytest.approx(dom(s).real, rel=1e-6)


def test_partner_mode_target_is_not_dominant():
    # The flutter pair shares its frequency; the partner of the shipped mode has growth
    # -d/m - 12.8 = -45.47 1/s. Matching it gives the shipped model, whose dominant mode is +12.8.
    r = calibrate(friction_oscillator(), _spec(target={"frequency_hz": F_T, "growth_rate_per_s": -D_MODAL - SIGMA_T}), QUIET)
    assert r.status == "not_dominant" and r.calibrated_nominal is None
    assert any(s.dominant_eigenvalue_per_s.real == pytest.approx(SIGMA_T, rel=1e-6) for s in r.solutions)
    assert r.uniqueness.startswith("One point") and "not_dominant" in r.uniqueness  # not "No solution"


def _branch_reference(mu: float, r0: float, s0: float) -> tuple[float, float]:
    """(scale, ky_ratio) from scipy fsolve on LAPACK eigenvalues, seed ratios, 1 % modal damping."""
    def res(x):
        s, r = x
        ev = _lapack({"kx_N_per_m": 11 * s, "ky_N_per_m": 20 * s * r, "kc_N_per_m": 10 * s, "mu": mu,
                      "dx_N_s_per_m": D_MODAL, "dy_N_s_per_m": D_MODAL})
        lam = ev[np.argmax(ev.real)]
        return [lam.real / W_T - SIGMA_T / W_T, lam.imag / W_T - 1.0]
    s, r = fsolve(res, [s0, r0], xtol=1e-13)
    return float(s), float(r)


def test_two_branches_at_fixed_friction_are_both_found_and_verified():
    spec = _spec(free=[
        {"parameterisation": "stiffness_scale", "bounds": [1e4, 1e6]},
        {"parameterisation": "ky_ratio", "bounds": [0.2, 2.0]},
    ])
    r = calibrate(friction_oscillator({"mu": 0.5}), spec, QUIET)
    assert r.status == "ok" and not r.unique
    assert [s.status for s in r.solutions] == ["ok", "ok"]
    low, high = r.solutions
    # The mu = 0.5 window is ky in (16 -+ sqrt(85)) at unit scale: the growth rate 12.8 is met
    # once on each flank (independent fsolve from starts near each edge).
    for sol, r0, s0 in ((low, 0.34, 1.9e5), (high, 1.25, 1.16e5)):
        s_ref, r_ref = _branch_reference(0.5, r0, s0)
        assert sol.free_values["stiffness_scale"] == pytest.approx(s_ref, rel=1e-8)
        assert sol.free_values["ky_ratio"] == pytest.approx(r_ref, rel=1e-8)
        ev = _lapack(sol.parameters)
        dom = ev[np.argmax(ev.real)]
        assert dom.real == pytest.approx(SIGMA_T, rel=1e-6) and dom.imag == pytest.approx(W_T, rel=1e-6)
    assert low.window.side_of_crossing == "below_crossing" and low.window.nearest_edge == "lower"
    assert high.window.side_of_crossing == "above_crossing" and high.window.nearest_edge == "upper"
    assert low.window.lower_edge < 1.0 < low.window.upper_edge
    # select picks the requested branch.
    r_above = calibrate(friction_oscillator({"mu": 0.5}), spec.model_copy(update={"select": "above_crossing"}), QUIET)
    assert r_above.calibrated_nominal["ky_N_per_m"] == pytest.approx(high.parameters["ky_N_per_m"], rel=1e-8)


def test_low_edge_variant_is_one_branch():
    low_edge = dict(shipped_host("seed_tmd_variant"))  # the parameters of problems/seed_tmd_variant.yaml
    d = low_edge["dx_N_s_per_m"]
    assert low_edge["dy_N_s_per_m"] == d  # equal damping on both DOFs
    spec = _spec(
        free=[{"parameterisation": "stiffness_scale", "bounds": [0.1, 10.0]}, {"parameterisation": "ky_ratio", "bounds": [0.3, 3.0]}],
        structural_damping={"dx_N_s_per_m": d, "dy_N_s_per_m": d},
        multistart=12,
    )
    r = calibrate(friction_oscillator(low_edge), spec, QUIET)
    assert r.status == "ok" and len([s for s in r.solutions if s.status == "ok"]) == 2
    below = [s for s in r.solutions if s.window.side_of_crossing == "below_crossing"]
    assert len(below) == 1
    # The contract's variant, printed to 10 digits (its own growth rate is 12.8 to 1.5e-8).
    assert below[0].free_values["stiffness_scale"] == pytest.approx(1.0, abs=1e-7)
    assert below[0].free_values["ky_ratio"] == pytest.approx(1.0, abs=1e-7)
    assert below[0].window.nearest_edge == "lower"


def test_damping_ratio_target_squeal_convention_gives_same_calibration(shipped):
    zeta_squeal = -2 * SIGMA_T / W_T  # squeal convention, negative = unstable
    r = calibrate(friction_oscillator(), _spec(target={"frequency_hz": F_T, "damping_ratio": zeta_squeal,
                                                        "damping_convention": "squeal"}, multistart=1), QUIET)
    assert r.status == "ok"
    assert r.solution.free_values["mu"] == pytest.approx(shipped.solution.free_values["mu"], rel=1e-10)


def test_growth_rate_from_damping_conventions():
    w = 2 * math.pi * 100.0
    z = 0.05
    s = growth_rate_from_damping(100.0, z, "classical")
    assert -s / abs(complex(s, w)) == pytest.approx(z, rel=1e-14)  # definition -Re/|lambda|
    assert growth_rate_from_damping(100.0, z, "squeal") == pytest.approx(-z * w / 2, rel=1e-14)


def test_regularised_minimum_deviation_beats_a_known_feasible_point(shipped):
    # Four unknowns, two targets: the minimum log deviation from a nominal that misses the target.
    nominal = {"kx_N_per_m": 1.5e6, "ky_N_per_m": 2.5e6, "kc_N_per_m": 1.2e6, "mu": 0.3}
    free = [{"parameter": k, "bounds": [1e5, 1e7]} for k in ("kx_N_per_m", "ky_N_per_m", "kc_N_per_m")]
    free.append({"parameter": "mu", "bounds": [0.0, 1.0]})
    r = calibrate(friction_oscillator(nominal), _spec(free=free, multistart=4), QUIET)
    assert r.status == "ok", r.message
    ev = _lapack(r.calibrated_nominal)
    assert ev.real.max() == pytest.approx(SIGMA_T, rel=1e-6)
    # The shipped calibration is feasible for this problem: the optimum deviates no more than it.
    p = shipped.calibrated_nominal
    known = sum(math.log(p[k] / nominal[k]) ** 2 for k in ("kx_N_per_m", "ky_N_per_m", "kc_N_per_m"))
    known += (p["mu"] - nominal["mu"]) ** 2  # mu: linear deviation scaled by max|bound| = 1
    assert r.solution.deviation <= known + 1e-12
    assert all(m.moved for m in r.solution.moved)


@pytest.mark.parametrize(
    "change, fragment",
    [
        ({"structural_damping": None}, "structural_damping"),
        ({"structural_damping": {"dx_N_s_per_m": 1.0}}, "both"),
        ({"target": {"frequency_hz": 260.0, "damping_ratio": -0.01}}, "damping_convention"),
        ({"free": [{"parameter": "mu", "bounds": [0.0, 1.0]}]}, "at least two"),
        ({"free": [{"parameter": "mu", "bounds": [0, 1]}, {"parameter": "dx_N_s_per_m", "bounds": [0, 1]}]}, "explicit input"),
        ({"target": {"frequency_hz": 260.0, "growth_rate_per_s": 1.0, "signal": "x.csv"}}, "not both"),
    ],
)
def test_spec_rejects_ambiguous_input(change, fragment):
    data = {**SHIPPED, **change}
    if change.get("structural_damping", 0) is None:
        del data["structural_damping"]
    with pytest.raises(ValidationError, match=fragment):
        CalibrationSpec.model_validate(data)


def test_signal_target_needs_resolved_numbers():
    spec = _spec(target={"signal": "data/moan.csv", "channel": "accel"}, multistart=1)
    with pytest.raises(ValueError, match="identify"):
        calibrate(friction_oscillator(), spec, QUIET)
    r = calibrate(friction_oscillator(), spec, QUIET, target_frequency_hz=F_T, target_growth_rate=SIGMA_T)
    assert r.status == "ok"


def test_matrix_model_scale_maps_to_its_own_parameter(shipped):
    from tmd_design.models import matrix_model

    s0 = shipped.solution.free_values["stiffness_scale"]
    # Seed K at unit scale (11:20:10, 45 deg) and the friction stiffness of the calibrated springs model.
    K_s = np.array([[16.0, -5.0], [-5.0, 25.0]])
    K_f = s0 * np.array([[0.0, 25.0], [0.0, 0.0]])
    host = matrix_model(np.eye(2), D_MODAL * np.eye(2), K_s, K_f)
    r = calibrate(host, _spec(structural_damping={"as_modelled": True}), QUIET)
    assert r.status == "ok"
    # Same physics as the shipped problem, so the same (scale, mu).
    assert r.solution.free_values["stiffness_scale"] == pytest.approx(s0, rel=1e-9)
    assert r.solution.free_values["mu"] == pytest.approx(shipped.solution.free_values["mu"], rel=1e-8)
    assert r.solution.window is None  # no ky parameter: no ky drift window
    with pytest.raises(ValueError, match="as_modelled"):
        calibrate(host, _spec(), QUIET)


def test_iteration_limit_is_failed_not_infeasible():
    # Two IPOPT iterations cannot converge from any start, but the target is reachable: the
    # result must not claim infeasibility, and must not produce a model.
    r = calibrate(friction_oscillator(), _spec(max_iterations=2, multistart=3), QUIET)
    assert r.status == "failed" and r.calibrated_nominal is None
    assert "Maximum_Iterations_Exceeded" in r.message
    assert r.best_reachable_growth_rate_per_s > SIGMA_T


def test_results_pickle(shipped):
    r = pickle.loads(pickle.dumps(shipped))
    assert r == shipped and r.kind == "calibration"
    assert r.calibrated_nominal == shipped.calibrated_nominal
    w, w0 = r.solution.window, shipped.solution.window
    assert np.array_equal(w.curve_r, w0.curve_r) and np.array_equal(w.curve_growth_rate_per_s, w0.curve_growth_rate_per_s)
    assert np.array_equal(r.solution.eigenvalues, shipped.solution.eigenvalues)


def test_renderer_summary_markdown_and_figure(shipped, tmp_path):
    s = json.loads(json.dumps(render.summary(shipped), allow_nan=False))
    sol = shipped.solution
    assert s["target"]["growth_rate_per_s"] == SIGMA_T and s["growth_rate_per_s"] == sol.growth_rate_per_s
    assert s["solutions"][0]["solver_status"] == sol.solver_status and s["starts"][0]["solver_status"]
    assert s["window"]["peak_growth_rate_per_s"] == sol.window.peak_growth_rate_per_s
    assert s["parameter_changes"]["kx_N_per_m"]["ratio"] == pytest.approx(sol.free_values["stiffness_scale"], rel=1e-12)
    assert s["best_reachable_growth_rate_per_s"] is None
    md = render.markdown(shipped, Figures(tmp_path / "fig"))
    assert not md.startswith("#") and "## " not in md  # the body only: the heading is the pipeline's
    assert "**Status: ok**" in md and "| growth rate [1/s] (LAPACK) |" in md
    assert (tmp_path / "fig" / "calibration_windows.png").stat().st_size > 10_000
    fig, ax = figure()
    assert render.draw_windows(shipped, ax) is fig


def test_renderer_of_a_failed_calibration(tmp_path):
    r = calibrate(friction_oscillator(), _spec(max_iterations=2, multistart=3), QUIET)
    assert pickle.loads(pickle.dumps(r)) == r
    s = json.loads(json.dumps(render.summary(r), allow_nan=False))
    assert s["status"] == "failed" and s["solutions"] == [] and s["window"] is None and s["solver_status"] is None
    assert s["best_reachable_growth_rate_per_s"] == pytest.approx(r.best_reachable_growth_rate_per_s, rel=1e-12)
    md = render.markdown(r, Figures(tmp_path / "fig"))
    assert "Largest growth rate found" in md and not (tmp_path / "fig").exists()  # no solution: no figure
