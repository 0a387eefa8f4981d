"""Write a :class:`~tmd_design.pipeline.ProblemResult` as report.md, report.html, figures and
summary.json, atomically."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from ..export import write_exports
from ..tabular import write_csv
from .figures import Figures
from .html import to_html
from .markdown import document
from .output import atomic_directory, inside
from .result_file import save_result
from .summary import summary

FIG_DIR = "figures"


def write_report(result, out_root: Path) -> Path:
    """Write ``out_root/NAME/`` atomically; returns the final folder.

    A failed run (a solve that did not meet its target, an infeasible design) writes its
    diagnostic report to ``NAME.failed/`` instead, so an earlier good report is never replaced by
    a failure; a later successful run removes the stale ``.failed`` folder. Both folders are direct
    children of ``out_root`` under a sanitised name (:func:`~tmd_design.report.output.safe_name`).
    """
    good = inside(Path(out_root), result.name)
    failed = inside(Path(out_root), good.name + ".failed")
    target = good if result.ok else failed
    with atomic_directory(target) as tmp:
        fig_dir = tmp / FIG_DIR
        fig_dir.mkdir()
        data = summary(result)
        figures = Figures(fig_dir, FIG_DIR, deferred=True)
        text = document(result, data, figures)
        figures.flush()
        (tmp / "report.md").write_text(text, encoding="utf-8")
        (tmp / "report.html").write_text(to_html(text, tmp, f"tmd_design: {result.name}"), encoding="utf-8")
        (tmp / "summary.json").write_text(json.dumps(data, indent=2, allow_nan=False), encoding="utf-8")
        if "cea" in data:
            write_csv(tmp / "cea_modes.csv", data["cea"]["modes"])
        for study in result.studies:
            if getattr(study, "kind", "") == "sweep":  # the root loci behind the sweep figures
                write_csv(tmp / "data" / f"sweep_{study.name}.csv", study.rows())
        if result.designs:
            write_exports(result, tmp)
        save_result(result, tmp)
    if result.ok:
        shutil.rmtree(failed, ignore_errors=True)
    return target

