"""The top-level problem file and the checks that need more than one field."""

from __future__ import annotations

from pathlib import Path

from .base import Name, Strict
from .loader import Located, ProblemError, dotted, load_located, validate_located
from .calibration import CalibrationSpec
from .certificates import CertificatesSpec
from .signal import SignalSource
from .claims import ClaimsSpec
from .design import DesignSpec
from .floquet import FloquetSpec
from .model import ModelSpec
from .time_domain import TimeDomainSpec
from .nondim import NondimensionalSpec
from .studies import StudySpec


class Problem(Strict):
    """A problem: one model and the studies to run on it."""

    name: Name | None = None
    description: str = ""
    model: ModelSpec
    studies: list[StudySpec] = []
    identify: list[SignalSource] = []
    calibration: CalibrationSpec | None = None
    design: DesignSpec | None = None
    certificates: CertificatesSpec | None = None
    time_domain: TimeDomainSpec | None = None
    floquet: list[FloquetSpec] = []
    nondimensional: NondimensionalSpec | None = None
    claims: ClaimsSpec | None = None


def physics_warnings(problem: Problem) -> list[tuple[tuple, str]]:
    """Legal but unusual input: (key path, message) pairs for stderr."""
    out = []
    for i, t in enumerate(problem.model.tmds):
        if t.damping_ratio is not None and not 0.005 <= t.damping_ratio <= 0.5:
            out.append((("model", "tmds", i, "damping_ratio"),
                        f"TMD damping ratio {t.damping_ratio} is outside the typical range [0.005, 0.5]"))
        if t.mass_ratio is not None and t.mass_ratio > 0.3:
            out.append((("model", "tmds", i, "mass_ratio"), f"TMD mass ratio {t.mass_ratio} is unusually large (> 0.3)"))
    return out


def matrix_model_errors(problem: Problem) -> list[tuple[tuple, str]]:
    """Defaults that belong to the friction oscillator must be explicit on a matrix model: the 260 Hz
    reference frequency of the brake-moan study and TMDs on its DOF ``y``."""
    if problem.model.family not in ("matrix", "fe"):
        return []
    out = []
    d = problem.design
    if d is not None and "reference_frequency_hz" not in d.model_fields_set:
        out.append((("design", "reference_frequency_hz"), "required for a matrix model (the default 260 Hz is "
                    "the brake-moan study's): give the frequency of the mode the TMD is to tune to"))
    tmds = [(("design", "tmds", i, "dof"), t) for i, t in enumerate(d.tmds if d is not None else ())]
    tmds += [(("model", "tmds", i, "dof"), t) for i, t in enumerate(problem.model.tmds)]
    for path, t in tmds:
        if "dof" not in t.model_fields_set:
            out.append((path, "required for a matrix model (the default DOF 'y' is the friction oscillator's): "
                        "name the DOF the TMD is attached to"))
    if d is not None and "tmds" not in d.model_fields_set:
        out.append((("design", "tmds"), "required for a matrix model: list the TMDs with their DOF"))
    return out


def physics_errors(problem: Problem) -> list[tuple[tuple, str]]:
    """Combinations that cannot describe a physical system."""
    out = matrix_model_errors(problem)
    for i, t in enumerate(problem.model.tmds):
        if t.damping_ratio is not None and t.damping_ratio >= 1.0:
            out.append((("model", "tmds", i, "damping_ratio"),
                        f"expected a TMD damping ratio in [0, 1) (an overdamped absorber does not tune); found {t.damping_ratio}"))
    names = [s.name for s in problem.studies]
    for i, s in enumerate(problem.studies):
        if names.count(s.name) > 1:
            out.append((("studies", i, "name"), f"study name '{s.name}' is used more than once"))
        if s.kind == "monte_carlo":
            continue
        ranges = [(("studies", i, "range"), s.parameter, s.range)] if s.kind == "sweep" else [
            (("studies", i, ax, "range"), getattr(s, ax).parameter, getattr(s, ax).range) for ax in ("x", "y")]
        for path, par, (lo, hi) in ranges:
            if par.endswith("_kg") and lo <= 0:
                out.append((path, f"expected masses > 0 for {par}; found range [{lo}, {hi}]"))
            elif (par.endswith(("_N_per_m", "_N_s_per_m", "_ratio")) or par in ("mu", "ky_drift")) and lo < 0:
                out.append((path, f"expected a non-negative range for {par}; found [{lo}, {hi}]"))
    return out


def declared_designs(problem: Problem) -> tuple[str, ...]:
    """Every design name the problem's stages produce, in order; the one list that validation
    checks references against and the pipeline's catalogue is made from.

    ``no_tmd`` (the bare host) always; ``model_tmds`` (the model section's TMDs); with a design
    section one per objective (the first is the primary design) and ``reference_tmd`` (5 % mass
    ratio, tuning ratio 1, 10 % damping at the design's reference frequency: the seed study's
    recommendation); the time-domain section's own.
    """
    names = ["no_tmd"]
    if problem.model.tmds:
        names.append("model_tmds")
    if problem.design is not None:
        names += [*problem.design.objectives, "reference_tmd"]
    if problem.time_domain is not None:
        names += [d.name for d in problem.time_domain.designs]
    return tuple(dict.fromkeys(names))


def design_aliases(problem: Problem) -> dict[str, str]:
    """Other names a problem file may use for a design: ``optimised`` for the first objective's
    design and the legacy ``seed_tmd`` for ``reference_tmd`` (with a design section)."""
    if problem.design is None:
        return {}
    primary = {"optimised": problem.design.objectives[0]} if problem.design.objectives else {}
    return {**primary, "seed_tmd": "reference_tmd"}


def reference_errors(problem: Problem) -> list[tuple[tuple, str]]:
    """Design names used by floquet and time_domain that nothing defines (caught before running)."""
    import difflib

    known = declared_designs(problem) + tuple(design_aliases(problem))
    uses = [(("floquet", i, "design"), f.design) for i, f in enumerate(problem.floquet)]
    if problem.time_domain is not None:
        uses += [(("time_domain", "runs", i, "designs", j), d)
                 for i, run in enumerate(problem.time_domain.runs) for j, d in enumerate(run.designs)]
    out = []
    for path, name in uses:
        if name not in known:
            close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            out.append((path, f"expected a known design ({', '.join(known)}); found '{name}'{hint}"))
    return out


def checked_problem(located: Located) -> Problem:
    """Validate and cross-check located data; raise :class:`ProblemError` on any defect."""
    problem = validate_located(Problem, located)
    errors = physics_errors(problem) + reference_errors(problem)
    if errors:
        raise ProblemError("\n".join(f"{located.where(p)}: {dotted(p)}: {m}" for p, m in errors))
    return with_aliases_resolved(problem)


def with_aliases_resolved(problem: Problem) -> Problem:
    """The problem with every design alias (``optimised``, ``seed_tmd``) replaced by the design's one
    name, so the effective problem (summary.json ``input``) and every stage use that name."""
    aliases = {k: v for k, v in design_aliases(problem).items() if k not in declared_designs(problem)}
    if not aliases:
        return problem
    floquet = [f.model_copy(update={"design": aliases.get(f.design, f.design)}) for f in problem.floquet]
    update: dict = {"floquet": floquet}
    if problem.time_domain is not None:
        runs = [r.model_copy(update={"designs": [aliases.get(d, d) for d in r.designs]})
                for r in problem.time_domain.runs]
        update["time_domain"] = problem.time_domain.model_copy(update={"runs": runs})
    return problem.model_copy(update=update)


def load_problem(path: Path | str) -> tuple[Problem, Located]:
    """Load, validate and cross-check a problem file; raise :class:`ProblemError` on any defect."""
    located = load_located(path)
    return checked_problem(located), located
