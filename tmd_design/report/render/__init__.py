"""One renderer per result type: ``summary(result) -> dict`` and ``markdown(result, figures) -> str``.

A renderer reads a result's data and draws; it never solves anything and never imports CasADi or
an analysis module. Results name their type by a ``kind`` class attribute, which selects the
renderer module here (each lists the kinds it renders in ``KINDS``).
"""

from __future__ import annotations

import importlib
from types import ModuleType
from typing import Any

from ..figures import Figures

# TRANSITION (redesign in progress): renderer modules are imported by name while the result types
# move over one by one; a result type without a renderer falls back to its own methods.
MODULES = ("map2d", "studies", "sweep", "design", "branches", "certificates", "time_domain", "floquet",
           "monte_carlo", "nondimensional", "identification", "calibration", "claims")


def _load() -> dict[str, ModuleType]:
    out = {}
    for name in MODULES:
        try:
            module = importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"{__name__}.{name}":
                raise
            continue
        out.update({kind: module for kind in module.KINDS})
    return out


RENDERERS: dict[str, ModuleType] = _load()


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
