"""Monte Carlo robustness study: sampling, intervals, exact probabilities, spec validation."""

from __future__ import annotations

import json
import pickle
from pathlib import Path

import numpy as np
import pytest
import yaml
from pydantic import ValidationError
from scipy.stats import beta, spearmanr

from tmd_design.build import attach
from tmd_design.models import friction_oscillator
from tmd_design.montecarlo import (NO_TMD, clopper_pearson_interval, correlation_matrix, design_value, draw,
                                   run_monte_carlo, wilson_interval)
from tmd_design.montecarlo.stage import MonteCarloStudies
from tmd_design.parameters import ParameterSpace
from tmd_design.progress import RunOptions
from tmd_design.report.figures import Figures
from tmd_design.report.render import monte_carlo as render
from tmd_design.spec.model import TMDSpec
from tmd_design.spec.montecarlo import MonteCarloSpec
from tmd_design.seed_study.hosts import shipped_host

LOW_EDGE = shipped_host("seed_tmd_variant")

QUIET = RunOptions(quiet=True)
# Exact unstable k_y window of the undamped seed model at mu = 0.5 (contract, discriminant of the
# biquadratic): ky in (16 - sqrt(85), 16 + sqrt(85)).
WINDOW = (16.0 - np.sqrt(85.0), 16.0 + np.sqrt(85.0))
P_EXACT = 2.0 * np.sqrt(85.0) / 30.0  # ky uniform on [0, 30]

# Low-k_y-edge brake-moan host (contract, issue 10): growth 12.8 1/s at 260 Hz, m = 1 kg.
EDGE = dict(LOW_EDGE)


def mc(**kw) -> MonteCarloSpec:
    return MonteCarloSpec.model_validate({"kind": "monte_carlo", "name": "t", **kw})


def ky_window_spec(samples: int, random_seed: int = 1) -> MonteCarloSpec:
    return mc(samples=samples, random_seed=random_seed, set={"mu": 0.5},
              parameters=[{"parameter": "ky_N_per_m", "distribution": "uniform", "low": 0.0, "high": 30.0}])


@pytest.fixture(scope="module")
def edge_spaces():
    host = friction_oscillator(EDGE)
    tmd = TMDSpec(mass_ratio=0.05, tuning_ratio=1.0, damping_ratio=0.1, reference_frequency_hz=260.0)
    return attach(host, [tmd]), ParameterSpace(host)


def test_exact_probability_of_the_ky_window(seed_space):
    r = run_monte_carlo(seed_space, ky_window_spec(4000), QUIET)
    d = r.designs[0]
    ky = r.samples[:, 0]
    # Every sample classified as the closed form says (boundaries have probability zero).
    inside = (ky > WINDOW[0]) & (ky < WINDOW[1])
    assert np.array_equal(d.unstable, inside)
    assert d.p_unstable == pytest.approx(np.mean(inside), abs=0)
    # The exact probability lies in the 95 % Wilson interval (a 95 % event for this fixed seed).
    lo, hi = d.interval
    assert lo < P_EXACT < hi
    assert abs(d.p_unstable - P_EXACT) < 4 * np.sqrt(P_EXACT * (1 - P_EXACT) / 4000)
    # Neutral (stable, undamped) samples are reported as sigma = 0 exactly.
    assert np.all(d.spectral_abscissa_per_s[~inside] == 0.0)
    assert np.all(d.spectral_abscissa_per_s[inside] > 0.0)


def test_interval_shrinks_like_one_over_sqrt_n(seed_space):
    widths = {}
    for n in (2000, 8000, 32000):
        d = run_monte_carlo(seed_space, ky_window_spec(n, random_seed=3), QUIET).designs[0]
        widths[n] = d.interval[1] - d.interval[0]
        assert d.interval[0] < P_EXACT < d.interval[1]
    # Wilson width ~ 2 z sqrt(p (1 - p) / N): quadrupling N halves it (p_hat moves a little: 5 %).
    assert widths[2000] / widths[8000] == pytest.approx(2.0, rel=0.05)
    assert widths[8000] / widths[32000] == pytest.approx(2.0, rel=0.05)


def test_intervals_against_published_values():
    # Newcombe (1998), Stat. Med. 17:857, Table II: 81/263, 15/148 and 0/20 at 95 %, 4 decimals.
    assert wilson_interval(81, 263) == pytest.approx((0.2553, 0.3662), abs=6e-5)
    assert wilson_interval(15, 148) == pytest.approx((0.0624, 0.1605), abs=6e-5)
    assert wilson_interval(0, 20) == pytest.approx((0.0, 0.1611), abs=6e-5)
    assert clopper_pearson_interval(81, 263) == pytest.approx((0.2527, 0.3676), abs=6e-5)
    # Clopper-Pearson from the beta quantiles (its closed form), an independent route to scipy's.
    k, n = 37, 500
    assert clopper_pearson_interval(k, n, 0.9) == pytest.approx(
        (beta.ppf(0.05, k, n - k + 1), beta.ppf(0.95, k + 1, n - k)), rel=1e-9)


def test_correlation_and_marginals_are_honoured():
    R = np.array([[1.0, 0.6, -0.3], [0.6, 1.0, 0.2], [-0.3, 0.2, 1.0]])
    n = 40000
    dists = mc(parameters=[
        {"parameter": "mu", "distribution": "normal", "mean": 0.37, "std": 0.03},
        {"parameter": "kx_N_per_m", "distribution": "normal", "mean": 11.0, "std": 2.0},
        {"parameter": "ky_N_per_m", "distribution": "normal", "mean": 20.0, "std": 1.0},
    ], correlation=R.tolist()).parameters
    s = draw(dists, n, random_seed=7, correlation=R)
    # Normal marginals: Pearson correlation = R; sampling error ~ (1 - r^2) / sqrt(N) < 0.005.
    assert np.corrcoef(s.values.T) == pytest.approx(R, abs=0.02)
    sd = np.array([0.03, 2.0, 1.0])
    assert np.all(np.abs(s.values.mean(axis=0) - [0.37, 11.0, 20.0]) < 4 * sd / np.sqrt(n))
    assert s.values.std(axis=0) == pytest.approx([0.03, 2.0, 1.0], rel=0.02)
    # Uniform and lognormal marginals through the same copula: uniform's Spearman correlation is
    # (6 / pi) asin(r / 2) (Gaussian copula closed form); lognormal keeps its mean and std.
    d2 = mc(parameters=[
        {"parameter": "ky_drift", "distribution": "uniform", "low": 0.7, "high": 1.3},
        {"parameter": "mu", "distribution": "uniform", "low": 0.3, "high": 0.4},
        {"parameter": "m_kg", "distribution": "lognormal", "mean": 1.0, "std": 0.1},
    ]).parameters
    R2 = np.array([[1.0, 0.7, 0.0], [0.7, 1.0, 0.0], [0.0, 0.0, 1.0]])
    u = draw(d2, n, random_seed=8, correlation=R2).values
    assert spearmanr(u[:, 0], u[:, 1]).statistic == pytest.approx(6 / np.pi * np.arcsin(0.35), abs=0.01)
    assert u[:, 0].min() >= 0.7 and u[:, 0].max() <= 1.3
    assert np.all(u[:, 2] > 0)
    assert u[:, 2].mean() == pytest.approx(1.0, abs=4 * 0.1 / np.sqrt(n))
    assert u[:, 2].std() == pytest.approx(0.1, rel=0.03)


def test_samples_are_fixed_by_the_seed_and_nested():
    d = ky_window_spec(10).parameters
    a, b = draw(d, 1000, 5).values, draw(d, 3000, 5).values
    assert np.array_equal(a, b[:1000])
    assert not np.array_equal(a, draw(d, 1000, 6).values)


def test_influence_signs_on_the_brake_moan_host(edge_spaces):
    _, host = edge_spaces
    spec = mc(samples=4000, random_seed=2, parameters=[
        {"parameter": "mu", "distribution": "normal", "mean": 0.1588, "std": 0.01},
        {"parameter": "ky_drift", "distribution": "uniform", "low": 0.95, "high": 1.05},
    ])
    d = run_monte_carlo(host, spec, QUIET).designs[0]
    inf = {i.parameter: i for i in d.influence}
    # Mode coupling: more friction, more growth; ky drift is measured from the low-ky edge of the
    # unstable window (issue 10), so raising ky moves deeper into it, lowering it leaves it.
    assert inf["mu"].spearman_rho > 0.3
    assert inf["mu"].quartile_difference > 0
    assert inf["ky_drift"].spearman_rho > 0.3
    assert inf["ky_drift"].p_unstable_top_quartile > inf["ky_drift"].p_unstable_bottom_quartile
    assert [abs(i.spearman_rho) for i in d.influence] == sorted((abs(i.spearman_rho) for i in d.influence), reverse=True)


def test_designs_against_no_tmd_on_the_brake_moan_host(edge_spaces, tmp_path):
    space, host = edge_spaces
    dh = {"tmd1_tuning_ratio": 1 / 1.05, "tmd1_damping_ratio": float(np.sqrt(3 * 0.05 / (8 * 1.05**3)))}
    spec = mc(samples=3000, random_seed=4, parameters=[
        {"parameter": "ky_drift", "distribution": "uniform", "low": 0.9, "high": 1.1},
        {"parameter": "mu", "distribution": "normal", "mean": 0.1588, "std": 0.01},
        {"parameter": "tmd1_tuning_ratio", "distribution": "normal", "mean": 1.0, "std": 0.02, "relative": True},
    ])
    r = run_monte_carlo(space, spec, QUIET, designs={"seed TMD": {}, "den Hartog": dh}, host_space=host)
    no = r.design(NO_TMD)
    # Contract: the bare host grows at 12.8 1/s at the nominal point.
    assert no.nominal_spectral_abscissa_per_s == pytest.approx(12.8, abs=1e-4)
    assert no.parameters == ("ky_drift", "mu")  # the TMD's tuning does not apply to the bare host
    seed = r.design("seed TMD")
    assert seed.nominal_spectral_abscissa_per_s < 0
    assert seed.p_unstable < no.p_unstable
    # Relative scatter: each design's tuning is scattered around its own value.
    assert design_value(space, "tmd1_tuning_ratio", dh) == pytest.approx(1 / 1.05, rel=1e-12)
    assert design_value(space, "tmd1_tuning_ratio", {}) == pytest.approx(1.0, rel=1e-12)
    s = render.summary(r)
    json.dumps(s, allow_nan=False)
    assert [d["name"] for d in s["designs"]] == ["seed TMD", "den Hartog", NO_TMD]
    md = render.markdown(r, Figures(tmp_path))
    assert "P(unstable)" in md and "Wilson" in md
    assert (tmp_path / "t_mc_histogram.png").stat().st_size > 0
    assert (tmp_path / "t_mc_influence.png").stat().st_size > 0


def test_yaml_example_parses():
    text = """
    kind: monte_carlo
    name: scatter
    samples: 20000
    random_seed: 1
    parameters:
      - {parameter: ky_drift, distribution: uniform, low: 0.7, high: 1.3}
      - {parameter: mu, distribution: normal, mean: 0.37, std: 0.03}
      - {parameter: tmd1_tuning_ratio, distribution: normal, mean: 1.0, std: 0.02, relative: true}
    correlation: [[1, 0.3, 0], [0.3, 1, 0], [0, 0, 1]]
    executor: {kind: processes, workers: 2}
    """
    s = MonteCarloSpec.model_validate(yaml.safe_load(text))
    assert s.samples == 20000 and s.executor.workers == 2
    assert correlation_matrix(s)[0, 1] == 0.3


P1 = {"parameter": "mu", "distribution": "normal", "mean": 0.37, "std": 0.03}
P2 = {"parameter": "ky_drift", "distribution": "uniform", "low": 0.7, "high": 1.3}


@pytest.mark.parametrize("bad, message", [
    ({"parameters": [{**P1, "std": 0.0}]}, "value > 0"),
    ({"parameters": [{**P2, "low": 1.3, "high": 0.7}]}, "low < high"),
    ({"parameters": [{**P1, "distribution": "weibull"}]}, "weibull"),
    ({"parameters": [{"parameter": "m_kg", "distribution": "lognormal", "mean": -1.0, "std": 0.1}]}, "value > 0"),
    ({"parameters": [P1, P1]}, "more than once"),
    ({"parameters": [P1, P2], "correlation": [[1, 0.5], [0.4, 1]]}, "symmetric"),
    ({"parameters": [P1, P2], "correlation": [[1, 0.5, 0], [0.5, 1, 0], [0, 0, 1]]}, "2 x 2"),
    ({"parameters": [P1, P2], "correlation": [[2, 0.5], [0.5, 1]]}, "unit diagonal"),
    ({"parameters": [P1, {**P2, "parameter": "mu2"}, {**P2, "parameter": "mu3"}],
      "correlation": [[1, 0.9, 0.9], [0.9, 1, -0.9], [0.9, -0.9, 1]]}, "positive definite"),
    ({"parameters": [P1], "executor": {"kind": "processes", "scheduler": "tcp://127.0.0.1:8786"}}, "only used with kind: dask"),
    ({"parameters": [P1], "executor": {"kind": "dask", "scheduler": "localhost:8786"}}, "pattern"),
    ({"parameters": [P1], "samples": 5}, "greater than or equal to 10"),
    ({"parameters": [P1], "sample": 100}, "Extra inputs"),
    ({"parameters": []}, "at least 1"),
])
def test_bad_spec_errors(bad, message):
    with pytest.raises(ValidationError, match=message):
        mc(**bad)


def test_unknown_parameter_names_the_closest(seed_space):
    with pytest.raises(KeyError, match="did you mean 'ky_N_per_m'"):
        run_monte_carlo(seed_space, mc(parameters=[{**P2, "parameter": "ky_N_per_mm"}]), QUIET)
    with pytest.raises(KeyError, match="did you mean 'mu'"):
        run_monte_carlo(seed_space, mc(parameters=[P1], designs={"a": {"muu": 0.3}}), QUIET)


def test_runs_from_yaml_on_the_brake_moan_design():
    from pydantic import TypeAdapter

    from tmd_design.build import build_host, build_space
    from tmd_design.spec.model import ModelSpec

    text = f"""
    model:
      family: friction_2dof
      parameters: {{m_kg: 1.0, kx_N_per_m: {EDGE['kx_N_per_m']}, ky_N_per_m: {EDGE['ky_N_per_m']},
                    kc_N_per_m: {EDGE['kc_N_per_m']}, mu: {EDGE['mu']},
                    dx_N_s_per_m: {EDGE['dx_N_s_per_m']}, dy_N_s_per_m: {EDGE['dy_N_s_per_m']}}}
      tmds:
        - {{name: tmd1, dof: y, mass_ratio: 0.05, tuning_ratio: 1.0, damping_ratio: 0.1, reference_frequency_hz: 260}}
    study:
      kind: monte_carlo
      name: scatter
      samples: 2000
      random_seed: 1
      parameters:
        - {{parameter: ky_drift, distribution: uniform, low: 0.9, high: 1.1}}
        - {{parameter: mu, distribution: normal, mean: 0.1588, std: 0.01}}
        - {{parameter: tmd1_damping_ratio, distribution: lognormal, mean: 1.0, std: 0.2, relative: true}}
      correlation: [[1, 0.3, 0], [0.3, 1, 0], [0, 0, 1]]
      interval: clopper_pearson
      executor: {{kind: processes, workers: 2}}
    """
    doc = yaml.safe_load(text)
    model = TypeAdapter(ModelSpec).validate_python(doc["model"])
    space = build_space(model, Path("."))
    host = ParameterSpace(build_host(model, Path(".")))
    spec = MonteCarloSpec.model_validate(doc["study"])
    r = run_monte_carlo(space, spec, QUIET, host_space=host)
    assert r.run["executor"] == {"kind": "processes", "workers": 2}
    tmd, bare = r.designs
    assert bare.name == NO_TMD
    for d in (tmd, bare):
        assert d.interval == clopper_pearson_interval(d.n_unstable, d.n_valid)
        assert d.interval[0] <= d.p_unstable <= d.interval[1]
    # The TMD tuned to 260 Hz stabilises the nominal point (contract, issue 10) and lowers P(unstable).
    assert tmd.nominal_spectral_abscissa_per_s < 0 < bare.nominal_spectral_abscissa_per_s
    assert tmd.p_unstable < bare.p_unstable


def test_samples_without_finite_eigenvalues_count_neither_way(seed_space, tmp_path):
    # m = 0 makes M singular: no state matrix exists, so those samples are invalid, not stable.
    spec = mc(samples=200, parameters=[P1], designs={"massless": {"m_kg": 0.0}, "unit mass": {"mu": 0.5}})
    r = run_monte_carlo(seed_space, spec, QUIET)
    bad, good = r.design("massless"), r.design("unit mass")
    assert bad.n_valid == 0 and np.isnan(bad.p_unstable) and bad.influence == ()
    assert good.n_valid == 200
    s = render.summary(r)
    json.dumps(s, allow_nan=False)
    assert s["designs"][0]["p_unstable"] is None
    assert "massless" in render.markdown(r, Figures(tmp_path))


def test_a_design_on_another_model_shares_the_samples(edge_spaces):
    space, host = edge_spaces
    spec = mc(samples=1500, random_seed=9, parameters=[
        {"parameter": "ky_drift", "distribution": "uniform", "low": 0.9, "high": 1.1},
        {"parameter": "tmd1_damping_ratio", "distribution": "lognormal", "mean": 1.0, "std": 0.2, "relative": True},
    ])
    r = run_monte_carlo(space, spec, QUIET, designs={"seed TMD": {}, "bare": (host, {})}, host_space=host)
    # The bare host given as a design equals the automatic "no TMD" design sample for sample.
    assert np.array_equal(r.design("bare").spectral_abscissa_per_s, r.design(NO_TMD).spectral_abscissa_per_s)
    assert r.design("bare").parameters == ("ky_drift",)


def test_results_pickle_and_the_stage_renders(edge_spaces, tmp_path):
    space, host = edge_spaces
    spec = mc(samples=500, random_seed=5, parameters=[
        {"parameter": "ky_drift", "distribution": "uniform", "low": 0.9, "high": 1.1},
        {"parameter": "tmd1_damping_ratio", "distribution": "lognormal", "mean": 1.0, "std": 0.2, "relative": True},
    ])
    r = run_monte_carlo(space, spec, QUIET, host_space=host)
    stage = MonteCarloStudies((r,))
    back = pickle.loads(pickle.dumps(stage))
    got, want = back.results[0], r
    assert got.random_seed == 5 and got.run == want.run
    for a, b in zip(got.designs, want.designs):
        assert np.array_equal(a.spectral_abscissa_per_s, b.spectral_abscissa_per_s)
        assert a.influence == b.influence and a.distribution_per_s == b.distribution_per_s
    # The stage renders as a list of its studies (summary.json key ``monte_carlo``), schema-2 names.
    s = json.loads(json.dumps(render.summary(stage), allow_nan=False))
    assert isinstance(s, list) and [x["name"] for x in s] == ["t"]
    assert s[0]["random_seed"] == 5 and "seed" not in s[0]
    d = s[0]["designs"][0]
    assert d["nominal_spectral_abscissa_per_s"] == pytest.approx(r.designs[0].nominal_spectral_abscissa_per_s)
    assert d["spectral_abscissa_per_s"]["q50"] == pytest.approx(
        np.median(r.designs[0].valid_spectral_abscissa_per_s), rel=1e-12)
    md = render.markdown(stage, Figures(tmp_path / "figures"))
    assert not md.lstrip().startswith("## ") and "### Monte Carlo `t`" in md
    assert "](figures/t_mc_histogram.png)" in md and "](figures/t_mc_influence.png)" in md
    for name in ("t_mc_histogram.png", "t_mc_influence.png"):
        assert (tmp_path / "figures" / name).stat().st_size > 1000
    # draw_* draw on given axes.
    from tmd_design.report.figures import figure
    fig, ax = figure()
    assert render.draw_histograms(r, ax) is fig
    fig2, axes = figure(1, 2)
    assert render.draw_influence(r, axes) is fig2


def test_growth_rates_equal_up_to_rounding_rank_as_ties():
    # Half the samples share one growth rate up to rounding noise (a plateau, 1e-13 here), the rest
    # rise with x. Ranked raw, the noise on the plateau adds a random component to rho; on the
    # tolerance grid the plateau ties, and rho is that of the exact plateau (no noise at all).
    from tmd_design.montecarlo.statistics import influence

    rng = np.random.default_rng(7)
    x = rng.uniform(0.0, 1.0, 4000)
    exact = np.where(x < 0.5, -13.3957510750, -13.0 + 10 * x)
    noisy = exact + np.where(x < 0.5, 1e-13 * rng.standard_normal(x.size), 0.0)
    unstable = exact > 0
    tied = influence(x[:, None], ["x"], noisy, unstable, resolution=1e-6)[0].spearman_rho
    raw = influence(x[:, None], ["x"], noisy, unstable)[0].spearman_rho
    ref = influence(x[:, None], ["x"], exact, unstable)[0].spearman_rho
    assert tied == pytest.approx(ref, abs=1e-12)
    assert abs(raw - ref) > 1e-3  # the noise ranks: the plateau's order is random
