"""Eigenvalue studies declared in YAML: ``sweep`` (root locus) and ``map`` (two parameters)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from .base import Finite, Name, Overrides, ParameterName, Range, Strict
from .model import TMDSpec
from .montecarlo import MonteCarloSpec


class Overlay(Strict):
    """A second curve on the same axes, e.g. undamped against damped."""

    label: str
    set: Overrides


class SweepSpec(Strict):
    kind: Literal["sweep"]
    name: Name
    parameter: ParameterName
    range: Range
    points: Annotated[int, Field(ge=3, le=200001)] = 201
    set: Overrides = {}
    label: str | None = None
    overlays: list[Overlay] = []
    description: str = ""
    tmds: list[TMDSpec] | None = None  # None: the model's TMDs; a list (maybe empty) replaces them
    # Critical values a source quotes (e.g. a paper read off a plot), compared with the exact ones.
    quoted_critical_values: list[Finite] | None = None
    quoted_source: str = ""


class Axis(Strict):
    parameter: ParameterName
    range: Range
    points: Annotated[int, Field(ge=3, le=2001)] = 101


class MapSpec(Strict):
    kind: Literal["map"]
    name: Name
    x: Axis
    y: Axis
    set: Overrides = {}
    tmds: list[TMDSpec] | None = None  # None: the model's TMDs; a list (maybe empty) replaces them
    description: str = ""


StudySpec = Annotated[SweepSpec | MapSpec | MonteCarloSpec, Field(discriminator="kind")]
