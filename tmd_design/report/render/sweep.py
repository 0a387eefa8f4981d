"""Renderer of a one-parameter sweep: root-locus figure, critical values, quoted-value comparison."""

from __future__ import annotations

import numpy as np

from ..figures import figure, mark_zero, pretty

KINDS = ("sweep",)


def _curve(r, c) -> dict:
    k = int(np.argmax(c.spectral_abscissa))
    return {
        "label": c.label,
        "set": dict(c.overrides),
        "critical_values": list(c.critical_values),
        "unstable_intervals": [list(i) for i in c.unstable_intervals],
        "closed_form": None if c.closed_form is None else dict(c.closed_form),
        "coalescence": dict(c.coalescence),
        "max_growth_rate_per_s": float(c.spectral_abscissa[k]),
        "max_growth_rate_at": float(r.grid[k]),
        "neutral_tolerance_per_s": c.tolerance,
    }


def summary(r) -> dict:
    out = {
        "name": r.name,
        "kind": "sweep",
        "parameter": r.parameter,
        "range": [float(r.grid[0]), float(r.grid[-1])],
        "points": int(len(r.grid)),
        "critical_values": list(r.main.critical_values),
        "unstable_intervals": [list(i) for i in r.main.unstable_intervals],
    }
    out.update({k: v for k, v in _curve(r, r.main).items() if k not in out})
    out["overlays"] = [_curve(r, c) for c in r.overlays]
    out["quoted_comparison"] = r.quoted_comparison()
    return out


def draw_root_locus(r, axes=None):
    """Imaginary and real parts of the eigenvalues against the parameter (two axes); returns the figure."""
    if axes is None:
        fig, (ax_im, ax_re) = figure(2, 1, size=(6.4, 5.6), sharex=True)
    else:
        ax_im, ax_re = axes
        fig = ax_im.figure
    styles = [dict(color="tab:blue", lw=1.6)] + [dict(color=c, lw=1.0, ls=":") for c in ("0.5", "tab:orange", "tab:green")]
    for c, st in zip(r.curves, styles):
        # Branches ordered by value, not tracked: a coalesced pair (+sigma, -sigma) has equal
        # imaginary parts, so tracking by Im would zig-zag between its members.
        ims = np.sort(c.eigenvalues.imag, axis=1)
        res = np.sort(c.eigenvalues.real, axis=1)
        for j in range(c.eigenvalues.shape[1]):
            lab = c.label if j == 0 else None
            ax_im.plot(r.grid, ims[:, j], label=lab, **st)
            ax_re.plot(r.grid, res[:, j], label=lab, **st)
        for x in c.critical_values:
            ax_re.axvline(x, color=st["color"], lw=0.7, ls="--")
    ax_im.set_ylabel("Im λ [rad/s]")
    ax_re.set_ylabel("Re λ = growth rate σ [1/s]")
    ax_re.set_xlabel(pretty(r.parameter))
    mark_zero(ax_re)
    ax_im.legend(loc="best")
    ax_im.set_title(f"Root locus: {r.name}")
    return fig


def _fmt_values(values) -> str:
    return ", ".join(f"{v:.10g}" for v in values) or "none"


def markdown(r, figures) -> str:
    link = figures.add(f"{r.name}_root_locus", draw_root_locus(r), f"root locus {r.name}")
    lines = [f"### Sweep `{r.name}`: {r.parameter} over [{r.grid[0]:g}, {r.grid[-1]:g}] ({len(r.grid)} points)", ""]
    if r.description:
        lines += [r.description, ""]
    lines += ["| configuration | critical values | unstable intervals | closed form | max growth rate [1/s] (at) |",
              "|---|---|---|---|---|"]
    for c in r.curves:
        cf = "n/a" if c.closed_form is None else _fmt_values(c.closed_form["critical_values"])
        k = int(np.argmax(c.spectral_abscissa))
        intervals = ", ".join(f"[{a:.6g}, {b:.6g}]" for a, b in c.unstable_intervals) or "none"
        lines.append(f"| {c.label} | {_fmt_values(c.critical_values)} | {intervals} | {cf} | "
                     f"{c.spectral_abscissa[k]:.4g} ({r.grid[k]:.4g}) |")
    methods = {c.closed_form["method"] for c in r.curves if c.closed_form}
    if methods:
        lines += ["", "Closed forms: " + "; ".join(sorted(methods)) + "."]
    co = r.main.coalescence
    if co["merge"] or co["split"]:
        lines += ["", f"Frequencies merge at {', '.join(f'{x:.8g}' for x in co['merge']) or '-'} and split at "
                      f"{', '.join(f'{x:.8g}' for x in co['split']) or '-'} ({r.parameter})."]
    else:
        lines += ["", f"Frequencies do not merge; closest approach {co['closest_gap_rad_per_s']:.4g} rad/s at "
                      f"{r.parameter} = {co['closest_approach_at']:.6g}."]
    for c in r.quoted_comparison():
        lines += ["", f"Quoted value {c['quoted']:g} ({c['source'] or 'quoted'}) against the exact "
                      f"{c['exact']:.10g}: relative difference {100 * c['relative_difference']:+.3g} %."]
    return "\n".join(lines + ["", link, ""])
