"""Band eigenvalues tracked through the host's receptance: the same band as LAPACK's, exact
derivatives, LAPACK wherever tracking is unsafe, and a designer whose answer does not change."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import krenk_problem

from tmd_design.design import band as band_module
from tmd_design.design import design_tmd
from tmd_design.design.eigen_band import Band, band
from tmd_design.design.receptance import BandTracker, PoleCache, host_poles
from tmd_design.design.setup import setup
from tmd_design.models import matrix_model
from tmd_design.progress import RunOptions
from tmd_design.spec.design import DesignSpec

QUIET = RunOptions(quiet=True)


def chain_host(n: int = 8):
    """n unit masses in a chain (260-340 Hz), 1 % damping, and one friction entry K_f = e_p e_q^T
    coupling the two closest modes with the flutter-prone sign (the scaling benchmark's host,
    smaller): at mu = 0.3 those two modes flutter, about +10 1/s. Returns (host, flutter mode's
    frequency [Hz], the DOF where that mode is largest)."""
    w0 = 2 * np.pi * 260.0
    K = np.diag(w0**2 * (1.0 + 0.3 * np.arange(n) / (n - 1)))
    for i in range(n - 1):
        K[np.ix_([i, i + 1], [i, i + 1])] += 0.5 * w0**2 * np.array([[1.0, -1.0], [-1.0, 1.0]])
    lam, Phi = np.linalg.eigh(K)
    a = int(np.argmin(np.diff(lam)))
    C = np.outer(Phi[:, a], Phi[:, a + 1]) * np.outer(Phi[:, a + 1], Phi[:, a])
    np.fill_diagonal(C, 0.0)
    p, q = np.unravel_index(np.argmin(C), C.shape)
    Kf = np.zeros((n, n))
    Kf[p, q] = w0**2
    host = matrix_model(np.eye(n), 2 * 0.01 * w0 * np.eye(n), K, Kf, 0.3)
    _, D, Kt = host.evaluate()
    ev, V = np.linalg.eig(np.block([[np.zeros((n, n)), np.eye(n)], [-Kt, -D]]))
    i = int(np.argmax(ev.real))
    return host, abs(ev[i].imag) / (2 * np.pi), int(np.argmax(np.abs(V[:n, i])))


def chain_setup(n_tmd: int, formulation: str = "band"):
    host, f_hz, dof = chain_host()
    dofs = [dof, (dof + 3) % 8, (dof + 5) % 8][:n_tmd]
    tmds = [{"name": f"t{i + 1}", "dof": f"q{d + 1}"} for i, d in enumerate(dofs)]
    spec = DesignSpec(reference_frequency_hz=f_hz, tmds=tmds, baselines={"enabled": False},
                      solver={"formulation": formulation},
                      uncertain=[{"parameter": "stiffness_scale", "range": [0.9, 1.1], "samples": 7}])
    return host, spec, setup(host, spec)


def _walk(s, steps: int = 6, size: float = 0.02, seed: int = 3):
    """Designs along a random walk from the box centre, steps of ``size`` x the box width."""
    rng = np.random.default_rng(seed)
    x = s.space.center()
    out = [x]
    for _ in range(steps):
        x = s.space.clip(x + size * (rng.random(x.size) - 0.5) * (s.space.upper - s.space.lower))
        out.append(x)
    return out


@pytest.mark.parametrize("n_tmd", [1, 3])
def test_the_tracked_band_is_lapacks_band_along_a_design_path(n_tmd):
    # Reference: the band from the coupled state matrix's LAPACK eigendecomposition, left and right
    # vectors (eigen_band.band). Newton on det X = 0 converges to 1e-13 relative: eigenvalues agree
    # to 1e-11 x omega_ref, derivatives to 1e-8 of their largest.
    _, _, s = chain_setup(n_tmd)
    size = s.problem.band_size
    tracker = BandTracker(s.ev, s.scenarios, size, 2e-3)
    w = s.space.omega_ref_rad_per_s
    for x in _walk(s):
        got, ref = tracker.band(x), band(s.ev, x, s.scenarios, size)
        np.testing.assert_allclose(got.eigenvalues, ref.eigenvalues, rtol=0, atol=1e-11 * w)
        np.testing.assert_allclose(got.derivatives, ref.derivatives, rtol=0, atol=1e-8 * np.abs(ref.derivatives).max())
    # the first call seeds every scenario by LAPACK; after it, steps of 2 % of the box are followed
    # by Newton in (nearly) every scenario (3 TMDs: 1 of 714 fell back, measured)
    after_seed = tracker.lapack_scenarios - len(s.scenarios)
    assert 0 <= after_seed <= 0.01 * 6 * len(s.scenarios)


def test_spectra_the_caller_computed_seed_the_tracker_without_a_second_lapack_pass():
    # The active-set loop has every scenario's LAPACK eigenvalues at the start design already; the
    # tracker seeded with them (at that design up to a unit-box round trip) gives the same band
    # (reference: LAPACK's band, 1e-11 x omega_ref) and solves no eigenproblem of its own.
    _, _, s = chain_setup(1)
    size, w = s.problem.band_size, s.space.omega_ref_rad_per_s
    x = s.space.center()
    spectra = (x, s.ev.spectra(x, s.scenarios))
    np.testing.assert_array_equal(spectra[1].real.max(axis=1), s.ev.growth(x, s.scenarios)[0])
    tracker = BandTracker(s.ev, s.scenarios, size, 2e-3, spectra=spectra)
    x_round_trip = s.problem.from_unit(s.problem.to_unit(x))
    got, ref = tracker.band(x_round_trip), band(s.ev, x_round_trip, s.scenarios, size)
    np.testing.assert_allclose(got.eigenvalues, ref.eigenvalues, rtol=0, atol=1e-11 * w)
    assert tracker.lapack_scenarios == 0
    # spectra of another design are not used
    far = BandTracker(s.ev, s.scenarios, size, 2e-3, spectra=(s.space.lower, spectra[1]))
    np.testing.assert_allclose(far.band(x).eigenvalues, band(s.ev, x, s.scenarios, size).eigenvalues,
                               rtol=0, atol=1e-11 * w)
    assert far.lapack_scenarios == len(s.scenarios)


def test_the_receptance_residues_rebuild_the_hosts_dynamic_compliance():
    # G(l) = sum_k R_k / (l - lam_k) against a direct solve of (M l^2 + D l + K) at the TMD DOFs,
    # at a point off the poles (1e-10 relative).
    _, _, s = chain_setup(3)
    hp = host_poles(s.ev, s.scenarios)
    l = 1j * 1.7e3 + 20.0
    G = np.einsum("sp,spab->sab", 1.0 / (l - hp.poles), hp.residues)
    M, D, K = s.scenarios.host_stacks(s.host)
    J = list(s.ev._host_dof)
    direct = np.linalg.inv(M * l**2 + D * l + K)[:, J][:, :, J]
    np.testing.assert_allclose(G, direct, rtol=1e-10, atol=0)


def test_a_pole_cache_decomposes_each_host_once_and_keeps_the_scenario_order():
    _, _, s = chain_setup(1)
    cache = PoleCache(s.ev)
    whole = cache.poles(s.scenarios)
    rows = np.array([9, 2, 30, 2])
    part = cache.poles(s.scenarios.subset(rows))
    np.testing.assert_array_equal(part.poles, whole.poles[rows])
    # 7 drift samples x tolerance corners share 7 hosts
    assert len(cache._rows) == 7


def test_a_large_step_or_a_coalescence_falls_back_to_lapack_and_stays_exact():
    # The undamped 1-DOF host with a TMD at the exceptional point (Krenk's optimum, see
    # test_band.py): the two band eigenvalues coalesce, where tracking cannot tell them apart. The
    # tracker must hand that scenario to LAPACK and still return LAPACK's band, to the accuracy a
    # defective pair has (sqrt(machine eps) relative, see NOTES.md: LAPACK splits the double pair by
    # 4e-7 of |lambda| here).
    w0, mu = 2 * np.pi * 10.0, 0.05
    s = setup(*krenk_problem(w0, mu))
    tracker = BandTracker(s.ev, s.scenarios, 2, 2e-3)
    tracker.band(np.array([mu, 0.9, 0.1]))
    seeded = tracker.lapack_scenarios
    at_ep = np.array([mu, 1 / (1 + mu), np.sqrt(mu / (1 + mu))])
    got, ref = tracker.band(at_ep), band(s.ev, at_ep, s.scenarios, 2)
    assert tracker.lapack_scenarios > seeded
    np.testing.assert_allclose(got.eigenvalues, ref.eigenvalues, rtol=0, atol=2e-8 * w0)


def test_a_trackers_subset_follows_its_scenarios_as_the_whole_tracker_would():
    # The active set's next round takes its scenarios' roots from the tracker that checked every
    # scenario. Reference: LAPACK's band on those scenarios (1e-11 x omega_ref) along a design path;
    # the subset never re-seeds by LAPACK, and the whole tracker stays where it was.
    _, _, s = chain_setup(1)
    size, w = s.problem.band_size, s.space.omega_ref_rad_per_s
    path = _walk(s)
    whole = BandTracker(s.ev, s.scenarios, size, 2e-3)
    whole.band(path[0])
    rows = np.array([1, 4, 6, 20])
    part = whole.subset(rows)
    for x in path[1:]:
        got, ref = part.band(x), band(s.ev, x, s.scenarios.subset(rows), size)
        np.testing.assert_allclose(got.eigenvalues, ref.eigenvalues, rtol=0, atol=1e-11 * w)
    assert part.lapack_scenarios == 0
    np.testing.assert_array_equal(whole.x, path[0])


def test_tracked_intermediate_checks_save_lapack_passes_and_keep_the_answer(monkeypatch):
    # From 2 % of the box off the optimum, a first subset of 8 scenarios grows over the rounds.
    # Checking the rounds in between by the tracker instead of LAPACK must not change the answer
    # (worst case to 1e-7 1/s, design to 1e-5 of the box: the rounds' seeds differ by rounding),
    # the eigenvalues returned must still be LAPACK's at the answer, and fewer scenarios go through
    # LAPACK, counting the tracker's own re-seeds (measured: 70 against 105, none re-seeded).
    _, _, s = chain_setup(1)
    optimum = s.problem.solve_band(s.scenarios, "min_max_growth", s.space.center()).x
    x0 = s.space.clip(optimum + 0.02 * (s.space.upper - s.space.lower) * np.array([1.0, -1.0, 1.0]))
    monkeypatch.setattr(band_module, "ACTIVE_MAX_FIRST", 1)
    evaluator = type(s.ev)
    spectra, tracked_band, passes = evaluator.spectra, BandTracker.band, []

    def counted(self, x, scen):
        passes.append(len(scen))
        return spectra(self, x, scen)

    def reseeds_counted(self, x):
        before = self.lapack_scenarios
        out = tracked_band(self, x)
        passes.append(self.lapack_scenarios - before)
        return out

    monkeypatch.setattr(evaluator, "spectra", counted)
    monkeypatch.setattr(BandTracker, "band", reseeds_counted)
    out = {}
    for name, threshold in (("lapack", 10**9), ("tracked", 0)):
        monkeypatch.setattr(band_module, "FOLLOW_MIN_STATE_SIZE", threshold)
        passes.clear()
        sol, lam = s.problem._solve_active(s.scenarios, "min_max_growth", x0, 0.0, None)
        out[name] = sol, lam, sum(passes)
    (a, _, lapack_a), (b, lam_b, lapack_b) = out["lapack"], out["tracked"]
    assert lapack_a > 2 * len(s.scenarios), "one round only: the test does not exercise the checks"
    assert lapack_b < lapack_a
    np.testing.assert_array_equal(lam_b, spectra(s.ev, b.x, s.scenarios))
    worst = [s.ev.growth(x, s.scenarios)[0].max() for x in (a.x, b.x)]
    assert worst[1] == pytest.approx(worst[0], abs=1e-7)
    assert np.max(np.abs(a.x - b.x) / (s.space.upper - s.space.lower)) < 1e-5


def test_a_follower_that_loses_its_scenarios_gives_way_to_lapack(monkeypatch):
    # From the box centre the first round's answer is too far for the tracker to follow most
    # scenarios (it re-seeds them by LAPACK): from then on the rounds are checked by LAPACK passes
    # alone, and the answer is the one every check by LAPACK gives (1e-7 1/s).
    _, _, s = chain_setup(1)
    monkeypatch.setattr(band_module, "ACTIVE_MAX_FIRST", 1)
    made, follower = [], band_module.BandProblem._follower

    def spy(self, *args):
        made.append(follower(self, *args))
        return made[-1]

    monkeypatch.setattr(band_module.BandProblem, "_follower", spy)
    answers = {}
    for name, threshold in (("lapack", 10**9), ("tracked", 0)):
        monkeypatch.setattr(band_module, "FOLLOW_MIN_STATE_SIZE", threshold)
        made.clear()
        answers[name] = s.problem._solve_active(s.scenarios, "min_max_growth", s.space.center(), 0.0, None)[0]
    assert len(made) == 1 and made[0] is not None and made[0].lapack_scenarios > len(s.scenarios) // 2
    worst = [s.ev.growth(answers[k].x, s.scenarios)[0].max() for k in ("lapack", "tracked")]
    assert worst[1] == pytest.approx(worst[0], abs=1e-7)


def test_an_eigenvalue_the_tracker_missed_is_caught_by_lapack_and_solved_again(monkeypatch):
    # Make the tracker blind to the top eigenvalue on its first use (it reports the second as the
    # first): the band solve then believes a bound that LAPACK violates at its answer. The active
    # set loop must see that, solve again (re-seeded by LAPACK), and end feasible on every scenario.
    _, _, s = chain_setup(1)
    real_band = BandTracker.band
    calls = {"blind": 0}

    def blind(self, x):
        b = real_band(self, x)
        if not hasattr(blind, "done"):
            calls["blind"] += 1
            lam = b.eigenvalues.copy()
            lam[:, 0] = lam[:, 1]
            return Band(lam, b.derivatives, b.partner)
        return b

    monkeypatch.setattr(BandTracker, "band", blind)
    real_solve = band_module.BandProblem.solve_band

    def once(self, *args, **kwargs):
        sol = real_solve(self, *args, **kwargs)
        blind.done = True
        return sol

    monkeypatch.setattr(band_module.BandProblem, "solve_band", once)
    sol = s.problem.solve_active(s.scenarios, "min_max_growth", s.space.center())
    growth = s.ev.growth(sol.x, s.scenarios)[0]
    assert calls["blind"] > 0
    assert growth.max() <= sol.growth_bound_per_s + 1e-6


def test_tracking_does_not_change_the_designers_answer(monkeypatch):
    # Same 8-DOF problem with tracked and with LAPACK bands: the same verified worst case (1e-6 1/s:
    # both solves stop at IPOPT's tolerance on the same NLP) and design (1e-4 of the box).
    import sys

    host, spec, s = chain_setup(1)
    assert s.problem.tracking
    tracked = design_tmd(host, spec, QUIET)
    setup_module = sys.modules["tmd_design.design.setup"]

    class LapackBand(setup_module.BandProblem):
        def __init__(self, *a, **k):
            super().__init__(*a, **{**k, "tracking": False})

    monkeypatch.setattr(setup_module, "BandProblem", LapackBand)
    plain = design_tmd(host, spec, QUIET)
    assert tracked.verified and plain.verified
    assert tracked.worst_case_growth_rate == pytest.approx(plain.worst_case_growth_rate, abs=1e-6)
    width = s.space.upper - s.space.lower
    assert np.max(np.abs(tracked.x - plain.x) / width) < 1e-4


def test_a_host_mode_with_a_node_at_the_tmd_joins_the_band_unchanged():
    # Three equal masses in a symmetric chain: the antisymmetric mode (1, 0, -1) has a node at the
    # middle mass, where the TMD sits and where most of the damping acts, so it is the least damped
    # mode and no TMD can touch it: an eigenvalue of every design (derivative 0), not a root of the
    # receptance equation. It must be in the tracked band as LAPACK has it.
    w0 = 2 * np.pi * 100.0
    K = w0**2 * np.array([[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 2.0]])
    D = 2 * 0.002 * w0 * np.eye(3) + np.diag([0.0, 0.1 * w0, 0.0])
    host = matrix_model(np.eye(3), D, K, np.zeros((3, 3)))
    spec = DesignSpec(reference_frequency_hz=100 * np.sqrt(2.0), tmds=[{"name": "t", "dof": "q2"}],
                      baselines={"enabled": False}, solver={"formulation": "band"},
                      uncertain=[{"parameter": "stiffness_scale", "range": [0.9, 1.1], "samples": 3}])
    s = setup(host, spec)
    hp = host_poles(s.ev, s.scenarios)
    assert np.all(hp.decoupled.sum(axis=1) == 2)  # the antisymmetric pair, in every scenario
    # closed form: K's antisymmetric eigenvalue is 2 w0^2 r; 0.2 % damping shifts it by 2e-6
    antisymmetric = hp.poles[hp.decoupled & (hp.poles.imag > 0)]
    np.testing.assert_allclose(np.abs(antisymmetric.imag), w0 * np.sqrt(2 * s.scenarios.uncertain[:, 0]), rtol=1e-4)
    tracker = BandTracker(s.ev, s.scenarios, 2, 2e-3)
    for x in _walk(s, steps=3):
        got, ref = tracker.band(x), band(s.ev, x, s.scenarios, 2)
        np.testing.assert_allclose(got.eigenvalues, ref.eigenvalues, rtol=0, atol=1e-11 * w0)
        np.testing.assert_allclose(got.derivatives, ref.derivatives, rtol=0, atol=1e-8 * np.abs(ref.derivatives).max())
    # it is the spectral abscissa, and with mass-proportional damping its real part is -c / 2m =
    # -0.002 w0 whatever the drift (closed form)
    np.testing.assert_allclose(got.eigenvalues[:, 0].real, -0.002 * w0, rtol=1e-9)


def test_a_host_at_its_own_coalescence_is_left_to_lapack():
    # K = w0^2 [[1, 1], [0, 1]] (unit masses, a small damping) is a Jordan block: the host's two
    # modes coincide and are defective, its eigenvectors are (numerically) dependent and the pole
    # sum cannot be trusted. The tracker must mark it and give LAPACK's band, values and derivatives.
    w0 = 2 * np.pi * 50.0
    host = matrix_model(np.eye(2), 0.01 * w0 * np.eye(2), w0**2 * np.array([[1.0, 1.0], [0.0, 1.0]]),
                        np.zeros((2, 2)))
    spec = DesignSpec(reference_frequency_hz=50.0, tmds=[{"name": "t", "dof": "q1"}], baselines={"enabled": False},
                      uncertain=[{"parameter": "stiffness_scale", "range": [0.9, 1.1], "samples": 3}])
    s = setup(host, spec)
    assert not host_poles(s.ev, s.scenarios).reliable.any()
    tracker = BandTracker(s.ev, s.scenarios, 3, 2e-3)
    for x in _walk(s, steps=2):
        got, ref = tracker.band(x), band(s.ev, x, s.scenarios, 3)
        np.testing.assert_array_equal(got.eigenvalues, ref.eigenvalues)
        np.testing.assert_array_equal(got.derivatives, ref.derivatives)


@pytest.mark.parametrize("n_tmd", [1, 2, 3, 4])
def test_newtons_determinant_and_slope_are_the_adjugate_forms(n_tmd):
    # Reference: det X and tr(adj X X') from the adjugate path (_pencil, Jacobi's formula), on
    # random poles, residues and TMD values; the entry-wise forms agree to rounding (1e-14).
    from tmd_design.design.receptance import HostPoles, _newton_terms, _pencil

    rng = np.random.default_rng(n_tmd)
    S, K, P = 5, 7, 12
    hp = HostPoles(rng.standard_normal((S, P)) + 1j * rng.standard_normal((S, P)),
                   rng.standard_normal((S, P, n_tmd, n_tmd)) + 1j * rng.standard_normal((S, P, n_tmd, n_tmd)),
                   np.ones(S, dtype=bool))
    lam = rng.standard_normal((S, K)) + 1j * rng.standard_normal((S, K))
    m, k, c = (rng.random((S, n_tmd)) + 0.5 for _ in range(3))
    _, _, det, slope = _pencil(hp, lam, m, k, c)
    got_det, got_slope = _newton_terms(hp, lam, m, k, c)
    np.testing.assert_allclose(got_det, det, rtol=0, atol=1e-14 * np.abs(det).max())
    np.testing.assert_allclose(got_slope, slope, rtol=0, atol=1e-14 * np.abs(slope).max())
