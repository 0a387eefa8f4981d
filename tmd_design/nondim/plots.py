"""Figures of the nondimensional study (matplotlib, Agg)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import TwoSlopeNorm  # noqa: E402

from .result import CollapseCheck, DesignMap, PiMap  # noqa: E402


def _norm(z: np.ndarray) -> TwoSlopeNorm:
    lo, hi = float(np.nanmin(z)), float(np.nanmax(z))
    eps = 1e-12
    return TwoSlopeNorm(vmin=min(lo, -eps), vcenter=0.0, vmax=max(hi, eps))


def plot_pi_map(pm: PiMap, path: Path) -> None:
    """Growth rate sigma/w0 of the damped host over (Pi1, Pi2), boundaries, marked points."""
    fig, ax = plt.subplots(figsize=(7, 5))
    z = pm.growth_rate_damped
    cs = ax.pcolormesh(pm.pi1, pm.pi2, z, cmap="RdBu_r", norm=_norm(z), shading="auto")
    fig.colorbar(cs, ax=ax, label="growth rate sigma / w0 (damped host) [-]")
    ax.contour(pm.pi1, pm.pi2, z, levels=[0.0], colors="k", linewidths=0.8, linestyles=":")
    ax.plot(pm.flutter_pi1_closed_form, pm.boundary_pi2, "k-", lw=1.5, label="sigma = 0, undamped (closed form)")
    ax.plot(pm.onset_pi1_undamped_numeric, pm.boundary_pi2, "wo", ms=3, mec="k", label="undamped (brentq)")
    ax.plot(pm.onset_pi1_damped_numeric, pm.boundary_pi2, "g--", lw=1.2, label="sigma = 0, damped host")
    if pm.onset_pi1_tmd_numeric is not None:
        ax.plot(pm.onset_pi1_tmd_numeric, pm.boundary_pi2, "m-.", lw=1.2, label="sigma = 0, with TMD(s)")
    for m in pm.marks:
        ax.plot([m.x], [m.y], "k*", ms=12)
        ax.annotate(m.label, (m.x, m.y), textcoords="offset points", xytext=(6, 6))
    ax.set_xlim(pm.pi1[0], pm.pi1[-1])
    ax.set_ylim(pm.pi2[0], pm.pi2[-1])
    ax.set_xlabel("Pi1 = mu KN [-]")
    ax.set_ylabel("Pi2 = w1/w2 [-]")
    ax.set_title(f"Pi1-Pi2 map ({pm.family}; Pi3 = {pm.pi3:.3g}, K22* = {pm.K22:.3g} held)")
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_design_map(dm: DesignMap, path: Path) -> None:
    fig, ax = plt.subplots(figsize=(7, 5))
    z = dm.growth_rate
    cs = ax.pcolormesh(dm.mass_ratio, dm.damping_ratio, z, cmap="RdBu_r", norm=_norm(z), shading="auto")
    fig.colorbar(cs, ax=ax, label="growth rate sigma / w0 [-]")
    if np.nanmin(z) < 0 < np.nanmax(z):
        ax.contour(dm.mass_ratio, dm.damping_ratio, z, levels=[0.0], colors="k", linewidths=1.5)
    ax.plot([dm.best_mass_ratio], [dm.best_damping_ratio], "k+", ms=12, label="grid minimum")
    for m in dm.marks:
        ax.plot([m.x], [m.y], "k*", ms=12)
        ax.annotate(m.label, (m.x, m.y), textcoords="offset points", xytext=(6, 6))
    ax.set_xlabel("mass ratio m_R [-]")
    ax.set_ylabel("TMD damping ratio zeta [-]")
    ax.set_title(f"TMD design map, gamma = {dm.tuning_ratio:.4g} (w_t/w0), black: sigma = 0")
    ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_collapse(col: CollapseCheck, path: Path) -> None:
    """Growth rate of the sampled brakes: seed's two groups held vs the complete set held."""
    fig, axes = plt.subplots(1, len(col.cases), figsize=(5 * len(col.cases), 4), squeeze=False)
    for ax, c in zip(axes[0], col.cases):
        idx = np.arange(len(c.two_groups))
        ax.plot(idx, c.two_groups[:, 1], "o", ms=3, label="(Pi1, Pi2) held")
        ax.plot(idx, c.canonical[:, 1], "x", ms=3, label="complete set held")
        ax.axhline(c.base_growth_rate_w2, color="k", lw=0.8, label="problem")
        ax.axhline(0.0, color="r", lw=0.8, ls="--", label="sigma = 0")
        ax.set_xlabel("sample")
        ax.set_ylabel("growth rate sigma / w2 [-]")
        ax.set_title(c.label)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
