"""Pipeline stage ``branches``: the design on every verified calibration branch, compared."""

from __future__ import annotations

import dataclasses

from ..context import Context
from ..core import Design
from ..progress import status
from ..spec.design import DesignSpec
from ..spec.problem import Problem
from .result import BranchEntry, BranchesStudy
from .solve import design_tmd

# Relative differences of a branch's design from the selected one's that count as disagreement.
DISAGREEMENT = (("mass_ratio", 0.2), ("tuning_ratio", 0.05), ("damping_ratio", 0.3))


def applies(problem: Problem) -> bool:
    return (problem.design is not None and problem.calibration is not None
            and problem.calibration.design_branches == "all")


def disagreements(entries: tuple[BranchEntry, ...], selected: int) -> tuple[str, ...]:
    """Where a branch's recommendation differs from the selected branch's (TMD ratios beyond
    :data:`DISAGREEMENT`, the reference TMD's verdict, the existence of a robustly stable design)."""
    out = []
    ref = next(e for e in entries if e.index == selected)
    for e in entries:
        if e.index == selected:
            continue
        for a, b in zip(ref.design.variables, e.design.variables):
            for key, tol in DISAGREEMENT:
                x, y = a[key], b[key]
                if abs(x - y) > tol * max(abs(x), abs(y), 1e-12):
                    out.append(f"{e.label}: {a['name']}.{key} {y:.4g} vs {x:.4g} on the selected branch "
                               f"(differs by more than {100 * tol:.0f} %)")
        sel_seed = ref.design.baseline("reference_tmd").worst_case_growth_rate if ref.design.baselines else None
        oth_seed = e.design.baseline("reference_tmd").worst_case_growth_rate if e.design.baselines else None
        if sel_seed is not None and oth_seed is not None and (sel_seed < 0) != (oth_seed < 0):
            out.append(f"{e.label}: the reference TMD is {'stable' if oth_seed < 0 else 'unstable'} here "
                       f"({oth_seed:+.4g} 1/s) but {'stable' if sel_seed < 0 else 'unstable'} on the selected "
                       f"branch ({sel_seed:+.4g} 1/s)")
        if e.design.worst_case_growth_rate >= 0 > ref.design.worst_case_growth_rate:
            out.append(f"{e.label}: no robustly stable design in the box (worst {e.design.worst_case_growth_rate:+.4g} 1/s)")
    return tuple(out)


def run(spec: DesignSpec, ctx: Context) -> BranchesStudy | None:
    """The design (with baselines) and its frozen-time certificate on every verified branch."""
    from ..certificates.stage import frozen_certificate

    cal, study = ctx.results["calibration"], ctx.results.get("design")
    if study is None or sum(sol.status == "ok" for sol in cal.solutions) <= 1:
        return None
    entries = []
    for k, sol in enumerate(cal.solutions):
        if sol.status != "ok":
            continue
        side = sol.window.side_of_crossing if sol.window is not None else None
        label = f"branch {k}"
        host = dataclasses.replace(ctx.host, nominal=dict(sol.parameters))
        if k == cal.selected:
            res = study.primary
        else:
            status(f"  design on {label} ({side})", ctx.options)
            res = design_tmd(host, spec, ctx.options)
        cert = None
        if ctx.problem.certificates is not None and ctx.problem.certificates.enabled:
            cert = frozen_certificate(ctx.problem.certificates, host, Design(res.objective, res.tmds),
                                      ctx.reference_frequency_hz(), ctx.options)
        entries.append(BranchEntry(k, label, dict(sol.parameters), side, res, cert))
    return BranchesStudy(tuple(entries), cal.selected, disagreements(tuple(entries), cal.selected))
