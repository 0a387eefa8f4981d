"""Tables of results as rows of plain values, and as pandas DataFrames when pandas is installed."""

from __future__ import annotations

import csv
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any


def to_dataframe(rows: Iterable[Mapping[str, Any]]):
    """A pandas DataFrame of ``rows`` (pandas is optional: ``pip install pandas``)."""
    try:
        import pandas as pd
    except ImportError as exc:
        raise ImportError("to_dataframe() needs pandas (pip install pandas); the rows are also in the CSV files "
                          "of the results folder") from exc
    return pd.DataFrame(list(rows))


def write_csv(path: Path, rows: list[Mapping[str, Any]]) -> Path | None:
    """``rows`` as CSV (lists joined with ';'); nothing for an empty table."""
    if not rows:
        return None
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: ";".join(map(str, v)) if isinstance(v, (list, tuple)) else v for k, v in r.items()})
    return path


MAX_DEPTH = 8


def arrays_of(obj: Any, prefix: str = "", depth: int = 0) -> dict[str, Any]:
    """Every numeric array inside a result (dataclass fields, mappings, sequences), keyed by its
    dotted path (``design.results.0.curves.maps.1.worst_growth_rate_per_s``): the numbers the
    report's figures are drawn from, for :func:`write_npz`."""
    import dataclasses

    import numpy as np

    out: dict[str, Any] = {}
    if depth > MAX_DEPTH or obj is None:
        return out
    if isinstance(obj, np.ndarray):
        if obj.size and obj.dtype.kind in "biufc":
            out[prefix] = obj
        return out
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        items = ((f.name, getattr(obj, f.name)) for f in dataclasses.fields(obj))
    elif isinstance(obj, Mapping):
        items = ((str(k), v) for k, v in obj.items())
    elif isinstance(obj, (list, tuple)) and obj and not all(isinstance(v, (int, float, str, bool)) for v in obj):
        items = ((str(i), v) for i, v in enumerate(obj))
    else:
        return out
    for name, value in items:
        out.update(arrays_of(value, f"{prefix}.{name}" if prefix else name, depth + 1))
    return out


def write_npz(path: Path, result) -> Path | None:
    """One compressed ``data.npz`` with :func:`arrays_of` of every section of a problem's result."""
    import numpy as np

    arrays: dict[str, Any] = {}
    for section in result.sections:
        arrays.update(arrays_of(section.result, section.key))
    if not arrays:
        return None
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **arrays)
    return path
