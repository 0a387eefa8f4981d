"""report.md: title, verdict, the model, one section per stage (in pipeline order), provenance."""

from __future__ import annotations

import numpy as np

from . import render
from .figures import Figures
from .verdict import verdict_markdown


def _matrix_md(label: str, X: np.ndarray) -> str:
    rows = ["[" + ", ".join(f"{v:.6g}" for v in row) + "]" for row in X]
    return f"- {label} = [" + ", ".join(rows) + "]"


def _dof_list(names) -> str:
    return ", ".join(names) if len(names) <= 20 else ", ".join(names[:8]) + f", ... ({len(names)} in all), " + ", ".join(names[-4:])


def model_markdown(model) -> list[str]:
    return [
        "## Model", "",
        f"{model.description}. DOFs: {_dof_list(model.dof_names)}.", "",
        "| parameter | nominal value |", "|---|---|",
        *[f"| {k} | {v:.10g} |" for k, v in model.parameters.items()], "",
        *(["Nominal matrices (SI):", "",
           _matrix_md("M [kg]", model.M), _matrix_md("D [N s/m]", model.D), _matrix_md("K [N/m]", model.K), ""]
          if len(model.dof_names) <= 8 else
          [f"The nominal matrices ({len(model.dof_names)} x {len(model.dof_names)}) are too large to print here.", ""]),
        "Growth rate σ = Re λ [1/s]; spectral abscissa = max σ; the stability boundary is σ = 0. "
        "Growth rates below about 10 sqrt(eps) |λ| are numerically zero (defective eigenvalues at coalescence).",
        "",
    ]


def slug(heading: str) -> str:
    """The anchor GitHub and Python-Markdown's toc extension both give a heading."""
    import re

    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return re.sub(r"[ ]+", "-", text)


def _section(heading: str, body: str) -> str:
    return f"## {heading}\n\n{body.strip()}\n"


def document(result, summary_data: dict, figures: Figures) -> str:
    """The whole report; figures are drawn through ``figures``."""
    v = summary_data.get("verdict")
    status = f"Status: **{result.status}**" + ("" if not result.messages else " — " + "; ".join(result.messages))
    heads = (["Verdict"] if v else []) + ["Model"] + [s.heading for s in result.sections] + ["Appendix: provenance"]
    toc = ["**Contents**: " + " · ".join(f"[{h}](#{slug(h)})" for h in heads), ""]
    parts = [f"# tmd_design report: {result.name}", "", result.problem.description.strip(), "", status, "", *toc,
             verdict_markdown(v) if v else "", *model_markdown(result.model)]
    for s in result.sections:
        parts += [_section(s.heading, render.markdown(s.result, figures)), ""]
    parts += ["## Appendix: provenance", "", f"- source: `{result.source}`"]
    parts += [f"- {k}: {val}" for k, val in summary_data["versions"].items()]
    parts += [f"- git revision: {summary_data.get('git_revision') or 'n/a'}", ""]
    parts += ["Timings [s]:", "", *[f"- {k}: {t:.3f}" for k, t in result.timings_s.items()], ""]
    return "\n".join(parts)
