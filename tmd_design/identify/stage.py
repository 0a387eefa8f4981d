"""Pipeline stage ``identification``: the dominant growing mode of every measured signal."""

from __future__ import annotations

from ..context import Context
from ..spec.loader import ProblemError
from ..spec.problem import Problem
from ..spec.signal import SignalSource
from .pencil import identify_source
from .result import IdentificationResult, SignalError, identification_result


def applies(problem: Problem) -> bool:
    cal = problem.calibration
    return bool(problem.identify) or (cal is not None and cal.target.signal is not None)


def run(spec: list[SignalSource], ctx: Context) -> IdentificationResult:
    """Every ``identify`` signal (``spec``), then the calibration's signal target (last) if any.

    An explicit calibration target (numbers, not a signal) is compared with every mode.
    """
    problem = ctx.problem
    sources = [(f"identify[{i}]", s) for i, s in enumerate(spec)]
    target = problem.calibration.target if problem.calibration is not None else None
    if target is not None and target.signal is not None:
        sources.append(("calibration.target.signal", target.signal_source()))
    modes = []
    for where, source in sources:
        try:
            modes.append(identify_source(source, ctx.base_dir))
        except SignalError as exc:
            raise ProblemError(f"{where}: {exc}") from None
    f = g = None
    if target is not None and target.signal is None:
        f, g = target.resolved()
    return identification_result(tuple(modes), f, g)
