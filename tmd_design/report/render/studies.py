"""Renderer of the ``studies`` stage: its sweeps and maps, in YAML order."""

from __future__ import annotations

from . import map2d, sweep

KINDS = ("studies",)
_BY_KIND = {"sweep": sweep, "map": map2d}


def summary(result) -> list[dict]:
    return [_BY_KIND[r.kind].summary(r) for r in result.results]


def markdown(result, figures) -> str:
    return "\n".join(_BY_KIND[r.kind].markdown(r, figures) for r in result.results)
