"""Run the claims check: evaluate the catalogue (and the alternatives) into a :class:`ClaimsResult`."""

from __future__ import annotations

import time

from ..progress import RunOptions, status
from ..spec.claims import ClaimsSpec
from .alternatives import MODELLING_CHOICES, evaluate_alternatives
from .catalogue import evaluate_catalogue
from .context import ClaimContext
from .result import ClaimsResult


def run_claims(spec: ClaimsSpec, options: RunOptions = RunOptions()) -> ClaimsResult:
    """Check every claim of the seed (and, if ``spec.alternatives``, the alternative choices).

    Returns an empty result when ``spec.enabled`` is false.
    """
    t0 = time.perf_counter()
    if not spec.enabled:
        return ClaimsResult((), (), MODELLING_CHOICES, {}, 0.0)
    status("checking the seed's claims", options)
    ctx = ClaimContext(options)
    claims = evaluate_catalogue(ctx)
    alternatives = evaluate_alternatives(ctx) if spec.alternatives else ()
    maps = {k: ctx.tmd_map(k) for k in ("main", "variant")}
    return ClaimsResult(claims, alternatives, MODELLING_CHOICES, maps, time.perf_counter() - t0)
