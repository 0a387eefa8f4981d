"""End-to-end behaviour of the pipeline that spans sections: files, failures, executors."""

import json
import textwrap

import numpy as np
import pytest

from tmd_design.api import from_dict
from tmd_design.cli import main
from tmd_design.executors import ProcessExecutor
from tmd_design.models import friction_oscillator
from tmd_design.spec.studies import MapSpec
from tmd_design.studies.map2d import run_map


def test_matrix_model_from_csv_files_reproduces_the_seed_critical_friction(tmp_path):
    # K_s and K_f of the seed base model (45 deg, springs normal force): K(mu) = K_s + mu K_f.
    M, D, K0 = friction_oscillator({"mu": 0.0}).evaluate()
    _, _, K1 = friction_oscillator({"mu": 1.0}).evaluate()
    for name, X in {"M": M, "D": D, "Ks": K0, "Kf": K1 - K0}.items():
        np.savetxt(tmp_path / f"{name}.csv", X, delimiter=",")
    pf = from_dict({
        "model": {"family": "matrix", "M": "M.csv", "D": "D.csv", "K_s": "Ks.csv", "K_f": "Kf.csv"},
        "studies": [{"kind": "sweep", "name": "mu", "parameter": "mu", "range": [0.0, 0.6]}],
    }, base_dir=tmp_path)
    # Exact: the discriminant root 181/500 (tests/test_sweeps.py).
    assert pf.run().studies[0].critical_values == pytest.approx([0.362], rel=1e-9)


def test_missing_matrix_file_is_an_input_error(tmp_path, capsys):
    p = tmp_path / "m.yaml"
    p.write_text("model: {family: matrix, M: nope.csv, D: [[0]], K_s: [[1]], K_f: [[0]]}\n")
    assert main([str(p), "--out", str(tmp_path / "r"), "--quiet"]) == 2
    assert "matrix file not found" in capsys.readouterr().err


UNREACHABLE = textwrap.dedent("""\
    name: unreachable
    model:
      family: friction_2dof
      parameters: {m_kg: 1.0, kx_N_per_m: 11.0, ky_N_per_m: 20.0, kc_N_per_m: 10.0, mu: 0.3}
    calibration:
      target: {frequency_hz: 260.0, growth_rate_per_s: 500.0}
      free:
        - {parameterisation: stiffness_scale, bounds: [1.0e3, 1.0e7]}
        - {parameter: mu, bounds: [0.0, 0.4]}
      structural_damping: {modal_damping_ratio: 0.01}
      multistart: 4
    studies:
      - {kind: sweep, name: drift, parameter: ky_drift, range: [0.7, 1.3], points: 11}
    """)


def test_unreachable_calibration_exits_nonzero_and_writes_no_calibrated_model(tmp_path, capsys):
    # +500 1/s at 260 Hz needs more friction than 0.4 (the largest reachable is about 70 1/s).
    p = tmp_path / "unreachable.yaml"
    p.write_text(UNREACHABLE)
    out = tmp_path / "results"
    assert main([str(p), "--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "calibration infeasible" in err
    assert not (out / "unreachable").exists()  # no report that looks like a result
    summary = json.loads((out / "unreachable.failed" / "summary.json").read_text())
    assert summary["status"] == "failed"
    assert summary["calibration"]["status"] == "infeasible"
    assert "studies" not in summary  # nothing ran on a model that does not meet its target
    assert "ky_N_per_m" not in json.dumps(summary["calibration"].get("parameters") or {})


def test_map_on_worker_processes_is_identical_to_serial(seed_space):
    spec = MapSpec(kind="map", name="m", x={"parameter": "mu", "range": (0, 0.6), "points": 21},
                   y={"parameter": "ky_N_per_m", "range": (5, 30), "points": 21}, set={"dx_N_s_per_m": 0.1})
    serial = run_map(seed_space, spec)
    with ProcessExecutor(2) as ex:
        parallel = run_map(seed_space, spec, executor=ex)
    np.testing.assert_array_equal(serial.spectral_abscissa, parallel.spectral_abscissa)


def _chain_files(tmp_path, n: int = 4):
    """A matrix host of n masses (chain springs, one friction entry) in CSV files (benchmarks' chain)."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    from bench_scaling import chain

    M, D, Ks, Kf, mu, _ = chain(n)
    for name, X in {"M": M, "D": D, "Ks": Ks, "Kf": Kf}.items():
        np.savetxt(tmp_path / f"{name}.csv", X, delimiter=",")
    return f"model: {{family: matrix, M: M.csv, D: D.csv, K_s: Ks.csv, K_f: Kf.csv, mu: {mu}}}\n"


def test_matrix_host_design_runs_end_to_end(tmp_path):
    # The bugs met on matrix hosts (issue 16 item 5): the default drift ky_drift (the structural
    # stiffness scale on a matrix model), the automatic drift scenarios without a time_domain section
    # (perturbed at the TMD's DOF, not 'y'), and the equal-mass comparison with the baselines off.
    p = tmp_path / "chain.yaml"
    p.write_text(_chain_files(tmp_path) + textwrap.dedent("""\
        design:
          reference_frequency_hz: 260.0
          tmds: [{name: tmd1, dof: q3}]
          uncertain: [{parameter: ky_drift, range: [0.9, 1.1], samples: 5}]
          baselines: {enabled: false}
          equal_mass_comparison: 0.05
        """))
    assert main([str(p), "--out", str(tmp_path / "r"), "--quiet"]) == 0
    s = json.loads((tmp_path / "r" / "chain" / "summary.json").read_text())
    assert s["design"]["verified"] and s["design"]["worst_case_at"].keys() == {"ky_drift"}
    assert s["design"]["equal_mass_comparison"]["reference_tmd_worst_case_growth_rate_per_s"] is not None
    assert set(s["time_domain"]["runs"]["progressive"]) == {"no_tmd", "min_max_growth", "reference_tmd"}


def test_matrix_host_defaults_of_the_friction_oscillator_are_input_errors(tmp_path, capsys):
    p = tmp_path / "chain.yaml"
    p.write_text(_chain_files(tmp_path) + "design:\n  tmds: [{name: tmd1}]\n")
    assert main([str(p), "--validate"]) == 2
    err = capsys.readouterr().err
    assert f"{p}:2: design.reference_frequency_hz: required for a matrix model" in err
    assert f"{p}:3: design.tmds[0].dof: required for a matrix model" in err


ALIASES = textwrap.dedent("""\
    name: aliases
    model:
      family: friction_2dof
      parameters: {m_kg: 1.0, kx_N_per_m: 11.0, ky_N_per_m: 20.0, kc_N_per_m: 10.0, mu: 0.37,
                   dx_N_s_per_m: 0.05, dy_N_s_per_m: 0.05}
    design:
      reference_frequency_hz: 0.75
      tmds: [{name: tmd1, dof: y}]
      uncertain: [{parameter: ky_drift, range: [0.95, 1.05], samples: 5}]
      baselines: {enabled: false}
    floquet:
      - {name: periodic, design: optimised, parameter: ky_N_per_m, kind: factor,
         point: {amplitude: 0.05, frequency_hz: 1.0}}
    time_domain:
      runs:
        - {name: step, duration_s: 1.0, initial_displacement_m: {y: 0.001}, designs: [no_tmd, optimised, seed_tmd]}
    """)


def test_a_design_has_one_name_everywhere_and_old_names_are_aliases(tmp_path):
    # `optimised` (the primary design) and `seed_tmd` are accepted in the problem file, and every
    # output names the design by its one name: the objective and reference_tmd.
    p = tmp_path / "aliases.yaml"
    p.write_text(ALIASES)
    assert main([str(p), "--out", str(tmp_path / "r"), "--quiet"]) == 0
    folder = tmp_path / "r" / "aliases"
    s = json.loads((folder / "summary.json").read_text())
    assert set(s["time_domain"]["runs"]["step"]) == {"no_tmd", "min_max_growth", "reference_tmd"}
    assert s["floquet"][0]["design"] == "min_max_growth"
    assert sorted(f.stem for f in (folder / "designs").iterdir()) == ["min_max_growth", "no_tmd", "reference_tmd"]
    text = (folder / "report.md").read_text() + (folder / "summary.json").read_text()
    assert "optimised" not in text and "seed_tmd" not in text
