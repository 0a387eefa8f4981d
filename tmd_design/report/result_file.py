"""``result.pkl``: the run's :class:`~tmd_design.pipeline.ProblemResult`, to load back in Python.

A pickle runs code when loaded: load only results folders you (or your colleagues) wrote.
"""

from __future__ import annotations

import pickle
from pathlib import Path

from .._version import __version__

RESULT_FILE = "result.pkl"


def save_result(result, folder: Path) -> Path:
    """Pickle ``result`` (with the tmd_design version) into ``folder/result.pkl``."""
    path = Path(folder) / RESULT_FILE
    with path.open("wb") as fh:
        pickle.dump({"tmd_design_version": __version__, "result": result}, fh, protocol=pickle.HIGHEST_PROTOCOL)
    return path


def load_result(folder: str | Path):
    """The :class:`~tmd_design.pipeline.ProblemResult` saved in a results folder (see the module note)."""
    path = Path(folder) / RESULT_FILE
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no saved result (written by tmd_design runs from version 0.2 on)")
    with path.open("rb") as fh:
        data = pickle.load(fh)  # noqa: S301 - a results folder of one's own (module note)
    if data.get("tmd_design_version") != __version__:
        import warnings

        warnings.warn(f"{path} was written by tmd_design {data.get('tmd_design_version')}, this is {__version__}",
                      stacklevel=2)
    return data["result"]
