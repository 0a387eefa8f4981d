"""The seed study's claims checked one by one on the seed base, calibrated and variant models."""

from .alternatives import Alternative, evaluate_alternatives
from .catalogue import CATALOGUE, SECTIONS, Claim, evaluate_catalogue
from .context import ClaimContext
from .result import ClaimsResult
from .run import run_claims

__all__ = [
    "CATALOGUE",
    "SECTIONS",
    "Alternative",
    "Claim",
    "ClaimContext",
    "ClaimsResult",
    "evaluate_alternatives",
    "evaluate_catalogue",
    "run_claims",
]
