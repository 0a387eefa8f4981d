"""Renderer of the identification: per signal the mode, its fitted modes and a four-panel figure
(signal with fit and envelope, log envelope, spectrum, poles); the comparison with the target.

Renders both the stage result (kind ``identification``) and one mode on its own (kind
``identified_mode``, used by ``python -m tmd_design identify FILE``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ...jsonsafe import json_safe
from ..figures import Figures, figure

KINDS = ("identification", "identified_mode")


# -- summary ----------------------------------------------------------------------------------------
def mode_summary(mode) -> dict:
    """summary.json entry of one identified mode."""
    return json_safe({
        "frequency_hz": float(mode.frequency_hz),
        "growth_rate_per_s": float(mode.growth_rate_per_s),
        "frequency_std_hz": float(mode.frequency_std_hz),
        "growth_rate_std_per_s": float(mode.growth_rate_std_per_s),
        "damping_ratio_classical": float(mode.damping_ratio_classical),
        "damping_ratio_squeal": float(mode.damping_ratio_squeal),
        "growing": bool(mode.growing),
        "amplitude_at_window_start": float(mode.amplitude),
        "offset": float(mode.offset),
        "all_modes": [
            {"frequency_hz": float(f), "growth_rate_per_s": float(g), "amplitude": float(a)}
            for f, g, a in mode.all_modes
        ],
        "source": mode.source,
        "channel": mode.channel,
        "window_s": [float(mode.window_s[0]), float(mode.window_s[1])],
        "sample_rate_hz": float(mode.sample_rate_hz),
        "analysis_rate_hz": float(mode.analysis_rate_hz),
        "model_order": int(mode.model_order),
        "residual_rms": float(mode.residual_rms),
        "snr_db_estimated": float(mode.snr_db),
    })


def comparison_summary(c) -> dict:
    """summary.json entry of one comparison with the calibration target."""
    return {"source": c.source, "frequency_difference_hz": c.frequency_difference_hz,
            "growth_rate_difference_per_s": c.growth_rate_difference_per_s,
            "frequency_difference_in_std": c.frequency_difference_in_std,
            "growth_rate_difference_in_std": c.growth_rate_difference_in_std, "consistent": bool(c.consistent)}


def summary(r) -> dict:
    """The ``identification`` section of summary.json (or one mode's entry for a single mode)."""
    if r.kind == "identified_mode":
        return mode_summary(r)
    return json_safe({"modes": [mode_summary(m) for m in r.modes],
                      "target_comparison": [comparison_summary(c) for c in r.comparisons]})


# -- figures ----------------------------------------------------------------------------------------
def _envelope(mode) -> np.ndarray:
    """A exp(sigma tau) of the dominant mode on the window's time base."""
    return mode.amplitude * np.exp(mode.growth_rate_per_s * (mode.t_s - mode.t_s[0]))


def _check(mode) -> None:
    if mode.t_s.size == 0:
        raise ValueError("IdentifiedMode carries no samples to draw")


def draw_signal(mode, ax=None):
    """The signal, the fitted model and offset +/- the dominant envelope against time."""
    _check(mode)
    if ax is None:
        _, ax = figure(size=(5.5, 3.7))
    t, env = mode.t_s, _envelope(mode)
    ax.plot(t, mode.x, lw=0.5, color="0.55", label="signal")
    ax.plot(t, mode.fitted, lw=0.6, color="C0", alpha=0.8, label="fitted model")
    ax.plot(t, mode.offset + env, color="C3", lw=1.4, label="offset +/- dominant envelope")
    ax.plot(t, mode.offset - env, color="C3", lw=1.4)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(_channel_label(mode.channel))
    ax.set_title(f"f = {mode.frequency_hz:.2f} Hz, sigma = {mode.growth_rate_per_s:+.2f} 1/s")
    ax.legend(fontsize=8, loc="upper left")
    return ax.figure


def draw_envelope(mode, ax=None):
    """Log envelope: |analytic signal| of the dominant part against A exp(sigma t) and the residual RMS."""
    _check(mode)
    if ax is None:
        _, ax = figure(size=(5.5, 3.7))
    t = mode.t_s
    ax.semilogy(t, mode.dominant_envelope, lw=0.5, color="0.55", label="|analytic signal| of dominant part")
    ax.semilogy(t, _envelope(mode), color="C3", lw=1.4,
                label=f"A exp(sigma t), sigma = {mode.growth_rate_per_s:+.2f} 1/s")
    ax.semilogy(t, np.full_like(t, mode.residual_rms), "k:", lw=1, label="residual RMS")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"envelope {_channel_label(mode.channel).split(' ', 1)[-1]}")
    ax.legend(fontsize=8, loc="lower right")
    return ax.figure


def _channel_label(channel: str | None) -> str:
    """``accel_m_per_s2`` -> ``accel [m/s^2]``; a channel without a unit suffix -> ``[signal unit]``."""
    units = {"_m_per_s2": "m/s^2", "_m_per_s": "m/s", "_m": "m", "_N": "N", "_Pa": "Pa", "_V": "V"}
    name = str(channel) if channel not in (None, "") else "signal"
    for suffix, unit in units.items():
        if name.endswith(suffix):
            return f"{name[: -len(suffix)]} [{unit}]"
    return f"channel {name} [signal unit]" if channel not in (None, "") else "signal [signal unit]"


def draw_spectrum(mode, ax=None):
    """Hann amplitude spectrum with the fitted frequencies (dashed) and the identified one."""
    if ax is None:
        _, ax = figure(size=(5.5, 3.7))
    ax.semilogy(mode.spectrum_hz, mode.spectrum, lw=0.8, color="0.3")
    for k, (fk, _, _) in enumerate(mode.all_modes):
        ax.axvline(fk, color="0.7", ls="--", lw=0.8, label="fitted modes" if k == 0 else None)
    ax.axvline(mode.frequency_hz, color="C3", lw=1.2, label=f"identified {mode.frequency_hz:.2f} Hz")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("amplitude spectrum (Hann) [signal unit]")
    ax.legend(fontsize=8)
    return ax.figure


def draw_poles(mode, ax=None):
    """Growth rate against frequency of every fitted mode; the dominant one with +/- 2 std bars."""
    if ax is None:
        _, ax = figure(size=(5.5, 3.7))
    fk = np.array([m[0] for m in mode.all_modes])
    gk = np.array([m[1] for m in mode.all_modes])
    ax.plot(fk, gk, "o", color="0.5", label="fitted modes")
    ax.errorbar(
        [mode.frequency_hz], [mode.growth_rate_per_s], xerr=[2 * mode.frequency_std_hz],
        yerr=[2 * mode.growth_rate_std_per_s], fmt="s", color="C3", capsize=3, label="dominant (+/- 2 std)",
    )
    ax.axhline(0.0, color="k", lw=0.8, label="sigma = 0")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("growth rate sigma [1/s]")
    ax.legend(fontsize=8)
    return ax.figure


def draw_identification(mode, axes=None):
    """The four panels on a 2 x 2 grid of axes (or a new figure); returns the figure."""
    if axes is None:
        fig, axes = figure(2, 2, size=(11, 7.5))
        fig.suptitle(f"Mode identification: {Path(mode.source).name}")
    draw_signal(mode, axes[0, 0])
    draw_envelope(mode, axes[0, 1])
    draw_spectrum(mode, axes[1, 0])
    draw_poles(mode, axes[1, 1])
    return axes[0, 0].figure


# -- Markdown ---------------------------------------------------------------------------------------
def mode_markdown(mode, figures: Figures, stem: str = "identification", title: str | None = None) -> str:
    """Markdown of one mode (under ``title`` if given); its figure is ``<stem>.png``."""
    link = figures.add(stem, draw_identification(mode), "identification")
    ch = f", channel `{mode.channel}`" if mode.channel else ""
    rows = "\n".join(f"| {f:.3f} | {g:+.3f} | {a:.4g} |" for f, g, a in mode.all_modes)
    verdict = "growing (unstable)" if mode.growing else "no growing mode found: least-damped energetic mode"
    return (
        (f"{title}\n\n" if title else "")
        + f"Source `{mode.source}`{ch}, window {mode.window_s[0]:.4f} to {mode.window_s[1]:.4f} s, "
        f"sampled at {mode.sample_rate_hz:.6g} Hz, analysed at {mode.analysis_rate_hz:.6g} Hz "
        f"(matrix pencil, order {mode.model_order}, refined by variable-projection least squares).\n\n"
        f"- Dominant mode, {verdict}: **f = {mode.frequency_hz:.3f} +/- {mode.frequency_std_hz:.3f} Hz**, "
        f"**growth rate sigma = {mode.growth_rate_per_s:+.3f} +/- {mode.growth_rate_std_per_s:.3f} 1/s** "
        "(one standard error, residual-based)\n"
        f"- Damping ratio: classical -sigma/|lambda| = {mode.damping_ratio_classical:+.5f}; "
        f"squeal convention -2 sigma/omega = {mode.damping_ratio_squeal:+.5f}\n"
        f"- Offset {mode.offset:.4g}, residual RMS {mode.residual_rms:.4g}, "
        f"estimated SNR {mode.snr_db:.1f} dB (fitted modal power / residual power)\n\n"
        "| frequency [Hz] | growth rate [1/s] | amplitude at window start |\n|---|---|---|\n"
        f"{rows}\n\n"
        f"{link}\n"
    )


def _comparison_markdown(c) -> str:
    verdict = "consistent with" if c.consistent else "**inconsistent with**"
    return (
        f"The mode identified from `{Path(c.source).name}` is {verdict} the calibration target: "
        f"frequency {c.frequency_difference_hz:+.4g} Hz ({c.frequency_difference_in_std:.2f} std), "
        f"growth rate {c.growth_rate_difference_per_s:+.4g} 1/s ({c.growth_rate_difference_in_std:.2f} std)."
    )


def markdown(r, figures: Figures) -> str:
    """The section body: one subsection and figure per signal, then the target comparisons."""
    if r.kind == "identified_mode":
        return mode_markdown(r, figures)
    parts = [mode_markdown(m, figures, stem=f"identification_{i}" if i else "identification",
                           title=f"### Signal `{Path(m.source).name}`")  # one figure per signal
             for i, m in enumerate(r.modes)]
    parts += [_comparison_markdown(c) for c in r.comparisons]
    return "\n\n".join(parts) + "\n"
