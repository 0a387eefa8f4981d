"""YAML section ``claims``: check the seed study's claims one by one (tmd_design.claims).

Example::

    claims: {enabled: true, alternatives: true}

The claims are checked on fixed models (the seed's base model, the calibrated brake-moan model and
the low-k_y-edge variant), not on the problem's own model: the section has no physical inputs.
"""

from __future__ import annotations

from .base import Strict


class ClaimsSpec(Strict):
    """Which parts of the claims check to run."""

    enabled: bool = True
    alternatives: bool = True  # recompute the conclusions under the alternative modelling choices
