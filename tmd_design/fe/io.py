"""Finite-element matrix files in, sparse throughout (scipy.sparse CSR).

Formats (``format: auto`` picks by content, then suffix):

* Matrix Market (``%%MatrixMarket`` header; ``scipy.io.mmread``), general or symmetric;
* scipy sparse ``.npz`` (``scipy.sparse.save_npz``);
* Abaqus ``*MATRIX GENERATE`` coordinate text (``*MATRIX OUTPUT, FORMAT=COORDINATE``): one entry
  per line ``row_node, row_dof, col_node, col_dof, value``; the DOF names ``n<node>.u<dof>`` come
  from the file (the YAML can name a node and a direction). Abaqus writes a symmetric matrix as one
  triangle: if no entry lies on the other side of the diagonal, the triangle is mirrored;
* Nastran OP4 (``.op4``, ASCII or binary) through pyNastran, when it is installed (pyNastran 1.4
  pins numpy < 2, so it is not a dependency; ``pip install --no-deps pyNastran cpylog`` works);
* dense ``.npy`` and ``.csv`` (small models).

Errors name the file and the line but never echo its content.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.io
import scipy.sparse as sp

FORMATS = ("auto", "matrix_market", "npz", "abaqus", "op4", "npy", "csv")


class MatrixFileError(ValueError):
    """A matrix file that cannot be used; the message names the file (and line), never its content."""


@dataclass(frozen=True)
class MatrixFile:
    """A sparse matrix read from a file, with the DOF names the file carries (or None)."""

    matrix: sp.csr_matrix
    dof_names: tuple[str, ...] | None
    path: str
    format: str


def detect_format(path: Path) -> str:
    """The format of ``path`` from its first bytes, then its suffix."""
    with path.open("rb") as fh:
        head = fh.read(256)
    if head.startswith(b"%%MatrixMarket"):
        return "matrix_market"
    if head.startswith(b"PK"):
        return "npz"
    if head.startswith(b"\x93NUMPY"):
        return "npy"
    suffix = path.suffix.lower()
    if suffix == ".op4":
        return "op4"
    text = head.decode("latin-1")
    first = next((ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith(("*", "#"))), "")
    if len(first.split(",")) == 5:
        return "abaqus"
    if suffix == ".csv":
        return "csv"
    raise MatrixFileError(f"{path}: unknown matrix format (expected Matrix Market, scipy .npz, Abaqus "
                          "coordinate text, Nastran .op4, .npy or .csv); name it with format: ...")


def read_matrix(path: str | Path, fmt: str = "auto") -> MatrixFile:
    """Read one matrix file; ``fmt`` one of :data:`FORMATS`."""
    path = Path(path)
    if fmt not in FORMATS:
        raise MatrixFileError(f"{path}: unknown format {fmt!r}; known: {', '.join(FORMATS)}")
    kind = detect_format(path) if fmt == "auto" else fmt
    reader = {"matrix_market": _mtx, "npz": _npz, "abaqus": _abaqus, "op4": _op4, "npy": _npy, "csv": _csv}[kind]
    try:
        A, names = reader(path)
    except MatrixFileError:
        raise
    except Exception as exc:  # noqa: BLE001 - every reader failure is a bad input file
        raise MatrixFileError(f"{path}: not a readable {kind.replace('_', ' ')} matrix ({type(exc).__name__}: "
                              f"{_no_content(exc)})") from None
    A = sp.csr_matrix(A, dtype=float)
    if A.shape[0] != A.shape[1]:
        raise MatrixFileError(f"{path}: expected a square matrix, found shape {A.shape}")
    if not np.all(np.isfinite(A.data)):
        raise MatrixFileError(f"{path}: holds non-finite values (NaN or inf)")
    return MatrixFile(A, names, str(path), kind)


def _no_content(exc: Exception) -> str:
    text = str(exc).splitlines()[0] if str(exc) else ""
    return re.sub(r"'[^']*'|\"[^\"]*\"|b'[^']*'", "'...'", text)[:160]


def _mtx(path: Path):
    return sp.csr_matrix(scipy.io.mmread(str(path))), None


def _npz(path: Path):
    return sp.load_npz(path), None


def _npy(path: Path):
    return sp.csr_matrix(np.load(path, allow_pickle=False)), None


def _csv(path: Path):
    return sp.csr_matrix(np.loadtxt(path, delimiter=",", ndmin=2)), None


def _op4(path: Path):
    try:
        from pyNastran.op4.op4 import read_op4
    except ImportError as exc:  # pyNastran itself, or cpylog, which --no-deps leaves out
        raise MatrixFileError(f"{path}: reading Nastran OP4 needs pyNastran and cpylog (pip install --no-deps "
                              f"pyNastran cpylog); the import failed: {exc}") from None
    mats = read_op4(str(path))
    if len(mats) != 1:
        raise MatrixFileError(f"{path}: holds {len(mats)} matrices ({', '.join(mats)}); export one per file")
    (value,) = mats.values()
    arr = value[1] if isinstance(value, tuple) else getattr(value, "data", value)
    return sp.csr_matrix(arr), None


def _abaqus(path: Path):
    rows, cols, vals, keys = [], [], [], {}
    with path.open("r", encoding="latin-1") as fh:
        for lineno, line in enumerate(fh, start=1):
            s = line.strip()
            if not s or s.startswith(("*", "#")):
                continue
            parts = s.split(",")
            if len(parts) != 5:
                raise MatrixFileError(f"{path}:{lineno}: expected 5 comma-separated fields "
                                      f"(row node, row dof, column node, column dof, value), found {len(parts)}")
            try:
                rn, rd, cn, cd = (int(float(p)) for p in parts[:4])
                v = float(parts[4])
            except ValueError:
                raise MatrixFileError(f"{path}:{lineno}: expected integer node and DOF numbers and a numeric value") from None
            for key in ((rn, rd), (cn, cd)):
                keys.setdefault(key, len(keys))
            rows.append(keys[(rn, rd)])
            cols.append(keys[(cn, cd)])
            vals.append(v)
    if not vals:
        raise MatrixFileError(f"{path}: no matrix entries")
    order = sorted(keys, key=lambda k: (k[0], k[1]))
    perm = np.empty(len(keys), dtype=int)
    for new, key in enumerate(order):
        perm[keys[key]] = new
    r, c = perm[np.asarray(rows)], perm[np.asarray(cols)]
    n = len(keys)
    A = sp.coo_matrix((np.asarray(vals), (r, c)), shape=(n, n)).tocsr()
    if not np.any(r < c) or not np.any(r > c):  # one triangle of a symmetric matrix
        A = A + sp.triu(A, 1).T + sp.tril(A, -1).T
    return A, tuple(f"n{node}.u{dof}" for node, dof in order)


def read_names(path: str | Path, n: int) -> tuple[str, ...]:
    """DOF names, one per line (blank lines and ``#`` comments skipped); exactly ``n`` of them."""
    path = Path(path)
    names = [ln.strip() for ln in path.read_text(encoding="utf-8", errors="replace").splitlines()
             if ln.strip() and not ln.lstrip().startswith("#")]
    if len(names) != n:
        raise MatrixFileError(f"{path}: {len(names)} DOF names for {n} degrees of freedom")
    if len(set(names)) != n:
        raise MatrixFileError(f"{path}: DOF names are not unique")
    return tuple(names)


def read_coordinates(path: str | Path, dof_names: tuple[str, ...]) -> np.ndarray:
    """Node position [m] of every DOF from a CSV ``dof,x_m,y_m[,z_m]``: an (n, 2 or 3) array."""
    path = Path(path)
    lines = [ln for ln in path.read_text(encoding="utf-8", errors="replace").splitlines() if ln.strip()]
    header = [h.strip() for h in lines[0].split(",")]
    if header[:3] != ["dof", "x_m", "y_m"]:
        raise MatrixFileError(f"{path}:1: expected the header dof,x_m,y_m[,z_m]")
    index = {name: i for i, name in enumerate(dof_names)}
    out = np.full((len(dof_names), len(header) - 1), np.nan)
    for lineno, line in enumerate(lines[1:], start=2):
        parts = [p.strip() for p in line.split(",")]
        if len(parts) != len(header) or parts[0] not in index:
            raise MatrixFileError(f"{path}:{lineno}: expected {len(header)} fields and a known DOF name")
        try:
            out[index[parts[0]]] = [float(p) for p in parts[1:]]
        except ValueError:
            raise MatrixFileError(f"{path}:{lineno}: expected numeric coordinates") from None
    return out
