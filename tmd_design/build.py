"""Turn a validated ``model`` section into a :class:`ParameterSpace` (symbolic model + references)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .models import TMDAttachment, friction_oscillator, host_mass, matrix_model, tmd_si, with_tmds
from .parameters import ParameterSpace, TMDReference
from .spec.loader import ProblemError
from .spec.model import FrictionModelSpec, MatrixModelSpec, TMDSpec


def _matrix(value, label: str, base_dir: Path) -> np.ndarray:
    if isinstance(value, str):
        path = base_dir / value
        if not path.exists():
            raise ProblemError(f"model.{label}: matrix file not found: {path}")
        try:
            arr = np.load(path) if path.suffix == ".npy" else np.loadtxt(path, delimiter=",", ndmin=2)
        except Exception as exc:  # noqa: BLE001 - any reader failure is a bad input file
            raise ProblemError(f"model.{label}: cannot read matrix file {path}: {exc}") from None
    else:
        arr = np.asarray(value, dtype=float)
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1]:
        raise ProblemError(f"model.{label}: expected a square matrix, found shape {arr.shape}")
    return arr


def build_host(spec: FrictionModelSpec | MatrixModelSpec, base_dir: Path):
    """The host model (no TMDs) of a model section, and the parameter its drift factor scales."""
    if isinstance(spec, FrictionModelSpec):
        values = spec.parameters.model_dump(exclude_none=True)
        return friction_oscillator(values, spec.normal_force), "ky_N_per_m"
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
    return host, "stiffness_scale"


def attach(host, tmds: list[TMDSpec], drift_target: str) -> ParameterSpace:
    """Host plus TMDs, each converted to SI with its ratio references recorded."""
    attachments, refs = [], []
    for t in tmds:
        if t.dof not in host.dof_names:
            raise ProblemError(f"model.tmds: TMD '{t.name}' on unknown DOF '{t.dof}'; host DOFs: {', '.join(host.dof_names)}")
        m_host = host_mass(host, t.dof)
        if t.m_kg is not None:
            m, k, d = t.m_kg, t.k_N_per_m, t.d_N_s_per_m
            omega_ref = float(np.sqrt(k / m)) if t.reference_frequency_hz is None else 2 * np.pi * t.reference_frequency_hz
        else:
            omega_ref = 2 * np.pi * t.reference_frequency_hz
            m, k, d = tmd_si(t.mass_ratio, t.tuning_ratio, t.damping_ratio, m_host, omega_ref)
        attachments.append(TMDAttachment(t.name, t.dof, float(m), float(k), float(d)))
        refs.append(TMDReference(t.name, t.dof, m_host, float(omega_ref)))
    names = [t.name for t in tmds]
    if len(set(names)) != len(names):
        raise ProblemError(f"model.tmds: TMD names must be unique, found {names}")
    return ParameterSpace(with_tmds(host, attachments), tuple(refs), drift_target)


def build_space(spec, base_dir: Path) -> ParameterSpace:
    host, drift_target = build_host(spec, base_dir)
    return attach(host, list(spec.tmds), drift_target)


def tmd_attachments(space: ParameterSpace) -> list[TMDAttachment]:
    """The TMDs of a space as SI attachments at their nominal values."""
    from .models import tmd_parameter_names

    out = []
    for ref in space.tmds:
        m, k, d = (space.model.nominal[n] for n in tmd_parameter_names(ref.name))
        out.append(TMDAttachment(ref.name, ref.dof, m, k, d))
    return out


def host_values(space: ParameterSpace) -> dict[str, float]:
    """Nominal SI values of the host's own parameters (TMD parameters left out)."""
    from .models import tmd_parameter_names

    tmd_names = {n for ref in space.tmds for n in tmd_parameter_names(ref.name)}
    return {k: v for k, v in space.model.nominal.items() if k not in tmd_names}
