"""Write a :class:`~tmd_design.pipeline.ProblemResult` as report.md, figures and summary.json."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np

from ..jsonsafe import json_safe as _clean
from ..pipeline import ProblemResult
from .html import to_html
from .output import atomic_directory
from .provenance import git_revision, versions
from .verdict import verdict, verdict_markdown

SCHEMA_VERSION = 1
FIG_DIR = "figures"


def summary(result: ProblemResult) -> dict:
    """The machine-readable interface (documented in README, section summary.json)."""
    out = _summary_sections(result)
    v = verdict(out)
    if v is not None:
        out["verdict"] = _clean(v)
    return out


def _summary_sections(result: ProblemResult) -> dict:
    return _clean({
        "schema_version": SCHEMA_VERSION,
        "problem": result.name,
        "source": result.source,
        "status": result.status,
        "messages": list(result.messages),
        "versions": versions(),
        "git_revision": git_revision(Path(__file__).parent),
        "input": result.problem.model_dump(mode="json"),
        "model": {
            "family": result.space.model.name,
            "description": result.space.model.description,
            "dof_names": list(result.space.model.dof_names),
            "parameters": dict(result.space.model.nominal),
        },
        "studies": [s.to_summary() for s in result.studies],
        **{key: section.to_summary() for key, _, section in result.sections},
        "timings_s": result.timings_s,
    })


EARLY = ("identification", "calibration")


def _section_md(heading: str, body: str) -> str:
    """A section under its pipeline heading; a body that brings its own level-2 title keeps it."""
    return body if body.lstrip().startswith("## ") else f"## {heading}\n\n{body}"


def _matrix_md(label: str, X: np.ndarray) -> str:
    rows = ["[" + ", ".join(f"{v:.6g}" for v in row) + "]" for row in X]
    return f"- {label} = [" + ", ".join(rows) + "]"


def markdown(result: ProblemResult, fig_dir: Path, summary_data: dict | None = None) -> str:
    model = result.space.model
    M, D, K = model.evaluate()
    v = (summary_data or {}).get("verdict")
    parts = [
        f"# tmd_design report: {result.name}",
        "",
        result.problem.description.strip(),
        "",
        f"Status: **{result.status}**" + ("" if not result.messages else " — " + "; ".join(result.messages)),
        "",
        verdict_markdown(v) if v else "",
        "## Model",
        "",
        f"{model.description}. DOFs: {', '.join(model.dof_names)}.",
        "",
        "| parameter | nominal value |",
        "|---|---|",
        *[f"| {k} | {v:.10g} |" for k, v in model.nominal.items()],
        "",
        "Nominal matrices (SI):",
        "",
        _matrix_md("M [kg]", M),
        _matrix_md("D [N s/m]", D),
        _matrix_md("K [N/m]", K),
        "",
        "Growth rate σ = Re λ [1/s]; spectral abscissa = max σ; the stability boundary is σ = 0. "
        "Growth rates below about 10 sqrt(eps) |λ| are numerically zero (defective eigenvalues at coalescence).",
        "",
    ]
    early = [s for s in result.sections if s[0] in EARLY]
    late = [s for s in result.sections if s[0] not in EARLY]
    for _, heading, section in early:
        parts += [_section_md(heading, section.report_markdown(fig_dir, FIG_DIR)), ""]
    if result.studies:
        parts += ["## Eigenvalue studies", ""]
        for s in result.studies:
            parts.append(s.report_markdown(fig_dir, FIG_DIR))
    for _, heading, section in late:
        parts += [_section_md(heading, section.report_markdown(fig_dir, FIG_DIR)), ""]
    parts += ["## Appendix: provenance", "", f"- source: `{result.source}`"]
    known = summary_data or {}  # the summary already ran the version and git queries
    parts += [f"- {k}: {v}" for k, v in (known.get("versions") or versions()).items()]
    rev = known["git_revision"] if "git_revision" in known else git_revision(Path(__file__).parent)
    parts += [f"- git revision: {rev or 'n/a'}", ""]
    parts += ["Timings [s]:", "", *[f"- {k}: {v:.3f}" for k, v in result.timings_s.items()], ""]
    return "\n".join(parts)


def write_report(result: ProblemResult, out_root: Path) -> Path:
    """Write ``out_root/NAME/`` atomically; returns the final folder.

    A failed run (a solve that did not meet its target, an infeasible design) writes its
    diagnostic report to ``NAME.failed/`` instead, so an earlier good report is never replaced by
    a failure; a later successful run removes the stale ``.failed`` folder.
    """
    good = Path(out_root) / result.name
    target = good if result.ok else good.with_name(result.name + ".failed")
    with atomic_directory(target) as tmp:
        fig_dir = tmp / FIG_DIR
        fig_dir.mkdir()
        data = summary(result)
        text = markdown(result, fig_dir, data)
        (tmp / "report.md").write_text(text, encoding="utf-8")
        (tmp / "report.html").write_text(to_html(text, tmp, f"tmd_design: {result.name}"), encoding="utf-8")
        (tmp / "summary.json").write_text(json.dumps(data, indent=2, allow_nan=False), encoding="utf-8")
    if result.ok:
        shutil.rmtree(good.with_name(result.name + ".failed"), ignore_errors=True)
    return target
