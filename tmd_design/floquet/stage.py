"""Pipeline stage ``floquet``: each periodic-drift study, at a point and/or over a map."""

from __future__ import annotations

import numpy as np

from ..context import Context
from ..core import Drift
from ..models import with_tmds
from ..spec.floquet import FloquetSpec
from ..spec.loader import ProblemError
from .solver import FloquetMap, FloquetResult, FloquetSolver, FloquetStudies, floquet_map


def run_one(spec: FloquetSpec, ctx: Context) -> tuple[FloquetResult | None, FloquetMap | None]:
    model = with_tmds(ctx.host, list(ctx.catalogue.get(spec.design).tmds))
    drift = Drift.resolve(spec.parameter, model.drift_target, spec.kind)
    point = None
    if spec.point is not None:
        solver = FloquetSolver(model, drift.parameter, drift.kind, dict(spec.set), spec.rtol, spec.method)
        point = solver.solve(spec.r0, spec.point.amplitude, spec.point.frequency_hz)
    fmap = None
    if spec.amplitudes is not None:
        a = np.linspace(*spec.amplitudes.range, spec.amplitudes.points)
        f = np.linspace(*spec.frequencies_hz.range, spec.frequencies_hz.points)
        fmap = floquet_map(model, drift.parameter, spec.r0, a, f, drift.kind, dict(spec.set), ctx.options, spec.rtol,
                           spec.method, label=f"{spec.name} ({spec.design})")
    return point, fmap


def run(spec: list[FloquetSpec], ctx: Context) -> FloquetStudies:
    entries = []
    for s in spec:
        try:
            point, fmap = run_one(s, ctx)
        except (KeyError, ValueError) as exc:
            raise ProblemError(f"floquet {s.name}: {exc.args[0] if exc.args else exc}") from None
        entries.append((s.name, s.design, point, fmap))
    return FloquetStudies(tuple(entries))
