"""The pipeline as one ordered list of stages: key, heading, when it applies, how it runs.

The runner walks this list in order; the report's sections and headings come from it too (each
section of a :class:`~tmd_design.pipeline.result.ProblemResult` carries its stage's key and
heading), so the order is written down exactly once.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..calibration import stage as calibration
from ..certificates import stage as certificates
from ..context import OK, Context, Outcome
from ..design import branches
from ..design import stage as design
from ..fe import stage as fe
from ..floquet import stage as floquet
from ..identify import stage as identification
from ..montecarlo import stage as monte_carlo
from ..nondim import stage as nondimensional
from ..seed_study import stage as claims
from ..spec.problem import Problem
from ..studies import stage as studies
from ..timedomain import stage as time_domain


def _keep(ctx: Context, result: Any) -> Context:
    return ctx


def _ok(result: Any) -> Outcome:
    return OK


@dataclass(frozen=True)
class Stage:
    """One step of the pipeline.

    Parameters
    ----------
    key
        Its key in summary.json and in :attr:`Context.results`.
    heading
        Its section heading in the report.
    applies
        Whether the problem asks for it.
    spec
        The problem's section it runs on.
    run
        ``run(spec, context) -> result`` (None: nothing to report).
    advance
        The context the later stages see (e.g. the calibrated host, new designs).
    outcome
        Messages, failure and whether the later stages can run.
    concurrent
        The stage only reads the context (its ``advance`` keeps it): it may run in a forked
        worker beside the later stages (:mod:`.concurrent`).
    """

    key: str
    heading: str
    applies: Callable[[Problem], bool]
    spec: Callable[[Problem], Any]
    run: Callable[[Any, Context], Any]
    advance: Callable[[Context, Any], Context] = _keep
    outcome: Callable[[Any], Outcome] = _ok
    concurrent: bool = False


STAGES: tuple[Stage, ...] = (
    Stage("cea", "Complex eigenvalue analysis of the FE model", fe.applies, lambda p: p.model, fe.run_cea),
    Stage("identification", "Mode identified from the measured signal", identification.applies,
          lambda p: p.identify, identification.run),
    Stage("calibration", "Calibration to the measured mode", lambda p: p.calibration is not None,
          lambda p: p.calibration, calibration.run, calibration.advance, calibration.outcome),
    Stage("studies", "Eigenvalue studies", studies.applies, lambda p: p.studies, studies.run),
    Stage("design", "Robust TMD design", lambda p: p.design is not None, lambda p: p.design, design.run,
          design.advance, design.outcome),
    Stage("fe_verification", "The designs on the full FE model", fe.verification_applies, lambda p: p.design,
          fe.run_verification, outcome=fe.verification_outcome),
    Stage("branches", "Calibration branches: the design on each", branches.applies, lambda p: p.design,
          branches.run),
    Stage("certificates", "Stability certificates", certificates.applies, lambda p: p.certificates, certificates.run,
          concurrent=True),
    Stage("time_domain", "Time-domain verification", time_domain.applies, lambda p: p.time_domain,
          time_domain.run, time_domain.advance),
    Stage("floquet", "Periodic drift: Floquet analysis", lambda p: bool(p.floquet), lambda p: p.floquet, floquet.run,
          concurrent=True),
    Stage("monte_carlo", "Monte Carlo robustness", monte_carlo.applies, lambda p: p.studies, monte_carlo.run),
    Stage("nondimensional", "Nondimensional form and Pi groups", lambda p: p.nondimensional is not None,
          lambda p: p.nondimensional, nondimensional.run),
    Stage("claims", "The seed's claims, checked", claims.applies, lambda p: p.claims, claims.run),
)
