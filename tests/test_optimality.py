"""Evidence of optimality, separate from verification: a poor local optimum is verified (its value
is the dense-grid truth) but a baseline beats it; the designer must notice, restart from the better
point in a global search, and report the gap in a local one."""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tmd_design.design import DesignStudy, solve, stage
from tmd_design.design.optimality import assess
from tmd_design.design.setup import setup
from tmd_design.models import matrix_model
from tmd_design.progress import RunOptions
from tmd_design.spec.design import DesignSpec

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from bench_scaling import chain  # noqa: E402

QUIET = RunOptions(quiet=True)
# On the 8-DOF chain host with a 5 % TMD on q8, two basins (measured from 8 Halton starts): tuning
# 1.254 reaches -18.61 1/s, tuning 1.077 only -17.39 1/s. The start below lies in the poor one
# (IPOPT from tuning 1.05 ends there at every damping ratio 0.012-0.1 tried).
POOR_START = np.array([[0.05, 1.05, 0.012]])


def _spec(search: str) -> tuple:
    M, D, Ks, Kf, mu, _ = chain(8)
    host = matrix_model(M, D, Ks, Kf, mu)
    spec = DesignSpec(reference_frequency_hz=260.0, tmds=[{"name": "t", "dof": "q8", "mass_ratio": 0.05}], multistart=1,
                      search=search, uncertain=[{"parameter": "mu", "range": [mu, 1.25 * mu], "samples": 11}],
                      tolerances={"as_scenarios": False},
                      baselines={"grid_resolution": 3, "differential_evolution": True, "de_popsize": 8, "de_maxiter": 40})
    return host, spec


@pytest.fixture(scope="module", params=["global", "local"])
def run(request):
    host, spec = _spec(request.param)
    s = setup(host, spec)
    cache: dict = {}
    first = solve.run_objective(s, "min_max_growth", QUIET, cache=cache, extra_starts=POOR_START)
    base = solve.run_baselines(s, "min_max_growth", 0.05, QUIET, cache)
    return request.param, s, first, solve._against_baselines(s, first, base, QUIET, cache, None)


def test_the_poor_local_optimum_is_verified_but_beaten(run):
    _, s, first, final = run
    # the value is the dense truth of that design, and differential evolution finds a better one
    assert first.verified and first.worst_case_growth_rate == pytest.approx(-17.39, abs=0.01)
    de = final.baseline("differential_evolution").worst_case_growth_rate
    assert de < first.worst_case_growth_rate - 1.0


def test_global_search_restarts_from_the_better_baseline(run):
    search, _, first, final = run
    if search != "global":
        pytest.skip("global search only")
    assert final.worst_case_growth_rate == pytest.approx(-18.61, abs=0.01) and final.verified
    o = final.optimality
    assert o.passed and o.gap_to_baselines["differential_evolution"] <= o.tolerance


def test_local_search_reports_the_gap_without_failing(run):
    search, _, first, final = run
    if search != "local":
        pytest.skip("local search only")
    assert np.allclose(final.x, first.x)
    o = final.optimality
    assert o.passed and o.gap_to_baselines["differential_evolution"] == pytest.approx(1.22, abs=0.02)
    assert "beaten by baseline differential_evolution" in o.reason


def test_a_global_design_beaten_by_a_baseline_fails_the_run(run):
    # The record of the poor design against the baselines it lost to, under a global search: a
    # failed check, and the design stage's outcome is a failure with the reason.
    _, s, first, final = run
    s_global = replace(s, spec=s.spec.model_copy(update={"search": "global"}))
    o = assess(s_global, "min_max_growth", first.x, first.worst_case_growth_rate, None, None, final.baselines,
               first.multistart)
    assert not o.passed and "differential_evolution" in o.reason
    out = stage.outcome(DesignStudy((replace(first, optimality=o),)))
    assert out.failed and any("not the best design found" in m for m in out.messages)


def test_parallel_starts_give_the_serial_answer(monkeypatch):
    # The starts' IPOPT solves run in forked workers on hosts of PARALLEL_MIN_DOF DOFs or more;
    # they are independent and deterministic, so every start ends where it ends in one process.
    from tmd_design.design import optimise

    host, spec = _spec("local")
    s = setup(host, spec)
    starts = POOR_START.repeat(3, 0) * [[1, 1, 1], [1, 1.1, 2], [1, 1.2, 4]]  # three basins' worth
    parallel = optimise.solve_starts(s, "min_max_growth", starts, 0.0)
    if parallel is None:
        pytest.skip("this machine cannot fork workers (one core or no fork)")
    serial = [s.problem.solve(s.scenarios, "min_max_growth", x0) for x0 in starts]
    for p, q in zip(parallel, serial):
        assert p.status == q.status and p.iterations == q.iterations
        np.testing.assert_array_equal(p.x, q.x)
