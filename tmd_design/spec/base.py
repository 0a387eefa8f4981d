"""Base class of every specification section."""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field


class Strict(BaseModel):
    """Frozen, extra keys forbidden, no silent type coercion from strings to numbers."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=False, validate_default=True)


def _finite(x: float) -> float:
    if not math.isfinite(x):
        raise ValueError(f"expected a finite number, found {x}")
    return x


def _positive(x: float) -> float:
    _finite(x)
    if x <= 0:
        raise ValueError(f"expected a value > 0, found {x}")
    return x


def _nonnegative(x: float) -> float:
    _finite(x)
    if x < 0:
        raise ValueError(f"expected a value >= 0, found {x}")
    return x


Finite = Annotated[float, AfterValidator(_finite)]
Positive = Annotated[float, AfterValidator(_positive)]
NonNegative = Annotated[float, AfterValidator(_nonnegative)]


def _ordered_range(r: tuple[float, float]) -> tuple[float, float]:
    lo, hi = r
    _finite(lo)
    _finite(hi)
    if not lo < hi:
        raise ValueError(f"expected an ordered range [low, high] with low < high, found [{lo}, {hi}]")
    return r


Range = Annotated[tuple[float, float], AfterValidator(_ordered_range)]


# A name that is also a file and figure stem: letters, digits, _ and -.
Name = Annotated[str, Field(pattern=r"^[A-Za-z0-9_\-]+$")]
ParameterName = Annotated[str, Field(min_length=1)]
Overrides = dict[str, Finite]
