"""The identified mode and the error type of the identification."""

from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass, field

import numpy as np

class SignalError(ValueError):
    """A signal that cannot be read or identified; the message names the source."""


@dataclass(frozen=True)
class IdentifiedMode:
    """The dominant growing mode identified from one signal window.

    ``frequency_hz`` is the damped frequency Im(lambda) / (2 pi), ``growth_rate`` = Re(lambda) [1/s];
    the ``*_std`` fields are one standard error. ``all_modes`` holds every oscillatory mode of the
    fitted model as (frequency_hz, growth_rate, amplitude at the window start), sorted by frequency.
    ``window`` is (t_start_s, t_end_s) of the samples used.
    """

    frequency_hz: float
    growth_rate: float
    frequency_std_hz: float
    growth_rate_std: float
    damping_ratio_classical: float
    all_modes: tuple[tuple[float, float, float], ...]
    source: str
    channel: str | None
    window: tuple[float, float]
    growing: bool = True
    amplitude: float = 0.0
    offset: float = 0.0
    sample_rate_hz: float = 0.0
    analysis_rate_hz: float = 0.0
    model_order: int = 0
    residual_rms: float = 0.0
    snr_db: float = 0.0
    # The data behind the figure; not part of equality or the summary.
    t_s: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False, compare=False)
    x: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False, compare=False)
    fitted: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False, compare=False)
    dominant_component: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False, compare=False)

    @property
    def eigenvalue(self) -> complex:
        """lambda = growth_rate + i 2 pi frequency_hz [1/s], the target of a calibration."""
        return complex(self.growth_rate, 2.0 * math.pi * self.frequency_hz)

    @property
    def damping_ratio_squeal(self) -> float:
        """-2 Re(lambda) / Im(lambda), the complex-eigenvalue-analysis convention."""
        return -2.0 * self.growth_rate / (2.0 * math.pi * self.frequency_hz)

    def to_summary(self) -> dict:
        return {
            "frequency_hz": float(self.frequency_hz),
            "growth_rate_per_s": float(self.growth_rate),
            "frequency_std_hz": float(self.frequency_std_hz),
            "growth_rate_std_per_s": float(self.growth_rate_std),
            "damping_ratio_classical": float(self.damping_ratio_classical),
            "damping_ratio_squeal": float(self.damping_ratio_squeal),
            "growing": bool(self.growing),
            "amplitude_at_window_start": float(self.amplitude),
            "offset": float(self.offset),
            "all_modes": [
                {"frequency_hz": float(f), "growth_rate_per_s": float(g), "amplitude": float(a)}
                for f, g, a in self.all_modes
            ],
            "source": self.source,
            "channel": self.channel,
            "window_s": [float(self.window[0]), float(self.window[1])],
            "sample_rate_hz": float(self.sample_rate_hz),
            "analysis_rate_hz": float(self.analysis_rate_hz),
            "model_order": int(self.model_order),
            "residual_rms": float(self.residual_rms),
            "snr_db_estimated": float(self.snr_db),
        }

    def report_markdown(self, fig_dir: pathlib.Path, rel: str, stem: str = "identification",
                        title: str = "## Mode identified from the signal") -> str:
        """Markdown of this mode; its figure is ``fig_dir/<stem>.png``."""
        fig_dir = pathlib.Path(fig_dir)
        fig_dir.mkdir(parents=True, exist_ok=True)
        from .plots import plot_identification

        plot_identification(self, fig_dir / f"{stem}.png")
        ch = f", channel `{self.channel}`" if self.channel else ""
        rows = "\n".join(
            f"| {f:.3f} | {g:+.3f} | {a:.4g} |" for f, g, a in self.all_modes
        )
        verdict = "growing (unstable)" if self.growing else "no growing mode found: least-damped energetic mode"
        return (
            f"{title}\n\n"
            f"Source `{self.source}`{ch}, window {self.window[0]:.4f} to {self.window[1]:.4f} s, "
            f"sampled at {self.sample_rate_hz:.6g} Hz, analysed at {self.analysis_rate_hz:.6g} Hz "
            f"(matrix pencil, order {self.model_order}, refined by variable-projection least squares).\n\n"
            f"- Dominant mode, {verdict}: **f = {self.frequency_hz:.3f} +/- {self.frequency_std_hz:.3f} Hz**, "
            f"**growth rate sigma = {self.growth_rate:+.3f} +/- {self.growth_rate_std:.3f} 1/s** "
            "(one standard error, residual-based)\n"
            f"- Damping ratio: classical -sigma/|lambda| = {self.damping_ratio_classical:+.5f}; "
            f"squeal convention -2 sigma/omega = {self.damping_ratio_squeal:+.5f}\n"
            f"- Offset {self.offset:.4g}, residual RMS {self.residual_rms:.4g}, "
            f"estimated SNR {self.snr_db:.1f} dB (fitted modal power / residual power)\n\n"
            "| frequency [Hz] | growth rate [1/s] | amplitude at window start |\n|---|---|---|\n"
            f"{rows}\n\n"
            f"![identification]({rel}/{stem}.png)\n"
        )
