"""Two-parameter stability map: spectral abscissa on a grid with the sigma = 0 contour."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from matplotlib.colors import TwoSlopeNorm

from ..parameters import ParameterSpace
from ..plotting import figure, pretty, save
from ..progress import RunOptions, progress
from ..stability import abscissa_and_tolerance

CHUNK = 20000


@dataclass(frozen=True)
class MapResult:
    name: str
    x_parameter: str
    y_parameter: str
    x: np.ndarray = field(repr=False)
    y: np.ndarray = field(repr=False)
    spectral_abscissa: np.ndarray = field(repr=False)  # shape (len(y), len(x))
    overrides: Mapping[str, float]
    tolerance: float = 0.0  # growth rates with |sigma| below this are numerically zero
    description: str = ""
    markers: tuple[tuple[str, float, float], ...] = ()

    @property
    def stable_fraction(self) -> float:
        """Fraction of grid points with spectral abscissa <= the numerical-zero tolerance."""
        return float(np.mean(self.spectral_abscissa <= self.tolerance))

    def to_summary(self) -> dict:
        k = np.unravel_index(np.argmin(self.spectral_abscissa), self.spectral_abscissa.shape)
        K = np.unravel_index(np.argmax(self.spectral_abscissa), self.spectral_abscissa.shape)
        return {
            "name": self.name,
            "kind": "map",
            "parameter": [self.x_parameter, self.y_parameter],
            "x_range": [float(self.x[0]), float(self.x[-1]), int(len(self.x))],
            "y_range": [float(self.y[0]), float(self.y[-1]), int(len(self.y))],
            "set": dict(self.overrides),
            "stable_fraction": self.stable_fraction,
            "min_growth_rate": float(self.spectral_abscissa[k]),
            "min_growth_rate_at": [float(self.x[k[1]]), float(self.y[k[0]])],
            "max_growth_rate": float(self.spectral_abscissa[K]),
            "max_growth_rate_at": [float(self.x[K[1]]), float(self.y[K[0]])],
            "critical_values": [],
            "unstable_intervals": [],
        }

    def plot(self, path: Path) -> Path:
        fig, ax = figure(size=(6.4, 4.6))
        # Numerically-zero growth rates (neutral undamped points) are drawn as exactly zero so the
        # boundary contour does not trace LAPACK noise.
        S = np.where(np.abs(self.spectral_abscissa) <= self.tolerance, 0.0, self.spectral_abscissa)
        lim = float(np.max(np.abs(S))) or 1.0
        lo, hi = float(S.min()), float(S.max())
        norm = TwoSlopeNorm(vmin=min(lo, -1e-12 * lim), vcenter=0.0, vmax=max(hi, 1e-12 * lim))
        mesh = ax.pcolormesh(self.x, self.y, S, cmap="RdBu_r", norm=norm, shading="auto")
        fig.colorbar(mesh, ax=ax, label="spectral abscissa max Re λ [1/s]")
        level = self.tolerance if np.any(S == 0.0) else 0.0
        crosses = bool(np.any(S <= level) and np.any(S > level))
        if crosses:
            ax.contour(self.x, self.y, S, levels=[level], colors="w", linewidths=1.8)
            ax.plot([], [], color="w", lw=1.8, label="σ = 0")
        for label, mx, my in self.markers:
            ax.plot(mx, my, marker="*", ms=11, mec="k", mfc="gold", ls="none", label=label)
        ax.set_xlabel(pretty(self.x_parameter))
        ax.set_ylabel(pretty(self.y_parameter))
        ax.set_title(f"Stability map: {self.name}")
        if self.markers or crosses:
            ax.legend(loc="upper right", facecolor="0.85")
        return save(fig, path)

    def report_markdown(self, fig_dir: Path, rel: str) -> str:
        fig = self.plot(fig_dir / f"{self.name}_map.png")
        s = self.to_summary()
        lines = [
            f"### Map `{self.name}`: {self.x_parameter} x {self.y_parameter} ({len(self.x)} x {len(self.y)} points)",
            "",
            self.description,
            "",
            f"Stable fraction of the grid: {100 * s['stable_fraction']:.1f} %. Largest decay (min spectral abscissa) "
            f"{s['min_growth_rate']:.4g} 1/s at ({s['min_growth_rate_at'][0]:.4g}, {s['min_growth_rate_at'][1]:.4g}); "
            f"largest growth {s['max_growth_rate']:.4g} 1/s at ({s['max_growth_rate_at'][0]:.4g}, {s['max_growth_rate_at'][1]:.4g}).",
            "",
            f"![map {self.name}]({rel}/{fig.name})",
            "",
        ]
        return "\n".join(lines)


def spectral_abscissa_grid(space: ParameterSpace, xp: str, x: np.ndarray, yp: str, y: np.ndarray,
                           overrides: Mapping[str, float], options: RunOptions,
                           executor=None) -> tuple[np.ndarray, float]:
    """Spectral abscissa on the (y, x) grid, evaluated in batches, and its numerical-zero tolerance.

    With an ``executor`` (:mod:`tmd_design.executors`) the batches run there; the numbers are
    identical to the serial path.
    """
    X, Y = np.meshgrid(x, y)
    xs, ys = X.ravel(), Y.ravel()
    if executor is not None:
        from ..executors import spectral_abscissa_batch

        P = space.batch({xp: xs, yp: ys}, overrides)
        sigma, tol = spectral_abscissa_batch(space, P, executor, options=options, desc="map")
        return sigma.reshape(X.shape), float(np.max(tol))
    out = np.empty(xs.size)
    tol = 0.0
    starts = range(0, xs.size, CHUNK)
    for s in progress(starts, "map", options, total=len(starts)):
        cols = {xp: xs[s:s + CHUNK], yp: ys[s:s + CHUNK]}
        A = space.state_matrices(cols, overrides)
        sigma, tol_chunk = abscissa_and_tolerance(A)
        out[s:s + CHUNK] = sigma
        tol = max(tol, float(np.max(tol_chunk)))
    return out.reshape(X.shape), tol


def run_map(space: ParameterSpace, spec, options: RunOptions = RunOptions(), executor=None) -> MapResult:
    space.check(spec.x.parameter)
    space.check(spec.y.parameter)
    x = np.linspace(*spec.x.range, spec.x.points)
    y = np.linspace(*spec.y.range, spec.y.points)
    S, tol = spectral_abscissa_grid(space, spec.x.parameter, x, spec.y.parameter, y, spec.set, options, executor)
    return MapResult(spec.name, spec.x.parameter, spec.y.parameter, x, y, S, dict(spec.set), tol, spec.description)
