"""Renderer of time-domain runs and studies: per-run summaries, the findings that compare the
numbers, tables per scenario, response and design-comparison figures, and the Floquet checks of the
seed's drift scenarios (through the Floquet renderer)."""

from __future__ import annotations

import math
import re

import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from ...jsonsafe import json_float
from ..figures import STYLE, figure, mark_zero, pretty
from . import floquet as floquet_render

KINDS = ("time_domain", "time_domain_run")

# The drift presets the per-design findings refer to: the progressive ramp (divergence
# time against the nominal instability) and the periodic drift the Floquet check is exact for.
NOMINAL_SCENARIO = "progressive"
FLOQUET_SCENARIO = "constant_sinusoidal"

_PORTRAIT_POINTS = 8000  # phase-portrait samples drawn (figures, not data)
_BUCKETS = 1500  # time slices of a drawn history: about the figure's pixel columns


# --- words -------------------------------------------------------------------------------------

def _growing(run) -> bool:
    """Not diverged, but larger at the end than at the start and with a positive fitted growth."""
    return run.envelope.growth_rate_per_s > 0 and run.amplitude_ratio[-1] > 1.0


def headline(run) -> str:
    """One phrase: diverged when; growing (still below the divergence threshold) or bounded, with
    peak ratio and fitted growth."""
    if run.diverged:
        return f"diverged at t = {run.divergence_time_s:.3f} s"
    what = "growing, not diverged" if _growing(run) else "bounded"
    return (
        f"{what} over {run.trajectory.t_s[-1]:.3g} s (peak ratio {run.amplitude_ratio.max():.3g}, "
        f"fitted growth {run.envelope.growth_rate_per_s:.3g} 1/s)"
    )


def run_finding(run) -> str:
    """One sentence per run: the headline and the frozen-time growth rates along it."""
    return (f"{run.scenario} / {run.design}: {headline(run)}; frozen-time sigma max "
            f"{np.max(run.frozen_abscissa_per_s):.3g} 1/s, mean {np.mean(run.frozen_abscissa_per_s):.3g} 1/s.")


def _find(study, scenario: str, design: str):
    return next((r for r in study.runs if r.scenario == scenario and r.design == design), None)


def _nominal_finding(design: str, sigma0: float, run) -> str:
    factor = run.trajectory.divergence_factor
    return (
        f"{design}: unstable already at the nominal stiffness (sigma = {sigma0:.4g} 1/s), so it diverges "
        f"without any drift: {factor:g}x is reached after ln(factor)/sigma = "
        f"{math.log(factor) / sigma0:.3f} s at constant sigma; {run.scenario} run: "
        + (f"diverged at {run.divergence_time_s:.3f} s." if run.diverged else "did not diverge.")
    )


def _sine(fr) -> str:
    f = "" if fr.frequency_hz == 1.0 else f"{fr.frequency_hz:g} "
    return f"r = {fr.r0:g} + {fr.amplitude:g} sin(2 pi {f}t)"


def _floquet_finding(design: str, fr, run) -> str:
    return (
        f"{design}, constant sinusoidal {_sine(fr)}: Floquet exponent {fr.exponent_per_s:.4g} 1/s "
        f"(frozen-time max {fr.frozen_max_per_s:.4g}, mean {fr.frozen_mean_per_s:.4g} 1/s, frozen-unstable "
        f"{100 * fr.frozen_unstable_fraction:.0f} % of the period); time series "
        + (f"diverged at {run.divergence_time_s:.3f} s" if run.diverged else
           f"{'growing' if _growing(run) else 'bounded'} "
           f"with fitted growth {run.envelope.growth_rate_per_s:.4g} 1/s")
        + "."
    )


def findings(study) -> list[str]:
    """The study's findings: geometric runs, one sentence per linear run, then per design the
    nominal instability and the Floquet check (drift scenarios)."""
    out = [f"{r.scenario} (geometric nonlinear, L = {r.anchor_distance_m:g} m): {headline(r)}."
           for r in study.runs if r.geometric]
    out += [run_finding(r) for r in study.runs if not r.geometric]
    nominal = dict(study.nominal_abscissa_per_s)
    checks = dict(study.floquet)
    for d in dict.fromkeys([*nominal, *checks]):
        run = _find(study, NOMINAL_SCENARIO, d)
        if nominal.get(d, 0.0) > 0 and run is not None:
            out.append(_nominal_finding(d, nominal[d], run))
        run = _find(study, FLOQUET_SCENARIO, d)
        if d in checks and run is not None:
            out.append(_floquet_finding(d, checks[d], run))
    return out


# --- summary -----------------------------------------------------------------------------------

def run_summary(r) -> dict:
    """summary.json entry of one run (``runs[scenario][design]``)."""
    tr, env = r.trajectory, r.envelope
    ratio = r.amplitude_ratio
    return {
        "scenario": r.scenario,
        "design": r.design,
        "diverged": bool(tr.diverged),
        "divergence_time_s": json_float(tr.divergence_time_s),
        "divergence_factor": float(tr.divergence_factor),
        "completed": tr.completed,
        "integrated_until_s": float(tr.t_s[-1]),
        "final_amplitude_ratio": float(ratio[-1]),
        "peak_amplitude_ratio": float(ratio.max()),
        "growth_rate_per_s": json_float(env.growth_rate_per_s),
        "envelope_dof": r.envelope_dof,
        "dof_growth_rates_per_s": {k: json_float(v) for k, v in r.dof_growth_rates_per_s.items()},
        "window_growth_rates_per_s": [json_float(x) for x in env.window_growth_rate_per_s],
        "window_start_s": [float(x) for x in env.window_start_s],
        "frozen_max_growth_rate_per_s": float(np.max(r.frozen_abscissa_per_s)),
        "frozen_mean_growth_rate_per_s": float(np.mean(r.frozen_abscissa_per_s)),
        "method": tr.method,
        "samples": int(tr.t_s.size),
        "wall_time_s": float(tr.wall_time_s),
        "message": tr.message,
    }


def study_summary(s) -> dict:
    """summary.json ``time_domain``: runs by scenario and design, findings, ``floquet_<design>``."""
    per: dict[str, dict] = {}
    for r in s.runs:
        per.setdefault(r.scenario, {})[r.design] = run_summary(r)
    out: dict = {"name": s.name, "runs": per, "findings": findings(s)}
    for design, fr in s.floquet:
        out[f"floquet_{design}"] = floquet_render.point_summary(fr)
    return out


def summary(r) -> dict:
    return run_summary(r) if r.kind == "time_domain_run" else study_summary(r)


# --- figures -----------------------------------------------------------------------------------

def _thin(*arrays: np.ndarray) -> list[np.ndarray]:
    """Every k-th sample, at most ``_PORTRAIT_POINTS`` (for curves that are not functions of time)."""
    step = max(1, len(arrays[0]) // _PORTRAIT_POINTS)
    return [a[::step] for a in arrays]


def _envelope(t: np.ndarray, y: np.ndarray, buckets: int = _BUCKETS) -> tuple[np.ndarray, np.ndarray]:
    """A time history reduced to the minimum and maximum of each of ``buckets`` time slices.

    A 260 Hz response over seconds has far more oscillations than the figure has pixel columns:
    drawn whole it is a solid band that costs seconds to rasterise; the extremes per column draw
    the same band (no sample's excursion is lost, unlike striding, which aliases)."""
    n = len(t)
    if n <= 2 * buckets:
        return t, y
    edges = np.linspace(0, n, buckets + 1).astype(int)
    lo = np.minimum.reduceat(y, edges[:-1])
    hi = np.maximum.reduceat(y, edges[:-1])
    tt = np.repeat(t[edges[:-1]], 2)
    return tt, np.column_stack([lo, hi]).ravel()


def _shade_unstable(ax, t: np.ndarray, sigma: np.ndarray, label: str | None = "frozen-time unstable",
                    color: str = "red") -> None:
    # growth rates within LAPACK noise of zero (undamped neutral modes) are not shaded
    unstable = sigma > 1e-9 * max(1.0, float(np.max(np.abs(sigma))))
    if np.any(unstable):
        ax.fill_between(t, 0, 1, where=unstable, transform=ax.get_xaxis_transform(), color=color, alpha=0.12,
                        step="mid", label=label)


MAX_DRAWN_DOFS = 8


def _dof_label(name: str) -> str:
    # a reduced FE host's generalised coordinates (mass-normalised modes) are not displacements
    return f"{name} [m kg^0.5]" if re.fullmatch(r"mode\d+", name) else f"{name} [m]"


def drawn_dofs(run) -> list[int]:
    """The DOFs a response figure draws: all up to ``MAX_DRAWN_DOFS``; on larger hosts (an FE
    model's modal coordinates) the envelope DOF and the largest peaks, in DOF order."""
    tr = run.trajectory
    n = len(tr.dof_names)
    if n <= MAX_DRAWN_DOFS:
        return list(range(n))
    keep = {tr.dof_names.index(run.envelope_dof)} if run.envelope_dof in tr.dof_names else set()
    for i in np.argsort(-np.abs(tr.q).max(axis=0)):
        if len(keep) >= MAX_DRAWN_DOFS:
            break
        keep.add(int(i))
    return sorted(keep)


def _response_axes(run) -> tuple[list, object]:
    """A new figure: one time axis per drawn DOF, the amplitude and each extra signal (left), the
    phase portrait (right, full height)."""
    tr = run.trajectory
    rows = len(drawn_dofs(run)) + 1 + len(tr.extra)
    with mpl.rc_context(STYLE):
        fig = Figure(figsize=(12, 2.4 * rows * 0.75 + 1.5), layout="constrained")
        gs = fig.add_gridspec(rows, 3)
        first = fig.add_subplot(gs[0, :2])
        time_axes = [first] + [fig.add_subplot(gs[i, :2], sharex=first) for i in range(1, rows)]
        return time_axes, fig.add_subplot(gs[:, 2])


def draw_amplitude(run, ax=None):
    """Amplitude ratio ||z|| / ||z(0)|| on a log axis with the envelope peaks; returns the figure."""
    if ax is None:
        fig, ax = figure(size=(8, 3))
    tr, env = run.trajectory, run.envelope
    tt, aa = _envelope(tr.t_s, run.amplitude_ratio)
    ax.semilogy(tt, aa, lw=0.6, label="||z|| / ||z(0)||")
    if env.peak_t_s.size:
        ax.semilogy(env.peak_t_s, env.peak_amplitude / env.amplitude0, "k.", ms=1.5,
                    label=f"peaks of |{run.envelope_dof}| / ||z(0)||")
    if tr.diverged:
        ax.axhline(tr.divergence_factor, color="r", ls=":", lw=0.8, label=f"divergence {tr.divergence_factor:g}x")
    ax.set_ylabel("amplitude ratio [-]")
    # Below a millionth of the initial amplitude the curve is the integrator's error, not response.
    _floor(ax)
    ax.legend(fontsize=7, loc="best")
    return ax.figure


AMPLITUDE_FLOOR = 1e-6
PORTRAIT_FLOOR = 1e-3  # of the largest amplitude ratio: smaller motion is invisible on the portrait


def _floor(ax) -> None:
    """Cut a log amplitude-ratio axis at 1e-6 of the initial amplitude: below it the curve is the
    integrator's error (rtol ~1e-8 of the largest state), not response."""
    lo, hi = ax.get_ylim()
    if lo < AMPLITUDE_FLOOR:
        ax.set_ylim(0.5 * AMPLITUDE_FLOOR, max(hi, 10 * AMPLITUDE_FLOOR))
        ax.axhline(AMPLITUDE_FLOOR, color="0.6", lw=0.6, ls="--", label="floor: 1e-6 of the initial amplitude")


def draw_phase_portrait(run, ax=None):
    """y against x (or the first two DOFs); returns the figure."""
    if ax is None:
        fig, ax = figure(size=(4.5, 4.5))
    tr = run.trajectory
    if "x" in tr.dof_names and "y" in tr.dof_names:
        ix, iy = tr.dof_names.index("x"), tr.dof_names.index("y")
    else:  # the first two drawn DOFs (on a large host: those with the largest peaks)
        shown = drawn_dofs(run)
        ix, iy = shown[0], shown[min(1, len(shown) - 1)]
    # Only while the motion is visible on the portrait's scale: a decayed tail thinned to a few
    # thousand points would alias into zig-zags about the origin.
    visible = np.flatnonzero(run.amplitude_ratio >= PORTRAIT_FLOOR * np.max(run.amplitude_ratio))
    end = int(visible[-1]) + 1 if visible.size else len(tr.t_s)
    xx, yy = _thin(tr.q[:end, ix], tr.q[:end, iy])
    ax.plot(xx, yy, lw=0.4)
    if end < len(tr.t_s):
        ax.set_title(f"phase portrait (t <= {tr.t_s[end - 1]:.3g} s)")
    else:
        ax.set_title("phase portrait")
    ax.set_xlabel(_dof_label(tr.dof_names[ix]))
    ax.set_ylabel(_dof_label(tr.dof_names[iy]))
    ax.set_aspect("equal", adjustable="datalim")
    # few ticks in scientific notation: millimetre amplitudes written out overlap each other
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(MaxNLocator(4))
    ax.ticklabel_format(style="sci", scilimits=(-2, 3))
    return ax.figure


def draw_response(run, axes=None):
    """Every DOF against time, the amplitude on a log axis, the extra signals (parameter histories,
    coupling angle) and the phase portrait.

    ``axes``: (time axes, one per drawn DOF (:func:`drawn_dofs`) + amplitude + extra signal,
    phase-portrait axis); None draws
    on a new figure. Returns the figure.
    """
    time_axes, ax_portrait = _response_axes(run) if axes is None else axes
    tr = run.trajectory
    shown = drawn_dofs(run)
    n = len(shown)
    for ax, i in zip(time_axes, shown):
        d = tr.dof_names[i]
        tt, qq = _envelope(tr.t_s, tr.q[:, i])
        ax.plot(tt, qq, lw=0.6)
        ax.set_ylabel(_dof_label(d))
        ax.axhline(0, color="k", lw=0.4)
        if tr.diverged:
            ax.axvline(tr.divergence_time_s, color="r", ls="--", lw=0.8)
    draw_amplitude(run, time_axes[n])
    for ax, key in zip(time_axes[n + 1:], tr.extra):
        tt, ee = _envelope(tr.t_s, tr.extra[key])
        ax.plot(tt, ee, lw=0.6, color="C2")
        ax.set_ylabel(pretty(key))
    time_axes[-1].set_xlabel("t [s]")
    draw_phase_portrait(run, ax_portrait)
    fig = ax_portrait.figure
    more = "" if n == len(tr.dof_names) else f"\n{n} of {len(tr.dof_names)} DOFs drawn (largest peaks); data/ has all"
    fig.suptitle(f"{run.scenario} / {run.design}: {headline(run)}{more}", fontsize=10)
    return fig


def draw_comparison(study, scenario: str, axes=None):
    """The designs of one scenario on the same axes: amplitude ratio (log) and the frozen-time
    spectral abscissa with its unstable stretches shaded; ``axes`` (top, bottom). Returns the figure."""
    if axes is None:
        fig, (ax1, ax2) = figure(2, 1, size=(11, 6.5), sharex=True)
    else:
        ax1, ax2 = axes
    runs = [r for r in study.runs if r.scenario == scenario]
    for k, r in enumerate(runs):
        tt, aa = _envelope(r.trajectory.t_s, r.amplitude_ratio)
        lab = r.design + (f" (diverged at {r.divergence_time_s:.2f} s)" if r.diverged else "")
        ax1.semilogy(tt, aa, lw=0.7, color=f"C{k}", label=lab)
        ax2.plot(r.t_abscissa_s, r.frozen_abscissa_per_s, lw=1.0, color=f"C{k}", label=r.design)
        if r.diverged:
            ax1.axvline(r.divergence_time_s, color=f"C{k}", ls="--", lw=0.8)
    for k, r in enumerate(runs):
        _shade_unstable(ax2, r.t_abscissa_s, r.frozen_abscissa_per_s, f"frozen-unstable ({r.design})", f"C{k}")
    fac = runs[0].trajectory.divergence_factor
    ax1.axhline(fac, color="r", ls=":", lw=0.8, label=f"divergence threshold {fac:g}x")
    ax1.set_ylabel("||z|| / ||z(0)|| [-]")
    _floor(ax1)
    # legends beside the axes: inside they cover the curves of some designs
    ax1.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    mark_zero(ax2, "sigma = 0")
    ax2.set_ylabel("frozen-time spectral abscissa [1/s]")
    ax2.set_xlabel("t [s]")
    ax2.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax1.set_title(f"scenario {scenario}: designs compared")
    return ax1.figure


# --- markdown ----------------------------------------------------------------------------------

def _slug(s: str) -> str:
    return re.sub(r"[^A-Za-z0-9_\-]+", "_", s).strip("_")


TABLE_HEAD = ["| design | diverged | divergence time [s] | peak ratio | final ratio | fitted growth [1/s] | "
              "frozen max sigma [1/s] |", "|---|---|---|---|---|---|---|"]


def _row(r) -> str:
    s = run_summary(r)
    dt = "-" if s["divergence_time_s"] is None else f"{s['divergence_time_s']:.3f}"
    g = "-" if s["growth_rate_per_s"] is None else f"{s['growth_rate_per_s']:.4g}"
    return (f"| {r.design} | {'yes' if r.diverged else 'no'} | {dt} | {s['peak_amplitude_ratio']:.3g} | "
            f"{s['final_amplitude_ratio']:.3g} | {g} | {s['frozen_max_growth_rate_per_s']:.4g} |")


def _scenario_markdown(study, scenario: str, figures) -> list[str]:
    runs = [r for r in study.runs if r.scenario == scenario]
    stem = f"td_{_slug(study.name)}_{_slug(scenario)}"
    lines = [f"#### Scenario `{scenario}`", ""]
    if runs[0].description:
        lines += [runs[0].description, ""]
    lines += TABLE_HEAD + [_row(r) for r in runs] + [""]
    if len(runs) > 1:
        lines += [figures.add(f"{stem}_compare", draw_comparison(study, scenario), f"{scenario}: designs compared"), ""]
    # The comparison carries every design's amplitude; the DOF histories and the phase portrait are
    # drawn for the last design listed (the automatic scenarios list the optimised design last):
    # one figure per design and scenario made the report long and its writing slow (~1 s each).
    r = runs[-1]
    if len(runs) > 1:
        lines += [f"DOF histories of `{r.design}` (the other designs' amplitudes are in the comparison above):", ""]
    lines += [figures.add(f"{stem}_{_slug(r.design)}", draw_response(r), f"{scenario}, {r.design}"), ""]
    return lines


def study_markdown(s, figures) -> str:
    lines = [f"### Time-domain study: {s.name}", ""]
    for sc in s.scenarios():
        lines += _scenario_markdown(s, sc, figures)
    if s.floquet:
        lines += ["#### Floquet check of the periodic drift", ""]
        for design, fr in s.floquet:
            lines += [f"Design `{design}`:", "", floquet_render.point_markdown(fr)]
    found = findings(s)
    if found:
        lines += ["**Findings**", ""] + [f"- {f}" for f in found] + [""]
    return "\n".join(lines)


def run_markdown(r, figures) -> str:
    stem = f"td_{_slug(r.scenario)}_{_slug(r.design)}"
    return "\n".join([f"{r.scenario} / {r.design}: {headline(r)}.", "", *TABLE_HEAD, _row(r), "",
                      figures.add(stem, draw_response(r), f"{r.scenario}, {r.design}"), ""])


def markdown(r, figures) -> str:
    return run_markdown(r, figures) if r.kind == "time_domain_run" else study_markdown(r, figures)
