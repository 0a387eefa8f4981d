"""Pipeline stage ``nondimensional``: Pi groups, maps and the collapse check of the model."""

from __future__ import annotations

from ..context import Context
from ..spec.loader import ProblemError
from ..spec.nondim import NondimensionalSpec
from .result import NondimensionalResult
from .run import run_nondimensional


def run(spec: NondimensionalSpec, ctx: Context) -> NondimensionalResult:
    space = ctx.space
    if space.model.family != "friction_2dof":
        raise ProblemError("nondimensional: only the friction_2dof model family has a nondimensional form")
    return run_nondimensional(spec, space.host_values(), space.model.variant, space.nominal_tmds(), ctx.options,
                              ctx.name)
