"""Figure of an identification: signal with fit and envelope, log envelope, spectrum, poles."""

from __future__ import annotations

import pathlib

import numpy as np
from scipy import signal as sps

from .result import IdentifiedMode


def plot_identification(mode: IdentifiedMode, path: str | pathlib.Path) -> pathlib.Path:
    """Signal with the fitted envelope, log envelope, spectrum (Hz) and pole map, to a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = pathlib.Path(path)
    t, x = mode.t_s, mode.x
    if t.size == 0:
        raise ValueError("IdentifiedMode carries no samples to plot")
    tau = t - t[0]
    env = mode.amplitude * np.exp(mode.growth_rate * tau)
    fig, axs = plt.subplots(2, 2, figsize=(11, 7.5))

    ax = axs[0, 0]
    ax.plot(t, x, lw=0.5, color="0.55", label="signal")
    ax.plot(t, mode.fitted, lw=0.6, color="C0", alpha=0.8, label="fitted model")
    ax.plot(t, mode.offset + env, color="C3", lw=1.4, label="offset +/- dominant envelope")
    ax.plot(t, mode.offset - env, color="C3", lw=1.4)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"channel {mode.channel}" if mode.channel else "signal")
    ax.set_title(f"f = {mode.frequency_hz:.2f} Hz, sigma = {mode.growth_rate:+.2f} 1/s")
    ax.legend(fontsize=8, loc="upper left")

    ax = axs[0, 1]
    # Isolate the dominant mode: remove the offset and the other fitted modes, then Hilbert envelope.
    isolated = x - (mode.fitted - mode.dominant_component)
    hil = np.abs(sps.hilbert(isolated))
    ax.semilogy(t, hil, lw=0.5, color="0.55", label="|analytic signal| of dominant part")
    ax.semilogy(t, env, color="C3", lw=1.4, label=f"A exp(sigma t), sigma = {mode.growth_rate:+.2f} 1/s")
    ax.semilogy(t, np.full_like(t, mode.residual_rms), "k:", lw=1, label="residual RMS")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("envelope")
    ax.legend(fontsize=8, loc="lower right")

    ax = axs[1, 0]
    n = x.size
    fs = mode.sample_rate_hz
    spec = np.abs(np.fft.rfft((x - mode.offset) * np.hanning(n))) * 2 / np.hanning(n).sum()
    f = np.fft.rfftfreq(n, 1 / fs)
    fmax = min(fs / 2, max(2.5 * max(m[0] for m in mode.all_modes), 3 * mode.frequency_hz))
    m = f <= fmax
    ax.semilogy(f[m], spec[m], lw=0.8, color="0.3")
    for fk, _, _ in mode.all_modes:
        ax.axvline(fk, color="0.7", ls="--", lw=0.8)
    ax.axvline(mode.frequency_hz, color="C3", lw=1.2, label=f"identified {mode.frequency_hz:.2f} Hz")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("amplitude spectrum (Hann)")
    ax.legend(fontsize=8)

    ax = axs[1, 1]
    fk = np.array([m_[0] for m_ in mode.all_modes])
    gk = np.array([m_[1] for m_ in mode.all_modes])
    ax.plot(fk, gk, "o", color="0.5", label="fitted modes")
    ax.errorbar(
        [mode.frequency_hz], [mode.growth_rate], xerr=[2 * mode.frequency_std_hz], yerr=[2 * mode.growth_rate_std],
        fmt="s", color="C3", capsize=3, label="dominant (+/- 2 std)",
    )
    ax.axhline(0.0, color="k", lw=0.8, label="sigma = 0")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("growth rate sigma [1/s]")
    ax.legend(fontsize=8)
    fig.suptitle(f"Mode identification: {pathlib.Path(mode.source).name}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
