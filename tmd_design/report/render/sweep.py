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
        "critical_frequencies_hz": list(c.critical_frequencies_hz),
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
        "critical_frequencies_hz": list(r.main.critical_frequencies_hz),
        "unstable_intervals": [list(i) for i in r.main.unstable_intervals],
    }
    out.update({k: v for k, v in _curve(r, r.main).items() if k not in out})
    out["overlays"] = [_curve(r, c) for c in r.overlays]
    out["quoted_comparison"] = r.quoted_comparison()
    return out


def draw_root_locus(r, axes=None):
    """Imaginary and real parts of the eigenvalues against the parameter (two axes); returns the figure."""
    if axes is None:
        fig, (ax_im, ax_re) = figure(2, 1, size=(9.0, 5.6), sharex=True)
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
            lab = (f"{c.label}: all modes" if c is r.main else c.label) if j == 0 else None
            ax_im.plot(r.grid, ims[:, j], label=lab, **st)
            ax_re.plot(r.grid, res[:, j], label=lab, **st)
        for x, f in zip(c.critical_values, c.critical_frequencies_hz or (None,) * len(c.critical_values)):
            lab = None if f is None else f"critical {pretty(r.parameter)} = {x:.4g} ({f:.4g} Hz)"
            ax_re.axvline(x, color=st["color"], lw=0.7, ls="--", label=lab if c is r.main else None)
    # which branch is which: the least stable mode (the spectral abscissa) marked in both panels,
    # only where it is one mode (where two share the largest real part, e.g. undamped, it is not)
    ls = r.main.least_stable
    re_sorted = np.sort(r.main.eigenvalues.real, axis=1)
    scale = np.abs(r.main.eigenvalues).max()
    unique = (re_sorted[:, -1] - re_sorted[:, -2] > 1e-6 * scale) if re_sorted.shape[1] > 1 else np.ones(len(ls), bool)
    step = max(1, len(r.grid) // 150)
    idx = np.arange(0, len(r.grid), step)
    idx = idx[unique[idx]]
    ax_im.plot(r.grid[idx], np.abs(ls.imag[idx]), ".", color="tab:red", ms=3, label="least stable mode")
    ax_re.plot(r.grid[idx], ls.real[idx], ".", color="tab:red", ms=3, label="least stable mode")
    ax_im.set_ylabel("Im λ [rad/s]")
    ax_re.set_ylabel("Re λ = growth rate σ [1/s]")
    ax_re.set_xlabel(pretty(r.parameter))
    mark_zero(ax_re)
    # beside the panels: inside, a legend covers branches of some sweep
    ax_im.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    ax_re.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    ax_im.set_title(f"Root locus: {r.name}")
    return fig


def _fmt_values(values) -> str:
    return ", ".join(f"{v:.10g}" for v in values) or "none"


def _coalescence_text(co, parameter: str) -> str:
    """What the merge/split numbers measure: threshold crossings of the smallest frequency gap."""
    tol = co.get("gap_tolerance_rad_per_s")
    closest = (f"closest approach {co['closest_gap_rad_per_s']:.4g} rad/s at {parameter} = "
               f"{co['closest_approach_at']:.6g}")
    if not (co["merge"] or co["split"]):
        return f"The two closest frequencies never come within {tol:.3g} rad/s of each other; {closest}."
    into = (f"falls below it at {parameter} = " + ", ".join(f"{x:.8g}" for x in co["merge"]) if co["merge"]
            else "is below it from the start of the range")
    out = (f"rises above it at {parameter} = " + ", ".join(f"{x:.8g}" for x in co["split"]) if co["split"]
           else "stays below it to the end of the range")
    return (f"Coalescence (the smallest gap between two frequencies below {tol:.3g} rad/s, a threshold of "
            f"1.5e-5 of the spectral radius): the gap {into} and {out}; {closest}.")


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
    lines += ["", _coalescence_text(co, r.parameter)]
    if r.main.critical_frequencies_hz:
        lines += ["", "Frequency of the mode that changes stability at each critical value: "
                  + "; ".join(f"{r.parameter} = {x:.8g}: {f:.6g} Hz ({2 * np.pi * f:.6g} rad/s)"
                              for x, f in zip(r.main.critical_values, r.main.critical_frequencies_hz)) + "."]
    for c in r.quoted_comparison():
        lines += ["", f"Quoted value {c['quoted']:g} ({c['source'] or 'quoted'}) against the exact "
                      f"{c['exact']:.10g}: relative difference {100 * c['relative_difference']:+.3g} %."]
    return "\n".join(lines + ["", link, ""])
