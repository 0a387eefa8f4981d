"""Bad input ends in one clear message (file, line, key path, expected, found) and exit 2."""

import textwrap

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tmd_design.cli import main
from tmd_design.spec.loader import ProblemError, parse_located, validate_located
from tmd_design.spec.problem import Problem, load_problem

GOOD = textwrap.dedent(
    """\
    name: tiny
    model:
      family: friction_2dof
      parameters:
        m_kg: 1.0
        kx_N_per_m: 11.0
        ky_N_per_m: 20.0
        kc_N_per_m: 10.0
    studies:
      - kind: sweep
        name: mu
        parameter: mu
        range: [0.0, 0.6]
        points: 21
    """
)


def error_of(text: str, tmp_path) -> str:
    path = tmp_path / "p.yaml"
    path.write_text(text)
    with pytest.raises(ProblemError) as exc:
        load_problem(path)
    return str(exc.value)


def test_the_good_problem_validates(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(GOOD)
    problem, _ = load_problem(path)
    assert problem.studies[0].points == 21


def test_unknown_key_names_line_path_and_suggestion(tmp_path):
    msg = error_of(GOOD.replace("kc_N_per_m: 10.0", "kc_N_per_mm: 10.0"), tmp_path)
    assert "p.yaml:8: model.parameters.kc_N_per_mm: unknown key; did you mean 'kc_N_per_m'?" in msg


def test_wrong_type_says_expected_and_found(tmp_path):
    msg = error_of(GOOD.replace("ky_N_per_m: 20.0", "ky_N_per_m: twenty"), tmp_path)
    assert "p.yaml:7: model.parameters.ky_N_per_m: expected a number; found 'twenty' (str)" in msg


def test_negative_mass(tmp_path):
    msg = error_of(GOOD.replace("m_kg: 1.0", "m_kg: -1.0"), tmp_path)
    assert "p.yaml:5: model.parameters.m_kg: expected a value > 0, found -1.0" in msg


def test_inverted_range(tmp_path):
    msg = error_of(GOOD.replace("[0.0, 0.6]", "[0.6, 0.0]"), tmp_path)
    assert "p.yaml:13: studies[0].range: expected an ordered range [low, high] with low < high, found [0.6, 0.0]" in msg


def test_nan_is_refused(tmp_path):
    msg = error_of(GOOD.replace("kx_N_per_m: 11.0", "kx_N_per_m: .nan"), tmp_path)
    assert "p.yaml:6: model.parameters.kx_N_per_m: expected a finite number, found nan" in msg


def test_misspelt_study_kind_suggests_the_right_one(tmp_path):
    msg = error_of(GOOD.replace("kind: sweep", "kind: swep"), tmp_path)
    assert "studies[0].kind: expected one of sweep, map, monte_carlo; found 'swep'; did you mean 'sweep'?" in msg


def test_unknown_sweep_parameter_is_caught_before_running(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(GOOD.replace("parameter: mu", "parameter: muu"))
    problem, located = load_problem(path)
    from tmd_design.pipeline import run

    with pytest.raises(ProblemError, match=r"p.yaml:12: studies\[0\].parameter: unknown parameter 'muu'; did you mean 'mu'\?"):
        run(problem, located)


def test_duplicate_keys_are_errors_not_overwrites(tmp_path):
    msg = error_of(GOOD.replace("  m_kg: 1.0\n", "  m_kg: 1.0\n    m_kg: 2.0\n"), tmp_path)
    assert "duplicate key (first given on line 5)" in msg


def test_missing_file(tmp_path):
    with pytest.raises(ProblemError, match="file not found"):
        load_problem(tmp_path / "nope.yaml")


def test_overdamped_tmd_is_refused(tmp_path):
    text = GOOD.replace(
        "    kc_N_per_m: 10.0\n",
        "    kc_N_per_m: 10.0\n  tmds:\n    - {name: t1, dof: y, mass_ratio: 0.05, tuning_ratio: 1.0, damping_ratio: 1.5, reference_frequency_hz: 0.7}\n",
    )
    msg = error_of(text, tmp_path)
    assert "model.tmds[0].damping_ratio: expected a TMD damping ratio in [0, 1)" in msg


# Property: any mutation of a valid problem ends in success or one clean ProblemError, never a
# traceback of another type.
scalars = st.one_of(st.none(), st.booleans(), st.integers(-5, 5), st.floats(allow_nan=True, allow_infinity=True),
                    st.text(max_size=6), st.lists(st.integers(-3, 3), max_size=3))


def _paths(obj, prefix=()):
    yield prefix
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _paths(v, prefix + (i,))


BASE = yaml.safe_load(GOOD)
ALL_PATHS = [p for p in _paths(BASE) if p]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(path=st.sampled_from(ALL_PATHS), value=scalars, rename=st.booleans())
def test_malformed_problems_always_end_in_a_clean_error(path, value, rename):
    import copy

    data = copy.deepcopy(BASE)
    parent = data
    for p in path[:-1]:
        parent = parent[p]
    key = path[-1]
    if rename and isinstance(parent, dict):
        parent[str(key) + "x"] = parent.pop(key)
    else:
        parent[key] = value
    text = yaml.safe_dump(data)
    try:
        validate_located(Problem, parse_located(text, "fuzz.yaml"))
    except ProblemError as exc:
        msg = str(exc)
        assert msg.startswith("fuzz.yaml") and "Traceback" not in msg


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(path=st.sampled_from(ALL_PATHS), value=scalars)
def test_cli_exit_code_is_2_for_malformed_input(tmp_path, capsys, path, value):
    import copy

    data = copy.deepcopy(BASE)
    parent = data
    for p in path[:-1]:
        parent = parent[p]
    parent[path[-1]] = value
    f = tmp_path / "fuzz.yaml"
    f.write_text(yaml.safe_dump(data))
    code = main([str(f), "--validate", "--quiet"])
    err = capsys.readouterr().err
    assert code in (0, 2)
    if code == 2:
        assert "fuzz.yaml" in err and "Traceback" not in err


def test_misspelt_design_reference_is_caught_before_the_run(tmp_path):
    # A floquet study names a design that only exists once the design section has run; a typo must
    # fail at validation, not after a minute of optimisation.
    text = GOOD + textwrap.dedent("""\
        design:
          reference_frequency_hz: 0.7
          tmds: [{name: tmd1, dof: y}]
          uncertain: [{parameter: ky_drift, range: [0.9, 1.1]}]
        floquet:
          - {name: f, design: optimized, point: {amplitude: 0.1, frequency_hz: 1.0}}
        """)
    msg = error_of(text, tmp_path)
    assert "floquet[0].design: expected a known design" in msg and "did you mean 'optimised'?" in msg


def test_schema_1_keys_name_their_schema_2_spelling(tmp_path):
    # Renamed keys (README, "Migrating from schema 1") are errors that say the new name.
    msg = error_of(GOOD + "certificates: {drift_parameter: ky_N_per_m, interval: [0.7, 1.3]}\n", tmp_path)
    assert "certificates.drift_parameter: unknown key; renamed to 'parameter' in schema 2" in msg
    assert "certificates.interval: unknown key; renamed to 'range' in schema 2" in msg


def test_a_design_needs_an_objective(tmp_path, capsys):
    # An empty objective list used to pass --validate and fail at run time (found by the mutation test).
    p = tmp_path / "e.yaml"
    p.write_text("model: {family: friction_2dof, parameters: {m_kg: 1.0, kx_N_per_m: 11.0, ky_N_per_m: 20.0,"
                 " kc_N_per_m: 10.0, mu: 0.37}}\n"
                 "design: {objective: [], reference_frequency_hz: 1.0, tmds: [{name: t, dof: y}]}\n")
    assert main([str(p), "--validate"]) == 2
    assert f"{p}:2: design.objective: expected one objective or a list of distinct ones" in capsys.readouterr().err
