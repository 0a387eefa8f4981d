"""Amplitude envelope by peak tracking, windowed growth-rate fits, threshold crossing times.

The envelope of one displacement q_j(t) is the sequence of local maxima of |q_j|, each refined by
a parabola through log|q_j| at the three samples around it. For a single mode
q_j = |c| e^{sigma t} cos(omega t + phi) the maxima of log|q_j| satisfy tan(omega t + phi) =
sigma / omega, so they recur exactly every pi / omega and rise by sigma per unit time: a
least-squares line through log(peaks) gives sigma = Re(lambda) (the growth rate) exactly, up to
the peak refinement. With several modes present a window spanning several beats gives the dominant
growth rate. (The scaled-state norm ||z|| is a poor peak signal: for a nearly circular mode it has
no maxima at all; it serves as the phase-independent amplitude for divergence and ratios.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Envelope:
    """Peak envelope of an amplitude signal and its windowed exponential fits.

    ``window_growth_rate_per_s`` is the least-squares slope of log(peak) in each window
    [``window_start_s``, ``window_end_s``); NaN where a window holds fewer than 3 peaks;
    ``growth_rate_per_s`` the slope through all peaks. Peaks below ``resolution`` (the smallest
    amplitude the integration resolves) are kept but enter no fit.
    """

    peak_t_s: np.ndarray
    peak_amplitude: np.ndarray
    window_start_s: np.ndarray
    window_end_s: np.ndarray
    window_growth_rate_per_s: np.ndarray
    growth_rate_per_s: float
    amplitude0: float
    resolution: float = 0.0

    def at(self, times: np.ndarray | float) -> np.ndarray | float:
        """Envelope value at ``times`` (log-linear interpolation between peaks)."""
        if self.peak_t_s.size == 0:
            return np.full(np.shape(times), np.nan) if np.ndim(times) else math.nan
        out = np.exp(np.interp(times, self.peak_t_s, np.log(self.peak_amplitude)))
        return float(out) if np.ndim(out) == 0 else out

    @property
    def final_ratio(self) -> float:
        """Last envelope peak over the initial amplitude of the signal."""
        return float(self.peak_amplitude[-1] / self.amplitude0) if self.peak_amplitude.size else math.nan

    @property
    def finite_window_rates_per_s(self) -> np.ndarray:
        """The window growth rates [1/s] of the windows that hold enough peaks for a fit."""
        return self.window_growth_rate_per_s[np.isfinite(self.window_growth_rate_per_s)]


def peaks(t: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Local maxima of ``a`` (> 0) with parabolic refinement in log(a); (times, values)."""
    t = np.asarray(t, dtype=float)
    a = np.asarray(a, dtype=float)
    if a.size < 3:
        return np.empty(0), np.empty(0)
    with np.errstate(divide="ignore"):
        la = np.log(np.maximum(a, np.finfo(float).tiny))
    i = np.nonzero((la[1:-1] > la[:-2]) & (la[1:-1] >= la[2:]))[0] + 1
    y0, y1, y2 = la[i - 1], la[i], la[i + 1]
    den = y0 - 2 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.where(den < 0, 0.5 * (y0 - y2) / den, 0.0)
    d = np.clip(d, -0.5, 0.5)
    h = t[1] - t[0]
    tp = t[i] + d * h
    lp = y1 - 0.25 * (y0 - y2) * d
    return tp, np.exp(lp)


def fit_growth_rate(times: np.ndarray, values: np.ndarray) -> float:
    """Least-squares slope of log(values) against times [1/s]; NaN with fewer than 3 points."""
    if len(times) < 3:
        return math.nan
    return float(np.polyfit(np.asarray(times), np.log(np.asarray(values)), 1)[0])


def envelope(
    t: np.ndarray, a: np.ndarray, window_s: float | None = None, n_windows: int = 8, amplitude0: float | None = None,
    resolution: float = 0.0,
) -> Envelope:
    """Peak envelope of the signal ``a(t)`` (e.g. |q_j|) with growth rates fitted in consecutive windows.

    Parameters
    ----------
    amplitude0
        Reference for :attr:`Envelope.final_ratio`; default ``a[0]``.
    window_s
        Window length [s]; default the sampled span divided by ``n_windows``.
    resolution
        Peaks below this amplitude enter no fit: a decaying response that reaches the integrator's
        absolute tolerance levels off there, and a line through those peaks reports a decay rate
        set by the tolerance (measured on the shipped brake-moan design: -5.8 1/s through every
        peak over 4 s, -13.4 1/s through the peaks above 1e4 times the tolerance).
    """
    t = np.asarray(t, dtype=float)
    a = np.asarray(a, dtype=float)
    tp, ap = peaks(t, a)
    fit = ap >= resolution
    span = float(t[-1] - t[0]) if t.size > 1 else 0.0
    w = window_s if window_s is not None else (span / n_windows if span > 0 else 1.0)
    n_win = max(1, int(math.ceil(span / w - 1e-9))) if span > 0 else 1
    starts = t[0] + w * np.arange(n_win)
    ends = np.minimum(starts + w, t[-1] + 1e-12 * max(1.0, span))
    rates = np.array([fit_growth_rate(tp[fit & (tp >= s) & (tp < e)], ap[fit & (tp >= s) & (tp < e)])
                      for s, e in zip(starts, ends)])
    return Envelope(
        peak_t_s=tp,
        peak_amplitude=ap,
        window_start_s=starts,
        window_end_s=ends,
        window_growth_rate_per_s=rates,
        growth_rate_per_s=fit_growth_rate(tp[fit], ap[fit]),
        amplitude0=float(amplitude0 if amplitude0 is not None else (a[0] if a.size else math.nan)),
        resolution=float(resolution),
    )


def crossing_time(t: np.ndarray, a: np.ndarray, level: float) -> float | None:
    """First time ``a`` passes ``level`` (log-linear interpolation), None if it never does."""
    a = np.asarray(a, dtype=float)
    idx = np.nonzero(a > level)[0]
    if idx.size == 0:
        return None
    j = int(idx[0])
    if j == 0:
        return float(t[0])
    a0, a1 = a[j - 1], a[j]
    if a0 <= 0 or a1 <= a0:
        return float(t[j])
    frac = (math.log(level) - math.log(a0)) / (math.log(a1) - math.log(a0))
    return float(t[j - 1] + frac * (t[j] - t[j - 1]))
