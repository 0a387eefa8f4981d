"""Figures of the robust design (matplotlib, Agg): stability maps, drift curves, root locus."""

from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..stability import sorted_eigenvalues  # noqa: E402
from ..models import state_matrix  # noqa: E402
from .baselines import single_tmd_space  # noqa: E402
from .result import DesignResult  # noqa: E402
from .scenarios import scenario_product, tolerance_corners  # noqa: E402
from .verify import Evaluator, host_growth  # noqa: E402


def _drift_grid(result: DesignResult, n: int = 601):
    """A 1-D grid over the first uncertain axis (others at their mid-range)."""
    axes = list(result.axes)
    counts = [n] + [1] * (len(axes) - 1)
    return axes, counts


def drift_curve(result: DesignResult, x, space, corners, n: int = 601) -> tuple[np.ndarray, np.ndarray]:
    """Worst (over tolerance corners) growth rate against the first uncertain parameter."""
    axes, counts = _drift_grid(result, n)
    scen = scenario_product(result.host, axes, corners, counts=counts, sampling="uniform")
    g = Evaluator(result.host, space).growth(x, scen)[0].reshape(n, -1).max(axis=1)
    return scen.uncertain[:: corners.shape[0], 0], g


def plot_drift_curves(result: DesignResult, path: pathlib.Path, n: int = 601) -> None:
    """growth(r) of the optimum and of every baseline, worst over the tolerance corners."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    r, g = drift_curve(result, result.x, result.space, result.corners, n)
    ax.plot(r, g, "k-", lw=2.2, label=f"optimum ({result.objective})")
    for b in result.baselines:
        if b.x is None:
            axes, counts = _drift_grid(result, n)
            scen = scenario_product(result.host, axes, np.ones((1, 0)), counts=counts, sampling="uniform")
            ax.plot(scen.uncertain[:, 0], host_growth(result.host, scen), "--", label="no TMD")
            continue
        sp = b.space or result.space
        corners = result.corners if sp.n_tmd == result.space.n_tmd else tolerance_corners({}, sp.n_tmd)
        rb, gb = drift_curve(result, b.x, sp, corners, n)
        ax.plot(rb, gb, lw=1.1, label=b.name)
    ax.axhline(0.0, color="r", lw=0.8)
    ax.text(r[0], 0.0, " sigma = 0", color="r", va="bottom", fontsize=8)
    name = result.axes[0].parameter
    ax.set_xlabel("drift factor r (ky = r ky_nominal) [-]" if name == "ky_drift" else name)
    ax.set_ylabel("worst-case growth rate sigma [1/s]")
    ax.set_title("Worst case over tolerance corners against the drift")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def stability_map(result: DesignResult, tuning_ratio: float, n: int = 41) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Worst case over the optimisation drift samples (nominal corner) on a (mass, damping) grid."""
    sp = result.space
    mr = np.linspace(sp.tmds[0].mass_ratio[0], max(sp.tmds[0].mass_ratio[1], 1.2 * result.x[0]), n)
    zr = np.linspace(sp.tmds[0].damping_ratio[0], sp.tmds[0].damping_ratio[1], n)
    Mg, Zg = np.meshgrid(mr, zr, indexing="ij")
    X = np.stack([Mg.ravel(), np.full(Mg.size, tuning_ratio), Zg.ravel()], axis=1)
    one = single_tmd_space(sp, result.x[:3])
    scen = scenario_product(result.host, result.axes, np.ones((1, 3)))
    return mr, zr, Evaluator(result.host, one).worst(X, scen).reshape(n, n)


def plot_stability_map(result: DesignResult, path: pathlib.Path, n: int = 41) -> None:
    """Two panels: the optimum's tuning ratio and tuning ratio 1; sigma = 0 contour, designs marked."""
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.3), sharey=True)
    for ax, tr, title in ((axs[0], result.x[1], "optimal tuning"), (axs[1], 1.0, "tuning ratio 1")):
        mr, zr, W = stability_map(result, tr, n)
        lim = np.max(np.abs(W))
        pc = ax.pcolormesh(zr, mr, W, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto")
        cs = ax.contour(zr, mr, W, levels=[0.0], colors="w", linewidths=1.5)
        ax.clabel(cs, fmt={0.0: "sigma = 0"}, fontsize=7)
        ax.plot(result.x[2], result.x[0], "k*", ms=12, label="optimum")
        for b in result.baselines:
            if b.x is not None and abs(b.x[1] - tr) < 1e-9 * max(1.0, tr) + 1e-12:
                ax.plot(b.x[2], b.x[0], "o", mfc="none", ms=8, label=b.name)
            elif b.x is not None:
                ax.plot(b.x[2], b.x[0], "x", ms=6, label=f"{b.name} (tuning {b.x[1]:.3f})")
        ax.set_title(f"{title}: tuning ratio {tr:.4f}")
        ax.set_xlabel("TMD damping ratio [-]")
        fig.colorbar(pc, ax=ax, label="worst-case growth rate [1/s]")
    axs[0].set_ylabel("mass ratio [-]")
    axs[1].legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def plot_root_locus(result: DesignResult, path: pathlib.Path, n: int = 301) -> None:
    """Eigenvalues of the optimum (nominal corner) against the first uncertain parameter."""
    axes, counts = _drift_grid(result, n)
    scen = scenario_product(result.host, axes, np.ones((1, 3 * result.space.n_tmd)), counts=counts, sampling="uniform")
    ev = Evaluator(result.host, result.space)
    A = state_matrix(*[Z[0] for Z in ev.matrices(result.x, scen)])
    lam = sorted_eigenvalues(A)
    r = scen.uncertain[:, 0]
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    for k in range(lam.shape[1]):
        axs[0].plot(r, lam[:, k].imag / (2 * np.pi), lw=1.2)
        axs[1].plot(r, lam[:, k].real, lw=1.2)
    axs[1].axhline(0.0, color="r", lw=0.8)
    axs[1].text(r[0], 0.0, " sigma = 0", color="r", va="bottom", fontsize=8)
    xl = "drift factor r [-]" if axes[0].parameter == "ky_drift" else axes[0].parameter
    axs[0].set_xlabel(xl)
    axs[1].set_xlabel(xl)
    axs[0].set_ylabel("damped frequency Im(lambda)/(2 pi) [Hz]")
    axs[1].set_ylabel("growth rate Re(lambda) [1/s]")
    axs[0].set_title("Root locus of the optimum: frequencies")
    axs[1].set_title("growth rates")
    for a in axs:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
