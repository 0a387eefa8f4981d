"""The seed's claims table (tmd_design.seed_study): coverage of the seed's sections, computed values,
and spot values pinned against independent closed forms and independent eigenvalue computations."""

from __future__ import annotations

import json
import math
import pickle

import numpy as np
import pytest
from pydantic import ValidationError
from scipy.optimize import brentq

from tmd_design.core import TMD, tmd_si
from tmd_design.models import friction_oscillator, with_tmds
from tmd_design.progress import RunOptions
from tmd_design.report.figures import Figures
from tmd_design.report.render import claims as render
from tmd_design.seed_study import BASE, SECTIONS, ClaimContext, ClaimsResult, check_claims, run_claims
from tmd_design.seed_study.catalogue import claim_ky_oscillation
from tmd_design.seed_study.hosts import problem_path, shipped_host
from tmd_design.seed_study.mechanics import mu_crit
from tmd_design.spec.claims import ClaimsSpec
from tmd_design.spec.loader import ProblemError
from tmd_design.stability import spectral_abscissa

LOW_EDGE = shipped_host("seed_tmd_variant")

QUIET = RunOptions(quiet=True)

# The seed sections with checkable statements (issue 9 item 2): the catalogue must cover each.
REQUIRED_SECTIONS = {
    "Stability Analysis",
    "Mechanisms of Instability",
    "Stiffness Variation",
    "Impact of Viscous Damping",
    "Time-Domain Verification of Stability",
    "Analysis of Geometric Nonlinearity",
    "Analysis of Stiffness Variation",
    "Model Calibration",
    "TMD Parameter Study Results",
    "Time-Domain Verification and Robustness Study",
    "Constant sinusoidal oscillation",
    "Progressive Oscillation",
    "Progressive-Regressive Oscillation",
    "Nondimensional System Matrices",
    "Key Dimensionless Groups",
    "Pi Groups Sweep Study and the Stability Boundary",
    "Nondimensional TMD Design Space",
    "Conclusion",
}

# Contract fixture: the calibrated brake-moan host (fsolve) and the low-k_y-edge variant.
SCALE = 130154.097
MAIN = dict(kx_N_per_m=11 * SCALE, ky_N_per_m=20 * SCALE, kc_N_per_m=10 * SCALE, mu=0.366279657,
            dx_N_s_per_m=32.6725636, dy_N_s_per_m=32.6725636)
VARIANT = dict(LOW_EDGE)


MAIN_NAME, VARIANT_NAME = "brake_moan_260hz", "seed_tmd_variant"  # the hosts' one name: their problem's


@pytest.fixture(scope="module")
def ctx():
    return ClaimContext.from_problem(problem_path("seed_study"), QUIET)


@pytest.fixture(scope="module")
def result(ctx):
    return check_claims(ctx)


def _sigma(values: dict) -> float:
    m = friction_oscillator(values)
    return float(spectral_abscissa(np.array(m.state_function(m.parameter_vector()))))


def _onset_by_eigenvalues(dx: float, dy: float) -> float:
    """Critical friction of the damped base model by root-finding LAPACK's spectral abscissa."""
    return brentq(lambda mu: _sigma({"mu": mu, "dx_N_s_per_m": dx, "dy_N_s_per_m": dy}), 0.05, 0.6, xtol=1e-13)


def test_catalogue_covers_every_seed_section(result):
    assert set(result.sections) == REQUIRED_SECTIONS
    assert set(SECTIONS) == REQUIRED_SECTIONS


def test_every_claim_has_a_computed_value_and_a_verdict(result):
    assert len(result.claims) >= 30
    for c in result.claims:
        assert c.tmd_value not in (None, "", "None"), c
        assert c.holds in ("yes", "no", "partly", "depends"), c
        assert c.model and c.seed_value and c.claim_text, c
    assert {c.holds for c in result.claims} >= {"yes", "no"}


def test_tmd_claims_name_both_models(result):
    """Issue 10 item 4: the TMD sections are checked on the main model and the variant."""
    for section in ("TMD Parameter Study Results", "Time-Domain Verification and Robustness Study",
                    "Constant sinusoidal oscillation", "Conclusion"):
        models = {c.model.split(";")[0].split(",")[0].split(" (")[0] for c in result.claims if c.section == section}
        assert {MAIN_NAME, VARIANT_NAME} <= models, (section, models)


def test_every_row_names_one_of_the_three_hosts(result):
    """One name per host, everywhere: every claim's and alternative's model starts with it."""
    names = (BASE, MAIN_NAME, VARIANT_NAME)
    assert tuple(n for n, _ in result.hosts) == names
    for row in result.claims + result.alternatives:
        assert row.model.startswith(names), row
    assert tuple(n for n, _ in result.maps) == (MAIN_NAME, VARIANT_NAME)


def test_summary_is_json_and_report_has_one_row_per_claim(result, tmp_path):
    rows = render.summary(result)
    json.dumps(rows)
    assert [r["kind"] for r in rows] == ["claim"] * len(result.claims) + ["alternative"] * len(result.alternatives)
    md = render.markdown(result, Figures(tmp_path))
    rows = [ln for ln in md.splitlines() if ln.startswith("| ") and ln.endswith(" |")]
    assert len(rows) == 2 + len(result.claims) + len(result.alternatives)  # two header rows
    assert (tmp_path / f"claims_tmd_map_{MAIN_NAME}.png").exists()
    assert "| seed section | claim | seed's value | tmd_design's value | model | holds | note |" in md


def test_renderer_draws_both_tmd_maps_and_writes_a_section_body(result, tmp_path):
    figures = Figures(tmp_path / "fig")
    md = render.markdown(result, figures)
    assert figures.names == [f"claims_tmd_map_{MAIN_NAME}.png", f"claims_tmd_map_{VARIANT_NAME}.png"]
    assert all((tmp_path / "fig" / n).stat().st_size > 0 for n in figures.names)
    assert not any(ln.startswith("## ") for ln in md.splitlines())  # the heading is the pipeline's
    fig = render.draw_tmd_map(dict(result.maps)[VARIANT_NAME])
    assert fig.axes and fig.axes[0].get_title().endswith(f"claims_{VARIANT_NAME}_tmd")


def test_result_is_plain_data_that_pickles(result):
    back = pickle.loads(pickle.dumps(result))
    assert isinstance(back, ClaimsResult) and back.kind == "claims"
    assert back.claims == result.claims and back.alternatives == result.alternatives
    assert back.choices == result.choices and back.hosts == result.hosts
    for (n0, m0), (n1, m1) in zip(result.maps, back.maps):
        assert n0 == n1 and np.array_equal(m0.spectral_abscissa, m1.spectral_abscissa)
        assert m1.markers == (("seed 5 %/10 %", 0.05, 0.10),)


def test_mu_crit_matches_the_discriminant():
    # Closed form by hand: K = [[16, -5 + 25 mu], [-5, 25]]; (K11 - K22)^2 + 4 K12 K21 = 181 - 500 mu = 0.
    assert mu_crit(friction_oscillator()) == pytest.approx(181 / 500, rel=1e-13)


def test_symmetric_damping_mu_crit_matches_hurwitz_by_hand():
    # D = d I: H3 = d^2 (trK^2 - 4 det K + 2 d^2 trK) = 0 with trK = 41, det K = 375 + 125 mu
    # => mu = (181 + 2 * 0.49 * 41) / 500 = 0.44236 exactly.
    exact = (181 + 2 * 0.7**2 * 41) / 500
    assert exact == pytest.approx(0.44236, abs=1e-12)
    assert mu_crit(friction_oscillator(), 0.7, 0.7) == pytest.approx(exact, rel=1e-12)
    # Independent method: LAPACK spectral abscissa root (transversal crossing, so tight).
    assert _onset_by_eigenvalues(0.7, 0.7) == pytest.approx(exact, abs=1e-8)


def test_ziegler_damping_lowers_mu_crit_below_undamped():
    mc = mu_crit(friction_oscillator(), 0.01, 1.0)
    assert mc < 0.362 - 0.1  # the seed's "damping is robust" fails by a wide margin
    assert _onset_by_eigenvalues(0.01, 1.0) == pytest.approx(mc, abs=1e-7)


def test_ky_threshold_is_16_plus_sqrt85(ctx):
    res = ctx.stiffness_sweep("ky_N_per_m")
    # Discriminant in ky at mu = 0.5 (by hand): ky^2 - 32 ky + 171 = 0 -> 16 -+ sqrt(85).
    assert max(res.main.closed_form["critical_values"]) == pytest.approx(16 + math.sqrt(85), rel=1e-12)
    # Eigenvalue-located edges, limited by the defective-coalescence accuracy (NOTES: ~1e-6).
    lo, hi = res.unstable_intervals[0]
    assert (lo, hi) == pytest.approx((16 - math.sqrt(85), 16 + math.sqrt(85)), abs=1e-6)


def test_ky_oscillation_verdict_follows_the_floquet_exponent(ctx):
    (c,) = claim_ky_oscillation(ctx)
    fr = ctx.ky_oscillation_floquet
    assert fr.exponent_per_s > 0.05  # divergent overall (seed) although 49 % of the period is frozen-stable
    assert c.holds == "yes"


def test_calibrated_main_model_matches_the_contract_fixture(ctx):
    n = ctx.main.nominal
    for k, v in MAIN.items():
        assert n[k] == pytest.approx(v, rel=1e-6), k


def test_hosts_are_the_shipped_problems_hosts(ctx):
    """The claims load the problems instead of restating them: the same hosts as seed_study.hosts."""
    assert (ctx.main_name, ctx.variant_name) == (MAIN_NAME, VARIANT_NAME)
    assert dict(ctx.main.nominal) == dict(shipped_host(MAIN_NAME))
    assert dict(ctx.variant.nominal) == VARIANT
    assert ctx.calibration_spec.multistart == 8  # the problem's own calibration section
    assert ctx.target_frequency_hz == 260.0 and ctx.target_growth_rate_per_s == 12.8
    # The base model is the seed_study problem's model section.
    assert dict(ctx.base.nominal) == dict(friction_oscillator().nominal)


def test_seed_time_domain_runs_keep_their_durations(ctx):
    """Regimes 20 s, critical 100 s, nonlinear 40 s, all from x(0) = 0.01 m (ClaimContext.baselines)."""
    study = ctx.baselines
    durations = {(r.scenario, r.design): r.trajectory.duration_s for r in study.runs}
    assert durations == {("mu_0.2", "no_tmd"): 20.0, ("mu_0.362", "no_tmd"): 100.0, ("mu_0.4", "no_tmd"): 20.0,
                         ("geometric_mu_0.5", "geometric_consistent"): 40.0,
                         ("geometric_mu_0.5", "geometric_seed"): 40.0, ("geometric_mu_0.5", "linear"): 40.0}
    for r in study.runs:
        assert r.trajectory.dof("x")[0] == 0.01 and r.trajectory.dof("y")[0] == 0.0
    assert study.run("geometric_mu_0.5", "geometric_seed").anchor_distance_m == 1.0


@pytest.mark.parametrize("values, sign, key", [(MAIN, +1, MAIN_NAME), (VARIANT, -1, VARIANT_NAME)])
def test_seed_tmd_verdict_per_model_matches_direct_eigenvalues(result, values, sign, key):
    """The 5 %/10 % TMD tuned to 260 Hz: destabilising on the main model, stabilising on the variant."""
    host = friction_oscillator(values)
    m, k, d = tmd_si(0.05, 1.0, 0.10, 1.0, 2 * math.pi * 260.0)
    model = with_tmds(host, [TMD("tmd1", "y", m, k, d, 1.0, 260.0)])
    sigma = float(spectral_abscissa(np.array(model.state_function(model.parameter_vector()))))
    assert np.sign(sigma) == sign and abs(sigma) > 5.0
    (row,) = [c for c in result.claims if c.section == "Conclusion" and "effectively stabilises" in c.claim_text
              and c.model.startswith(key)]
    assert row.holds == ("yes" if sign < 0 else "no")


def test_progressive_failure_time_is_explained_by_the_nominal_growth_rate(result):
    # ln(1e6) / 12.8 = 1.079 s: the seed's "fails around t = 1 s" needs no drift.
    rows = [c for c in result.claims if c.section == "Progressive Oscillation" and "without TMD" in c.claim_text]
    assert len(rows) == 2 and all(f"{math.log(1e6) / 12.8:.2f} s" in c.tmd_value for c in rows)


def test_problem_file_sections_validate():
    """problems/seed_study.yaml: seed base model + a claims section naming the problems it loads."""
    import pathlib

    import yaml

    from tmd_design.spec.model import FrictionModelSpec

    data = yaml.safe_load((pathlib.Path(__file__).parents[1] / "problems" / "seed_study.yaml").read_text())
    spec = ClaimsSpec.model_validate(data["claims"])
    assert spec.enabled and spec.alternatives
    assert (spec.main_problem, spec.variant_problem) == ("brake_moan_260hz.yaml", "seed_tmd_variant.yaml")
    assert (spec.main_problem, spec.variant_problem) == (ClaimsSpec().main_problem, ClaimsSpec().variant_problem)
    assert all((problem_path("seed_study").parent / f).is_file() for f in (spec.main_problem, spec.variant_problem))
    params = FrictionModelSpec.model_validate(data["model"]).parameters
    assert (params.kx_N_per_m, params.ky_N_per_m, params.kc_N_per_m, params.m_kg) == (11.0, 20.0, 10.0, 1.0)


def test_disabled_and_strict_spec(ctx, tmp_path):
    assert run_claims(ClaimsSpec(enabled=False), ctx.base, tmp_path, QUIET).claims == ()
    with pytest.raises(ValidationError):
        ClaimsSpec(enabled=True, unknown=1)
    with pytest.raises(ValidationError):
        ClaimsSpec(main_problem="brake_moan_260hz")
    with pytest.raises(ProblemError, match="claims.main_problem: problem file not found"):
        ClaimContext.load(ClaimsSpec(), ctx.base, tmp_path, QUIET)
    with pytest.raises(ProblemError, match="no calibration section"):
        ClaimContext.load(ClaimsSpec(main_problem="seed_tmd_variant.yaml"), ctx.base, problem_path("seed_study").parent)
