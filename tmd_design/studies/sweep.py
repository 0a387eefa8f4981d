"""One-parameter sweep: root locus, unstable intervals, exact critical values, coalescence."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..parameters import ParameterSpace
from ..stability import SQRT_EPS, eigenvalues, sorted_eigenvalues, spectral_abscissa, upper_sorted
from .closed_form import closed_form_boundaries
from .critical import coalescence, critical_values


@dataclass(frozen=True)
class Curve:
    """Root locus of one configuration along the sweep: eigenvalues (Im >= 0, sorted by Im) and the
    spectral abscissa at every grid point, critical values, coalescence and the closed form."""

    label: str
    overrides: Mapping[str, float]
    eigenvalues: np.ndarray = field(repr=False)  # (N, n_dof), Im >= 0, sorted by Im
    spectral_abscissa: np.ndarray = field(repr=False)
    critical_values: tuple[float, ...]
    unstable_intervals: tuple[tuple[float, float], ...]
    coalescence: Mapping[str, object]
    closed_form: Mapping[str, object] | None
    tolerance: float
    # the frequency [Hz] of the least stable eigenvalue at each critical value (the mode that turns)
    critical_frequencies_hz: tuple[float, ...] = ()

    @property
    def least_stable(self) -> np.ndarray:
        """The eigenvalue with the largest real part at every grid point (its Im >= 0)."""
        k = np.argmax(self.eigenvalues.real, axis=1)
        return self.eigenvalues[np.arange(len(k)), k]


@dataclass(frozen=True)
class SweepResult:
    """A one-parameter sweep: the main configuration and its overlays on one grid."""

    kind: ClassVar[str] = "sweep"
    name: str
    parameter: str
    grid: np.ndarray = field(repr=False)
    main: Curve
    overlays: tuple[Curve, ...] = ()
    description: str = ""
    quoted_critical_values: tuple[float, ...] | None = None
    quoted_source: str = ""

    def quoted_comparison(self) -> list[dict]:
        """Each value a source quotes beside the nearest exact critical value."""
        if not self.quoted_critical_values:
            return []
        out = []
        for v in self.quoted_critical_values:
            exact = min(self.main.critical_values, key=lambda c: abs(c - v), default=float("nan"))
            out.append({"quoted": v, "exact": exact, "relative_difference": (v - exact) / exact if exact else float("nan"),
                        "source": self.quoted_source})
        return out

    @property
    def critical_values(self) -> tuple[float, ...]:
        return self.main.critical_values

    @property
    def unstable_intervals(self) -> tuple[tuple[float, float], ...]:
        return self.main.unstable_intervals

    @property
    def curves(self) -> tuple[Curve, ...]:
        return (self.main,) + self.overlays

    def rows(self) -> list[dict]:
        """One row per grid point, curve and mode: the root locus as a table (SI; frequencies in Hz)."""
        out = []
        for c in self.curves:
            for i, r in enumerate(self.grid):
                for k, lam in enumerate(c.eigenvalues[i]):
                    out.append({"curve": c.label or "main", self.parameter: float(r), "mode": k + 1,
                                "growth_rate_per_s": float(lam.real), "omega_rad_per_s": float(lam.imag),
                                "frequency_hz": float(abs(lam.imag) / (2 * np.pi)),
                                "spectral_abscissa_per_s": float(c.spectral_abscissa[i])})
        return out

    def to_dataframe(self):
        """:meth:`rows` as a pandas DataFrame (pandas optional)."""
        from ..tabular import to_dataframe

        return to_dataframe(self.rows())

    def plot(self, axes=None):
        """The root locus (imaginary and real parts) on two given axes or a new figure; returns the figure."""
        from ..report.render.sweep import draw_root_locus

        return draw_root_locus(self, axes)


def _curve(space: ParameterSpace, parameter: str, grid: np.ndarray, overrides: Mapping[str, float], label: str) -> Curve:
    A = space.state_matrices({parameter: grid}, overrides)
    lam = eigenvalues(A)
    ev = upper_sorted(lam)
    sigma = lam.real.max(axis=-1)
    radius = float(np.abs(lam).max())
    tol = 10.0 * SQRT_EPS * radius

    def sa(x: float) -> float:
        return float(spectral_abscissa(space.state_matrices({parameter: [x]}, overrides)[0]))

    def gap(x: float) -> float:
        e = sorted_eigenvalues(space.state_matrices({parameter: [x]}, overrides))[0]
        return float(np.min(np.diff(e.imag))) if e.shape[0] > 1 else np.inf

    def frequency_hz(x: float) -> float:
        e = sorted_eigenvalues(space.state_matrices({parameter: [x]}, overrides))[0]
        return float(abs(e[np.argmax(e.real)].imag) / (2 * np.pi))

    crit, intervals = critical_values(grid, sigma, sa, tol)
    gaps = np.min(np.diff(ev.imag, axis=1), axis=1) if ev.shape[1] > 1 else np.full(len(grid), np.inf)
    co = coalescence(grid, gaps, gap, gap_tol=1e3 * SQRT_EPS * float(radius)) if ev.shape[1] > 1 else {
        "merge": [], "split": [], "merged_at_start": False, "closest_approach_at": float("nan"), "closest_gap_rad_per_s": float("inf"),
        "gap_tolerance_rad_per_s": float("nan")}
    cf = closed_form_boundaries(space, parameter, float(grid[0]), float(grid[-1]), overrides)
    return Curve(label, dict(overrides), ev, sigma, tuple(crit), tuple(tuple(i) for i in intervals), co, cf, tol,
                 tuple(frequency_hz(x) for x in crit))


def run_sweep(space: ParameterSpace, spec) -> SweepResult:
    """Evaluate a :class:`~tmd_design.spec.studies.SweepSpec` on ``space``."""
    space.check(spec.parameter)
    grid = np.linspace(spec.range[0], spec.range[1], spec.points)
    main = _curve(space, spec.parameter, grid, spec.set, spec.label or "as specified")
    overlays = tuple(
        _curve(space, spec.parameter, grid, {**spec.set, **ov.set}, ov.label) for ov in spec.overlays
    )
    quoted = tuple(spec.quoted_critical_values) if spec.quoted_critical_values else None
    return SweepResult(spec.name, spec.parameter, grid, main, overlays, spec.description, quoted, spec.quoted_source)
