"""A careless or hostile user (issue 17): no input loses data, exhausts the machine, leaks a file,
crashes with a traceback, or passes an unstable design as ok."""

from __future__ import annotations

import copy
import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import tmd_design as td
from tmd_design.cli import main
from tmd_design.report.output import atomic_directory, safe_name

from test_schema import _paths  # every key path of a document (the schema's own property test)

ROOT = Path(__file__).resolve().parents[1]
SEED = ROOT / "problems" / "seed_2dof_baseline.yaml"
MAIN = ROOT / "problems" / "brake_moan_260hz.yaml"

HOST = """\
model:
  family: friction_2dof
  normal_force: springs
  parameters: {m_kg: 1.0, kx_N_per_m: 11.0, ky_N_per_m: 20.0, kc_N_per_m: 10.0, alpha_deg: 45.0,
               dx_N_s_per_m: 0.0, dy_N_s_per_m: 0.0, mu: 0.5}
"""
SWEEP = "studies: [{kind: sweep, name: mu, parameter: mu, range: [0.0, 0.6], points: 5}]\n"
# A 0.05-0.1 % TMD cannot stabilise the seed oscillator at mu = 0.5 (sampled worst +0.50 1/s).
TINY_TMD = HOST.replace("model:", "name: tiny_tmd\nmodel:") + textwrap.dedent("""\
    design:
      objective: min_max_growth
      reference_frequency_hz: 0.7
      tmds: [{name: tmd1, dof: y, mass_ratio: [0.0005, 0.001]}]
      uncertain: [{parameter: ky_drift, range: [0.9, 1.1], samples: 5}]
      multistart: 1
      baselines: {enabled: false}
    """)


def run_cli(args, capsys) -> tuple[int, str]:
    code = main([str(a) for a in args])
    return code, capsys.readouterr().err


def one_clean_line(err: str) -> str:
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


# ----------------------------------------------------------------------------------------------
# 1. data loss: report folders only ever inside --out


@pytest.mark.parametrize("stem", ["..", "...", "a..b"])
def test_a_dotted_file_name_never_makes_out_itself_the_report(tmp_path, capsys, stem):
    out = tmp_path / "out"
    out.mkdir()
    (out / "precious.txt").write_text("keep me")
    problem = tmp_path / f"{stem}.yaml"
    problem.write_text(HOST + SWEEP)  # no name: the file stem would name the folder
    code, _ = run_cli([problem, "--out", out, "--quiet"], capsys)
    assert code == 0
    assert (out / "precious.txt").read_text() == "keep me"
    folders = [p for p in out.iterdir() if p.is_dir()]
    assert [p.name for p in folders] == [safe_name(stem)]
    assert (folders[0] / "summary.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["out", problem.name])


def test_api_names_cannot_escape_the_results_root(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "precious.txt").write_text("keep me")
    for name in (".", "..", "../../evil", "x" * 300):
        folder = td.save(td.from_dict(yaml.safe_load(HOST + SWEEP), name=name).run(), out)
        assert folder.parent == out and len(folder.name) <= 100
    assert (out / "precious.txt").read_text() == "keep me"
    assert not (tmp_path / "evil").exists()


def test_safe_name_keeps_ordinary_names_and_neutralises_the_rest():
    assert safe_name("brake_moan_260hz") == "brake_moan_260hz"
    assert safe_name("..") == safe_name(".") == "problem"
    assert "/" not in safe_name("a/../b") and not safe_name("../x").startswith(".")
    assert len(safe_name("y" * 300)) == 100


# ----------------------------------------------------------------------------------------------
# 2. a design that misses its target is a failed run, for every objective


def test_an_unstable_min_max_design_fails_and_keeps_the_earlier_report(tmp_path, capsys):
    out = tmp_path / "out"
    good = tmp_path / "tiny_tmd.yaml"
    good.write_text(HOST.replace("model:", "name: tiny_tmd\nmodel:") + SWEEP)
    assert run_cli([good, "--out", out, "--quiet"], capsys)[0] == 0
    before = (out / "tiny_tmd" / "summary.json").read_bytes()
    good.write_text(TINY_TMD)
    code, err = run_cli([good, "--out", out, "--quiet"], capsys)
    assert code == 1
    assert "no design within the bounds meets spectral abscissa <= 0 1/s" in err
    assert (out / "tiny_tmd" / "summary.json").read_bytes() == before
    failed = json.loads((out / "tiny_tmd.failed" / "summary.json").read_text())
    assert failed["status"] == "failed"
    assert failed["design"]["feasible"] is False
    assert failed["design"]["worst_case_growth_rate_per_s"] > 0.0  # the design is unstable


def test_only_ipopt_success_statuses_count_as_solver_ok():
    from tmd_design.design.optimise import solver_ok
    from tmd_design.design.formulation import NLPSolution
    import numpy as np

    fields = NLPSolution.__dataclass_fields__
    base = {k: None for k in fields}
    base.update(x=np.zeros(3), status="Maximum_Iterations_Exceeded", success=False, primal_feasible=True)
    assert not solver_ok(NLPSolution(**{k: base[k] for k in fields}))
    base.update(status="Solve_Succeeded", success=True)
    assert solver_ok(NLPSolution(**{k: base[k] for k in fields}))


# ----------------------------------------------------------------------------------------------
# 3. resources: rejected before allocation, in bounded memory


_MEASURED = ("import resource, sys\nfrom tmd_design.cli import main\ncode = main(sys.argv[1:])\n"
             "print('peak_rss_kb', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)\n"
             "sys.exit(code)\n")


def _child_peak_rss_mb(args: list[str], timeout_s: float = 60.0) -> tuple[int, str, float]:
    """Exit code, stderr and the peak RSS [MB] of a CLI run in its own process (measured by itself,
    so the test process's own size and other children do not count)."""
    p = subprocess.run([sys.executable, "-c", _MEASURED, *args], capture_output=True, text=True, timeout=timeout_s)
    lines = p.stderr.strip().splitlines()
    peak = next(float(ln.split()[1]) for ln in reversed(lines) if ln.startswith("peak_rss_kb"))
    return p.returncode, "\n".join(ln for ln in lines if not ln.startswith("peak_rss_kb")), peak / 1024.0


BOMB = "".join(f"{c}: &{c} [{', '.join(['*' + p] * 9) if p else ', '.join(['x'] * 9)}]\n"
               for p, c in zip(["", "a", "b", "c", "d", "e", "f", "g", "h"], "abcdefghi"))


@pytest.mark.parametrize("case", ["alias_bomb", "deep_nesting", "huge_list", "fifo", "dev_zero"])
def test_hostile_files_are_refused_fast_in_bounded_memory(tmp_path, case):
    f = tmp_path / "p.yaml"
    if case == "alias_bomb":
        f.write_text(BOMB)  # 9**9 ~ 3.9e8 nodes if expanded
    elif case == "deep_nesting":
        f.write_text("a: " + "[" * 5000 + "]" * 5000 + "\n")
    elif case == "huge_list":
        f.write_text(HOST.replace("mu: 0.5}", "mu: 0.5}\n  extra: [" + "1.0, " * 1_000_000 + "1.0]"))
    elif case == "fifo":
        os.mkfifo(f)
    else:
        f = Path("/dev/zero")
    t0 = time.perf_counter()
    code, err, peak_mb = _child_peak_rss_mb([str(f), "--validate"])
    assert code == 2 and time.perf_counter() - t0 < 30
    one_clean_line(err)
    assert peak_mb < 1024, f"peak RSS {peak_mb:.0f} MB"


@pytest.mark.parametrize("edit, expect", [
    ("design.verification.dense_points", "at most 100001 points"),
    ("studies[0].samples", "expected a smaller value (le 2000000)"),
])
def test_point_and_sample_counts_have_upper_bounds(tmp_path, capsys, edit, expect):
    data = yaml.safe_load(HOST)
    if edit.startswith("design"):
        data["design"] = {"reference_frequency_hz": 0.7, "tmds": [{"name": "t", "dof": "y"}],
                          "verification": {"dense_points": 1_000_000_000}}
    else:
        data["studies"] = [{"kind": "monte_carlo", "name": "mc", "samples": 100_000_000,
                            "parameters": [{"parameter": "mu", "distribution": "uniform", "low": 0.1, "high": 0.2}]}]
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump(data))
    code, err = run_cli([f, "--validate"], capsys)
    assert code == 2
    line = one_clean_line(err)
    assert expect in line


def test_a_time_domain_run_too_long_to_store_names_the_memory(tmp_path):
    from tmd_design.timedomain.integrate import IntegratorOptions, _output_grid

    with pytest.raises(ValueError, match="GiB"):
        _output_grid(1e9, 2 * 3.141592653589793 * 260.0, IntegratorOptions())


# ----------------------------------------------------------------------------------------------
# 4. disclosure


def test_html_is_sanitised_and_embeds_only_its_own_figures(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    text = ("name: xss\ndescription: 'A <script>alert(1)</script> model <img src=\"/etc/hostname\"> "
            "and ![x](../../../../etc/hostname.png)'\n" + HOST + SWEEP)
    f.write_text(text)
    assert run_cli([f, "--out", tmp_path / "out", "--quiet"], capsys)[0] == 0
    html = (tmp_path / "out" / "xss" / "report.html").read_text()
    assert "<script" not in html and "alert(1)</script>" not in html
    assert "/etc/hostname" not in html
    assert html.count("data:image/png;base64,") >= 1  # its own figures are embedded


def test_matrix_file_errors_name_the_file_but_never_echo_its_content(tmp_path, capsys):
    (tmp_path / "M.csv").write_text("zebra:x:0:0:quokka\n")
    f = tmp_path / "m.yaml"
    f.write_text("model: {family: matrix, M: M.csv, D: [[0]], K_s: [[1]], K_f: [[0]]}\n")
    code, err = run_cli([f, "--validate"], capsys)
    line = one_clean_line(err)
    assert code == 2 and "M.csv" in line and "m.yaml:1" in line and "zebra" not in line and "quokka" not in line


def test_input_files_outside_the_problem_folder_need_an_explicit_flag(tmp_path, capsys):
    import numpy as np

    data = tmp_path / "elsewhere"
    data.mkdir()
    np.savetxt(data / "M.csv", [[1.0]], delimiter=",")
    prob = tmp_path / "p"
    prob.mkdir()
    f = prob / "m.yaml"
    f.write_text("model: {family: matrix, M: ../elsewhere/M.csv, D: [[0]], K_s: [[1]], K_f: [[0]]}\n" + SWEEP)
    code, err = run_cli([f, "--validate"], capsys)
    assert code == 2 and "--allow-outside-paths" in one_clean_line(err)
    assert run_cli([f, "--validate", "--allow-outside-paths"], capsys)[0] == 0


# ----------------------------------------------------------------------------------------------
# 5./6. input errors: exit 2, one line, file:line and key path


@pytest.mark.parametrize("edit, expect", [
    (("model", "parameters", "kx_N_per_m"), True),
    (("model", "parameters", "m_kg"), "1.0"),
])
def test_booleans_and_strings_are_not_numbers(tmp_path, capsys, edit, expect):
    data = yaml.safe_load(HOST)
    data["model"]["parameters"][edit[-1]] = expect
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump(data))
    code, err = run_cli([f, "--validate"], capsys)
    line = one_clean_line(err)
    assert code == 2 and f"model.parameters.{edit[-1]}: expected a number" in line and "p.yaml:" in line


def test_yaml_1_2_exponent_floats_are_numbers(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(HOST.replace("dx_N_s_per_m: 0.0", "dx_N_s_per_m: 1e-3") + SWEEP)
    assert run_cli([f, "--validate"], capsys)[0] == 0


@pytest.mark.parametrize("expression", ["10**400", "9**9**9", "1/0", "+".join(["t"] * 5000), "1e999"])
def test_hostile_time_expressions_are_input_errors(expression):
    from tmd_design.spec.expressions import ExpressionError, check_expression

    with pytest.raises(ExpressionError):
        check_expression(expression)


@pytest.mark.parametrize("text", [
    "model: {family: friction_2dof, parameters: {m_kg: 1.0, kx_N_per_m: 1e300, ky_N_per_m: 20.0, kc_N_per_m: 10.0, mu: 0.3}}\n",
    "model: {family: matrix, M: [[" + "9" * 5000 + "]], D: [[0]], K_s: [[1]], K_f: [[0]]}\n",
    "model: {family: matrix, M: [[1, 2], [3]], D: [[0]], K_s: [[1]], K_f: [[0]]}\n",
    "model: {family: matrx, M: [[1]], D: [[0]], K_s: [[1]], K_f: [[0]]}\n",
    HOST + "studies: [{kind: sweep, name: s, parameter: mu, range: [0, 1], set: {m_kg: -1.0}}]\n",
])
def test_extreme_and_unphysical_values_are_one_line_input_errors(tmp_path, capsys, text):
    f = tmp_path / "p.yaml"
    f.write_text(text)
    code, err = run_cli([f, "--validate"], capsys)
    assert code == 2
    assert one_clean_line(err).startswith(str(f))


def test_a_misspelt_enum_value_gets_a_suggestion(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(HOST.replace("friction_2dof", "friction_2dfo"))
    assert "did you mean 'friction_2dof'" in one_clean_line(run_cli([f, "--validate"], capsys)[1])


@pytest.mark.parametrize("content", ["t,a\n0,1\n1,2,3\n2,3\n", "t,a\n", ""])
def test_malformed_signal_files_are_input_errors(tmp_path, capsys, content):
    (tmp_path / "s.csv").write_text(content)
    f = tmp_path / "p.yaml"
    f.write_text(HOST + "identify: [{signal: s.csv, channel: a}]\n")
    code, err = run_cli([f, "--out", tmp_path / "out", "--quiet"], capsys)
    assert code == 2 and "s.csv" in one_clean_line(err)


def test_a_broken_problem_does_not_stop_the_rest_of_a_batch(tmp_path, capsys, monkeypatch):
    run_mod = sys.modules["tmd_design.pipeline.run"]

    good = tmp_path / "good.yaml"
    good.write_text(HOST.replace("model:", "name: good\nmodel:") + SWEEP)
    bad = tmp_path / "bad.yaml"
    bad.write_text(HOST.replace("model:", "name: bad\nmodel:") + SWEEP)
    real = run_mod.preflight

    def flaky(problem, *a, **k):
        if problem.name == "bad":
            raise RuntimeError("simulated internal failure")
        return real(problem, *a, **k)

    monkeypatch.setattr(run_mod, "preflight", flaky)
    code, err = run_cli([bad, good, "--out", tmp_path / "out", "--quiet"], capsys)
    assert code == 1
    assert "internal error" in err and "Traceback" not in err
    assert (tmp_path / "out" / "good" / "summary.json").exists()


# ----------------------------------------------------------------------------------------------
# 7./8./9. --out, Dask, API


def test_an_unwritable_out_is_found_before_any_computation(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")
    t0 = time.perf_counter()
    code, err = run_cli([MAIN, "--out", blocker, "--quiet"], capsys)
    assert code == 2 and "--out" in one_clean_line(err) and time.perf_counter() - t0 < 5


def test_a_silent_dask_scheduler_fails_within_seconds(tmp_path, capsys):
    t0 = time.perf_counter()
    code, err = run_cli([SEED, "--scheduler", "tcp://127.0.0.1:9", "--out", tmp_path, "--quiet"], capsys)
    assert code == 2 and "no Dask scheduler answers" in one_clean_line(err)
    assert time.perf_counter() - t0 < 10
    assert run_cli([SEED, "--executor", "dask", "--workers", "0", "--out", tmp_path], capsys)[0] == 2


@pytest.mark.parametrize("call", [lambda: td.from_dict(None), lambda: td.from_dict(42), lambda: td.save(None),
                                  lambda: td.load(3)])
def test_api_misuse_is_a_clear_type_error(call):
    with pytest.raises(TypeError, match="expected"):
        call()


# ----------------------------------------------------------------------------------------------
# atomic swap: kill -9 at any moment, and concurrent writers

WRITER = textwrap.dedent("""\
    import sys, time
    from pathlib import Path
    from tmd_design.report.output import atomic_directory
    target, tag, n = Path(sys.argv[1]), sys.argv[2], int(sys.argv[3])
    for i in range(n):
        with atomic_directory(target) as tmp:
            for k in range(20):
                (tmp / f"part{k}.txt").write_text(f"{tag}{i}")
            (tmp / "complete").write_text(f"{tag}{i}")
    """)


def _complete(target: Path) -> bool:
    marker = (target / "complete").read_text()
    return all((target / f"part{k}.txt").read_text() == marker for k in range(20))


def test_kill_9_at_any_moment_leaves_the_old_or_the_new_report_in_place(tmp_path):
    target = tmp_path / "report"
    with atomic_directory(target) as tmp:
        for k in range(20):
            (tmp / f"part{k}.txt").write_text("first")
        (tmp / "complete").write_text("first")
    script = tmp_path / "writer.py"
    script.write_text(WRITER)
    for delay in (0.05, 0.12, 0.2, 0.31, 0.45, 0.6, 0.8):
        p = subprocess.Popen([sys.executable, str(script), str(target), "k", "100000"])
        time.sleep(delay)
        p.send_signal(signal.SIGKILL)
        p.wait()
        assert target.is_dir() and _complete(target), f"killed after {delay} s"
    # The next writer cleans what the killed ones left behind.
    subprocess.run([sys.executable, str(script), str(target), "z", "1"], check=True)
    assert (target / "complete").read_text() == "z0"
    leftovers = [p.name for p in tmp_path.iterdir() if p.name.startswith((".tmp-", ".old-"))]
    assert leftovers == []


def test_concurrent_writers_of_one_report_queue_instead_of_failing(tmp_path):
    target = tmp_path / "report"
    script = tmp_path / "writer.py"
    script.write_text(WRITER)
    procs = [subprocess.Popen([sys.executable, str(script), str(target), tag, "15"], stderr=subprocess.PIPE)
             for tag in "ab"]
    errs = [p.communicate(timeout=120)[1].decode() for p in procs]
    assert [p.returncode for p in procs] == [0, 0], errs
    assert _complete(target) and (target / "complete").read_text() in ("a14", "b14")
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith((".tmp-", ".old-"))] == []


# ----------------------------------------------------------------------------------------------
# property: mutations of the shipped main problem, through the CLI's --validate


MAIN_DATA = yaml.safe_load(MAIN.read_text())


MAIN_PATHS = [p for p in _paths(MAIN_DATA) if p]
hostile = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6), st.integers(10**15, 10**30),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
    st.sampled_from(["1e300", "-1e300", "10**400", "1/0", "../../etc/passwd", "/dev/zero", "<script>", "auto"]),
    st.lists(st.floats(-1e3, 1e3), max_size=4), st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(path=st.sampled_from(MAIN_PATHS), value=hostile, how=st.sampled_from(["set", "rename", "delete"]))
def test_any_mutation_of_the_main_problem_is_valid_or_one_clean_exit_2(tmp_path, capsys, path, value, how):
    data = copy.deepcopy(MAIN_DATA)
    parent = data
    for p in path[:-1]:
        parent = parent[p]
    key = path[-1]
    if how == "rename" and isinstance(parent, dict):
        parent[str(key) + "_"] = parent.pop(key)
    elif how == "delete" and isinstance(parent, dict):
        parent.pop(key)
    else:
        parent[key] = value
    f = tmp_path / "brake_moan_260hz.yaml"
    f.write_text(yaml.safe_dump(data))
    shutil.copytree(ROOT / "problems" / "data", tmp_path / "data", dirs_exist_ok=True)
    t0 = time.perf_counter()
    code = main([str(f), "--validate", "--quiet"])
    err = capsys.readouterr().err
    assert time.perf_counter() - t0 < 30
    assert code in (0, 2), err
    assert "Traceback" not in err
    if code == 2:
        first = err.strip().splitlines()[0]
        assert first.startswith(str(f)) or first.startswith("studies") or ": " in first


def test_an_unknown_tmd_dof_is_found_by_validate_with_file_and_line(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text("model: {family: matrix, M: [[1, 0], [0, 1]], D: [[0, 0], [0, 0]], K_s: [[2, -1], [-1, 2]], "
                 "K_f: [[0, 1], [-1, 0]]}\ndesign: {reference_frequency_hz: 1.0, tmds: [{name: a, dof: q3}]}\n")
    code, err = run_cli([f, "--validate"], capsys)
    assert code == 2 and "p.yaml:2: design.tmds[0].dof: unknown DOF 'q3'" in one_clean_line(err)
