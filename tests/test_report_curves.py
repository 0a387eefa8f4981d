"""The design report's curves and maps on a host larger than the full-count size: fewer points,
every value still an exact LAPACK value, and the report says how many.

Reference: LAPACK eigenvalues of the host + TMD model assembled by ``models.with_tmds`` (the
symbolic model, independent of the designer's numeric assembly), at the map's grid designs.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_receptance import chain_host

from tmd_design.core import TMD
from tmd_design.design import budget
from tmd_design.design.result import DesignStudy
from tmd_design.design.scenarios import scenario_product
from tmd_design.design.setup import setup
from tmd_design.design.solve import design_tmd_all
from tmd_design.models import host_mass, state_matrix, with_tmds
from tmd_design.progress import RunOptions
from tmd_design.report.figures import Figures
from tmd_design.report.render import design as render
from tmd_design.spec.design import DesignSpec
from tmd_design.stability import spectral_abscissa


def test_counts_are_full_on_small_hosts_and_keep_a_maps_work_bounded_beyond():
    for size in range(2, budget.FULL_DOF + 1):
        assert budget.curve_points(601, size) == 601 and budget.curve_points(301, size) == 301
    for size in range(2, budget.MAP_FULL_DOF + 1):
        assert budget.map_points(size, 21) == budget.MAP_POINTS_FULL
    full_work = budget.MAP_POINTS_FULL**2 * 21 * budget.MAP_FULL_DOF**3
    for size in (13, 17, 22, 33, 65):
        for samples in (11, 21, 41):
            p = budget.map_points(size, samples)
            assert budget.MAP_POINTS_FLOOR <= p <= budget.MAP_POINTS_FULL and p % 2 == 1
            # the odd rounding may add up to one point per axis; the floor may exceed the budget
            assert (p - 2) ** 2 * samples * size**3 <= full_work or p == budget.MAP_POINTS_FLOOR
    for size in (9, 13, 17, 22, 33, 65):
        assert budget.CURVE_POINTS_FLOOR <= budget.curve_points(601, size) < 601


@pytest.fixture(scope="module")
def large_design():
    host, f_hz, dof = chain_host(14)  # 14 DOFs + 1 TMD: beyond FULL_DOF = 8 and MAP_FULL_DOF = 12
    spec = DesignSpec(reference_frequency_hz=f_hz, tmds=[{"name": "t1", "dof": f"q{dof + 1}"}],
                      baselines={"enabled": False},
                      uncertain=[{"parameter": "stiffness_scale", "range": [0.9, 1.1], "samples": 21}])
    return host, spec, design_tmd_all(host, spec, RunOptions(quiet=True), with_curves=True)[0]


def test_a_large_hosts_maps_and_curves_use_the_budgeted_counts(large_design):
    host, spec, r = large_design
    c, size = r.curves, host.n_dof + 1
    p = budget.map_points(size, 21)
    assert p < budget.MAP_POINTS_FULL
    assert [m.worst_growth_rate_per_s.shape for m in c.maps] == [(p, p), (p, p)]
    assert all(m.drift_samples == 21 for m in c.maps)
    assert len(c.drift[0].r) == budget.curve_points(601, size) < 601
    assert c.root_locus.shape == (budget.curve_points(301, size), size)
    # the optimum's drift curve never exceeds its verified worst case (same LAPACK, coarser line)
    assert c.drift[0].growth_rate_per_s.max() <= r.worst_case_growth_rate + 1e-9


def test_a_large_hosts_map_values_are_exact_lapack_worst_cases(large_design):
    host, spec, r = large_design
    m = r.curves.maps[1]  # at tuning ratio 1
    drift = scenario_product(host, setup(host, spec).axes, np.ones((1, 3))).uncertain[:, 0]
    t = spec.tmds[0]
    for i, j in ((0, 0), (len(m.mass_ratio) // 2, len(m.damping_ratio) - 1), (-1, 1)):
        tmd = TMD.from_ratios("t1", t.dof, float(m.mass_ratio[i]), m.tuning_ratio, float(m.damping_ratio[j]),
                              host_mass(host, t.dof), spec.reference_frequency_hz)
        model = with_tmds(host, [tmd])
        worst = max(spectral_abscissa(state_matrix(*model.evaluate({"stiffness_scale": float(r_)}))) for r_ in drift)
        # two assemblies of the same matrices: equal to rounding, sqrt(eps) x omega_ref where a
        # pair is near coalescence (a defective eigenvalue moves like the square root of a change)
        tol = np.sqrt(np.finfo(float).eps) * 2 * np.pi * spec.reference_frequency_hz
        assert m.worst_growth_rate_per_s[i, j] == pytest.approx(worst, abs=tol)


def test_the_report_states_a_budgeted_maps_grid(large_design, tmp_path):
    _, _, r = large_design
    p = r.curves.maps[0].mass_ratio.size
    text = render.markdown(DesignStudy((r,)), Figures(tmp_path))
    assert f"Each map: {p} x {p} designs, each the worst of 21 drift samples" in text
    assert f"fewer than the {budget.MAP_POINTS_FULL} x {budget.MAP_POINTS_FULL} of a small host" in text
