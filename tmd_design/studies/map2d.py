"""Two-parameter stability map: spectral abscissa on a grid with the sigma = 0 contour."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..parameters import ParameterSpace
from ..progress import RunOptions, progress
from ..stability import abscissa_and_tolerance, first_extreme

CHUNK = 20000


@dataclass(frozen=True)
class MapResult:
    """Spectral abscissa on a (y, x) grid of two parameters."""

    kind: ClassVar[str] = "map"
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

    def rows(self) -> list[dict]:
        """One row per grid point: the two parameters and the spectral abscissa [1/s]."""
        return [{self.x_parameter: float(x), self.y_parameter: float(y), "spectral_abscissa_per_s": float(self.spectral_abscissa[i, j])}
                for i, y in enumerate(self.y) for j, x in enumerate(self.x)]

    def to_dataframe(self):
        """:meth:`rows` as a pandas DataFrame (pandas optional)."""
        from ..tabular import to_dataframe

        return to_dataframe(self.rows())

    @property
    def stable_fraction(self) -> float:
        """Fraction of grid points with spectral abscissa <= the numerical-zero tolerance."""
        return float(np.mean(self.spectral_abscissa <= self.tolerance))

    def plot(self, ax=None):
        """The heat map with the sigma = 0 contour on a given axis or a new figure; returns the figure."""
        from ..report.render.map2d import draw_map

        return draw_map(self, ax)

    def extreme(self, which: str) -> tuple[float, float, float]:
        """(growth rate [1/s], x, y) of the ``"min"`` or ``"max"`` spectral abscissa of the grid; of
        points within the numerical-zero ``tolerance`` of it, the first in grid order."""
        S = self.spectral_abscissa
        k = np.unravel_index(first_extreme(S, self.tolerance, which), S.shape)
        return float(S[k]), float(self.x[k[1]]), float(self.y[k[0]])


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
