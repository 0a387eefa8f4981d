"""How the claims write numbers: the computed value of a claim is a short phrase with its numbers."""

from __future__ import annotations

import math

from ..studies.sweep import SweepResult


def g(x: float | None, digits: int = 5) -> str:
    """``x`` to ``digits`` significant digits ("nan" for None or non-finite)."""
    return "nan" if x is None or not math.isfinite(x) else f"{x:.{digits}g}"


def pct(x: float) -> str:
    """A ratio as a percentage ("none" if not finite)."""
    return "none" if not math.isfinite(x) else f"{100 * x:.3g} %"


def intervals(res: SweepResult) -> str:
    """The unstable intervals of a sweep, e.g. "[7.753, 30]"."""
    return ", ".join(f"[{a:.4g}, {b:.4g}]" for a, b in res.unstable_intervals) or "none"


