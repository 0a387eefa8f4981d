"""Every shipped problem validates, and the README's Python example runs as written."""

import os
import re
from pathlib import Path

import pytest

from tmd_design.cli import main

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = sorted((ROOT / "problems").glob("*.yaml"))


def test_there_are_shipped_problems():
    assert len(PROBLEMS) >= 6


@pytest.mark.parametrize("path", PROBLEMS, ids=[p.stem for p in PROBLEMS])
def test_shipped_problem_validates(path, capsys):
    assert main([str(path), "--validate", "--quiet"]) == 0, capsys.readouterr().err


def test_every_shipped_problem_has_its_report_in_results():
    missing = [p.stem for p in PROBLEMS if not (ROOT / "results" / p.stem / "summary.json").exists()]
    assert not missing, f"regenerate with: python -m tmd_design problems/*.yaml (missing {missing})"


def test_readme_python_example_runs(tmp_path, monkeypatch):
    text = (ROOT / "README.md").read_text()
    section = text.split("## Python API", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    monkeypatch.chdir(ROOT)
    code = code.replace('"my_results"', repr(str(tmp_path / "my_results")))
    code = code.replace('"mu_root_locus.png"', repr(str(tmp_path / "mu_root_locus.png")))
    exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "my_results" / "seed_2dof_baseline" / "summary.json").exists()
    assert (tmp_path / "mu_root_locus.png").exists()
    assert os.path.getsize(tmp_path / "mu_root_locus.png") > 1000
