"""Write a :class:`~tmd_design.pipeline.ProblemResult` as report.md, report.html, figures and
summary.json, atomically."""

from __future__ import annotations

import json
import shutil
from functools import partial
from pathlib import Path

import numpy as np

from ..export import write_exports
from ..forking import Background
from ..tabular import write_csv, write_npz
from .figures import Figures
from .html import to_html
from .markdown import document
from .output import atomic_directory, inside
from .result_file import save_result
from .summary import summary

FIG_DIR = "figures"


def write_report(result, out_root: Path) -> Path:
    """Write ``out_root/NAME/`` atomically; returns the final folder (see :func:`write_report_data`)."""
    return write_report_data(result, out_root)[0]


def write_report_data(result, out_root: Path) -> tuple[Path, dict]:
    """Write ``out_root/NAME/`` atomically; returns the final folder and the summary.json content.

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
        tables = Background(partial(write_data, result, tmp / "data"))  # CSV writing beside the rasterising
        try:
            figures.flush()
        except BaseException:
            tables.close()
            raise
        tables.result()
        (tmp / "report.md").write_text(text, encoding="utf-8")
        (tmp / "report.html").write_text(to_html(text, tmp, f"tmd_design: {result.name}"), encoding="utf-8")
        (tmp / "summary.json").write_text(json.dumps(data, indent=2, allow_nan=False), encoding="utf-8")
        if "cea" in data:
            write_csv(tmp / "cea_modes.csv", data["cea"]["modes"])
        if result.designs:
            write_exports(result, tmp)
        save_result(result, tmp)
    if result.ok:
        shutil.rmtree(failed, ignore_errors=True)
    return target, data



# A CSV beyond this many rows is not something to open in a spreadsheet; result.pkl has the rest.
MAX_CSV_ROWS = 200_000
# ... nor is a time history of every state of a large host: 55,000 rows x 131 columns (64 DOFs)
# made each CSV 150 MB, a 64-DOF run's folder 1.1 GB; data.npz and result.pkl hold every value.
MAX_CSV_VALUES = 2_000_000


def write_data(result, folder: Path) -> None:
    """The numbers behind the figures: CSV for sweeps, maps, Monte Carlo samples and time
    histories, and every array of every section in one ``data.npz``."""
    write_npz(folder / "data.npz", result)
    for study in result.studies:
        if getattr(study, "kind", "") in ("sweep", "map"):
            write_csv(folder / f"{study.kind}_{study.name}.csv", study.rows())
    mc = result.section("monte_carlo")
    for r in getattr(mc, "results", ()):
        if r.n_samples <= MAX_CSV_ROWS:
            write_csv(folder / f"monte_carlo_{r.name}.csv", r.rows())
    td = result.section("time_domain")
    for run in getattr(td, "runs", ()):
        tr = run.trajectory
        if len(tr.t_s) <= MAX_CSV_ROWS and len(tr.t_s) * (1 + 2 * len(tr.dof_names)) <= MAX_CSV_VALUES:
            # the same columns as run.rows(), written in one numpy call
            head = ["t_s", *(f"q_{d}_m" for d in tr.dof_names), *(f"v_{d}_m_per_s" for d in tr.dof_names)]
            folder.mkdir(parents=True, exist_ok=True)
            np.savetxt(folder / f"time_{run.scenario}_{run.design}.csv", np.column_stack([tr.t_s, tr.q, tr.v]),
                       delimiter=",", header=",".join(head), comments="", fmt="%.17g")
