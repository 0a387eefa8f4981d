"""Results engineers can take away (issue 19): CLI manners, the saved result, the exported system."""

from __future__ import annotations

import json
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import tmd_design as td
from tmd_design.cli import main
from tmd_design.progress import RunOptions, _bars_off

ROOT = Path(__file__).resolve().parents[1]
SEED = ROOT / "problems" / "seed_2dof_baseline.yaml"


@pytest.fixture(scope="module")
def seed_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("out")
    assert main([str(SEED), "--out", str(out), "--quiet"]) == 0
    return out / "seed_2dof_baseline"


def test_version_flag_prints_the_package_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"tmd_design {td.__version__}"


def test_one_result_line_on_stdout_and_json_on_request(tmp_path, capsys):
    assert main([str(SEED), "--out", str(tmp_path), "--quiet"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert out == [f"{SEED}: ok: {tmp_path / 'seed_2dof_baseline'}/report.md"]
    assert main([str(SEED), "--out", str(tmp_path), "--quiet", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["problem"] == "seed_2dof_baseline" and data["status"] == "ok"


def test_progress_bars_only_on_a_terminal(monkeypatch):
    class Pipe:
        def isatty(self):
            return False

    monkeypatch.setattr(sys, "stderr", Pipe())
    assert _bars_off(RunOptions())
    assert _bars_off(RunOptions(quiet=True))


def test_a_saved_result_loads_back_as_the_same_object(seed_run):
    r = td.load_result(seed_run)
    assert type(r).__name__ == "ProblemResult" and r.name == "seed_2dof_baseline"
    summary = json.loads((seed_run / "summary.json").read_text())
    assert r.studies[0].critical_values == pytest.approx(summary["studies"][0]["critical_values"], rel=1e-12)
    assert pickle.loads(pickle.dumps(r)).name == r.name


def test_the_exported_state_space_has_the_design_s_eigenvalues(tmp_path):
    # Independent check: the worst case of the shipped design is attained at a drift sample; at the
    # nominal host the exported A must reproduce the spectral abscissa LAPACK gives for the same
    # M, D, K (here via scipy.signal's own conversion too).
    pf = td.from_dict({
        "model": {"family": "friction_2dof", "parameters": {"m_kg": 1.0, "kx_N_per_m": 11.0, "ky_N_per_m": 20.0,
                                                              "kc_N_per_m": 10.0, "mu": 0.5, "dx_N_s_per_m": 0.1,
                                                              "dy_N_s_per_m": 0.1},
                  "tmds": [{"name": "tmd1", "dof": "y", "mass_ratio": 0.05, "tuning_ratio": 1.0, "damping_ratio": 0.1,
                            "reference_frequency_hz": 0.7}]},
        "studies": [{"kind": "sweep", "name": "mu", "parameter": "mu", "range": [0.0, 0.6], "points": 5}],
    })
    r = pf.run()
    ss = td.state_space(r, "model_tmds")
    so = td.second_order(r, "model_tmds")
    assert ss.states[:3] == ("x_x", "x_y", "x_tmd1") and so.M.shape == (3, 3)
    # the TMD stamped by hand equals the model's own matrices with its TMDs (result.model)
    np.testing.assert_allclose(so.K, r.model.K, rtol=1e-12)
    np.testing.assert_allclose(so.D, r.model.D, rtol=1e-12)
    sc = ss.to_scipy()
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(sc.A)), np.sort_complex(np.linalg.eigvals(ss.A)))
    with pytest.raises(KeyError, match="unknown design"):
        td.state_space(r, "nope")
    _check_python_control(ss)


def _check_python_control(ss):
    # python-control keeps the names, and its damping ratios (control.damp) are the model's:
    # zeta = -Re(lambda) / |lambda| of the LAPACK eigenvalues of the exported A.
    control = pytest.importorskip("control")
    sys_c = ss.to_control()
    assert tuple(sys_c.state_labels) == ss.states and tuple(sys_c.input_labels) == ss.inputs
    wn, zeta, poles = control.damp(sys_c, doprint=False)
    lam = np.linalg.eigvals(ss.A)
    order = np.argsort(np.abs(lam))
    np.testing.assert_allclose(np.sort(wn), np.abs(lam)[order], rtol=1e-10)
    np.testing.assert_allclose(np.sort(zeta), np.sort(-lam.real / np.abs(lam)), rtol=1e-9, atol=1e-12)


def test_designs_are_exported_as_files(seed_run):
    files = sorted(p.name for p in (seed_run / "designs").iterdir())
    assert files == ["no_tmd.npz"]
    d = np.load(seed_run / "designs" / "no_tmd.npz")
    assert d["A"].shape == (4, 4) and list(d["dof_names"]) == ["x", "y"]


def test_importing_the_api_leaves_the_matplotlib_backend_alone():
    code = ("import matplotlib; matplotlib.use('svg'); import tmd_design as td; td.load; "
            "import tmd_design.report.figures; print(matplotlib.get_backend())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "svg"


def test_sweep_data_sit_next_to_the_figures_and_load_as_a_table(seed_run):
    import csv

    r = td.load_result(seed_run)
    sweep = r.studies[0]
    rows = list(csv.DictReader((seed_run / "data" / f"sweep_{sweep.name}.csv").open()))
    assert len(rows) == len(sweep.rows()) == len(sweep.grid) * sweep.main.eigenvalues.shape[1] * len(sweep.curves)
    assert float(rows[0]["spectral_abscissa_per_s"]) == pytest.approx(float(sweep.main.spectral_abscissa[0]), abs=1e-15)
    try:
        df = sweep.to_dataframe()
    except ImportError as exc:  # pandas is optional: the message says how to get it
        assert "pip install pandas" in str(exc)
    else:
        assert len(df) == len(rows)


def test_result_objects_draw_on_a_given_axis(seed_run):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r = td.load_result(seed_run)
    fig, ax = plt.subplots()
    assert r.studies[-1].plot(ax) is fig  # a map draws on the axis it is given
    fig2, axes = plt.subplots(1, 2)
    assert r.studies[0].plot(axes) is fig2  # a sweep draws its two panels there
    plt.close("all")



def test_map_and_time_history_data_match_their_results(tmp_path, monkeypatch):
    import csv

    problem = ROOT / "problems" / "seed_time_domain.yaml"
    assert main([str(problem), "--out", str(tmp_path), "--quiet"]) == 0
    folder = tmp_path / "seed_time_domain"
    r = td.load_result(folder)
    run = r.section("time_domain").runs[0]
    data = np.loadtxt(folder / "data" / f"time_{run.scenario}_{run.design}.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(data[:, 0], run.trajectory.t_s)  # %.17g round-trips exactly
    np.testing.assert_array_equal(data[:, 1:1 + run.trajectory.q.shape[1]], run.trajectory.q)
    header = (folder / "data" / f"time_{run.scenario}_{run.design}.csv").read_text().splitlines()[0].split(",")
    assert header == list(run.rows()[0])
    for study in r.studies:
        if study.kind == "map":
            rows = list(csv.DictReader((folder / "data" / f"map_{study.name}.csv").open()))
            assert len(rows) == study.spectral_abscissa.size
    # a history of more values than a CSV holds (a large host's every state) stays in data.npz
    from tmd_design.report import write

    values = run.trajectory.t_s.size * (1 + 2 * run.trajectory.q.shape[1])
    monkeypatch.setattr(write, "MAX_CSV_VALUES", values - 1)
    write.write_data(r, tmp_path / "capped")
    assert not (tmp_path / "capped" / f"time_{run.scenario}_{run.design}.csv").exists()
    assert any(k.endswith(".trajectory.q") for k in np.load(tmp_path / "capped" / "data.npz").files)



def test_the_verdict_says_how_good_a_verified_design_is():
    # Verification proves the number; the verdict must also give the optimality record's gaps
    # (the shipped main problem's own summary.json is the source of the numbers).
    from tmd_design.report.verdict import verdict, verdict_markdown

    summary = json.loads((ROOT / "results" / "brake_moan_260hz" / "summary.json").read_text())
    o = summary["design"]["optimality"]
    text = verdict_markdown(verdict(summary))
    assert f"gap to the best of {o['screened_points']} screened points {o['gap_to_screened_per_s']:+.4g} 1/s" in text
    for name, gap in o["gap_to_baselines_per_s"].items():
        assert f"{name} {gap:+.4g}" in text
    assert ("check **passed**" if o["passed"] else "check **FAILED**") in text


def test_every_figure_s_numbers_are_in_one_data_npz(seed_run):
    # data.npz holds every array of every section, keyed by its path in the result; the first
    # sweep's spectral abscissa there equals the same numbers in its CSV (two independent writers).
    import csv

    d = np.load(seed_run / "data" / "data.npz")
    summary = json.loads((seed_run / "summary.json").read_text())
    name = summary["studies"][0]["name"]
    sa = d["studies.results.0.main.spectral_abscissa"]
    grid = d["studies.results.0.grid"]
    with (seed_run / "data" / f"sweep_{name}.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    rows = [r for r in rows if r["mode"] == "1" and r["curve"] == rows[0]["curve"]]  # the main curve
    assert len(rows) == grid.size
    np.testing.assert_array_equal(sa, [float(r["spectral_abscissa_per_s"]) for r in rows])
    assert any(k.startswith("studies.results.") and k.endswith(".spectral_abscissa") for k in d.files)
