"""FE models in (issue 18): every import format gives the same model, malformed files are input
errors, the CEA projection agrees with dense eigenvalues, the attachment correction works, and
placement finds the DOF that is known to be best."""

from __future__ import annotations

import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
import scipy.io
import scipy.sparse as sp

from tmd_design.cli import main
from tmd_design.fe.cea import check_mode, complex_modes, real_modes
from tmd_design.fe.io import MatrixFileError, read_matrix
from tmd_design.fe.model import FEModel, check
from tmd_design.fe.reduce import attachment_error, modal_mass

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from bench_scaling import chain  # noqa: E402  (the benchmark's chain host: one flutter pair)

N = 24


@pytest.fixture(scope="module")
def small():
    M, D, Ks, Kf, mu, _ = chain(N)
    return FEModel(sp.csr_matrix(M), sp.csr_matrix(D), sp.csr_matrix(Ks), sp.csr_matrix(Kf), mu,
                   tuple(f"q{i + 1}" for i in range(N)))


def dense_eigenvalues(m: FEModel) -> np.ndarray:
    M, D, K = m.M.toarray(), m.D.toarray(), m.stiffness().toarray()
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]])
    return np.linalg.eigvals(A)


# ----------------------------------------------------------------------------------------------
# import formats


def _abaqus_text(A: np.ndarray, nodes_per_dof: list[tuple[int, int]], lower_only: bool) -> str:
    lines = ["** exported by *MATRIX GENERATE, STIFFNESS / *MATRIX OUTPUT, FORMAT=COORDINATE"]
    for i, j in zip(*np.nonzero(A)):
        if lower_only and j > i:
            continue
        (rn, rd), (cn, cd) = nodes_per_dof[i], nodes_per_dof[j]
        lines.append(f"{rn}, {rd}, {cn}, {cd}, {A[i, j]:.17g}")
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("fmt", ["matrix_market", "npz", "abaqus", "npy", "csv", "op4"])
def test_every_format_reads_the_same_matrix(tmp_path, small, fmt):
    K = small.K_s.toarray()
    f = tmp_path / f"K.{ {'matrix_market': 'mtx', 'abaqus': 'mtx'}.get(fmt, fmt) }"
    if fmt == "matrix_market":
        scipy.io.mmwrite(str(f), sp.csr_matrix(K), symmetry="symmetric")
    elif fmt == "npz":
        sp.save_npz(f, sp.csr_matrix(K))
    elif fmt == "abaqus":
        # nodes 1..12 with DOFs 1, 2 each: n1.u1, n1.u2, n2.u1, ...; Abaqus writes one triangle
        f.write_text(_abaqus_text(K, [(i // 2 + 1, i % 2 + 1) for i in range(N)], lower_only=True))
    elif fmt == "npy":
        np.save(f, K)
    elif fmt == "csv":
        np.savetxt(f, K, delimiter=",")
    else:
        # the OP4 module, not just the package: installed --no-deps, it also needs cpylog
        OP4 = pytest.importorskip("pyNastran.op4.op4").OP4

        OP4().write_op4(str(f), {"KAA": (2, K)}, is_binary=False)
    got = read_matrix(f)
    assert got.format == fmt
    np.testing.assert_allclose(got.matrix.toarray(), K, rtol=1e-15, atol=1e-12 * abs(K).max())
    if fmt == "abaqus":  # DOF names come from the file
        assert got.dof_names[:3] == ("n1.u1", "n1.u2", "n2.u1")


@pytest.mark.parametrize("content, expect", [
    ("%%MatrixMarket matrix coordinate real general\n3 3 1\n1 1 x\n", "not a readable matrix market matrix"),
    ("PKgarbage", "not a readable npz matrix"),
    ("1, 1, 1, 1\n", "expected 5 comma-separated fields"),
    ("1, 1, 1, 1, 2.0\n1, one, 1, 1, 2.0\n", ":2: expected integer node and DOF numbers"),
])
def test_malformed_matrix_files_give_a_clear_error(tmp_path, content, expect):
    f = tmp_path / "K.mtx"
    f.write_text(content)
    with pytest.raises(MatrixFileError, match=expect):
        read_matrix(f, "abaqus" if content[0].isdigit() else "auto")


def test_an_op4_file_without_its_reader_says_what_to_install(tmp_path, monkeypatch):
    # pyNastran installed --no-deps lacks cpylog: the import of its OP4 module fails, and the error
    # names both packages and the failed import instead of claiming pyNastran is missing.
    monkeypatch.setitem(sys.modules, "pyNastran.op4.op4", None)  # import fails as if cpylog were absent
    f = tmp_path / "K.op4"
    f.write_text("placeholder")
    with pytest.raises(MatrixFileError, match=r"K\.op4: reading Nastran OP4 needs pyNastran and cpylog .*import failed"):
        read_matrix(f, "op4")


def _problem(tmp_path: Path, small: FEModel, extra: str = "", **override) -> Path:
    mats = {"M": small.M, "D": small.D, "K_s": small.K_s, "K_f": small.K_f, **override}
    for k, A in mats.items():
        scipy.io.mmwrite(str(tmp_path / f"{k}.mtx"), sp.csr_matrix(A))
    f = tmp_path / "fe.yaml"
    f.write_text(textwrap.dedent(f"""\
        name: fe_small
        model:
          family: fe
          files: {{M: M.mtx, D: D.mtx, K_s: K_s.mtx, K_f: K_f.mtx}}
          mu: {small.mu}
          reference_frequency_hz: 305.0
          reduction: {{max_frequency_hz: 1000.0, max_modes: 24}}
        """) + extra)
    return f


@pytest.mark.parametrize("bad, expect", [
    ("unsymmetric_M", "M must be symmetric"),
    ("indefinite_M", "not positive definite"),
    ("wrong_size", "25 DOFs, the other matrices have 24"),
])
def test_validate_reads_and_checks_every_file(tmp_path, capsys, small, bad, expect):
    M = small.M.toarray()
    if bad == "unsymmetric_M":
        M[0, 1] += 0.1 * M[0, 0]
    elif bad == "indefinite_M":  # positive diagonal, but a coupling larger than sqrt(M00 M11)
        M[0, 1] = M[1, 0] = 2.0 * np.sqrt(M[0, 0] * M[1, 1])
    kw = {"M": sp.csr_matrix(M)} if bad != "wrong_size" else {"D": sp.identity(N + 1)}
    f = _problem(tmp_path, small, **kw)
    assert main([str(f), "--validate"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and expect in err and "fe.yaml:" in err


# ----------------------------------------------------------------------------------------------
# CEA


def test_projection_on_every_mode_is_the_dense_eigenproblem(small):
    # With all N real modes kept the projection is a change of basis: the complex eigenvalues equal
    # the dense LAPACK eigenvalues of the full model (independent method) to rounding.
    modes = real_modes(small, 1e9, N)
    assert modes.frequencies_hz.size == N
    got = np.array([m.eigenvalue for m in complex_modes(small, modes)])
    ref = dense_eigenvalues(small)
    ref = ref[ref.imag >= 0]
    for lam in got:
        assert np.min(np.abs(ref - lam)) <= 1e-9 * abs(lam)


def test_a_truncated_projection_is_checked_on_the_full_model(small):
    modes = real_modes(small, 1000.0, 12)
    unstable = [m for m in complex_modes(small, modes) if m.unstable]
    assert unstable, "the chain host has one flutter pair near 305 Hz"
    c = check_mode(small, unstable[0])
    ref = dense_eigenvalues(small)
    nearest = ref[np.argmin(np.abs(ref - c.projected))]
    assert c.full == pytest.approx(nearest, rel=1e-9)  # the sparse shift-invert solve = dense LAPACK
    assert c.relative_difference == pytest.approx(abs(c.full - c.projected) / abs(c.full), rel=1e-12)
    assert 0 < c.relative_residual < 1


def test_the_static_attachment_mode_makes_the_tmd_dof_accurate(small):
    modes = real_modes(small, 1000.0, 10)
    target = max(complex_modes(small, modes), key=lambda m: m.growth_rate_per_s)
    dof = "q12"
    m = 0.05 * modal_mass(small, target.shape, dof)
    w = 2 * np.pi * target.frequency_hz
    e = attachment_error(small, modes, dof, m, m * w**2, 2 * 0.1 * m * w, target.eigenvalue)
    assert e.full is not None
    # Measured: 5.1e-4 with the correction, 2.1e-3 without (10 of 24 modes; the rest of the error is
    # the truncation of the host itself, which the correction does not address).
    assert e.error_corrected < e.error_uncorrected / 3
    assert e.error_corrected < 1e-3


def test_fe_problem_end_to_end_with_placement_and_full_model_verification(tmp_path, capsys, small):
    # The chain's flutter pair involves its last masses (q24 largest amplitude): a TMD there is
    # known to beat one on a DOF where the unstable mode barely moves (q2).
    extra = textwrap.dedent("""\
          placement: {candidates: [q2, q23], design_top: 2}
        design:
          reference_frequency_hz: 305.0
          tmds: [{name: tmd1, dof: q23}]
          uncertain: [{parameter: stiffness_scale, range: [0.98, 1.02], samples: 5}]
          multistart: 2
          baselines: {enabled: false}
        """).replace("  placement", "  placement", 1)
    f = _problem(tmp_path, small)
    f.write_text(f.read_text() + "  " + extra.lstrip())
    out = tmp_path / "out"
    code = main([str(f), "--out", str(out), "--quiet"])
    import json

    folder = out / "fe_small" if code == 0 else out / "fe_small.failed"
    data = json.loads((folder / "summary.json").read_text())
    cea = data["cea"]
    assert cea["unstable_modes"] and cea["checks"][0]["relative_difference"] < 1e-2
    ranking = [p["dof"] for p in sorted(cea["placement"], key=lambda p: p["design_rank"])]
    assert ranking[0] == "q23"
    assert (folder / "cea_modes.csv").exists()
    fv = data["fe_verification"]["designs"][0]
    # All 24 modes are kept here, so reduced and full differ only by the attachment basis and ARPACK's
    # tolerance; 0.5 1/s is a loose bound (about 3 % of the ~18 1/s decay rate), not a measured value.
    assert fv["spectral_abscissa_full_per_s"] == pytest.approx(fv["spectral_abscissa_reduced_per_s"], abs=0.5)
    assert code == (0 if data["status"] == "ok" else 1)


def test_check_rejects_a_massless_dof(small):
    M = small.M.toarray()
    M[3, 3] = 0.0
    bad = FEModel(sp.csr_matrix(M), small.D, small.K_s, small.K_f, small.mu, small.dof_names)
    with pytest.raises(MatrixFileError, match="non-positive"):
        check(bad, {"M": "M.mtx"})


def test_the_full_model_s_unstable_shape_makes_the_reduced_eigenvalue_exact(small):
    # Galerkin projection on a basis that spans an eigenvector x of the full model has (lambda, x)
    # as an exact eigenpair: V^T (lambda^2 M + lambda D + K) V y = V^T 0. With 10 of 24 modes the
    # truncated reduced model misses the flutter eigenvalue; adding Re x and Im x recovers the dense
    # LAPACK eigenvalue (independent method) to rounding.
    from tmd_design.fe.host import unstable_mode_vectors
    from tmd_design.fe.reduce import reduce

    modes = real_modes(small, 1000.0, 10)
    projected = complex_modes(small, modes)
    vectors = unstable_mode_vectors(small, projected, 4)
    assert len(vectors) == 1  # one flutter pair
    ref = dense_eigenvalues(small)
    target = max(ref, key=lambda z: z.real)

    def reduced_flutter(red) -> complex:
        n = red.M.shape[0]
        K = red.K_s + small.mu * red.K_f
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(red.M, K), -np.linalg.solve(red.M, red.D)]])
        lam = np.linalg.eigvals(A)
        return lam[np.argmin(np.abs(lam - target))]

    plain = reduce(small, modes, ["q12"], True, 0)
    enriched = reduce(small, modes, ["q12"], True, 0, vectors)
    assert enriched.n_mode_vectors == 2
    assert abs(reduced_flutter(plain) - target) > 1e-6 * abs(target)
    assert abs(reduced_flutter(enriched) - target) < 1e-10 * abs(target)
    # a smaller design basis (reduction.design_max_frequency_hz: 6 of the 10 modes) stays exact there too
    from tmd_design.fe.host import design_modes

    fewer = design_modes(modes, float(modes.frequencies_hz[5]))
    assert fewer.frequencies_hz.size == 6
    assert abs(reduced_flutter(reduce(small, fewer, ["q12"], True, 0, vectors)) - target) < 1e-10 * abs(target)


def test_modal_damping_is_the_dense_low_rank_term_on_every_path(small):
    # Modal damping zeta on the kept modes is D + M Phi diag(2 zeta w) Phi^T M. Reference: dense
    # LAPACK eigenvalues of the model with that D formed densely (independent of the low-rank code
    # paths: the projection, the Woodbury shift-invert solve and the residual check).
    from tmd_design.fe.cea import full_eigenvalue
    from tmd_design.fe.host import with_modal_damping

    modes = real_modes(small, 1e9, N)
    damped = with_modal_damping(small, modes, 0.02)
    Phi, w = modes.shapes, 2 * np.pi * modes.frequencies_hz
    M, K = small.M.toarray(), small.stiffness().toarray()
    D = small.D.toarray() + M @ Phi @ np.diag(2 * 0.02 * w) @ Phi.T @ M
    A = np.block([[np.zeros((N, N)), np.eye(N)], [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]])
    ref = np.linalg.eigvals(A)
    projected = complex_modes(damped, modes)
    for m in projected:  # every mode kept: the projection is exact
        assert np.min(np.abs(ref - m.eigenvalue)) <= 1e-9 * abs(m.eigenvalue)
    lam = max(projected, key=lambda m: m.growth_rate_per_s).eigenvalue
    full, diff, msg = full_eigenvalue(damped.M, damped.damping(), damped.stiffness(), lam + 1.0, damped.damping_low_rank)
    assert not msg and full == pytest.approx(ref[np.argmin(np.abs(ref - lam))], rel=1e-9)
    assert check_mode(damped, max(projected, key=lambda m: m.growth_rate_per_s)).relative_residual < 1e-9
    # and the damping lowers the growth rate of the flutter mode (zeta w = 0.02 x 1900 rad/s = 38 1/s)
    bare = max(complex_modes(small, modes), key=lambda m: m.growth_rate_per_s)
    assert lam.real < bare.growth_rate_per_s - 10.0
