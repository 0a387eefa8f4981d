"""The ``nondimensional`` YAML section and the runner end to end (small grids)."""

from __future__ import annotations

import json
import pickle

import numpy as np
import pytest
from pydantic import ValidationError

from tmd_design.core import TMD
from tmd_design.nondim import run_nondimensional
from tmd_design.progress import RunOptions
from tmd_design.report.figures import Figures, figure
from tmd_design.report.render import nondimensional as render
from tmd_design.spec.nondim import NondimensionalSpec
from tmd_design.seed_study.hosts import shipped_host

HIGH_EDGE = shipped_host("brake_moan_260hz")

CALIBRATED = dict(HIGH_EDGE)
W = 2 * np.pi * 260.0


def test_spec_defaults_and_strictness():
    s = NondimensionalSpec()
    assert s.pi2_range == (0.5, 1.5) and s.collapse_samples == 200
    with pytest.raises(ValidationError):
        NondimensionalSpec(pi1_rang=(0, 1))  # unknown key
    with pytest.raises(ValidationError):
        NondimensionalSpec(pi1_range=(1.0, 0.5))  # unordered
    with pytest.raises(ValidationError):
        NondimensionalSpec(collapse_alpha_deg_range=(0.0, 45.0))  # Pi3 = 0 cannot fix kappa
    with pytest.raises(ValidationError):
        NondimensionalSpec(marks=[{"label": "x", "pi1": -0.1, "pi2": 1.0}])
    s = NondimensionalSpec.model_validate({"marks": [{"label": "seed", "pi1": 0.45, "pi2": 0.8}],
                                           "collapse_families": ["contact"]})
    assert s.marks[0].pi2 == 0.8


def test_runner_summary_and_report(tmp_path):
    spec = NondimensionalSpec(pi1_points=15, pi2_points=9, boundary_points=7, design_points=7,
                              collapse_samples=8, marks=[{"label": "seed", "pi1": 0.45, "pi2": 0.8}])
    tmd = TMD("tmd1", "y", 0.05, 0.05 * W**2, 2 * 0.1 * 0.05 * W, 1.0, 260.0)
    res = run_nondimensional(spec, CALIBRATED, "springs", [tmd], RunOptions(quiet=True), "calibrated brake moan")
    summary = json.loads(json.dumps(render.summary(res), allow_nan=False))
    assert summary["round_trip"]["eigenvalue_rel_error"] < 1e-12
    assert summary["groups"]["pi1_mu_KN"] == pytest.approx(CALIBRATED["mu"] * 1.25, rel=1e-12)  # KN = 1 + Ks/2
    assert summary["pi_map"]["boundary_max_abs_error_closed_form_vs_numeric"] < 1e-8
    assert summary["collapse"]["two_groups_determine_stability"] is False
    assert [m["label"] for m in summary["pi_map"]["marks"]] == ["calibrated brake moan", "seed"]
    md = render.markdown(res, Figures(tmp_path / "fig", "fig"))
    for name in ("nondim_pi_map.png", "nondim_design_map.png", "nondim_collapse.png"):
        assert (tmp_path / "fig" / name).stat().st_size > 1000
        assert f"fig/{name}" in md
    assert "sign error" in md and "does not hold" in md
    # The section body only: the heading comes from the pipeline's stage list.
    assert not md.lstrip().startswith("#") and "### Groups of calibrated brake moan" in md
    # Schema 2: the collapse check's random seed; the TMD's groups refer to m and w0.
    assert summary["collapse"]["random_seed"] == spec.collapse_random_seed and "seed" not in summary["collapse"]
    t = summary["groups"]["tmds"][0]
    assert t["tuning_ratio_w0"] == pytest.approx(W / summary["omega0_rad_per_s"], rel=1e-12)
    assert t["tuning_ratio_w2"] == pytest.approx(t["tuning_ratio_w0"] / 1.25**0.5, rel=1e-12)
    # Plain data: the result pickles and renders the same after the round trip.
    back = pickle.loads(pickle.dumps(res))
    assert json.dumps(render.summary(back), allow_nan=False) == json.dumps(render.summary(res), allow_nan=False)
    # draw_* draw on given axes.
    fig, ax = figure()
    assert render.draw_pi_map(res.pi_map, ax) is fig
    fig, ax = figure()
    assert render.draw_design_map(res.design_map, ax) is fig
    fig, axes = figure(1, 2)
    assert render.draw_collapse(res.collapse, axes) is fig
