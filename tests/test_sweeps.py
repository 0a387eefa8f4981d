"""Critical values located numerically against closed forms derived by hand."""

import numpy as np
import pytest

from tmd_design.report.render import sweep as render
from tmd_design.spec.studies import MapSpec, SweepSpec
from tmd_design.studies.closed_form import critical_friction
from tmd_design.studies.map2d import run_map
from tmd_design.studies.sweep import run_sweep

# Seed base model at 45 deg: K11 = kx + k/2 = 16, K22 = ky + k/2 = 25, K12_0 = K21 = -k/2 = -5,
# normal stiffness ky + k/2 = 25 (springs model).


def sweep(space, **kw):
    kw.setdefault("points", 101)
    return run_sweep(space, SweepSpec(kind="sweep", name="t", **kw))


def test_undamped_critical_friction_is_the_discriminant_root(seed_space):
    # (K11 - K22)^2 + 4 K21 (K12_0 + mu N) = 0  ->  mu = (81 + 100) / 500 = 0.362 (seed: 0.3620).
    r = sweep(seed_space, parameter="mu", range=(0.0, 0.6))
    assert r.critical_values == pytest.approx([181 / 500], rel=1e-9)
    assert r.unstable_intervals[0][1] == 0.6
    assert critical_friction(1.0, 16.0, 25.0, -5.0, -5.0, 25.0) == pytest.approx(0.362, rel=1e-15)


def test_ky_instability_window_at_mu_half(seed_space):
    # Discriminant in ky at mu = 0.5: ky^2 - 32 ky + 171 = 0 -> ky = 16 -+ sqrt(85).
    r = sweep(seed_space, parameter="ky_N_per_m", range=(0.0, 30.0), points=301, set={"mu": 0.5})
    np.testing.assert_allclose(r.critical_values, [16 - np.sqrt(85), 16 + np.sqrt(85)], rtol=1e-9)
    assert len(r.unstable_intervals) == 1
    # The closed-form column agrees with the numerical one.
    np.testing.assert_allclose(r.main.closed_form["critical_values"], r.critical_values, rtol=1e-9)


@pytest.mark.parametrize("dx, dy", [(0.7, 0.7), (0.5, 1.0), (0.05, 1.0)])
def test_damped_critical_friction_is_the_hurwitz_root(seed_space, dx, dy):
    # H3 = a1 a2 a3 - a3^2 - a1^2 a4 = 0, explicit in mu (closed_form.critical_friction).
    expected = critical_friction(1.0, 16.0, 25.0, -5.0, -5.0, 25.0, dx, dy)
    r = sweep(seed_space, parameter="mu", range=(0.0, 0.9), set={"dx_N_s_per_m": dx, "dy_N_s_per_m": dy})
    assert r.critical_values == pytest.approx([expected], rel=1e-9)


def test_symmetric_damping_raises_the_critical_friction_to_0_44236(seed_space):
    # Equal damping d shifts every eigenvalue by -d/2 (D = d I); H3 = 0 gives mu = 0.44236 exactly,
    # where the seed reads "approximately 0.4" off its plot.
    r = sweep(seed_space, parameter="mu", range=(0.0, 0.6), set={"dx_N_s_per_m": 0.7, "dy_N_s_per_m": 0.7})
    assert r.critical_values == pytest.approx([0.44236], rel=1e-9)
    # Frequencies still merge at the undamped critical friction 0.362.
    assert r.main.coalescence["merge"] == pytest.approx([0.362], rel=1e-6)


def test_closest_approach_of_a_coalescence_is_the_first_point_past_the_merge(seed_space):
    # Past mu = 0.362 the undamped pair is a flutter pair with equal frequencies: the gap is zero
    # up to rounding over the whole unstable interval, so the closest approach is the first grid
    # point past the merge (0.36 + 0.006 on 101 points over [0, 0.6]), not wherever LAPACK's
    # rounding happened to make the gap smallest (which moved it by tens of cells between CPUs).
    r = sweep(seed_space, parameter="mu", range=(0.0, 0.6))
    co = r.main.coalescence
    assert co["merge"] == pytest.approx([0.362], rel=1e-6)
    assert co["closest_approach_at"] == pytest.approx(0.366, abs=1e-12)
    assert co["closest_gap_rad_per_s"] <= co["gap_tolerance_rad_per_s"]


def test_strongly_asymmetric_damping_lowers_the_critical_friction(seed_space):
    # Damping-induced destabilisation (Ziegler's paradox): with dx << dy the damped system loses
    # stability below the undamped mu_crit = 0.362; the Hurwitz formula says by how much.
    expected = critical_friction(1.0, 16.0, 25.0, -5.0, -5.0, 25.0, 0.01, 1.0)
    assert expected < 0.362
    r = sweep(seed_space, parameter="mu", range=(0.0, 0.6), set={"dx_N_s_per_m": 0.01, "dy_N_s_per_m": 1.0})
    assert r.critical_values == pytest.approx([expected], rel=1e-9)


def test_stable_sweep_reports_no_critical_values(seed_space):
    r = sweep(seed_space, parameter="mu", range=(0.0, 0.3))
    assert r.critical_values == () and r.unstable_intervals == ()
    assert render.summary(r)["max_growth_rate_per_s"] <= r.main.tolerance


def test_summary_carries_the_documented_keys(seed_space):
    s = render.summary(sweep(seed_space, parameter="mu", range=(0.0, 0.6)))
    for key in ("name", "kind", "parameter", "critical_values", "unstable_intervals"):
        assert key in s


def test_map_stable_fraction_matches_the_exact_boundary(seed_space):
    # Undamped, mu in [0, 0.6] x ky in [0, 30]: a grid point is unstable iff the discriminant
    # (16 - ky - 5)^2 + 4 (-5)(-5 + mu (ky + 5)) < 0.
    spec = MapSpec(kind="map", name="m", x={"parameter": "mu", "range": (0, 0.6), "points": 61},
                   y={"parameter": "ky_N_per_m", "range": (0, 30), "points": 61})
    r = run_map(seed_space, spec)
    MU, KY = np.meshgrid(r.x, r.y)
    disc = (11 - KY) ** 2 + 100 - 20 * MU * (KY + 5)
    far = np.abs(disc) > 1e-6  # points on the boundary itself are numerically undecidable
    unstable = r.spectral_abscissa > r.tolerance
    assert np.array_equal(unstable[far], (disc < 0)[far])


def test_sweep_and_map_results_pickle_and_render(seed_space, tmp_path):
    # Results are plain data (no CasADi objects); the renderers draw from them alone.
    import json
    import pickle

    from tmd_design.report.figures import Figures
    from tmd_design.report.render import map2d

    r = pickle.loads(pickle.dumps(sweep(seed_space, parameter="mu", range=(0.0, 0.6))))
    m = pickle.loads(pickle.dumps(run_map(seed_space, MapSpec(
        kind="map", name="m", x={"parameter": "mu", "range": (0, 0.6), "points": 11},
        y={"parameter": "ky_N_per_m", "range": (0, 30), "points": 11}))))
    figs = Figures(tmp_path)
    text = render.markdown(r, figs) + map2d.markdown(m, figs)
    assert (tmp_path / "t_root_locus.png").exists() and (tmp_path / "m_map.png").exists()
    assert "(figures/t_root_locus.png)" in text and "(figures/m_map.png)" in text
    s = json.loads(json.dumps(render.summary(r), allow_nan=False))
    assert s["critical_values"] == pytest.approx([0.362], rel=1e-9)  # 181/500, the discriminant root
    assert map2d.summary(m)["stable_fraction"] == m.stable_fraction


def test_the_mode_that_turns_unstable_is_reported_at_its_coalescence_frequency(seed_space):
    # At the undamped coalescence det(K - w^2 M) has a double root: w^2 = (K11 + K22) / (2 m)
    # = (16 + 25) / 2 = 20.5 rad^2/s^2 (friction only changes K12), so f = sqrt(20.5) / (2 pi) Hz.
    # The eigenvalue there is defective, so its frequency is good to about sqrt(eps) only.
    r = sweep(seed_space, parameter="mu", range=(0.0, 0.6))
    assert r.main.critical_frequencies_hz == pytest.approx([np.sqrt(20.5) / (2 * np.pi)], rel=1e-6)
    s = render.summary(r)
    assert s["critical_frequencies_hz"] == list(r.main.critical_frequencies_hz)


def test_the_coalescence_text_states_its_threshold_and_closest_approach(seed_space):
    # Below mu_crit the two frequencies approach but stay apart: w^2 = 20.5 -+ sqrt(4.5^2 + 5 (5 - 25 mu))
    # at mu = 0.3 gives a gap well above the 1.5e-5 x spectral-radius threshold (about 8e-5 rad/s).
    r = sweep(seed_space, parameter="mu", range=(0.0, 0.3))
    co = r.main.coalescence
    assert co["merge"] == [] and co["split"] == []
    w2 = 20.5 + np.array([-1, 1]) * np.sqrt(4.5 ** 2 + 5 * (5 - 25 * 0.3))
    assert co["closest_gap_rad_per_s"] == pytest.approx(np.diff(np.sqrt(w2))[0], rel=1e-9)
    # the threshold scales with the spectral radius over the sweep: the upper frequency at mu = 0
    radius = np.sqrt(20.5 + np.sqrt(4.5 ** 2 + 25))
    assert co["gap_tolerance_rad_per_s"] == pytest.approx(1e3 * np.sqrt(np.finfo(float).eps) * radius, rel=1e-9)
    text = render._coalescence_text(co, "mu")
    assert "never come within" in text and f"{co['closest_gap_rad_per_s']:.4g} rad/s at mu = 0.3" in text
