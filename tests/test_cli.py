"""The command line end to end on the shipped seed problem, and atomic output."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tmd_design.cli import main

ROOT = Path(__file__).resolve().parents[1]
SEED = ROOT / "problems" / "seed_2dof_baseline.yaml"


@pytest.fixture(scope="module")
def seed_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("results")
    proc = subprocess.run([sys.executable, "-m", "tmd_design", str(SEED), "--out", str(out), "--quiet"],
                          capture_output=True, text=True, cwd=ROOT)
    return proc, out / "seed_2dof_baseline"


def test_seed_problem_writes_report_summary_and_figures(seed_run):
    proc, folder = seed_run
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""  # --quiet
    assert (folder / "report.md").exists()
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["status"] == "ok"
    assert set(summary["versions"]) >= {"tmd_design", "casadi", "numpy"}
    for fig in (folder / "report.md").read_text().split("](figures/")[1:]:
        assert (folder / "figures" / fig.split(")")[0]).exists()


def test_seed_problem_critical_values_are_exact(seed_run):
    # Exact values: discriminant roots (undamped) and Hurwitz roots (damped), derived in
    # tests/test_sweeps.py; 1e-6 relative as the issue demands.
    _, folder = seed_run
    studies = {s["name"]: s for s in json.loads((folder / "summary.json").read_text())["studies"]}
    exact = {
        "mu_undamped": [0.362],
        "ky_at_mu_0p5": [16 - 85**0.5, 16 + 85**0.5],
        "mu_symmetric_damping": [0.44236],
    }
    for name, values in exact.items():
        assert studies[name]["critical_values"] == pytest.approx(values, rel=1e-6)
    for s in studies.values():
        if s["kind"] == "sweep" and s["closed_form"]:
            assert s["critical_values"] == pytest.approx(s["closed_form"]["critical_values"], rel=1e-6)


def test_bad_input_leaves_an_existing_report_untouched(seed_run, tmp_path, capsys):
    _, folder = seed_run
    out = tmp_path / "results"
    shutil.copytree(folder, out / "seed_2dof_baseline")
    before = (out / "seed_2dof_baseline" / "summary.json").read_bytes()
    bad = tmp_path / "seed_2dof_baseline.yaml"
    bad.write_text(SEED.read_text().replace("m_kg: 1.0", "m_kg: -1.0"))
    assert main([str(bad), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"{bad}:") and "m_kg: expected a value > 0" in err
    assert (out / "seed_2dof_baseline" / "summary.json").read_bytes() == before
    assert [p.name for p in out.iterdir()] == ["seed_2dof_baseline"]  # no temporary folders left


def test_a_run_failing_midway_keeps_the_old_report(tmp_path, monkeypatch):
    from tmd_design.report import write as write_mod

    out = tmp_path / "results"
    assert main([str(SEED), "--out", str(out), "--quiet"]) == 0
    before = (out / "seed_2dof_baseline" / "summary.json").read_bytes()

    def broken(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(write_mod, "document", broken)
    # An unexpected error is one line and exit 1 (a batch goes on), never a lost report.
    assert main([str(SEED), "--out", str(out), "--quiet"]) == 1
    assert (out / "seed_2dof_baseline" / "summary.json").read_bytes() == before
    visible = [p.name for p in out.iterdir() if not p.name.endswith(".lock")]
    assert visible == ["seed_2dof_baseline"]


def test_validate_only_writes_nothing(tmp_path):
    assert main([str(SEED), "--validate", "--quiet", "--out", str(tmp_path / "r")]) == 0
    assert not (tmp_path / "r").exists()


def test_help_runs():
    proc = subprocess.run([sys.executable, "-m", "tmd_design", "--help"], capture_output=True, text=True)
    assert proc.returncode == 0 and "--validate" in proc.stdout
