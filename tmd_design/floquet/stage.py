"""Pipeline stage ``floquet``: each periodic-drift study, at a point and/or over a map."""

from __future__ import annotations

import numpy as np

from ..context import Context
from ..models import with_tmds
from ..spec.floquet import FloquetSpec
from ..spec.loader import ProblemError
from .result import FloquetMap, FloquetResult, FloquetStudies
from .solver import FloquetSolver, floquet_map


def run_one(spec: FloquetSpec, ctx: Context) -> tuple[FloquetResult | None, FloquetMap | None]:
    """The point result and/or the map of one study (the solver resolves the drift on the model)."""
    model = with_tmds(ctx.host, list(ctx.catalogue.get(spec.design).tmds))
    point = None
    if spec.point is not None:
        solver = FloquetSolver(model, spec.parameter, spec.kind, dict(spec.set), spec.rtol, spec.method)
        point = solver.solve(spec.r0, spec.point.amplitude, spec.point.frequency_hz)
    fmap = None
    if spec.amplitudes is not None:
        a = np.linspace(*spec.amplitudes.range, spec.amplitudes.points)
        f = np.linspace(*spec.frequencies_hz.range, spec.frequencies_hz.points)
        fmap = floquet_map(model, spec.parameter, spec.r0, a, f, spec.kind, dict(spec.set), ctx.options, spec.rtol,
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
