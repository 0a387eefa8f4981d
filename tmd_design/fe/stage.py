"""Pipeline stages of an FE host: ``cea`` (first: the host's complex modes, their checks on the full
model, shapes, attachment correction, placement) and ``fe_verification`` (after the design: every
design's least stable modes on the full sparse model, nominal and at its worst drift)."""

from __future__ import annotations

import time

import numpy as np

from ..context import OK, Context, Outcome
from ..core import REFERENCE_TMD_RATIOS, tmd_si
from ..progress import RunOptions, progress, status
from .cea import check_mode, full_eigenvalue, mode_table, participation
from .host import FEHost
from .model import FEModel
from .reduce import attachment_error, modal_mass
from .result import CEAResult, FEDesignCheck, FEVerification, ShapeData

SHAPES_SHOWN = 3


def applies(problem) -> bool:
    return problem.model.family == "fe"


def _shape(model: FEModel, m) -> ShapeData:
    return ShapeData(m.index, m.frequency_hz, m.growth_rate_per_s, model.dof_names, np.abs(m.shape),
                     np.abs(m.left_shape), np.degrees(np.angle(m.shape)), model.coordinates)


def run_cea(spec, ctx: Context) -> CEAResult:
    fe: FEHost = ctx.fe
    model, opts = fe.model, ctx.options
    t0 = time.perf_counter()
    unstable = [m for m in fe.host_modes if m.unstable]
    red = np.linalg.eigvals(np.array(ctx.host.state_function(ctx.host.parameter_vector())))
    checks = []
    for m in progress(unstable, "CEA: unstable modes on the full model", opts):
        c = check_mode(model, m)
        near = complex(red[np.argmin(np.abs(red - m.eigenvalue))])  # the reduced host the designer uses
        checks.append({"mode": c.index, "eigenvalue_projected": c.projected, "eigenvalue_full": c.full,
                       "relative_difference": c.relative_difference, "relative_residual": c.relative_residual,
                       "eigenvalue_reduced_model": near,
                       "relative_difference_reduced_model": None if c.full is None else abs(near - c.full) / abs(c.full),
                       "message": c.message})
    t_checks = time.perf_counter() - t0
    target = fe.target
    pl = spec.placement
    cand = _candidates(model, target, pl)
    part = participation(target, model, cand)
    amp = np.abs(target.shape)
    rows = sorted(({"dof": d, "participation": part[d], "amplitude": float(amp[model.index(d)]),
                    "modal_mass_kg": modal_mass(model, target.shape, d)} for d in cand),
                  key=lambda r: -r["participation"])
    t1 = time.perf_counter()
    att = _attachment(fe, ctx)
    t_att = time.perf_counter() - t1
    t2 = time.perf_counter()
    placement = _placement(fe, ctx, rows[: pl.design_top] if pl is not None else [], opts) if pl is not None else ()
    t_pl = time.perf_counter() - t2
    shown = sorted(fe.host_modes, key=lambda m: -m.growth_rate_per_s)[:SHAPES_SHOWN]
    return CEAResult(
        n_dof=model.n_dof,
        nnz={k: int(getattr(model, k).nnz) for k in ("M", "D", "K_s", "K_f")},
        files=dict(fe.files), real_mode_frequencies_hz=fe.modes.frequencies_hz, cutoff_hz=fe.modes.cutoff_hz,
        cutoff_reached=fe.modes.cutoff_reached, reduced_dofs=fe.reduction.dof_names,
        modes=tuple(mode_table(list(fe.host_modes))), checks=tuple(checks),
        target={"mode": target.index, "frequency_hz": target.frequency_hz, "growth_rate_per_s": target.growth_rate_per_s,
                "unstable": target.unstable},
        shapes=tuple(_shape(model, m) for m in shown), participation=tuple(rows), attachment=att,
        placement=tuple(placement),
        timings_s={"read_and_check_s": fe.read_time_s, "real_modes_and_projection_s": fe.modes_time_s,
                   "full_model_checks_s": t_checks, "attachment_correction_s": t_att, "placement_s": t_pl})


def _candidates(model: FEModel, target, pl) -> list[str]:
    if pl is not None and pl.candidates != "auto":
        return [model.dof_names[model.index(d)] for d in pl.candidates]
    top = pl.top if pl is not None else 8
    return [model.dof_names[j] for j in np.argsort(-np.abs(target.shape * target.left_shape))[:top]]


def _attachment(fe: FEHost, ctx: Context) -> tuple[dict, ...]:
    """The correction measured at every attachment DOF of the reduced host with the reference TMD."""
    out = []
    target = fe.target
    w = 2 * np.pi * target.frequency_hz
    for dof in fe.reduction.attachment_dofs:
        # the reference TMD (5 % of the target mode's effective mass at the DOF, tuned to it, 10 %)
        m, k, d = tmd_si(*REFERENCE_TMD_RATIOS, modal_mass(fe.model, target.shape, dof), w)
        # measured on the designer's own basis (its modes, friction vectors and unstable shapes)
        e = attachment_error(fe.model, fe.basis_modes, dof, m, k, d, target.eigenvalue, fe.friction_vectors,
                             fe.mode_vectors)
        out.append({"dof": dof, "tmd_m_kg": m, "tmd_k_N_per_m": k, "tmd_d_N_s_per_m": d,
                    "eigenvalue_full": e.full, "eigenvalue_corrected": e.corrected,
                    "eigenvalue_uncorrected": e.uncorrected, "relative_error_corrected": e.error_corrected,
                    "relative_error_uncorrected": e.error_uncorrected})
    return tuple(out)


def _placement(fe: FEHost, ctx: Context, rows: list[dict], opts: RunOptions) -> list[dict]:
    """Designed worst case per candidate DOF (one TMD, the design section's settings, baselines off)."""
    design = ctx.problem.design
    if design is None or not rows:
        return [dict(r, worst_case_growth_rate_per_s=None, verified=None) for r in rows]
    from ..design import design_tmd

    out = []
    first = design.tmds[0]
    for r in rows:
        status(f"  placement: designing a TMD at {r['dof']}", opts)
        host = fe.reduced_for([r["dof"]])
        spec = design.model_copy(update={
            "tmds": [first.model_copy(update={"dof": r["dof"], "name": first.name})],
            "baselines": design.baselines.model_copy(update={"enabled": False}),
            "objective": "min_max_growth"})
        res = design_tmd(host, spec, RunOptions(quiet=True))
        out.append(dict(r, worst_case_growth_rate_per_s=res.worst_case_growth_rate, verified=res.verified,
                        variables=[{k: v for k, v in var.items()} for var in res.variables]))
    ranked = sorted(out, key=lambda r: r["worst_case_growth_rate_per_s"])
    for i, r in enumerate(ranked):
        r["design_rank"] = i + 1
    return ranked


# ----------------------------------------------------------------------------------------------
# after the design: every design on the full model


def verification_applies(problem) -> bool:
    return problem.model.family == "fe" and problem.design is not None


def run_verification(spec, ctx: Context) -> FEVerification:
    from ..stability import modes as reduced_modes

    t0 = time.perf_counter()
    fe: FEHost = ctx.fe
    section = ctx.results.get("design")
    worst = dict(section.primary.worst_case_at) if section is not None else {}
    scale = float(worst.get("stiffness_scale", 1.0))
    tol = max(1e-3, 1e-6 * 2 * np.pi * fe.target.frequency_hz)
    names, seen = [], {}
    for n in ctx.catalogue:  # each distinct design once (objectives may agree)
        if n in ("no_tmd", "reference_tmd", "model_tmds"):
            continue
        key = tuple((t.dof, round(t.m_kg, 15), round(t.k_N_per_m, 9), round(t.d_N_s_per_m, 12)) for t in ctx.catalogue.get(n).tmds)
        if key not in seen:
            seen[key] = n
            names.append(n)
    checks, messages = [], []
    for name in progress(names, "FE: designs on the full model", ctx.options):
        design = ctx.catalogue.get(name)
        space = ctx.design_space(name)
        for label, s in (("nominal", 1.0), ("worst drift", scale)):
            P = space.model.parameter_vector({"stiffness_scale": s})
            md = reduced_modes(np.array(space.model.state_function(P)))
            lam = np.asarray(md.eigenvalues)
            lam = lam[lam.imag >= 0]
            top = lam[np.argsort(-lam.real)[:3]]
            M, D, K = fe.model.with_tmds([(t.dof, t.m_kg, t.k_N_per_m, t.d_N_s_per_m) for t in design.tmds], s)
            rows = []
            for l in top:
                full, diff, msg = full_eigenvalue(M, D, K, complex(l), fe.model.padded_low_rank(len(design.tmds)))
                rows.append({"eigenvalue_reduced": complex(l), "eigenvalue_full": full, "relative_difference": diff,
                             "frequency_hz": abs(l.imag) / (2 * np.pi), "message": msg})
            sa_red = float(top[0].real)
            fulls = [r["eigenvalue_full"].real for r in rows if r["eigenvalue_full"] is not None]
            sa_full = max(fulls) if fulls else None
            table = [{"frequency_hz": abs(v.imag) / (2 * np.pi), "growth_rate_per_s": v.real,
                      "damping_ratio": -v.real / abs(v) if v else 0.0, "unstable": bool(v.real > 0)}
                     for v in lam[np.argsort(-lam.real)][:12]]
            checks.append(FEDesignCheck(name, tuple({"name": t.name, "dof": t.dof, "m_kg": t.m_kg,
                                                     "k_N_per_m": t.k_N_per_m, "d_N_s_per_m": t.d_N_s_per_m}
                                                    for t in design.tmds),
                                        tuple(table), tuple(rows), sa_red, sa_full,
                                        {"stiffness_scale": s, "case": label}))
            if sa_full is None:
                messages.append(f"design {name} ({label}): the full-model eigensolve did not converge")
            elif sa_full > 0 >= sa_red:
                messages.append(f"design {name} ({label}): stable on the reduced model ({sa_red:.4g} 1/s) but "
                                f"UNSTABLE on the full model ({sa_full:.4g} 1/s)")
    return FEVerification(tuple(checks), tol, tuple(messages), time.perf_counter() - t0)


def verification_outcome(result: FEVerification) -> Outcome:
    if result.messages:
        return Outcome(result.messages, failed=True)
    return OK
