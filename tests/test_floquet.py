"""Floquet multipliers (CasADi CVODES monodromy) against an independent scipy computation."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from tmd_design.floquet import FloquetSolver, FloquetStudies, floquet, floquet_map
from tmd_design.models import friction_oscillator
from tmd_design.progress import RunOptions
from tmd_design.report.render import floquet as render
from tmd_design.seed_study.hosts import shipped_host
from tmd_design.stability import spectral_abscissa

LOW_EDGE = shipped_host("seed_tmd_variant")

EDGE = dict(LOW_EDGE)  # contract, issue 10: growth 12.8 1/s at 260 Hz


def _seed_monodromy_scipy() -> np.ndarray:
    """Phi(1 s) of the seed base model, mu = 0.5, ky(t) = 25 + 5 sin(2 pi t), written out by hand."""

    def A(t):
        ky, mu, kx, kc = 25 + 5 * np.sin(2 * np.pi * t), 0.5, 11.0, 10.0
        K = np.array([[kx + kc / 2, -kc / 2 + mu * (ky + kc / 2)], [-kc / 2, ky + kc / 2]])
        return np.block([[np.zeros((2, 2)), np.eye(2)], [-K, np.zeros((2, 2))]])

    sol = solve_ivp(lambda t, y: (A(t) @ y.reshape(4, 4)).ravel(), (0.0, 1.0), np.eye(4).ravel(),
                    method="DOP853", rtol=1e-12, atol=1e-14)
    return sol.y[:, -1].reshape(4, 4)


def test_seed_reference_exponent_against_scipy():
    """Seed case: Floquet exponent by CasADi (Adams, rtol 1e-11) = scipy DOP853 (rtol 1e-12) to 1e-6 1/s.

    Both give 0.138102 1/s (the brief asks for 1e-4); frozen-time mean (0.1847) and max (0.4563)
    are far off, which the test also pins (frozen max = sigma at ky = 20, the closed-form biquadratic).
    """
    res = floquet(friction_oscillator(), "ky_N_per_m", 25.0, 5.0, 1.0, kind="absolute", values={"mu": 0.5})
    ref = float(np.max(np.log(np.abs(np.linalg.eigvals(_seed_monodromy_scipy())))))
    assert abs(res.exponent_per_s - ref) < 1e-6, (res.exponent_per_s, ref)
    assert res.exponent_per_s == pytest.approx(0.138102, abs=1e-4)
    assert not res.stable
    # frozen max at ky = 20: s^2 + 41 s + 437.5 = 0, lambda = sqrt(s), sigma = sqrt((|s| + Re s) / 2)
    s_abs, s_re = math.sqrt(437.5), -41 / 2
    assert res.frozen_max_per_s == pytest.approx(math.sqrt((s_abs + s_re) / 2), rel=1e-3)
    assert res.frozen_mean_per_s > 1.2 * res.exponent_per_s


def test_undamped_multipliers_conserve_volume():
    """Undamped: trace A = 0, so det Phi = 1 (Liouville) and the product of |rho| is 1."""
    res = floquet(friction_oscillator(), "ky_N_per_m", 25.0, 5.0, 1.0, kind="absolute", values={"mu": 0.5})
    assert np.prod(np.abs(res.multipliers)) == pytest.approx(1.0, abs=1e-8)


def test_zero_amplitude_gives_spectral_abscissa():
    """a = 0: time-invariant, Floquet exponent = spectral abscissa (12.8 1/s on the 260 Hz host)."""
    host = friction_oscillator(EDGE)
    sigma = spectral_abscissa(np.array(host.state_function(host.parameter_vector())))
    res = floquet(host, "ky_N_per_m", 1.0, 0.0, 2.0)
    assert res.exponent_per_s == pytest.approx(sigma, rel=1e-6)
    assert sigma == pytest.approx(12.8, rel=1e-6)


def test_factor_and_absolute_agree():
    """kind=factor on ky = 20 with r = 1.25 + 0.25 sin is the absolute ky = 25 + 5 sin."""
    m = friction_oscillator({"mu": 0.5})
    a = floquet(m, "ky_N_per_m", 1.25, 0.25, 1.0, kind="factor")
    b = floquet(m, "ky_N_per_m", 25.0, 5.0, 1.0, kind="absolute")
    assert a.exponent_per_s == pytest.approx(b.exponent_per_s, abs=1e-8)


def test_map_shapes_and_frozen_independent_of_frequency():
    host = friction_oscillator(EDGE)
    fm = floquet_map(host, "ky_N_per_m", 1.0, [0.0, 0.2], [1.0, 4.0], options=RunOptions(quiet=True))
    assert fm.exponent_per_s.shape == (2, 2)
    # frozen-time max over one period, recomputed here: ky = (1 + a sin(2 pi s)) ky_nominal at 256 phases
    i = host.index("ky_N_per_m")
    for j, a in enumerate([0.0, 0.2]):
        P = np.tile(host.parameter_vector(), (256, 1))
        P[:, i] *= 1.0 + a * np.sin(2 * np.pi * np.arange(256) / 256)
        ref = spectral_abscissa(host.state_matrices(P)).max()
        assert np.allclose(fm.frozen_max_per_s[:, j], ref, rtol=1e-12)  # every frequency row
    # a = 0 column: exponent = 12.8 at every frequency
    assert np.allclose(fm.exponent_per_s[:, 0], 12.8, rtol=1e-5)
    s = render.summary(fm)
    assert 0 <= s["frozen_mean_misclassified_fraction"] <= 1


def test_solver_reuse_matches_fresh():
    # A solver reused after another (r0, a, f) gives what a freshly built one gives.
    model = friction_oscillator({"mu": 0.5})
    fresh = FloquetSolver(model, "ky_N_per_m", "absolute").solve(25.0, 5.0, 1.0)
    solver = FloquetSolver(model, "ky_N_per_m", "absolute")
    solver.solve(25.0, 2.0, 3.0)
    assert solver.solve(25.0, 5.0, 1.0).exponent_per_s == pytest.approx(fresh.exponent_per_s, abs=1e-12)


def test_strongly_decaying_monodromy_keeps_its_accuracy():
    # With no drift (a = 0) the Floquet exponent is exactly the spectral abscissa, however long the
    # period: here 5 s of a 1300 Hz system decaying at ~40 1/s, so the monodromy shrinks to e^-200.
    # A single integration from the identity would lose it below the absolute tolerance; the
    # segmented product keeps it (reference: LAPACK eigenvalues of the frozen state matrix).
    from tmd_design.floquet import FloquetSolver
    from tmd_design.models import friction_oscillator
    from tmd_design.stability import spectral_abscissa

    host = friction_oscillator({"kx_N_per_m": 11e5, "ky_N_per_m": 20e5, "kc_N_per_m": 10e5,
                                "dx_N_s_per_m": 80.0, "dy_N_s_per_m": 80.0, "mu": 0.2})
    exact = float(spectral_abscissa(np.array(host.state_function(host.parameter_vector()))))
    r = FloquetSolver(host, "ky_N_per_m", "factor", {}, 1e-9).solve(1.0, 0.0, 0.2)
    assert exact < -30
    assert r.exponent_per_s == pytest.approx(exact, rel=1e-6)


def test_multipliers_below_the_monodromy_resolution_are_not_reported():
    # The seed case (exponent 0.138 1/s, ||Phi|| ~ 1): all four multipliers are resolved and equal
    # scipy's (DOP853, rtol 1e-12) to 1e-6. The shipped brake-moan host without a TMD grows by
    # e^35.5 in one period of r = 1 + 0.3 sin(2 pi t) (Floquet exponent 35.5 1/s): its subdominant
    # pair is rounding of the dominant one (it read 5.3 on one CPU and 12.2 on another, below the
    # resolution of 9e8), so the summary leaves it out and states the resolution instead.
    from tmd_design.seed_study.hosts import shipped_model

    seed = floquet(friction_oscillator(), "ky_N_per_m", 25.0, 5.0, 1.0, kind="absolute", values={"mu": 0.5})
    ref = np.sort(np.abs(np.linalg.eigvals(_seed_monodromy_scipy())))
    assert seed.multiplier_resolution < 1e-6 and seed.resolved_multipliers.size == 4
    np.testing.assert_allclose(np.sort(np.abs(seed.resolved_multipliers)), ref, rtol=1e-6)

    moan = floquet(shipped_model("brake_moan_260hz"), "ky_drift", 1.0, 0.3, 1.0, rtol=1e-9)
    s = render.point_summary(moan)
    assert moan.exponent_per_s == pytest.approx(35.5, abs=0.1)
    assert len(s["multipliers_abs"]) == moan.resolved_multipliers.size < moan.multipliers.size
    assert min(s["multipliers_abs"]) > s["multiplier_resolution_abs"] > 1e8
    assert s["multipliers_abs"][0] == pytest.approx(np.exp(moan.exponent_per_s), rel=1e-9)


def test_ky_drift_resolves_to_the_factor_on_ky():
    """The drift name ky_drift is the factor on the model's drift target (core.Drift), here k_y."""
    m = friction_oscillator({"mu": 0.5})
    a = floquet(m, "ky_drift", 1.25, 0.25, 1.0)
    b = floquet(m, "ky_N_per_m", 1.25, 0.25, 1.0, kind="factor")
    assert a.exponent_per_s == b.exponent_per_s
    assert a.drift == b.drift and a.parameter == "ky_N_per_m" and a.drift.kind == "factor"
    with pytest.raises(ValueError, match="factor"):
        FloquetSolver(m, "ky_drift", "absolute")
    with pytest.raises(KeyError):
        FloquetSolver(m, "bogus_N_per_m")


@pytest.fixture(scope="module")
def studies():
    m = friction_oscillator({"mu": 0.5})
    point = floquet(m, "ky_N_per_m", 25.0, 5.0, 1.0, kind="absolute")
    fmap = floquet_map(m, "ky_N_per_m", 25.0, [0.0, 4.0, 8.0], [0.5, 1.0, 1.5], "absolute",
                       options=RunOptions(quiet=True), label="seed ky")
    return FloquetStudies((("seed_ky", "no_tmd", point, fmap), ("only_point", "no_tmd", point, None)))


def test_results_pickle(studies):
    import pickle

    back = pickle.loads(pickle.dumps(studies))
    _, _, p, m = back.entries[0]
    assert p.exponent_per_s == studies.entries[0][2].exponent_per_s and p.drift == studies.entries[0][2].drift
    assert np.array_equal(m.exponent_per_s, studies.entries[0][3].exponent_per_s)
    assert render.summary(back) == render.summary(studies)


def test_renderer_summary_and_figures(studies, tmp_path):
    from tmd_design.report.figures import Figures

    s = render.summary(studies)
    json.dumps(s, allow_nan=False)
    assert [e["name"] for e in s] == ["seed_ky", "only_point"] and s[1]["map"] is None
    assert s[0]["point"]["floquet_exponent_per_s"] == pytest.approx(0.138102, abs=1e-4)
    assert s[0]["point"]["kind"] == "absolute" and s[0]["map"]["parameter"] == "ky_N_per_m"
    assert np.array(s[0]["map"]["floquet_exponent_per_s"]).shape == (3, 3)
    figures = Figures(tmp_path / "fig")
    md = render.markdown(studies, figures)
    assert figures.names == ["floquet_map_seed_ky.png"]
    assert (tmp_path / "fig" / "floquet_map_seed_ky.png").stat().st_size > 0
    assert "(figures/floquet_map_seed_ky.png)" in md and "### Floquet `seed_ky` (design: no_tmd)" in md
    assert "ky_N_per_m(t) = 25 + 5 sin(2 pi 1 t)" in md
    assert render.draw_map(studies.entries[0][3]).axes
