"""Pipeline stage ``time_domain``: the problem's runs, or the seed's drift scenarios for its designs."""

from __future__ import annotations

from ..context import Context
from ..core import Design
from ..spec.loader import ProblemError
from ..spec.problem import Problem
from .result import TimeDomainStudy
from .study import design_from_spec, run_spec, drift_scenarios_study

# With a design section and no time_domain section, the seed's drift scenarios run for these.
AUTOMATIC = ("no_tmd", "reference_tmd")


def applies(problem: Problem) -> bool:
    # The automatic drift scenarios (with Floquet checks) are the seed study's small-model habit; an
    # FE host's reduced model runs the time domain only when its problem asks for it.
    automatic = problem.design is not None and problem.model.family != "fe"
    return problem.time_domain is not None or automatic


def own_designs(ctx: Context) -> list[Design]:
    """The time-domain section's own designs, resolved on the host."""
    spec = ctx.problem.time_domain
    return [] if spec is None else [design_from_spec(d, ctx.host) for d in spec.designs]


def run(spec, ctx: Context) -> TimeDomainStudy:
    try:
        if spec is None:
            names = (*AUTOMATIC, ctx.problem.design.objectives[0])  # and the primary design
            chosen = [ctx.catalogue.get(n) for n in names if n in ctx.catalogue]
            # the perturbation starts where the designed TMD sits (the DOF that moves in the mode)
            dof = ctx.problem.design.tmds[0].dof
            return drift_scenarios_study(ctx.host, chosen, ctx.host.drift_target, ctx.options,
                                         initial_displacement_m={dof: 1e-3})
        cat = ctx.catalogue.with_designs(own_designs(ctx))
        # design aliases were resolved when the problem was loaded (spec.problem.with_aliases_resolved)
        return run_spec(spec, ctx.host, {n: cat.get(n) for n in cat}, ctx.options)
    except (KeyError, ValueError) as exc:
        raise ProblemError(f"time_domain: {exc.args[0] if exc.args else exc}") from None


def advance(ctx: Context, result: TimeDomainStudy) -> Context:
    return ctx.with_designs(own_designs(ctx))
