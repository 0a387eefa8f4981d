"""Run the claims check: evaluate the catalogue (and the alternatives) into a :class:`ClaimsResult`."""

from __future__ import annotations

import time
from pathlib import Path

from ..models import SymbolicModel
from ..progress import RunOptions, status
from ..spec.claims import ClaimsSpec
from .alternatives import evaluate_alternatives
from .catalogue import evaluate_catalogue
from .choices import host_descriptions, modelling_choices
from .context import ClaimContext
from .result import ClaimsResult


def check_claims(ctx: ClaimContext, alternatives: bool = True, problem_name: str = "") -> ClaimsResult:
    """Every claim of the seed on the hosts of ``ctx`` (and, if ``alternatives``, the alternative choices)."""
    t0 = time.perf_counter()
    status("checking the seed's claims", ctx.options)
    claims = evaluate_catalogue(ctx)
    alts = evaluate_alternatives(ctx) if alternatives else ()
    maps = tuple((k, ctx.tmd_map(k)) for k in ctx.tmd_hosts)
    return ClaimsResult(claims, alts, modelling_choices(ctx), host_descriptions(ctx, problem_name), maps,
                        time.perf_counter() - t0)


def run_claims(spec: ClaimsSpec, base: SymbolicModel, base_dir: Path | str,
               options: RunOptions = RunOptions(), problem_name: str = "") -> ClaimsResult:
    """Check the seed's claims with ``base`` as the base model and the problems ``spec`` names
    (relative to ``base_dir``) as the TMD hosts. Returns an empty result when ``spec.enabled`` is false.
    """
    if not spec.enabled:
        return ClaimsResult((), (), ())
    ctx = ClaimContext.load(spec, base, base_dir, options)
    return check_claims(ctx, spec.alternatives, problem_name)
