"""Turn a validated ``model`` section into a symbolic host and its TMDs."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .core import TMD
from .models import SymbolicModel, friction_oscillator, host_mass, matrix_model
from .parameters import ParameterSpace
from .spec.loader import ProblemError
from .spec.model import FrictionModelSpec, MatrixModelSpec, TMDSpec


def _matrix(value, label: str, base_dir: Path) -> np.ndarray:
    if isinstance(value, str):
        path = base_dir / value
        if not path.exists():
            raise ProblemError(f"model.{label}: matrix file not found: {path}")
        try:
            arr = np.load(path, allow_pickle=False) if path.suffix == ".npy" else np.loadtxt(path, delimiter=",", ndmin=2)
        except Exception as exc:  # noqa: BLE001 - any reader failure is a bad input file
            # The reader's message quotes the offending text: keep where it is, never what it says.
            reason = re.sub(r"'[^']*'|\"[^\"]*\"", "'...'", str(exc).splitlines()[0] if str(exc) else "")[:200]
            fmt = "a .npy array" if path.suffix == ".npy" else "comma-separated numbers"
            raise ProblemError(f"model.{label}: cannot read matrix file {path}: expected {fmt} "
                               f"({type(exc).__name__}: {reason})") from None
        if not np.issubdtype(np.asarray(arr).dtype, np.number):
            raise ProblemError(f"model.{label}: matrix file {path} holds {arr.dtype} values, expected numbers")
        arr = np.asarray(arr, dtype=float)
        if not np.all(np.isfinite(arr)):
            raise ProblemError(f"model.{label}: matrix file {path} holds non-finite values (NaN or inf)")
    else:
        try:
            arr = np.asarray(value, dtype=float)
        except ValueError:
            raise ProblemError(f"model.{label}: expected a square matrix (a list of equal-length rows of numbers)") from None
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1]:
        raise ProblemError(f"model.{label}: expected a square matrix, found shape {arr.shape}")
    return arr


def build_host(spec: FrictionModelSpec | MatrixModelSpec, base_dir: Path) -> SymbolicModel:
    """The host model (no TMDs) of a model section."""
    if isinstance(spec, FrictionModelSpec):
        values = spec.parameters.model_dump(exclude_none=True)
        return friction_oscillator(values, spec.normal_force)
    mats = {k: _matrix(getattr(spec, k), k, base_dir) for k in ("M", "D", "K_s", "K_f")}
    shapes = {k: v.shape for k, v in mats.items()}
    if len(set(shapes.values())) != 1:
        raise ProblemError(f"model: matrices differ in shape: {shapes}")
    try:
        host = matrix_model(mats["M"], mats["D"], mats["K_s"], mats["K_f"], spec.mu, spec.dof_names)
    except ValueError as exc:
        raise ProblemError(f"model: {exc}") from None
    if np.any(np.linalg.eigvalsh(0.5 * (mats["M"] + mats["M"].T)) <= 0):
        raise ProblemError("model.M: mass matrix must be positive definite")
    return host


def tmd_from_spec(host: SymbolicModel, t: TMDSpec, where: str = "model.tmds") -> TMD:
    """One TMD of the YAML (SI values or ratios) resolved against ``host``."""
    if t.dof not in host.dof_names:
        raise ProblemError(f"{where}: TMD '{t.name}' on unknown DOF '{t.dof}'; host DOFs: {', '.join(host.dof_names)}")
    m_host = host_mass(host, t.dof)
    if t.m_kg is not None:
        f_ref = t.reference_frequency_hz
        if f_ref is None:  # ratios of an SI TMD without a stated reference refer to its own frequency
            f_ref = float(np.sqrt(t.k_N_per_m / t.m_kg)) / (2 * np.pi)
        return TMD(t.name, t.dof, float(t.m_kg), float(t.k_N_per_m), float(t.d_N_s_per_m), m_host, float(f_ref))
    return TMD.from_ratios(t.name, t.dof, t.mass_ratio, t.tuning_ratio, t.damping_ratio, m_host,
                           float(t.reference_frequency_hz))


def tmds_from_spec(host: SymbolicModel, tmds: list[TMDSpec] | tuple[TMDSpec, ...],
                   where: str = "model.tmds") -> tuple[TMD, ...]:
    names = [t.name for t in tmds]
    if len(set(names)) != len(names):
        raise ProblemError(f"{where}: TMD names must be unique, found {names}")
    return tuple(tmd_from_spec(host, t, where) for t in tmds)


def attach(host: SymbolicModel, tmds: list[TMDSpec] | tuple[TMDSpec, ...], where: str = "model.tmds") -> ParameterSpace:
    """Host plus the TMDs of a YAML list, with their ratio references."""
    return ParameterSpace.attach(host, tmds_from_spec(host, tmds, where))


def build_space(spec, base_dir: Path) -> ParameterSpace:
    return attach(build_host(spec, base_dir), list(spec.tmds))
