"""A design is a named set of TMDs; the catalogue holds every design a problem's stages may name.

The names a problem can use are declared by the specification (``spec.problem.declared_designs``:
``no_tmd``, ``model_tmds``, the design section's objectives, ``reference_tmd`` and the
time-domain section's own). The pipeline creates the catalogue from that declaration and each stage
adds the designs it produces, so the names checked at validation time and the names the stages
look up are the same list.

A design has one name everywhere (report, summary.json, figures, CSV): the primary design is called
by its objective (``min_max_growth``). ``optimised`` (the first objective's design) and ``seed_tmd``
(the name of ``reference_tmd`` before summary schema 3) are accepted as aliases where a problem file
names a design; they resolve to the one real name.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field

from .tmd import TMD

NO_TMD = "no_tmd"

# The seed study's recommended TMD (baseline ``reference_tmd``): 5 % mass ratio, tuned to the reference
# frequency (tuning ratio 1), 10 % damping ratio.
REFERENCE_TMD_RATIOS = (0.05, 1.0, 0.10)


@dataclass(frozen=True)
class Design:
    """A named set of TMDs (empty: the bare host)."""

    name: str
    tmds: tuple[TMD, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "tmds", tuple(self.tmds))
        names = [t.name for t in self.tmds]
        if len(set(names)) != len(names):
            raise ValueError(f"design {self.name!r}: TMD names must be unique, found {names}")

    @property
    def total_mass_ratio(self) -> float:
        return float(sum(t.mass_ratio for t in self.tmds))

    def renamed(self, name: str) -> Design:
        return Design(name, self.tmds)

    def describe(self) -> list[dict]:
        return [t.describe() for t in self.tmds]


def _hint(name: str, known: Iterable[str]) -> str:
    close = difflib.get_close_matches(name, list(known), n=1, cutoff=0.6)
    return f"; did you mean '{close[0]}'?" if close else ""


@dataclass(frozen=True)
class DesignCatalogue:
    """Declared design names and the designs produced so far (immutable: ``with_designs`` copies).

    ``declared`` fixes which names exist; looking up a declared name whose stage has not produced
    it yet (or failed) is an error that says so, an undeclared name an error with a suggestion.
    """

    declared: tuple[str, ...] = (NO_TMD,)
    designs: Mapping[str, Design] = field(default_factory=dict)
    aliases: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "declared", tuple(dict.fromkeys((NO_TMD,) + tuple(self.declared))))
        designs = {NO_TMD: Design(NO_TMD), **dict(self.designs)}
        extra = [n for n in designs if n not in self.declared]
        if extra:
            raise KeyError(f"designs {extra} were not declared; declared: {', '.join(self.declared)}")
        object.__setattr__(self, "designs", designs)

    def with_designs(self, designs: Iterable[Design]) -> DesignCatalogue:
        """A catalogue with ``designs`` added (or replaced), each under its own name."""
        new = dict(self.designs)
        for d in designs:
            new[d.name] = d
        return DesignCatalogue(self.declared, new, self.aliases)

    def resolve(self, name: str) -> str:
        """The one name of the design ``name`` refers to (itself unless an alias)."""
        return self.aliases.get(name, name) if name not in self.declared else name

    def __contains__(self, name: object) -> bool:
        return name in self.designs

    def __iter__(self) -> Iterator[str]:
        return iter(n for n in self.declared if n in self.designs)

    def available(self) -> tuple[str, ...]:
        return tuple(self)

    def get(self, name: str) -> Design:
        """The design ``name`` (or an alias of it); KeyError naming the known designs (and a near miss)."""
        name = self.resolve(name)
        if name in self.designs:
            return self.designs[name]
        if name in self.declared:
            raise KeyError(f"design '{name}' is declared but was not produced (its stage did not run or failed); "
                           f"available: {', '.join(self)}")
        raise KeyError(f"unknown design '{name}'{_hint(name, self.declared)}; known: {', '.join(self.declared)}")
