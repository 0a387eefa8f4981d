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
