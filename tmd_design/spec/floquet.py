"""The ``floquet`` section: periodic drift r(t) = r0 + a sin(2 pi f t), one point or a map.

Example::

    floquet:
      - name: seed_ky
        parameter: ky_N_per_m
        kind: absolute
        r0: 25.0
        set: {mu: 0.5}
        point: {amplitude: 5.0, frequency_hz: 1.0}
      - name: drift_map
        design: reference_tmd
        amplitudes: {range: [0.0, 0.4], points: 21}
        frequencies_hz: {range: [0.2, 5.0], points: 25}
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from .base import Finite, Name, NonNegative, Positive, Range, Strict


class FloquetPoint(Strict):
    amplitude: NonNegative
    frequency_hz: Positive


class FloquetAxis(Strict):
    range: Range
    points: Annotated[int, Field(ge=2, le=401)] = 21


class FloquetSpec(Strict):
    name: Name
    parameter: Annotated[str, Field(min_length=1)] = "ky_drift"
    kind: Literal["factor", "absolute"] = "factor"
    r0: Finite = 1.0
    set: dict[str, Finite] = {}
    design: Name = "no_tmd"
    point: FloquetPoint | None = None
    amplitudes: FloquetAxis | None = None
    frequencies_hz: FloquetAxis | None = None
    rtol: Annotated[float, Field(gt=0, le=1e-4)] = 1e-9
    method: Literal["adams", "bdf"] = "adams"

    @model_validator(mode="after")
    def _point_or_map(self) -> "FloquetSpec":
        has_map = self.amplitudes is not None or self.frequencies_hz is not None
        if has_map and (self.amplitudes is None or self.frequencies_hz is None):
            raise ValueError("a map needs both 'amplitudes' and 'frequencies_hz'")
        if not has_map and self.point is None:
            raise ValueError("give 'point' (amplitude, frequency_hz) and/or a map (amplitudes, frequencies_hz)")
        if self.frequencies_hz is not None and self.frequencies_hz.range[0] <= 0:
            raise ValueError("frequencies_hz.range must be > 0")
        return self
