"""The hosts of problem files, loaded (and calibrated where the problem calibrates) as the problems
define them: one name per host, the problem's.

The shipped problems the seed study uses (``problems/NAME.yaml``):

* ``brake_moan_260hz``: the seed's stiffness ratios 11:20:10 scaled by one factor, friction free,
  1 % modal damping at 260 Hz, calibrated by IPOPT to 12.8 + i 2 pi 260 1/s; it sits above the
  crossing of the two natural frequencies (the high-k_y edge of its unstable window).
* ``seed_tmd_variant``: the low-k_y-edge fit on which the seed's TMD map holds (its parameters are
  written in that problem file).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType

from ..build import build_host
from ..calibration import CalibrationResult, calibrate
from ..models import SymbolicModel
from ..progress import RunOptions
from ..spec.calibration import CalibrationSpec
from ..spec.problem import Problem, load_problem

PROBLEMS_DIR = Path(__file__).resolve().parents[2] / "problems"


@dataclass(frozen=True)
class LoadedHost:
    """The host of one problem file.

    Parameters
    ----------
    name
        The problem's name (its file stem if it has none): the host's one name.
    path
        The problem file.
    problem
        The validated problem.
    shape
        The host its model section builds (before calibration).
    model
        The host the problem works on: ``shape`` calibrated by the problem's calibration section,
        or ``shape`` itself when the problem does not calibrate.
    calibration
        The calibration result (None without a calibration section).
    """

    name: str
    path: Path
    problem: Problem
    shape: SymbolicModel
    model: SymbolicModel
    calibration: CalibrationResult | None


def calibrated(shape: SymbolicModel, spec: CalibrationSpec, label: str,
               options: RunOptions = RunOptions(quiet=True)) -> tuple[SymbolicModel, CalibrationResult]:
    """``shape`` calibrated by ``spec`` (raises if the calibration fails)."""
    cal = calibrate(shape, spec, options)
    if not cal.ok:
        raise RuntimeError(f"calibration of {label} failed: {cal.status}: {cal.message}")
    return dataclasses.replace(shape, nominal=cal.calibrated_nominal), cal


@lru_cache(maxsize=None)
def _load(path: Path) -> LoadedHost:
    problem, located = load_problem(path)
    shape = build_host(problem.model, located.source_dir)
    name = problem.name or path.stem
    if problem.calibration is None:
        return LoadedHost(name, path, problem, shape, shape, None)
    model, cal = calibrated(shape, problem.calibration, name)
    return LoadedHost(name, path, problem, shape, model, cal)


def load_host(path: Path | str) -> LoadedHost:
    """The host of the problem file ``path`` (loaded and calibrated once per file)."""
    path = Path(path).resolve()
    if not path.is_file():
        raise FileNotFoundError(f"problem file {path} not found")
    return _load(path)


def problem_path(name: str) -> Path:
    """``problems/NAME.yaml`` of the repository this package was installed from."""
    path = PROBLEMS_DIR / f"{name}.yaml"
    if not path.is_file():
        raise FileNotFoundError(f"shipped problem {path} not found (the seed study needs the repository's problems/)")
    return path


def shipped_model(name: str) -> SymbolicModel:
    """The host of a shipped problem; calibrated when the problem has a calibration section."""
    return load_host(problem_path(name)).model


def shipped_host(name: str) -> MappingProxyType:
    """Nominal SI parameters of :func:`shipped_model` (read-only)."""
    return MappingProxyType(dict(shipped_model(name).nominal))
