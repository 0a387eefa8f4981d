"""Time-domain integration (CasADi CVODES) against closed forms and independent integrators."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from tmd_design.core import TMD, tmd_si
from tmd_design.models import friction_oscillator, with_tmds
from tmd_design.report.render import time_domain as render
from tmd_design.seed_study.hosts import shipped_host
from tmd_design.stability import spectral_abscissa
from tmd_design.timedomain import (
    IntegratorOptions,
    ParameterVariation,
    Scenario,
    analyse,
    crossing_time,
    envelope,
    simulate,
)

HIGH_EDGE = shipped_host("brake_moan_260hz")
LOW_EDGE = shipped_host("seed_tmd_variant")

# Calibrated brake-moan host (contract: fsolve calibration, dominant eigenvalue 12.8 + i 2 pi 260).
CALIBRATED = dict(HIGH_EDGE)

# Low-k_y-edge variant (contract, issue 10): growth 12.8 1/s at 260 Hz; a 260 Hz TMD stabilises it.
EDGE = dict(LOW_EDGE)


def _A(model, values=None):
    return np.array(model.state_function(model.parameter_vector(values)))


def _expm_reference(A, z0, t):
    """expm(A t_k) z0 on a uniform grid, by the exact one-step propagator (rounding error ~ k eps)."""
    step = expm(A * (t[1] - t[0]))
    out = np.empty((len(t), len(z0)))
    out[0] = z0
    for k in range(1, len(t)):
        out[k] = step @ out[k - 1]
    return out


@pytest.mark.parametrize("case", ["seed_mu_0.4", "calibrated_with_tmd"])
def test_matches_matrix_exponential(case):
    """Time-invariant system: z(t) = expm(A t) z0 (closed form); rel. error < 1e-6."""
    if case == "seed_mu_0.4":
        model, dur = friction_oscillator({"mu": 0.4}), 20.0
    else:
        host = friction_oscillator(EDGE)
        m, k, d = tmd_si(0.05, 1.0, 0.10, 1.0, 2 * math.pi * 260)
        model, dur = with_tmds(host, [TMD("tmd1", "y", m, k, d, 1.0, 260.0)]), 0.5
    sc = Scenario("lti", dur, initial_displacement_m={"x": 1e-3, "y": -2e-4})
    tr, _, _ = simulate(model, sc, IntegratorOptions())
    assert tr.completed and not tr.diverged
    n = model.n_dof
    z0 = np.r_[tr.q[0], tr.v[0]]
    ref = _expm_reference(_A(model), z0, tr.t_s)
    got = np.c_[tr.q, tr.v]
    # velocities compared in the same scaled units the solver uses (v / omega_ref)
    scale = np.r_[np.ones(n), np.full(n, 1 / tr.reference_omega_rad_per_s)]
    err = np.abs((got - ref) * scale).max() / np.abs(ref * scale).max()
    assert err < 1e-6, err


@pytest.mark.parametrize("values,duration", [({"mu": 0.4}, 80.0), (CALIBRATED, 1.0)])
def test_envelope_growth_rate_matches_eigenvalue(values, duration):
    """Fitted envelope growth (second half, generic initial state) = max Re(lambda) within 1 %."""
    model = friction_oscillator(values)
    sigma = spectral_abscissa(_A(model))
    sc = Scenario("g", duration, initial_displacement_m={"x": 1e-3})
    tr, ta, sig = simulate(model, sc, IntegratorOptions(divergence_factor=1e12))
    r = analyse("g", "host", tr, ta, sig)
    rates = r.envelope.finite_window_rates_per_s
    late = float(np.mean(rates[len(rates) // 2:]))
    assert abs(late / sigma - 1) < 0.01, (late, sigma)


def test_pure_mode_growth_rate_exact():
    """Initial state = Re(eigenvector): a single mode, so the peak fit gives sigma to 1e-4 relative."""
    model = friction_oscillator({"mu": 0.5})
    ev, V = np.linalg.eig(_A(model))
    i = int(np.argmax(ev.real))
    z0 = np.real(V[:, i] / V[0, i]) * 1e-3
    sc = Scenario("mode", 40.0, initial_displacement_m={"x": z0[0], "y": z0[1]},
                  initial_velocity_m_per_s={"x": z0[2], "y": z0[3]})
    tr, ta, sig = simulate(model, sc)
    r = analyse("mode", "host", tr, ta, sig)
    assert abs(r.envelope.growth_rate_per_s / ev[i].real - 1) < 1e-4


def test_critical_friction_grows_linearly():
    """mu = 181/500: double defective eigenvalue (Jordan block), amplitude ~ t, not exp(sigma t).

    Linear growth gives envelope(2T)/envelope(T) -> 2 for every T; an exponential with any rate
    would give e^{sigma T}, a ratio that changes with T.
    """
    model = friction_oscillator({"mu": 181 / 500})
    sc = Scenario("crit", 400.0, initial_displacement_m={"x": 1e-3})
    tr, _, _ = simulate(model, sc)
    assert not tr.diverged
    env = envelope(tr.t_s, np.abs(tr.dof("x")))
    ratios = [env.at(2 * T) / env.at(T) for T in (50.0, 100.0, 200.0)]
    for q in ratios:
        assert abs(q - 2.0) < 0.02, ratios
    # amplitude / t roughly constant over the second half
    late = env.peak_t_s > 200
    slope = env.peak_amplitude[late] / env.peak_t_s[late]
    assert slope.std() / slope.mean() < 0.02


def test_divergence_detected_and_stopped_without_overflow():
    """Calibrated host (sigma = 12.8 1/s): stops at 1e6 x initial, time from the closed form."""
    model = friction_oscillator(CALIBRATED)
    sc = Scenario("div", 20.0, initial_displacement_m={"x": 1e-3})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tr, _, _ = simulate(model, sc, IntegratorOptions(divergence_factor=1e6))
    assert tr.diverged and not tr.completed
    assert tr.t_s[-1] < 2.0  # stopped soon after crossing, not integrated to 20 s
    # reference crossing from the matrix exponential on a fine grid, same scaled norm
    A, w = _A(model), tr.reference_omega_rad_per_s
    t = np.linspace(0.9, 1.3, 4001)
    z0 = np.r_[tr.q[0], tr.v[0]]
    S = np.r_[1, 1, 1 / w, 1 / w]
    Phi0 = expm(A * 0.9)
    dA = expm(A * (t[1] - t[0]))
    zs, z = [], Phi0 @ z0
    for _ in t:
        zs.append(np.linalg.norm(z * S))
        z = dA @ z
    t_ref = crossing_time(t, np.array(zs), 1e6 * np.linalg.norm(z0 * S))
    dt = tr.t_s[1] - tr.t_s[0]
    assert abs(tr.divergence_time_s - t_ref) < dt
    assert np.all(np.isfinite(tr.q))


def test_fast_divergence_chunks_never_overflow():
    """A violently unstable system over a long horizon: the run stops, values stay finite."""
    model = friction_oscillator({"mu": 5.0})
    sc = Scenario("fast", 1e3, initial_displacement_m={"x": 1.0})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tr, _, _ = simulate(model, sc, IntegratorOptions(divergence_factor=1e6, samples_per_period=10))
    assert tr.diverged
    assert np.all(np.isfinite(tr.amplitude)) and tr.amplitude.max() < 1e6 * 1e3 * tr.amplitude0


def test_time_varying_matches_scipy_dop853():
    """ky(t) = 25 + 5 sin(2 pi t) at mu = 0.5 (seed): CasADi vs solve_ivp DOP853 rtol 1e-12."""
    model = friction_oscillator({"mu": 0.5})
    var = ParameterVariation("ky_N_per_m", "25 + 5*sin(2*pi*t)", "absolute")
    sc = Scenario("ky", 10.0, (var,), initial_displacement_m={"x": 1e-3})
    tr, _, _ = simulate(model, sc)

    def rhs(t, z):
        ky = 25 + 5 * np.sin(2 * np.pi * t)
        K = np.array([[11 + 5, -5 + 0.5 * (ky + 5)], [-5, ky + 5]])
        return np.r_[z[2:], -K @ z[:2]]

    sol = solve_ivp(rhs, (0, 10), [1e-3, 0, 0, 0], method="DOP853", t_eval=tr.t_s, rtol=1e-12, atol=1e-16)
    err = np.abs(tr.q - sol.y[:2].T).max() / np.abs(sol.y[:2]).max()
    assert err < 1e-6, err
    # the recorded parameter history is the expression
    assert np.allclose(tr.extra["ky_N_per_m"], 25 + 5 * np.sin(2 * np.pi * tr.t_s))


def test_factor_variation_scales_nominal():
    """kind=factor: p(t) = r(t) * nominal; constant r = 1.25 on ky = 20 equals ky = 25 (LTI)."""
    model = friction_oscillator({"mu": 0.5})
    a, _, _ = simulate(model, Scenario("f", 5.0, (ParameterVariation("ky_N_per_m", "1.25", "factor"),)))
    b, _, _ = simulate(model, Scenario("g", 5.0, parameters={"ky_N_per_m": 25.0}))
    assert np.allclose(a.q, b.q, rtol=0, atol=1e-12)


def test_summary_is_json():
    model = friction_oscillator({"mu": 0.4})
    sc = Scenario("s", 5.0, initial_displacement_m={"x": 1e-3})
    tr, ta, sig = simulate(model, sc)
    s = render.summary(analyse("s", "host", tr, ta, sig))
    json.dumps(s, allow_nan=False)
    for key in ("diverged", "divergence_time_s", "final_amplitude_ratio", "peak_amplitude_ratio", "growth_rate_per_s"):
        assert key in s
    assert s["diverged"] is False and s["divergence_time_s"] is None


def test_ky_drift_variation_is_the_factor_on_the_drift_target():
    """ParameterVariation("ky_drift") resolves through core.Drift: the factor on k_y (friction model)."""
    model = friction_oscillator({"mu": 0.5})
    a, _, _ = simulate(model, Scenario("d", 5.0, (ParameterVariation("ky_drift", "1 + 0.2*sin(2*pi*t)"),)))
    b, _, _ = simulate(model, Scenario("k", 5.0, (ParameterVariation("ky_N_per_m", "1 + 0.2*sin(2*pi*t)", "factor"),)))
    assert np.array_equal(a.q, b.q)
    assert list(a.extra) == ["ky_N_per_m"]  # the history is recorded under the SI parameter
    assert np.allclose(a.extra["ky_N_per_m"], 20.0 * (1 + 0.2 * np.sin(2 * np.pi * a.t_s)))
    with pytest.raises(ValueError, match="factor"):
        ParameterVariation("ky_drift", "25", "absolute")


def test_ky_drift_on_a_matrix_model_scales_the_stiffness():
    """On a matrix model ky_drift is the factor on stiffness_scale: r = 1.25 equals stiffness_scale = 1.25."""
    from tmd_design.models import matrix_model

    K = np.array([[16.0, -5.0], [-5.0, 25.0]])
    model = matrix_model(np.eye(2), 0.01 * np.eye(2), K, np.array([[0.0, 1.0], [0.0, 0.0]]), mu=0.3)
    a, _, _ = simulate(model, Scenario("d", 5.0, (ParameterVariation("ky_drift", "1.25"),),
                                       initial_displacement_m={"q1": 1e-3}))
    b, _, _ = simulate(model, Scenario("s", 5.0, parameters={"stiffness_scale": 1.25},
                                       initial_displacement_m={"q1": 1e-3}))
    assert np.allclose(a.q, b.q, rtol=0, atol=1e-12)


@pytest.fixture(scope="module")
def robustness():
    """The drift scenarios on the seed base model at mu = 0.4 (unstable without drift, ~0.7 Hz)."""
    from tmd_design.core import Design
    from tmd_design.progress import RunOptions
    from tmd_design.timedomain import drift_scenarios_study, reference_tmd_design

    host = friction_oscillator({"mu": 0.4})
    designs = [Design("no_tmd"), reference_tmd_design(host, frequency_hz=0.7)]
    return drift_scenarios_study(host, designs, "ky_drift", RunOptions(quiet=True))


def test_results_pickle(robustness):
    import pickle

    back = pickle.loads(pickle.dumps(robustness))
    assert back.name == robustness.name and len(back.runs) == len(robustness.runs) == 6
    for r, s in zip(robustness.runs, back.runs):
        assert np.array_equal(r.trajectory.q, s.trajectory.q)
        assert r.envelope.growth_rate_per_s == s.envelope.growth_rate_per_s or math.isnan(r.envelope.growth_rate_per_s)
    assert [d for d, _ in back.floquet] == ["no_tmd", "reference_tmd"]
    assert back.floquet_of("reference_tmd").exponent_per_s == robustness.floquet_of("reference_tmd").exponent_per_s
    assert render.summary(back) == render.summary(robustness)


def test_robustness_study_summary_and_findings(robustness):
    s = render.summary(robustness)
    json.dumps(s, allow_nan=False)
    assert set(s["runs"]) == {"constant_sinusoidal", "progressive", "progressive_regressive"}
    for sc in s["runs"].values():
        assert set(sc) == {"no_tmd", "reference_tmd"} and all(isinstance(r["diverged"], bool) for r in sc.values())
    for d in ("no_tmd", "reference_tmd"):
        fl = s[f"floquet_{d}"]
        assert fl["parameter"] == "ky_N_per_m" and fl["kind"] == "factor"
    nominal = dict(robustness.nominal_abscissa_per_s)
    assert nominal["no_tmd"] == pytest.approx(spectral_abscissa(_A(friction_oscillator({"mu": 0.4}))))
    found = s["findings"]
    assert len(found) == 6 + sum(v > 0 for v in nominal.values()) + 2
    assert found[-1].startswith("reference_tmd, constant sinusoidal r = 1 + 0.3 sin(2 pi t): Floquet exponent")
    assert "unstable already at the nominal stiffness" in found[6]


def test_renderer_writes_its_figures(robustness, tmp_path):
    from tmd_design.report.figures import Figures

    figures = Figures(tmp_path / "fig")
    md = render.markdown(robustness, figures)
    assert not md.lstrip().startswith("## ")
    assert "#### Floquet check of the periodic drift" in md and "**Findings**" in md
    # per scenario: the comparison of the designs and the DOF histories of the last design listed
    assert len(figures.names) == 3 * 2
    assert all(n.endswith(("_compare.png", f"_{robustness.runs[-1].design}.png")) for n in figures.names)
    for name in figures.names:
        assert (tmp_path / "fig" / name).stat().st_size > 0
        assert f"(figures/{name})" in md
    run = robustness.run("progressive", "no_tmd")
    json.dumps(render.summary(run), allow_nan=False)
    assert render.draw_response(run).axes and render.draw_comparison(robustness, "progressive").axes


def test_a_decay_below_the_integrators_tolerance_does_not_bias_the_fitted_growth_rate():
    # One damped mode, sigma = -zeta omega = -6.28 1/s (closed form), integrated for 10 s: the
    # response falls below CVODES's absolute tolerance (1e-12 of the start) after about 4.4 s and
    # levels off there. Fitted through every peak the line is pulled towards zero; through the
    # resolved peaks it is the closed-form rate (1e-4 relative: parabolic peak refinement).
    from tmd_design.timedomain.integrate import integrate_second_order
    from tmd_design.timedomain.result import resolution

    w, zeta = 2 * np.pi * 10.0, 0.1
    sigma = -zeta * w
    tr = integrate_second_order("decay", ("q",), lambda q, v, t: -2 * zeta * w * v - w**2 * q,
                                np.array([1e-3]), np.array([0.0]), 10.0, w)
    assert tr.absolute_tolerance_m == pytest.approx(1e-15)
    run = analyse("decay", "none", tr, np.array([0.0]), np.array([sigma]))
    assert run.envelope.resolution == resolution(tr) > tr.absolute_tolerance_m
    assert run.envelope.growth_rate_per_s == pytest.approx(sigma, rel=1e-4)
    unresolved = envelope(tr.t_s, np.abs(tr.q[:, 0])).growth_rate_per_s
    assert unresolved > 0.8 * sigma  # every peak: at least 20 % too slow a decay
    late = run.envelope.window_start_s >= 5.0
    assert np.all(np.isnan(run.envelope.window_growth_rate_per_s[late]))  # below resolution: no fit


def test_the_time_series_of_the_shipped_design_decays_at_its_floquet_rate():
    # Independent checks of one verdict: under the periodic drift r = 1 + 0.3 sin(2 pi t) the shipped
    # min-max design (results/brake_moan_260hz, rounded) has Floquet exponent -13.48 1/s (CVODES
    # monodromy); its 4 s time series, fitted through the resolved peaks, decays at the same rate
    # to 5 % (the fit also carries the start transient). Through every peak it read -5.1 to -5.7 1/s.
    from tmd_design.core import TMD, Design
    from tmd_design.progress import RunOptions
    from tmd_design.seed_study.hosts import shipped_model
    from tmd_design.timedomain import drift_scenarios_study

    tmd = TMD("tmd1", "y", 0.15, 265346.8, 6.1186, 1.0, 260.0)
    study = drift_scenarios_study(shipped_model("brake_moan_260hz"), [Design("min_max_growth", (tmd,))],
                                  "ky_drift", RunOptions(quiet=True))
    exponent = study.floquet_of("min_max_growth").exponent_per_s
    run = next(r for r in study.runs if r.scenario == "constant_sinusoidal")
    assert exponent == pytest.approx(-13.48, abs=0.01)
    assert run.envelope.growth_rate_per_s == pytest.approx(exponent, rel=0.05)
