"""The baselines' shortcuts change their cost, never their answer.

Reference: the same baseline computed the plain way in the same test (every grid design on every
scenario; differential evolution with every trial evaluated in full). Both sides are LAPACK on
the same matrices, so the comparisons are exact.
"""

from __future__ import annotations

import numpy as np
import pytest

from tmd_design.design import baselines as bl
from tmd_design.design.solve import setup
from tmd_design.models import friction_oscillator
from tmd_design.seed_study.hosts import shipped_host
from tmd_design.spec.design import DesignSpec


@pytest.fixture(scope="module")
def high():
    return friction_oscillator(dict(shipped_host("brake_moan_260hz")))


@pytest.mark.parametrize("drift", [(0.7, 1.3), (0.97, 1.03)])
def test_grid_branch_and_bound_picks_what_the_full_grid_picks(high, drift):
    # (0.97, 1.03): a narrow drift whose worst case need not sit at the range's ends, so the
    # coarse bound (ends and middle) is weak and the nominal-corner tightening has to do the work
    s = setup(high, DesignSpec(uncertain=[{"range": drift, "samples": 9}], baselines={"enabled": False}))
    bounds = bl.grid_lower_bounds(s.ev, s.scenarios, 9)
    X, worst = bl.grid_evaluate(s.ev, s.scenarios, 9)
    assert np.array_equal(bounds.X, X)
    assert np.all(bounds.lower <= worst)  # a lower bound, exactly (subset of the same LAPACK values)
    for objective in ("min_max_growth", "min_mass"):
        for margin in (0.0, 5.0):
            i, n_full = bl.grid_pick_exact(s.ev, bounds, s.scenarios, objective, margin)
            assert i == bl.grid_pick(s.ev, X, worst, objective, margin)
            assert n_full < len(X) / 4  # and it is a shortcut
    assert np.all(bounds.lower <= worst)  # still, after the tightening


@pytest.mark.parametrize("objective", ["min_max_growth", "min_mass"])
def test_differential_evolution_with_early_rejection_is_the_same_run(high, objective):
    s = setup(high, DesignSpec(uncertain=[{"range": (0.7, 1.3), "samples": 7}], baselines={"enabled": False}))
    args = (s.ev, s.scenarios, s.axes, s.corners, s.counts, objective, 0.0, 3, 8, 40, 1e-8, 1e-2)
    full = bl.de(*args, early_rejection=False)
    fast = bl.de(*args, early_rejection=True)
    assert np.array_equal(fast.x, full.x)
    assert fast.settings["history_best"] == full.settings["history_best"]  # every generation's best
    assert fast.settings["nit"] == full.settings["nit"]
    assert fast.worst_case_growth_rate == full.worst_case_growth_rate
    assert full.settings["scenario_evaluations"] == full.settings["scenario_evaluations_full"]
    assert fast.settings["scenario_evaluations"] < 0.8 * full.settings["scenario_evaluations"]


def test_auto_grid_keeps_the_one_tmd_grid_work_for_any_tmd_count_and_size():
    from tmd_design.design import budget

    # the one-TMD grid of the seed study's size keeps its 21 points per variable
    assert budget.grid_resolution("auto", 3, 3) == 21 and budget.grid_resolution(9, 3, 3) == 9
    for n_dof in (3, 8, 12, 17, 33, 65):
        for n_free in (1, 2, 3, 6, 9):
            p = budget.grid_resolution("auto", n_dof, n_free)
            assert 2 <= p <= 21
            # at most the 21^3 designs at 8 DOFs (scaled by 1/n^3 beyond), unless at the floor
            assert p**n_free <= 21**3 * min(1.0, (budget.FULL_DOF / n_dof) ** 3) * (1 + 1e-9) or p == 2
    assert budget.grid_resolution("auto", 5, 6) == 4  # two TMDs: 4^6 = 4096 designs, not 21^6
    assert budget.grid_resolution("auto", 11, 9) == 2  # three TMDs: the box corners


def test_an_explicit_grid_too_large_for_its_variables_is_an_input_error():
    two = [{"name": "a", "dof": "x"}, {"name": "b", "dof": "y"}]
    with pytest.raises(ValueError, match=r"grid_resolution 21 over 6 free design variables is 85,766,121 "
                                         r"grid designs \(at most 1,000,000\); use auto or at most 10"):
        DesignSpec(tmds=two, baselines={"grid_resolution": 21})
    assert DesignSpec(tmds=two, baselines={"grid_resolution": 10}).baselines.grid_resolution == 10
    assert DesignSpec(tmds=two, baselines={"grid_resolution": 21, "enabled": False})  # no grid: no limit


def test_auto_differential_evolution_runs_on_small_hosts_and_says_why_it_did_not_on_a_large_one():
    from test_receptance import chain_host

    from tmd_design.design import budget
    from tmd_design.design.solve import design_tmd
    from tmd_design.progress import RunOptions

    # the shipped 2-DOF problem (3 DOFs with the TMD, 3 variables, 105 scenarios) runs it
    assert budget.de_enabled("auto", 3, 3, 105) and not budget.de_enabled(False, 3, 3, 105)
    assert not budget.de_enabled("auto", 11, 9, 383) and budget.de_enabled(True, 11, 9, 383)  # 8 DOFs x 3 TMDs
    host, f_hz, dof = chain_host(17)  # 18 DOFs with the TMD
    spec = DesignSpec(reference_frequency_hz=f_hz, tmds=[{"name": "t1", "dof": f"q{dof + 1}"}],
                      uncertain=[{"parameter": "stiffness_scale", "range": [0.9, 1.1], "samples": 21}])
    r = design_tmd(host, spec, RunOptions(quiet=True))
    names = [b.name for b in r.baselines]
    assert "differential_evolution" not in names
    assert f"grid_{budget.grid_resolution('auto', 18, 3)}" in names
    assert any(n.startswith("differential_evolution not run: baselines.differential_evolution is auto") for n in r.notes)
    assert r.verified and r.optimality is not None
