"""Versions and revision of what produced a result."""

from __future__ import annotations

import platform
import subprocess
from pathlib import Path

import casadi
import numpy
import scipy

from .. import __version__


def versions() -> dict[str, str]:
    out = {
        "tmd_design": __version__,
        "casadi": casadi.__version__,
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "python": platform.python_version(),
    }
    try:
        import cvxpy

        out["cvxpy"] = cvxpy.__version__
    except ImportError:  # pragma: no cover - cvxpy is a dependency
        pass
    return out


def git_revision(path: Path) -> str | None:
    """The git revision of the checkout holding ``path`` (with ``-dirty``), if any."""
    try:
        rev = subprocess.run(["git", "-C", str(path), "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, timeout=5, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(path), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return None
