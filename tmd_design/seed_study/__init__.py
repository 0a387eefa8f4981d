"""The seed study (the 2-DOF brake-moan study this project started from) as an application of the
public API: its hosts are the shipped problems' hosts, loaded (:mod:`.hosts`), and its claims are
checked one by one on them (:mod:`.catalogue`, :mod:`.alternatives`, :func:`run_claims`).

The pipeline runs it as the ``claims`` stage (:mod:`.stage`) of a problem with a ``claims`` section
(problems/seed_study.yaml)."""

from .alternatives import evaluate_alternatives
from .catalogue import CATALOGUE, SECTIONS, evaluate_catalogue
from .context import BASE, ClaimContext
from .result import Alternative, Claim, ClaimsResult
from .run import check_claims, run_claims

__all__ = [
    "BASE",
    "CATALOGUE",
    "SECTIONS",
    "Alternative",
    "Claim",
    "ClaimContext",
    "ClaimsResult",
    "check_claims",
    "evaluate_alternatives",
    "evaluate_catalogue",
    "run_claims",
]
