"""Figures of time-domain runs (matplotlib, Agg): responses, phase portraits, design comparisons."""

from __future__ import annotations

import pathlib
from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .result import RunResult  # noqa: E402

_MAX_POINTS = 40000  # plotted samples per curve; beyond that, decimate (figures, not data)


def _thin(*arrays: np.ndarray) -> list[np.ndarray]:
    n = len(arrays[0])
    step = max(1, n // _MAX_POINTS)
    return [a[::step] for a in arrays]


def _shade_unstable(ax, t: np.ndarray, sigma: np.ndarray, label: str | None = "frozen-time unstable",
                    color: str = "red") -> None:
    # growth rates within LAPACK noise of zero (undamped neutral modes) are not shaded
    unstable = sigma > 1e-9 * max(1.0, float(np.max(np.abs(sigma))))
    if np.any(unstable):
        ax.fill_between(t, 0, 1, where=unstable, transform=ax.get_xaxis_transform(), color=color, alpha=0.12,
                        step="mid", label=label)


def plot_response(run: RunResult, path: pathlib.Path) -> None:
    """Every DOF against time, the envelope on a log axis, and the phase portrait y against x."""
    tr = run.trajectory
    n = len(tr.dof_names)
    extra_keys = [k for k in tr.extra]
    fig = plt.figure(figsize=(12, 2.4 * (n + 1 + len(extra_keys)) * 0.75 + 1.5))
    rows = n + 1 + len(extra_keys)
    gs = fig.add_gridspec(rows, 3)
    t = tr.t_s
    ax0 = None
    for i, d in enumerate(tr.dof_names):
        ax = fig.add_subplot(gs[i, :2], sharex=ax0)
        ax0 = ax0 or ax
        tt, qq = _thin(t, tr.q[:, i])
        ax.plot(tt, qq, lw=0.6)
        ax.set_ylabel(f"{d} [m]")
        ax.axhline(0, color="k", lw=0.4)
        if tr.diverged:
            ax.axvline(tr.divergence_time_s, color="r", ls="--", lw=0.8)
    ax = fig.add_subplot(gs[n, :2], sharex=ax0)
    tt, aa = _thin(t, run.amplitude_ratio)
    ax.semilogy(tt, aa, lw=0.6, label="||z|| / ||z(0)||")
    env = run.envelope
    if env.peak_t_s.size:
        ax.semilogy(env.peak_t_s, env.peak_amplitude / env.amplitude0, "k.", ms=1.5,
                    label=f"peaks of |{run.envelope_dof}| / ||z(0)||")
    if tr.diverged:
        ax.axhline(tr.divergence_factor, color="r", ls=":", lw=0.8, label=f"divergence {tr.divergence_factor:g}x")
    ax.set_ylabel("amplitude ratio [-]")
    ax.legend(fontsize=7, loc="upper left")
    for j, key in enumerate(extra_keys):
        axe = fig.add_subplot(gs[n + 1 + j, :2], sharex=ax0)
        tt, ee = _thin(t, tr.extra[key])
        axe.plot(tt, ee, lw=0.6, color="C2")
        unit = "deg" if key.endswith("_deg") else ("N/m" if "N_per_m" in key else "SI")
        axe.set_ylabel(f"{key} [{unit}]")
    fig.axes[-1].set_xlabel("t [s]")
    axp = fig.add_subplot(gs[:, 2])
    if "x" in tr.dof_names and "y" in tr.dof_names:
        ix, iy = tr.dof_names.index("x"), tr.dof_names.index("y")
    else:
        ix, iy = 0, min(1, n - 1)
    xx, yy = _thin(tr.q[:, ix], tr.q[:, iy])
    axp.plot(xx, yy, lw=0.4)
    axp.set_xlabel(f"{tr.dof_names[ix]} [m]")
    axp.set_ylabel(f"{tr.dof_names[iy]} [m]")
    axp.set_title("phase portrait")
    axp.set_aspect("equal", adjustable="datalim")
    fig.suptitle(f"{run.scenario} / {run.design}: {run.headline()}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_comparison(runs: Sequence[RunResult], path: pathlib.Path) -> None:
    """Designs on the same axes: amplitude ratio (log) and the frozen-time spectral abscissa."""
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    for k, r in enumerate(runs):
        tt, aa = _thin(r.trajectory.t_s, r.amplitude_ratio)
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
    ax1.legend(fontsize=8)
    ax2.axhline(0, color="k", lw=0.8, label="sigma = 0")
    ax2.set_ylabel("frozen-time spectral abscissa [1/s]")
    ax2.set_xlabel("t [s]")
    ax2.legend(fontsize=8)
    ax1.set_title(f"scenario {runs[0].scenario}: designs compared")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
