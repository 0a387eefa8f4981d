"""Pipeline stage ``calibration``: fit the host to the measured mode; later stages use the fit."""

from __future__ import annotations

import dataclasses

from ..context import Context, Outcome
from ..spec.calibration import CalibrationSpec
from .result import CalibrationResult
from .solve import calibrate


def run(spec: CalibrationSpec, ctx: Context) -> CalibrationResult:
    """Calibrate ``ctx.host``; a signal target takes the mode the identification stage found."""
    target = (None, None)
    if spec.target.signal is not None:
        mode = ctx.results["identification"].modes[-1]
        target = (mode.frequency_hz, mode.growth_rate_per_s)
    return calibrate(ctx.host, spec, ctx.options, *target)


def advance(ctx: Context, result: CalibrationResult) -> Context:
    """The calibrated host replaces the nominal one (a failed calibration stops the run instead)."""
    if not result.ok:
        return ctx
    return ctx.with_host(dataclasses.replace(ctx.host, nominal=result.calibrated_nominal))


def outcome(result: CalibrationResult) -> Outcome:
    if result.ok:
        return Outcome()
    return Outcome((f"calibration {result.status}: {result.message}",), failed=True, stop=True)
