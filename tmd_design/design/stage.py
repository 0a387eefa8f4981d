"""Pipeline stage ``design``: the robust TMD per objective; its designs join the catalogue."""

from __future__ import annotations

from ..context import Context, Outcome
from ..core import REFERENCE_TMD_RATIOS, TMD, Design
from ..models import host_mass
from ..progress import status
from ..spec.design import DesignSpec
from ..spec.loader import ProblemError
from .result import DesignStudy
from .solve import design_tmd, design_tmd_all


def run(spec: DesignSpec, ctx: Context) -> DesignStudy:
    """Every objective's verified design (and the equal-mass comparison when asked for)."""
    try:
        results = design_tmd_all(ctx.host, spec, ctx.options, with_curves=True)
        if spec.equal_mass_comparison is None:
            return DesignStudy(results)
        fixed = spec.model_copy(update={
            "objective": "min_max_growth",
            "tmds": tuple(t.model_copy(update={"mass_ratio": spec.equal_mass_comparison}) for t in spec.tmds),
            # the comparison needs the reference TMD's baseline, whatever the design's own baselines
            "baselines": spec.baselines.model_copy(update={"enabled": True, "grid_resolution": 2,
                                                           "differential_evolution": False}),
        })
        status(f"  equal-mass comparison at mass ratio {spec.equal_mass_comparison:g}", ctx.options)
        eq = design_tmd(ctx.host, fixed, ctx.options, "min_max_growth", with_baselines=True)
        return DesignStudy(results, eq, eq.baseline("reference_tmd"))
    except (KeyError, ValueError) as exc:
        raise ProblemError(f"design: {exc.args[0] if exc.args else exc}") from None


def outcome(section: DesignStudy) -> Outcome:
    """A design that is not verified or misses its margin fails the run (later stages still inform)."""
    messages = []
    for res in section.results:
        if not res.verified:
            messages.append(f"design {res.objective}: the optimum was NOT verified (IPOPT {res.solver_status}); "
                            f"dense worst case {res.worst_case_growth_rate:.4g} 1/s")
        elif not res.feasible:
            messages.append(f"design {res.objective}: no design within the bounds meets spectral abscissa <= "
                            f"{-res.margin_per_s if res.margin_per_s else 0.0:g} 1/s in every scenario; best found "
                            f"{res.worst_case_growth_rate:.4g} 1/s")
        if res.optimality is not None and not res.optimality.passed:
            messages.append(f"design {res.objective}: not the best design found: {res.optimality.reason} "
                            "(set design.search: local to accept a local design)")
    return Outcome(tuple(messages), failed=bool(messages))


def reference_tmd(spec: DesignSpec, host) -> Design:
    """The seed study's TMD (5 % mass, tuning ratio 1, 10 % damping) on the design's first TMD slot."""
    t = spec.tmds[0]
    tmd = TMD.from_ratios(t.name, t.dof, *REFERENCE_TMD_RATIOS, host_mass(host, t.dof), spec.reference_frequency_hz)
    return Design("reference_tmd", (tmd,))


def designs_of(section: DesignStudy, spec: DesignSpec, host) -> list[Design]:
    """One design per objective (the first is the primary design) and ``reference_tmd``."""
    out = [Design(r.objective, r.tmds) for r in section.results]
    return out + [reference_tmd(spec, host)]


def advance(ctx: Context, section: DesignStudy) -> Context:
    return ctx.with_designs(designs_of(section, ctx.problem.design, ctx.host))
