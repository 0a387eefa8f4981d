"""Expressions of t, presets, the geometric nonlinear model and the time_domain spec."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from tmd_design.models import friction_oscillator
from tmd_design.spec.floquet import FloquetSpec
from tmd_design.spec.time_domain import TimeDomainSpec
from tmd_design.timedomain import (
    ExpressionError,
    GeometricOscillator,
    Scenario,
    expression_function,
    preset_expression,
    simulate,
    simulate_geometric,
)
from tmd_design.timedomain.study import scenario_from_spec


def test_expression_evaluates_like_numpy():
    t = np.linspace(0, 3, 31)
    f = expression_function("2215240.6 * (1 + 0.3*sin(2*pi*1.0*t)) - abs(-t)**2 + max(t, 1) / sqrt(4) + exp(-t)*cos(t) + min(t, 2)")
    ref = 2215240.6 * (1 + 0.3 * np.sin(2 * np.pi * t)) - t**2 + np.maximum(t, 1) / 2 + np.exp(-t) * np.cos(t) + np.minimum(t, 2)
    assert np.allclose(f(t), ref, rtol=1e-14, atol=0)


@pytest.mark.parametrize(
    "text",
    [
        "__import__('os').system('true')",
        "t.real",
        "(lambda x: x)(t)",
        "sin(x=t)",
        "'a'",
        "t if t else 1",
        "t[0]",
        "q + 1",
        "sin",
        "t < 1",
        "sin(t, t)",
        "True",
        "",
    ],
)
def test_expression_rejects_everything_else(text):
    with pytest.raises(ExpressionError):
        expression_function(text)


def test_presets_follow_their_definitions():
    """Amplitude envelopes of the presets at the sine peaks t = k + 1/4 (f = 1 Hz)."""
    prog = expression_function(preset_expression("progressive"))
    pr = expression_function(preset_expression("progressive_regressive"))
    const = expression_function(preset_expression("constant_sinusoidal", amplitude=0.2, frequency_hz=2.0))
    # progressive: a(t) = 0.05 + 0.25 t / 4 -> at t = 0.25: 0.065625, at t = 3.25: 0.253125
    assert prog([0.25, 3.25]) == pytest.approx([1.065625, 1.253125], abs=1e-12)
    # progressive-regressive: a = 0.05 + 0.25 * triangle(0 -> 2 s -> 4 s)
    assert pr([0.25, 1.25, 2.25, 3.25, 5.25]) == pytest.approx(
        [1 + 0.05 + 0.25 * 0.125, 1 + 0.05 + 0.25 * 0.625, 1 + 0.05 + 0.25 * 0.875, 1 + 0.05 + 0.25 * 0.375, 1.05], abs=1e-12
    )
    assert const([0.125]) == pytest.approx([1.2], abs=1e-12)
    with pytest.raises(KeyError):
        preset_expression("progressive", amplitude=0.3)


def test_geometric_small_amplitude_equals_linear():
    """|q| << L: K(beta(q)) -> K(beta0) = the linear matrix (alpha = 90 - beta0), both variants.

    The deviation from the linear response is first order in |q| / L: ten times smaller initial
    amplitude, ten times smaller relative deviation (the linear response scales exactly).
    """
    for variant in ("consistent", "seed"):
        errs = []
        for x0 in (1e-7, 1e-8):
            sc = Scenario("g", 15.0, parameters={"mu": 0.5}, initial_displacement_m={"x": x0})
            lin, _, _ = simulate(friction_oscillator(), sc)
            g = GeometricOscillator({}, anchor_distance_m=1.0, friction_normal=variant)
            tr, _, _ = simulate_geometric(g, sc)
            assert abs(tr.extra["beta_deg"][0] - 45.0) < 1e-4  # x0 cos(b0) / L rad
            errs.append(np.abs(tr.q - lin.q).max() / np.abs(lin.q).max())
        assert errs[0] < 1e-4, (variant, errs)
        assert 5 < errs[0] / errs[1] < 20, (variant, errs)


def test_geometric_beta_geometry():
    """beta = atan2(L sin b0 + x, L cos b0 - y): moving the mass by (L/sqrt2)(1, 1) from 45 deg gives 90 deg."""
    g = GeometricOscillator({}, anchor_distance_m=2.0)
    L = 2.0
    assert math.degrees(g.beta(np.array([L / math.sqrt(2), L / math.sqrt(2) - 1e-12]))) == pytest.approx(90.0, abs=1e-6)
    assert math.degrees(g.beta(np.array([0.0, 0.0]))) == pytest.approx(45.0)


def test_geometric_variants_differ_away_from_45_deg():
    """friction normal: seed mu(ky + k s c) vs consistent mu(ky + k c^2) differ by mu k c (c - s)."""
    import casadi as ca

    g1, g2 = GeometricOscillator({}, 1.0, "consistent"), GeometricOscillator({}, 1.0, "seed")
    p = {"kx_N_per_m": 11.0, "ky_N_per_m": 20.0, "kc_N_per_m": 10.0, "mu": 0.5}
    b = math.radians(30)
    K1 = np.array(ca.DM(g1.stiffness(b, p)))
    K2 = np.array(ca.DM(g2.stiffness(b, p)))
    assert K1[0, 1] - K2[0, 1] == pytest.approx(0.5 * 10 * math.cos(b) * (math.cos(b) - math.sin(b)))


def _run(**kw):
    base = {"name": "r", "duration_s": 1.0}
    base.update(kw)
    return {"runs": [base]}


def test_spec_accepts_presets_and_expressions():
    s = TimeDomainSpec.model_validate(_run(variations=[
        {"parameter": "ky_N_per_m", "preset": "progressive", "preset_options": {"frequency_hz": 2.0}},
        {"parameter": "mu", "kind": "absolute", "expression": "0.3 + 0.1*t"},
    ]))
    sc = scenario_from_spec(s.runs[0])
    assert sc.variations[0].expression == preset_expression("progressive", frequency_hz=2.0)
    assert sc.variations[1].kind == "absolute"


@pytest.mark.parametrize(
    "bad",
    [
        _run(variations=[{"parameter": "ky_N_per_m"}]),
        _run(variations=[{"parameter": "ky_N_per_m", "preset": "progressive", "expression": "1"}]),
        _run(variations=[{"parameter": "ky_N_per_m", "preset": "progressive", "preset_options": {"bogus": 1}}]),
        _run(variations=[{"parameter": "ky_N_per_m", "preset": "progressive", "kind": "absolute"}]),
        _run(variations=[{"parameter": "ky_N_per_m", "expression": "open('x')"}]),
        _run(initial_displacement_m={"x": 0.0}),
        _run(divergence_factor=1.0),
        _run(model="geometric_nonlinear", designs=["no_tmd", "reference_tmd"]),
        _run(unknown_key=1),
        {"runs": [{"name": "a", "duration_s": 1}, {"name": "a", "duration_s": 2}]},
        {"designs": [{"name": "no_tmd"}], "runs": []},
    ],
)
def test_spec_rejects(bad):
    with pytest.raises(ValidationError):
        TimeDomainSpec.model_validate(bad)


def test_floquet_spec():
    FloquetSpec.model_validate({"name": "a", "point": {"amplitude": 0.3, "frequency_hz": 1.0}})
    with pytest.raises(ValidationError):
        FloquetSpec.model_validate({"name": "a"})
    with pytest.raises(ValidationError):
        FloquetSpec.model_validate({"name": "a", "amplitudes": {"range": [0, 0.3]}})


def test_spec_ky_drift_variation_runs_on_the_drift_target():
    """A YAML variation on ky_drift becomes the factor on the model's drift target (core.Drift)."""
    s = TimeDomainSpec.model_validate(_run(set={"mu": 0.5}, variations=[{"parameter": "ky_drift", "preset": "progressive"}]))
    tr, _, _ = simulate(friction_oscillator(), scenario_from_spec(s.runs[0]))
    r = expression_function(preset_expression("progressive"))(tr.t_s)
    assert np.allclose(tr.extra["ky_N_per_m"], 20.0 * r, rtol=1e-14)


def test_geometric_run_needs_the_springs_host():
    """The geometric nonlinear model exists for the friction_2dof 'springs' variant only (model family field)."""
    from tmd_design.timedomain import run_spec

    s = TimeDomainSpec.model_validate(_run(model="geometric_nonlinear", set={"mu": 0.5}))
    with pytest.raises(ValueError, match="springs"):
        run_spec(s, friction_oscillator(normal_force="contact"))
    study = run_spec(s, friction_oscillator())
    assert study.runs[0].geometric and study.runs[0].anchor_distance_m == 1.0
