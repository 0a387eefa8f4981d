"""Common quadratic Lyapunov certificates (cvxpy + Clarabel) for arbitrarily fast drift."""

from __future__ import annotations

import json
import pathlib
import pickle

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from tmd_design.certificates import (
    NOT_A_PROOF,
    CertificatesStudy,
    LMISettings,
    certified_decay_rate,
    drift_family,
    lyapunov_certificate,
    run_certificates,
    solve_vertex_lmi,
    widest_certified_interval,
    widest_stable_half_width,
)
from tmd_design.core import TMD
from tmd_design.models import friction_oscillator, with_tmds
from tmd_design.report import render as dispatch
from tmd_design.report.figures import Figures
from tmd_design.report.render import certificates as render
from tmd_design.spec.certificates import CertificatesSpec
from tmd_design.seed_study.hosts import shipped_host

LOW_EDGE = shipped_host("seed_tmd_variant")

W_REF = 2 * np.pi * 260.0
KY = "ky_N_per_m"
LOW_EDGE = dict(LOW_EDGE)
SEED_DAMPED = {"mu": 0.2, "dx_N_s_per_m": 0.1, "dy_N_s_per_m": 0.1}


@pytest.fixture(scope="module")
def low_tmd():
    tmd = TMD.from_ratios("t", "y", 0.05, 1.0, 0.1, 1.0, 260.0)  # host mass 1 kg, tuned against 260 Hz (W_REF)
    return with_tmds(friction_oscillator(LOW_EDGE), [tmd])


def test_point_interval_recovers_frozen_decay_rate(low_tmd):
    """On a near-point interval a Lyapunov P exists iff beta < -spectral abscissa (Lyapunov's theorem)."""
    fam = drift_family(low_tmd, KY, {}, W_REF)
    decay = -fam.spectral_abscissa(np.array([1.0]))[0] * W_REF
    iv = (1.0 - 1e-7, 1.0 + 1e-7)
    ok = lyapunov_certificate(low_tmd, KY, iv, {}, W_REF, 0.97 * decay)
    assert ok.certified and ok.status == "optimal"
    assert ok.p_min_eig > 0 and max(ok.vertex_margins) < 0
    # Above the decay rate of the vertex itself no P can exist: rejection is necessary here.
    bad = lyapunov_certificate(low_tmd, KY, iv, {}, W_REF, 1.03 * decay)
    assert not bad.certified


def test_returned_P_checked_independently(low_tmd):
    """Re-solve with cvxpy and re-check the vertex inequalities with numpy (not the solver's word)."""
    fam = drift_family(low_tmd, KY, {}, W_REF)
    s = solve_vertex_lmi(fam, (0.95, 1.05), 0.0)
    assert s.certified
    assert s.p_condition < LMISettings().max_condition
    assert all(m < 0 for m in s.vertex_margins)


def test_lmi_bounded_by_frozen_time(low_tmd):
    """A common P on [r1, r2] implies the frozen decay rate at each r: LMI rate <= frozen certificate."""
    iv = (0.9, 1.1)
    L = widest_certified_interval(low_tmd, KY, iv, {}, W_REF, settings=LMISettings(width_tolerance=5e-3))
    frozen = certified_decay_rate(low_tmd, KY, iv, {}, W_REF)
    assert L.interval_certified
    assert 0 < L.interval_decay_rate_per_s <= frozen.decay_rate_per_s * (1 + 1e-9)
    fam = drift_family(low_tmd, KY, {}, W_REF)
    r = np.linspace(*L.widest_interval, 201)
    assert fam.spectral_abscissa(r).max() < 0  # arbitrary-variation interval is frozen-stable too
    # arbitrary variation certified only inside the frozen-time stable interval (up to the LMI's width tolerance)
    assert 0 < L.widest_half_width <= widest_stable_half_width(fam, tolerance=1e-6) + 5e-3
    summ = render.summary_lmi(L)
    json.dumps(summ, allow_nan=False)
    assert summ["solver"] == "CLARABEL" and summ["note"] == NOT_A_PROOF
    assert sum(summ["status_counts"].values()) == summ["n_solves"] == len(L.solves)


def _floquet_radius(A0: np.ndarray, A1: np.ndarray, eps: float, omega: float) -> float:
    """Spectral radius of the monodromy matrix of z' = (A0 + (1 + eps sin(omega tau)) A1) z."""
    n = A0.shape[0]
    f = lambda t, z: ((A0 + (1 + eps * np.sin(omega * t)) * A1) @ z.reshape(n, n)).ravel()  # noqa: E731
    sol = solve_ivp(f, (0.0, 2 * np.pi / omega), np.eye(n).ravel(), rtol=1e-10, atol=1e-12)
    return float(np.abs(np.linalg.eigvals(sol.y[:, -1].reshape(n, n))).max())


def test_seed_lmi_failure_is_genuine_parametric_resonance():
    """Seed (mu 0.2, d 0.1): frozen-stable on [0.7, 1.3], LMI fails there, and Floquet shows why.

    r(tau) = 1 + 0.3 sin(2 tau) (twice the nondimensional frequency 1.0 of the upper mode with
    omega_ref = 5 rad/s) gives a monodromy spectral radius > 1 (parametric resonance): fast
    variation really destabilises. Inside the LMI-certified interval the same resonant forcing
    decays, at least as fast as the certified rate.
    """
    model = friction_oscillator(SEED_DAMPED)
    fam = drift_family(model, KY, {}, 5.0)
    frozen = certified_decay_rate(model, KY, (0.7, 1.3), {}, 5.0)
    assert frozen.certified
    L = widest_certified_interval(model, KY, (0.7, 1.3), {}, 5.0, settings=LMISettings(width_tolerance=2e-3))
    assert not L.interval_certified
    A0, A1 = fam.affine_state_matrix((0.7, 1.3))
    assert _floquet_radius(A0, A1, 0.3, 2.0) > 1.05
    w = L.widest_half_width
    assert w is not None and 0.01 < w < 0.3
    beta = L.widest_decay_rate_per_s / 5.0
    rho = _floquet_radius(A0, A1, 0.98 * w, 2.0)
    # V = z'Pz decays like exp(-2 beta tau): |z| <= sqrt(cond P) exp(-beta T) |z0|, with the
    # spectral radius of M^k bounded accordingly; one period suffices for rho < 1 here.
    assert rho < 1.0
    assert rho <= np.exp(-beta * np.pi) * (1 + 1e-6)  # T = 2 pi / 2


def test_refuses_non_affine_state_matrix():
    model = friction_oscillator(SEED_DAMPED)
    with pytest.raises(ValueError):
        lyapunov_certificate(model, "m_kg", (0.9, 1.1), {}, 5.0)
    with pytest.raises(ValueError, match="affine"):
        widest_certified_interval(model, "alpha_deg", (0.9, 1.1), {}, 5.0)


@pytest.fixture(scope="module")
def run_result(low_tmd):
    spec = CertificatesSpec(range=(0.9, 1.1), grid_points=2001, lmi={"width_tolerance": 1e-2})
    return run_certificates(low_tmd, spec, {}, W_REF)


def test_run_certificates_summary_and_report(run_result, tmp_path: pathlib.Path):
    res = run_result
    summ = render.summary(res)
    json.dumps(summ, allow_nan=False)
    assert summ["frozen_time"]["certified"]
    assert summ["arbitrary_variation"]["solver"] == "CLARABEL"
    assert summ["arbitrary_variation"]["status_counts"]
    md = render.markdown(res, Figures(tmp_path / "fig", "fig"))
    assert (tmp_path / "fig" / "certificates.png").stat().st_size > 1000
    assert "fig/certificates.png" in md and "not a proof of instability" in md


def test_results_pickle(run_result):
    """Results are plain data: they pickle, and the copy renders the same summary."""
    study = CertificatesStudy((("t", run_result),))
    for obj in (run_result, study, run_result.frozen, run_result.lmi, run_result.frozen.grid):
        pickle.loads(pickle.dumps(obj))
    copy = pickle.loads(pickle.dumps(study))
    assert json.dumps(dispatch.summary(copy), allow_nan=False) == json.dumps(dispatch.summary(study), allow_nan=False)
    np.testing.assert_array_equal(copy.get("t").frozen.grid.spectral_abscissa_per_s,
                                  run_result.frozen.grid.spectral_abscissa_per_s)


def test_stage_renderer_writes_figures(run_result, tmp_path: pathlib.Path):
    """The stage result: summary keyed by design (schema 2 names), Markdown linking existing figures."""
    study = CertificatesStudy((("a", run_result), ("b", run_result)))
    summ = dispatch.summary(study)
    json.dumps(summ, allow_nan=False)
    assert list(summ) == ["a", "b"]
    frozen, arb = summ["a"]["frozen_time"], summ["a"]["arbitrary_variation"]
    assert frozen["certified"] and frozen["decay_rate_per_s"] == run_result.frozen.decay_rate_per_s
    assert frozen["interval_factor"] == [0.9, 1.1] and "grid" in frozen
    assert {"widest_interval_factor", "widest_decay_rate_per_s", "reference_omega_rad_per_s"} <= set(arb)
    assert "certificate_time_s" in summ["a"] and "solve_time_s" in arb["solves"][0]
    figures = Figures(tmp_path / "figures")
    md = dispatch.markdown(study, figures)
    assert not md.startswith("## ") and "### Certificates: a" in md and "### Certificates: b" in md
    for stem in ("certificates_a", "certificates_b"):
        assert f"(figures/{stem}.png)" in md
        assert (tmp_path / "figures" / f"{stem}.png").stat().st_size > 1000
    fig = render.draw_certificate(run_result)
    assert fig.axes and fig.axes[0].get_lines()


def test_spec_validation():
    s = CertificatesSpec()
    assert s.range == (0.7, 1.3) and s.parameter == "ky_drift" and s.lmi.solver == "CLARABEL" and s.grid_points == 20001
    with pytest.raises(ValueError):
        CertificatesSpec(unknown=1)
    with pytest.raises(ValueError):  # the schema-1 name
        CertificatesSpec(interval=(0.7, 1.3))
    with pytest.raises(ValueError):
        CertificatesSpec(range=(1.3, 0.7))
    with pytest.raises(ValueError):
        CertificatesSpec(range=(-0.1, 1.3))
    with pytest.raises(ValueError):
        CertificatesSpec(lmi={"solver": "SCS"})
    with pytest.raises(ValueError):
        CertificatesSpec(lmi={"max_half_width": 1.0})
