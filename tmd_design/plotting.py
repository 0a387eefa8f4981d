"""Shared figure style: one look for every figure of a report."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "figure.dpi": 110,
    "savefig.dpi": 110,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "font.size": 9,
    "legend.fontsize": 8,
    "figure.constrained_layout.use": True,
}


def figure(nrows: int = 1, ncols: int = 1, size: tuple[float, float] = (6.4, 3.6), **kw):
    with plt.rc_context(STYLE):
        return plt.subplots(nrows, ncols, figsize=size, **kw)


def save(fig, path: Path | str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with plt.rc_context(STYLE):
        fig.savefig(path)
    plt.close(fig)
    return path


def mark_zero(ax, label: str = "σ = 0") -> None:
    """The stability boundary sigma = 0 on a growth-rate axis."""
    ax.axhline(0.0, color="k", lw=0.8, ls="--", label=label)


def pretty(name: str) -> str:
    """Axis label with unit for a parameter name like ``kx_N_per_m``."""
    units = {"_N_per_m": " [N/m]", "_N_s_per_m": " [N s/m]", "_kg": " [kg]", "_deg": " [deg]", "_hz": " [Hz]"}
    for suffix, unit in units.items():
        if name.endswith(suffix):
            return name[: -len(suffix)] + unit
    if name in ("mu",):
        return "friction coefficient μ [-]"
    if name == "ky_drift":
        return "stiffness drift factor r = k_y / k_y,nominal [-]"
    return name + " [-]"
