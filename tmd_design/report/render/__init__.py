"""One renderer per result type: ``summary(result) -> dict`` and ``markdown(result, figures) -> str``.

A renderer reads a result's data and draws; it never solves anything and never imports CasADi, a
solver or an analysis module. Results name their type by a ``kind`` class attribute, which selects
the renderer module here (each lists the kinds it renders in ``KINDS``).
"""

from __future__ import annotations

from types import ModuleType
from typing import Any

from ..figures import Figures
from . import (
    branches,
    calibration,
    certificates,
    claims,
    design,
    fe,
    floquet,
    identification,
    map2d,
    monte_carlo,
    nondimensional,
    studies,
    sweep,
    time_domain,
)

MODULES = (branches, calibration, certificates, claims, design, fe, floquet, identification, map2d, monte_carlo,
           nondimensional, studies, sweep, time_domain)
RENDERERS: dict[str, ModuleType] = {kind: module for module in MODULES for kind in module.KINDS}


def renderer(result: Any) -> ModuleType:
    """The renderer module of ``result`` (by its ``kind``)."""
    kind = getattr(result, "kind", None)
    if kind not in RENDERERS:
        raise TypeError(f"no renderer for {type(result).__name__} (kind {kind!r}); known kinds: {', '.join(sorted(RENDERERS))}")
    return RENDERERS[kind]


def summary(result: Any):
    """The summary.json part of ``result``."""
    return renderer(result).summary(result)


def markdown(result: Any, figures: Figures) -> str:
    """The report section body of ``result`` (its heading comes from the pipeline's stage list)."""
    return renderer(result).markdown(result, figures)
