"""Pipeline stage ``certificates``: frozen-time and arbitrary-variation certificates per design."""

from __future__ import annotations

import math

from ..context import Context
from ..core import Design
from ..models import SymbolicModel, with_tmds
from ..progress import RunOptions
from ..spec.certificates import CertificatesSpec
from ..spec.loader import ProblemError
from ..spec.problem import Problem
from .result import CertificatesStudy
from .study import run_certificates

# The designs certified, in this order, when the catalogue has them (the objectives' designs between).
CERTIFIED_BEFORE, CERTIFIED_AFTER = ("no_tmd",), ("reference_tmd", "model_tmds")


def applies(problem: Problem) -> bool:
    return problem.certificates is not None and problem.certificates.enabled


def run(spec: CertificatesSpec, ctx: Context) -> CertificatesStudy:
    w = 2 * math.pi * ctx.reference_frequency_hz()
    entries = []
    objectives = tuple(ctx.problem.design.objectives) if ctx.problem.design is not None else ()
    for name in (n for n in (*CERTIFIED_BEFORE, *objectives, *CERTIFIED_AFTER) if n in ctx.catalogue):
        model = with_tmds(ctx.host, list(ctx.catalogue.get(name).tmds))
        try:
            entries.append((name, run_certificates(model, spec, None, w, ctx.options)))
        except (KeyError, ValueError) as exc:
            raise ProblemError(f"certificates ({name}): {exc.args[0] if exc.args else exc}") from None
    return CertificatesStudy(tuple(entries))


def frozen_certificate(spec: CertificatesSpec, host: SymbolicModel, design: Design, reference_frequency_hz: float,
                       options: RunOptions) -> float | None:
    """The certified frozen-time decay rate [1/s] of one design (no LMI), None if not certified."""
    frozen_only = spec.model_copy(update={"lmi": spec.lmi.model_copy(update={"enabled": False})})
    c = run_certificates(with_tmds(host, list(design.tmds)), frozen_only, None,
                         2 * math.pi * reference_frequency_hz, options)
    return c.frozen.decay_rate_per_s if c.frozen.certified else None
