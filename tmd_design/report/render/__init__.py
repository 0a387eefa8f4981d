"""One renderer per result type: ``summary(result) -> dict`` and ``markdown(result, figures) -> str``.

A renderer reads a result's data and draws; it never solves anything and never imports CasADi or
an analysis module. Results name their type by a ``kind`` class attribute, which selects the
renderer module here (each lists the kinds it renders in ``KINDS``).
"""

from __future__ import annotations

from types import ModuleType
from typing import Any

from ..figures import Figures
from . import map2d, studies, sweep

RENDERERS: dict[str, ModuleType] = {kind: module for module in (map2d, studies, sweep) for kind in module.KINDS}


def renderer(result: Any) -> ModuleType | None:
    return RENDERERS.get(getattr(result, "kind", ""))


def summary(result: Any):
    """The summary.json part of ``result``."""
    r = renderer(result)
    if r is not None:
        return r.summary(result)
    return result.to_summary()  # a result type not yet given a renderer


def markdown(result: Any, figures: Figures) -> str:
    """The report section body of ``result`` (its heading comes from the pipeline's stage list)."""
    r = renderer(result)
    if r is not None:
        return r.markdown(result, figures)
    figures.folder.mkdir(parents=True, exist_ok=True)
    return result.report_markdown(figures.folder, figures.rel)
