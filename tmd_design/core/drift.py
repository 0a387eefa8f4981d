"""One drift type: a model parameter that varies, as a factor on its nominal value or absolutely.

``factor``: value = r * base (the drift convention: r = 1 is the nominal model); ``absolute``:
value = r. The virtual name ``ky_drift`` is the factor on the model family's drift target
(``ky_N_per_m`` for the friction oscillator, ``stiffness_scale`` for matrix models), so k_y / k_x
scales by r. Design scenarios, certificates, Floquet analyses, time-domain variations and Monte
Carlo studies all resolve their drift through :meth:`Drift.resolve`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

DRIFT = "ky_drift"
Kind = Literal["factor", "absolute"]
KINDS = ("factor", "absolute")


@dataclass(frozen=True)
class Drift:
    """Parameter ``parameter`` (an SI model parameter) drifting by ``kind``."""

    parameter: str
    kind: Kind = "factor"

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"drift kind must be one of {KINDS}, found {self.kind!r}")
        if self.parameter == DRIFT:
            raise ValueError(f"'{DRIFT}' is virtual: resolve it with Drift.resolve(name, drift_target)")

    @classmethod
    def resolve(cls, name: str, drift_target: str, kind: Kind = "factor") -> Drift:
        """``ky_drift`` -> factor on ``drift_target``; any other name -> that parameter with ``kind``."""
        if name == DRIFT:
            if kind != "factor":
                raise ValueError(f"'{DRIFT}' is a factor by definition (kind: factor), found kind {kind!r}")
            return cls(drift_target, "factor")
        return cls(name, kind)

    def value(self, r, base):
        """The parameter's value at drift ``r`` (floats, arrays or CasADi expressions)."""
        return r * base if self.kind == "factor" else r

    def label(self) -> str:
        return f"{self.parameter} = r x nominal" if self.kind == "factor" else f"{self.parameter} = r"
