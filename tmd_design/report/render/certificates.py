"""Renderer of the stability certificates: per design (kind ``certificate``) and the stage's
collection over the designs (kind ``certificates``).

Summary keys (schema 2): rates in 1/s end in ``_per_s``, times in ``_time_s``, the reference
frequency of the nondimensional time is ``reference_omega_rad_per_s``, intervals of the drift
factor r are ``interval_factor``.
"""

from __future__ import annotations

from ...jsonsafe import json_float as _f
from ..figures import figure, mark_zero, pretty

KINDS = ("certificates", "certificate")


# ---------------------------------------------------------------- summary.json


def summary_roots(s) -> dict:
    """A :class:`RootSummary`: real roots in r of one certificate polynomial."""
    return {
        "root_free": s.root_free,
        "roots_r": [float(r) for r in s.roots],
        "min_signed_value": _f(s.min_signed_value),
        "tolerance": float(s.tolerance),
        "degree_bound": int(s.degree_bound),
    }


def summary_interval(c) -> dict:
    """An :class:`IntervalCertificate` (one decay rate checked on one interval)."""
    return {
        "parameter": c.parameter,
        "interval_factor": list(map(float, c.interval)),
        "reference_omega_rad_per_s": float(c.reference_omega_rad_per_s),
        "decay_rate_per_s": float(c.decay_rate_per_s),
        "certified": c.certified,
        "reason": c.reason,
        "point_r": float(c.point_r),
        "point_spectral_abscissa_per_s": float(c.point_spectral_abscissa_per_s),
        "constant_coefficient": summary_roots(c.constant_coefficient),
        "hurwitz_determinant": summary_roots(c.hurwitz_determinant),
    }


def summary_grid(g) -> dict:
    """A :class:`GridDecayRate` (the arrays stay out of summary.json)."""
    return {"n_points": int(g.n_points), "decay_rate_per_s": float(g.decay_rate_per_s), "worst_r": float(g.worst_r)}


def summary_decay_rate(c) -> dict:
    """A :class:`DecayRateCertificate`: the certified frozen-time decay rate and its grid reference."""
    return {
        "parameter": c.parameter,
        "interval_factor": list(map(float, c.interval)),
        "reference_omega_rad_per_s": float(c.reference_omega_rad_per_s),
        "certified": c.certified,
        "decay_rate_per_s": _f(c.decay_rate_per_s),
        "upper_bound_per_s": _f(c.upper_bound_per_s),
        "upper_bound_at_r": _f(c.upper_bound_at_r),
        "rejected_per_s": _f(c.rejected_per_s),
        "iterations": int(c.iterations),
        "rtol": float(c.rtol),
        "reason": c.reason,
        "grid": None if c.grid is None else summary_grid(c.grid),
        "grid_relative_difference": _f(c.grid_relative_difference),
    }


def summary_lmi_solve(s) -> dict:
    """One :class:`LMISolve`."""
    return {
        "interval_factor": list(map(float, s.interval)),
        "decay_rate_per_s": float(s.decay_rate_per_s),
        "status": s.status,
        "verified": s.verified,
        "certified": s.certified,
        "p_min_eig": _f(s.p_min_eig),
        "p_condition": _f(s.p_condition),
        "vertex_margins": [_f(m) for m in s.vertex_margins],
        "solve_time_s": float(s.solve_time_s),
    }


def summary_lmi(L) -> dict:
    """An :class:`LMICertificate`: arbitrary-variation certificates with every solve."""
    return {
        "parameter": L.parameter,
        "solver": L.solver,
        "reference_omega_rad_per_s": float(L.reference_omega_rad_per_s),
        "interval_factor": list(map(float, L.interval)),
        "interval_certified": L.interval_certified,
        "interval_decay_rate_per_s": _f(L.interval_decay_rate_per_s),
        "min_decay_rate_per_s": float(L.min_decay_rate_per_s),
        "widest_half_width": _f(L.widest_half_width),
        "widest_interval_factor": None if L.widest_interval is None else list(L.widest_interval),
        "widest_decay_rate_per_s": _f(L.widest_decay_rate_per_s),
        "max_half_width": float(L.max_half_width),
        "width_tolerance": float(L.width_tolerance),
        "status_counts": L.statuses,
        "n_solves": len(L.solves),
        "worst_certified_vertex_margin": _f(L.worst_certified_vertex_margin),
        "solves": [summary_lmi_solve(s) for s in L.solves],
        "note": L.note,
    }


def summary_certificate(r) -> dict:
    """A :class:`CertificatesResult` (one design)."""
    return {
        "frozen_time": summary_decay_rate(r.frozen),
        "frozen_widest_half_width": _f(r.frozen_widest_half_width),
        "frozen_widest_at_search_cap": r.frozen_widest_at_search_cap,
        "certificate_time_s": float(r.certificate_time_s),
        "grid_time_s": _f(r.grid_time_s),
        "arbitrary_variation": None if r.lmi is None else summary_lmi(r.lmi),
    }


def summary(result) -> dict:
    """summary.json part: ``{design: ...}`` for the stage, one design's dict for a single result."""
    if result.kind == "certificate":
        return summary_certificate(result)
    return {name: summary_certificate(r) for name, r in result.entries}


# ---------------------------------------------------------------- figure


def draw_certificate(result, ax=None):
    """Grid spectral abscissa against r with the certified bound and the LMI interval; returns the figure."""
    if ax is None:
        fig, ax = figure(size=(7.0, 4.0))
    fig = ax.figure
    f = result.frozen
    if f.grid is not None:
        ax.plot(f.grid.r, f.grid.spectral_abscissa_per_s, lw=1.2, label=f"LAPACK grid ({f.grid.n_points} points)")
    if f.decay_rate_per_s is not None:
        ax.axhline(-f.decay_rate_per_s, color="C1", ls="--", label="certified bound -β (frozen time)")
    L = result.lmi
    if L is not None and L.widest_interval is not None:
        ax.axvspan(*L.widest_interval, color="C2", alpha=0.15, label="LMI: arbitrary variation certified")
    mark_zero(ax)
    ax.set_xlabel(f"drift factor r ({pretty(f.parameter).rsplit(' [', 1)[0]} = r x nominal) [-]")
    ax.set_ylabel("spectral abscissa max Re λ [1/s]")
    ax.legend(loc="best")
    return fig


# ---------------------------------------------------------------- Markdown


def _frozen_lines(result) -> list[str]:
    f = result.frozen
    if f.certified:
        lines = [f"- Frozen-time interval certificate: spectral abscissa <= -{f.decay_rate_per_s:.8g} 1/s "
                 "for every r in the interval (constant coefficient and Hurwitz determinant Delta_(N-1) "
                 f"root-free); the true decay rate lies in [{f.decay_rate_per_s:.8g}, {f.upper_bound_per_s:.8g}] 1/s, "
                 f"the upper end the LAPACK value at r = {f.upper_bound_at_r:.8g} (the bisection's test first "
                 f"failed at {f.rejected_per_s:.8g} 1/s, which proves nothing)."]
    else:
        lines = [f"- Frozen-time interval certificate: **not certified** ({f.reason})."]
    if f.grid is not None:
        d = f.grid_relative_difference
        lines.append(f"- {f.grid.n_points}-point LAPACK grid: decay rate {f.grid.decay_rate_per_s:.8g} 1/s "
                     f"(worst r = {f.grid.worst_r:.5f})"
                     + ("" if d is None else f", relative difference to the certificate {d:.2e}") + ".")
    lines.append(f"- Certificate time {1e3 * result.certificate_time_s:.2f} ms"
                 + ("" if result.grid_time_s is None else f" vs grid {1e3 * result.grid_time_s:.2f} ms") + ".")
    if result.frozen_widest_half_width is not None:
        w = result.frozen_widest_half_width
        cap = " (the search cap; wider may hold)" if result.frozen_widest_at_search_cap else ""
        lines.append(f"- Widest frozen-time stable interval around nominal: r in [{1 - w:.4f}, {1 + w:.4f}]{cap}.")
    return lines


def _lmi_lines(L) -> list[str]:
    lo, hi = L.interval
    lines = [f"- Arbitrarily fast variation (common quadratic Lyapunov function, {L.solver}):"]
    if L.interval_certified:
        lines.append(f"  on [{lo:g}, {hi:g}] decay rate {L.interval_decay_rate_per_s:.6g} 1/s certified.")
    else:
        lines.append(f"  on [{lo:g}, {hi:g}] no decay rate >= 0 certified.")
    if L.widest_interval is not None:
        a, b = L.widest_interval
        lines.append(f"  widest certified interval r in [{a:.4f}, {b:.4f}] (half width {L.widest_half_width:.4f}, "
                     f"tolerance {L.width_tolerance:g}), decay rate there {L.widest_decay_rate_per_s:.4g} 1/s.")
    else:
        lines.append("  no interval around nominal certified.")
    counts = ", ".join(f"{k}: {v}" for k, v in L.statuses.items())
    lines.append(f"  Solver statuses ({len(L.solves)} solves): {counts}; every P checked with eigvalsh.")
    lines.append(f"  {L.note}")
    return lines


def markdown_certificate(result, figures, stem: str = "certificates", caption: str = "certificates") -> str:
    """Body of one design's certificates (no heading); draws ``stem.png`` through ``figures``."""
    link = figures.add(stem, draw_certificate(result), caption)
    f = result.frozen
    lo, hi = f.interval
    lines = [f"Drift: {f.parameter} = r x nominal, r in [{lo:g}, {hi:g}]; nondimensional time with "
             f"omega_ref = {f.reference_omega_rad_per_s:.6g} rad/s.", ""]
    lines += _frozen_lines(result)
    if result.lmi is not None:
        lines += _lmi_lines(result.lmi)
    return "\n".join(lines + ["", link, ""])


def _table_row(name: str, r) -> str:
    f, L = r.frozen, r.lmi
    cert = f"{f.decay_rate_per_s:.6g}" if f.certified else f"not certified ({f.reason})"
    grid = "-" if f.grid is None else f"{f.grid.decay_rate_per_s:.6g} (r = {f.grid.worst_r:.4f})"
    if L is None:
        lmi = "-"
    elif L.widest_interval is None:
        lmi = "none"
    else:
        lmi = (f"[{L.widest_interval[0]:.4f}, {L.widest_interval[1]:.4f}], "
               f"decay {L.widest_decay_rate_per_s:.4g} 1/s")
    st = "-" if L is None else ", ".join(f"{k}: {v}" for k, v in L.statuses.items())
    return f"| {name} | {cert} | {grid} | {lmi} | {st} |"


def markdown(result, figures) -> str:
    """Section body: a table over the designs, then each design's certificates and figure."""
    if result.kind == "certificate":
        return markdown_certificate(result, figures)
    parts = ["| design | frozen-time certified decay rate [1/s] | LAPACK grid [1/s] | "
             "widest arbitrary-variation interval (LMI) | LMI statuses |",
             "|---|---|---|---|---|"]
    parts += [_table_row(name, r) for name, r in result.entries]
    parts += ["", "A failed LMI is not a proof of instability; a frozen-time certificate says nothing "
              "about fast time variation (see the Floquet analysis).", ""]
    for name, r in result.entries:
        parts += [f"### Certificates: {name}", "",
                  markdown_certificate(r, figures, stem=f"certificates_{name}", caption=f"certificates {name}")]
    return "\n".join(parts)
