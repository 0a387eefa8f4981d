"""Checks that need the built model: every parameter a study names exists (with a did-you-mean)."""

from __future__ import annotations

import difflib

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


# The physical sign of a parameter from its unit suffix or name (the same checks the model section's
# schema applies to its own values, here for ``set:`` overrides).
_POSITIVE = ("_kg", "_N_per_m", "mass_ratio", "tuning_ratio", "_hz", "stiffness_scale", "_drift")
_NONNEGATIVE = ("_N_s_per_m", "damping_ratio", "mu")


def physical_error(name: str, value: float) -> str | None:
    """Why ``value`` is not physical for parameter ``name`` (None when it is)."""
    if any(name.endswith(s) for s in _POSITIVE) and not value > 0:
        return f"{name} must be > 0; found {value:g}"
    if any(name.endswith(s) for s in _NONNEGATIVE) and not value >= 0:
        return f"{name} must be >= 0; found {value:g}"
    return None


def _override_values(i: int, s) -> list[tuple[tuple, str, float]]:
    out = [(("studies", i, "set", k), k, v) for k, v in s.set.items()]
    if s.kind == "sweep":
        out += [(("studies", i, "overlays", j, "set", k), k, v) for j, ov in enumerate(s.overlays) for k, v in ov.set.items()]
    if s.kind == "monte_carlo":
        out += [(("studies", i, "designs", d, k), k, v) for d, ov in s.designs.items() for k, v in ov.items()]
    return out


def check_names(problem: Problem, ctx: Context, located: Located) -> None:
    """Raise :class:`ProblemError` listing every unknown parameter name of the studies and every
    unphysical ``set:`` override (a negative mass, a zero stiffness)."""
    errors = []
    dofs = ctx.host.dof_names
    for i, t in enumerate(problem.design.tmds if problem.design is not None else ()):
        if t.dof not in dofs:
            close = difflib.get_close_matches(t.dof, dofs, n=1, cutoff=0.6)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            shown = ", ".join(dofs) if len(dofs) <= 12 else ", ".join(dofs[:12]) + ", ..."
            path = ("design", "tmds", i, "dof")
            errors.append(f"{located.where(path)}: {dotted(path)}: unknown DOF '{t.dof}'{hint} (host DOFs: {shown})")
    for i, s in enumerate(problem.studies):
        for path, name, value in _override_values(i, s):
            why = physical_error(name, float(value))
            if why:
                errors.append(f"{located.where(path)}: {dotted(path)}: {why}")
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
