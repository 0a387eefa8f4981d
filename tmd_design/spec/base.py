"""Base class of every specification section."""

from __future__ import annotations

import difflib
import math
import types
import typing
from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, model_validator
from pydantic_core import PydanticCustomError


def _wrong_number(tp: Any, value: Any) -> str | None:
    """Why ``value`` is not acceptable where ``tp`` wants a number, or None.

    pydantic's lax mode turns ``true`` into 1.0 and ``'1.0'`` into 1.0; a physical input written as
    a boolean or a quoted string is a mistake, so numeric fields take only int and float values
    (containers are checked element by element, unions only when no member takes the value as is).
    """
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _wrong_number(typing.get_args(tp)[0], value)
    if origin in (typing.Union, types.UnionType):
        members = typing.get_args(tp)
        if any(_takes_as_is(m, value) for m in members):
            return None
        reasons = [_wrong_number(m, value) for m in members]
        why = next((r for r in reasons if r), None)
        words = [w for m in members if typing.get_origin(m) is typing.Literal for w in typing.get_args(m)]
        if why and words and isinstance(value, str):
            close = difflib.get_close_matches(value, [str(w) for w in words], n=1, cutoff=0.5)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            return f"expected a number or one of {', '.join(map(str, words))}; found {value!r}{hint}"
        return why
    if tp in (float, int):
        if isinstance(value, (bool, str)):
            return f"expected a number; found {value!r} ({type(value).__name__})"
        return None
    if origin in (tuple, list) and isinstance(value, (list, tuple)):
        args = [a for a in typing.get_args(tp) if a is not Ellipsis]
        for i, v in enumerate(value):
            if args:
                why = _wrong_number(args[min(i, len(args) - 1)], v)
                if why:
                    return f"item {i}: {why}"
        return None
    if origin is dict and isinstance(value, dict):
        args = typing.get_args(tp)
        for k, v in value.items():
            why = _wrong_number(args[1], v) if len(args) == 2 else None
            if why:
                return f"{k}: {why}"
    return None


def _takes_as_is(tp: Any, value: Any) -> bool:
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _takes_as_is(typing.get_args(tp)[0], value)
    if origin is typing.Literal:
        return value in typing.get_args(tp)
    if tp is str:
        return isinstance(value, str)
    if tp is bool:
        return isinstance(value, bool)
    return False


class Strict(BaseModel):
    """Frozen, extra keys forbidden, numbers only where numbers are meant (no bool, no string)."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=False, validate_default=True)

    @model_validator(mode="before")
    @classmethod
    def _strict_numbers(cls, data: Any) -> Any:
        if isinstance(data, dict):
            for name, field in cls.model_fields.items():
                value = data.get(field.alias or name)
                if isinstance(value, (bool, str, list, tuple, dict)):
                    why = _wrong_number(field.annotation, value)
                    if why:
                        raise PydanticCustomError("strict_number", "{field}: {why}", {"field": field.alias or name, "why": why})
        return data


# No physical input of this tool comes near 1e15 in SI units (FE stiffness entries are ~1e9 N/m);
# larger values only overflow squares and products further on (1e300 Hz, a -1e300 bound).
MAX_MAGNITUDE = 1e15


def _finite(x: float) -> float:
    if not math.isfinite(x):
        raise ValueError(f"expected a finite number, found {x}")
    if abs(x) > MAX_MAGNITUDE:
        raise ValueError(f"expected a magnitude below {MAX_MAGNITUDE:g} (SI units), found {x:g}")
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
Name = Annotated[str, Field(pattern=r"^[A-Za-z0-9_\-]+$", max_length=100)]
ParameterName = Annotated[str, Field(min_length=1)]
Overrides = dict[str, Finite]
