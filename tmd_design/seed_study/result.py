"""The frozen results of the claims check: plain data (strings, numbers, map results); they pickle.

The summary rows, the tables and the TMD-map figures are :mod:`tmd_design.report.render.claims`.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import ClassVar, Literal

from ..studies.map2d import MapResult

Verdict = Literal["yes", "no", "partly", "depends"]
VERDICTS: tuple[Verdict, ...] = ("yes", "partly", "depends", "no")


@dataclass(frozen=True)
class Claim:
    """One claim of the seed beside tmd_design's computed value.

    ``model`` starts with the name of the host the value was computed on (see
    :attr:`ClaimsResult.hosts`), followed by the conditions (e.g. ``", mu = 0.5"``).
    """

    section: str
    claim_text: str
    seed_value: str
    tmd_value: str
    holds: Verdict
    model: str
    note: str = ""


@dataclass(frozen=True)
class Alternative:
    """One modelling choice set to one alternative, and what the checked conclusion becomes."""

    choice: str
    setting: str
    model: str
    result: str
    conclusion: str


@dataclass(frozen=True)
class ClaimsResult:
    """Every checked claim, the alternatives, the modelling choices, the hosts and the TMD maps.

    Parameters
    ----------
    claims, alternatives
        The rows, in the seed's order.
    choices
        The modelling choices made (sentences).
    hosts
        (name, description) of every host the claims name, base model first.
    maps
        (host name, TMD stability map) of the hosts the TMD claims are checked on.
    runtime_s
        Wall time of the check.
    """

    kind: ClassVar[str] = "claims"
    claims: tuple[Claim, ...]
    alternatives: tuple[Alternative, ...]
    choices: tuple[str, ...]
    hosts: tuple[tuple[str, str], ...] = ()
    maps: tuple[tuple[str, MapResult], ...] = ()
    runtime_s: float = 0.0

    @property
    def sections(self) -> tuple[str, ...]:
        """Seed sections covered, in order of first appearance."""
        return tuple(dict.fromkeys(c.section for c in self.claims))

    def verdict_counts(self, host: str | None = None) -> dict[str, int]:
        """Rows per verdict (only the rows computed on ``host`` if given)."""
        rows = self.claims if host is None else [c for c in self.claims if c.model.startswith(host)]
        return dict(Counter(c.holds for c in rows))
