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
