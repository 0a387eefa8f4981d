"""The hosts of the shipped problems, loaded (and calibrated where the problem calibrates) from
``problems/NAME.yaml``: one name per host, the problem's.

* ``brake_moan_260hz``: the seed's stiffness ratios 11:20:10 scaled by one factor, friction free,
  1 % modal damping at 260 Hz, calibrated by IPOPT to 12.8 + i 2 pi 260 1/s; it sits above the
  crossing of the two natural frequencies (the high-k_y edge of its unstable window).
* ``seed_tmd_variant``: the low-k_y-edge fit on which the seed's TMD map holds (its parameters are
  written in that problem file).
"""

from __future__ import annotations

import dataclasses
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType

from ..build import build_host
from ..calibration import calibrate
from ..models import SymbolicModel
from ..progress import RunOptions
from ..spec.problem import load_problem

PROBLEMS_DIR = Path(__file__).resolve().parents[2] / "problems"


def problem_path(name: str) -> Path:
    """``problems/NAME.yaml`` of the repository this package was installed from."""
    path = PROBLEMS_DIR / f"{name}.yaml"
    if not path.is_file():
        raise FileNotFoundError(f"shipped problem {path} not found (the seed study needs the repository's problems/)")
    return path


@lru_cache(maxsize=None)
def shipped_model(name: str) -> SymbolicModel:
    """The host of a shipped problem; calibrated when the problem has a calibration section."""
    problem, located = load_problem(problem_path(name))
    host = build_host(problem.model, located.source_dir)
    if problem.calibration is None:
        return host
    cal = calibrate(host, problem.calibration, RunOptions(quiet=True))
    if not cal.ok:
        raise RuntimeError(f"calibration of {name} failed: {cal.status}: {cal.message}")
    return dataclasses.replace(host, nominal=cal.calibrated_nominal)


def shipped_host(name: str) -> MappingProxyType:
    """Nominal SI parameters of :func:`shipped_model` (read-only)."""
    return MappingProxyType(dict(shipped_model(name).nominal))
