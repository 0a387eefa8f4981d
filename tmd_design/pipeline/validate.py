"""Checks that need the built model: every parameter a study names exists (with a did-you-mean)."""

from __future__ import annotations

from ..context import Context
from ..spec.loader import Located, ProblemError, dotted
from ..spec.problem import Problem
from ..studies.stage import study_space


def _study_names(i: int, s) -> list[tuple[tuple, str]]:
    """(key path, parameter name) of every parameter a study refers to."""
    if s.kind == "monte_carlo":
        out = [(("studies", i, "parameters", j, "parameter"), u.parameter) for j, u in enumerate(s.parameters)]
        out += [(("studies", i, "designs", d, k), k) for d, ov in s.designs.items() for k in ov]
    elif s.kind == "sweep":
        out = [(("studies", i, "parameter"), s.parameter)]
        out += [(("studies", i, "overlays", j, "set", k), k) for j, ov in enumerate(s.overlays) for k in ov.set]
    else:
        out = [(("studies", i, ax, "parameter"), getattr(s, ax).parameter) for ax in ("x", "y")]
    return out + [(("studies", i, "set", k), k) for k in s.set]


def check_names(problem: Problem, ctx: Context, located: Located) -> None:
    """Raise :class:`ProblemError` listing every unknown parameter name of the studies."""
    errors = []
    for i, s in enumerate(problem.studies):
        try:
            space = study_space(s, ctx, i)
        except ProblemError as exc:
            errors.append(f"{located.where(('studies', i, 'tmds'))}: {exc}")
            continue
        for path, name in _study_names(i, s):
            try:
                space.check(name)
            except KeyError as exc:
                errors.append(f"{located.where(path)}: {dotted(path)}: {exc.args[0]}")
    if errors:
        raise ProblemError("\n".join(errors))
