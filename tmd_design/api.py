"""Python API for notebooks: the same pipeline as the command line, without the shell.

>>> import tmd_design as td
>>> pf = td.load("problems/seed_2dof_baseline.yaml")     # or td.from_dict({...})
>>> result = pf.run()
>>> result.studies[0].critical_values                     # doctest: +SKIP
>>> td.save(result, "results")                            # same files as the CLI
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .naming import safe_name
from .pipeline import ProblemResult, run
from .progress import RunOptions
from .spec.loader import Located, load_located
from .spec.problem import Problem, checked_problem


@dataclass(frozen=True)
class ProblemFile:
    """A validated problem and where it came from (for line-aware errors and relative paths)."""

    problem: Problem
    located: Located

    def run(self, quiet: bool = True) -> ProblemResult:
        """Run every section; returns the frozen result (nothing is written)."""
        return run(self.problem, self.located, RunOptions(quiet=quiet))


def _checked(located: Located) -> ProblemFile:
    return ProblemFile(checked_problem(located), located)


def load(path: str | Path) -> ProblemFile:
    """Load and validate a YAML problem file (raises :class:`ProblemError` with file:line)."""
    if not isinstance(path, (str, Path)):
        raise TypeError(f"load: expected a path to a YAML problem file; found {type(path).__name__}")
    return _checked(load_located(path))


def from_dict(data: Mapping[str, Any], name: str = "python_problem", base_dir: str | Path = ".") -> ProblemFile:
    """Build a problem from Python data with the same schema as the YAML files.

    ``base_dir`` is where relative paths (matrix files, signals) are looked up.
    """
    if not isinstance(data, Mapping):
        raise TypeError(f"from_dict: expected a mapping with a 'model' section (the YAML schema); "
                        f"found {type(data).__name__}")
    if not isinstance(name, str) or not name:
        raise TypeError(f"from_dict: name must be a non-empty string; found {name!r}")
    source = str(Path(base_dir) / f"{safe_name(name)}.yaml")
    return _checked(Located(data=dict(data), lines={}, source=source))


def save(result: ProblemResult, out_root: str | Path = "results") -> Path:
    """Write report.md, report.html, summary.json and figures under ``out_root/NAME/``."""
    from .report.write import write_report

    if not isinstance(result, ProblemResult):
        raise TypeError(f"save: expected the ProblemResult of ProblemFile.run(); found {type(result).__name__}")
    if not isinstance(out_root, (str, Path)):
        raise TypeError(f"save: out_root must be a folder path; found {type(out_root).__name__}")
    return write_report(result, Path(out_root))


def summary(result: ProblemResult) -> dict:
    """The summary.json content of a result, as a dict."""
    from .report.summary import summary as _summary

    return _summary(result)
