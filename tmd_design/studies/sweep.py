"""One-parameter sweep: root locus, unstable intervals, exact critical values, coalescence."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..parameters import ParameterSpace
from ..plotting import figure, mark_zero, pretty, save
from ..stability import SQRT_EPS, eigenvalues, sorted_eigenvalues, spectral_abscissa, upper_sorted
from .closed_form import closed_form_boundaries
from .critical import coalescence, critical_values


@dataclass(frozen=True)
class Curve:
    """Root locus of one configuration along the sweep."""

    label: str
    overrides: Mapping[str, float]
    eigenvalues: np.ndarray = field(repr=False)  # (N, n_dof), Im >= 0, sorted by Im
    spectral_abscissa: np.ndarray = field(repr=False)
    critical_values: tuple[float, ...]
    unstable_intervals: tuple[tuple[float, float], ...]
    coalescence: Mapping[str, object]
    closed_form: Mapping[str, object] | None
    tolerance: float


@dataclass(frozen=True)
class SweepResult:
    name: str
    parameter: str
    grid: np.ndarray = field(repr=False)
    main: Curve
    overlays: tuple[Curve, ...] = ()
    description: str = ""
    seed_critical_values: tuple[float, ...] | None = None
    seed_source: str = ""

    def seed_comparison(self) -> list[dict]:
        """Each value the seed quotes beside the nearest exact critical value."""
        if not self.seed_critical_values:
            return []
        out = []
        for v in self.seed_critical_values:
            exact = min(self.main.critical_values, key=lambda c: abs(c - v), default=float("nan"))
            out.append({"seed": v, "exact": exact, "relative_difference": (v - exact) / exact if exact else float("nan"),
                        "source": self.seed_source})
        return out

    @property
    def critical_values(self) -> tuple[float, ...]:
        return self.main.critical_values

    @property
    def unstable_intervals(self) -> tuple[tuple[float, float], ...]:
        return self.main.unstable_intervals

    def to_summary(self) -> dict:
        def curve(c: Curve) -> dict:
            k = int(np.argmax(c.spectral_abscissa))
            return {
                "label": c.label,
                "set": dict(c.overrides),
                "critical_values": list(c.critical_values),
                "unstable_intervals": [list(i) for i in c.unstable_intervals],
                "closed_form": None if c.closed_form is None else dict(c.closed_form),
                "coalescence": dict(c.coalescence),
                "max_growth_rate": float(c.spectral_abscissa[k]),
                "max_growth_rate_at": float(self.grid[k]),
                "neutral_tolerance": c.tolerance,
            }

        out = {
            "name": self.name,
            "kind": "sweep",
            "parameter": self.parameter,
            "range": [float(self.grid[0]), float(self.grid[-1])],
            "points": int(len(self.grid)),
            "critical_values": list(self.main.critical_values),
            "unstable_intervals": [list(i) for i in self.main.unstable_intervals],
        }
        out.update({k: v for k, v in curve(self.main).items() if k not in out})
        out["overlays"] = [curve(c) for c in self.overlays]
        out["seed_comparison"] = self.seed_comparison()
        return out

    def plot(self, path: Path) -> Path:
        """Imaginary and real parts of the eigenvalues against the parameter, as the seed plots them."""
        fig, (ax_im, ax_re) = figure(2, 1, size=(6.4, 5.6), sharex=True)
        styles = [dict(color="tab:blue", lw=1.6)] + [dict(color=c, lw=1.0, ls=":") for c in ("0.5", "tab:orange", "tab:green")]
        for c, st in zip((self.main,) + self.overlays, styles):
            # Branches ordered by value, not tracked: a coalesced pair (+sigma, -sigma) has equal
            # imaginary parts, so tracking by Im would zig-zag between its members.
            ims = np.sort(c.eigenvalues.imag, axis=1)
            res = np.sort(c.eigenvalues.real, axis=1)
            for j in range(c.eigenvalues.shape[1]):
                lab = c.label if j == 0 else None
                ax_im.plot(self.grid, ims[:, j], label=lab, **st)
                ax_re.plot(self.grid, res[:, j], label=lab, **st)
            for x in c.critical_values:
                ax_re.axvline(x, color=st["color"], lw=0.7, ls="--")
        ax_im.set_ylabel("Im λ [rad/s]")
        ax_re.set_ylabel("Re λ = growth rate σ [1/s]")
        ax_re.set_xlabel(pretty(self.parameter))
        mark_zero(ax_re)
        ax_im.legend(loc="best")
        ax_im.set_title(f"Root locus: {self.name}")
        return save(fig, path)

    def report_markdown(self, fig_dir: Path, rel: str) -> str:
        fig = self.plot(fig_dir / f"{self.name}_root_locus.png")
        lines = [f"### Sweep `{self.name}`: {self.parameter} over [{self.grid[0]:g}, {self.grid[-1]:g}] ({len(self.grid)} points)", ""]
        if self.description:
            lines += [self.description, ""]
        lines += ["| configuration | critical values | unstable intervals | closed form | max growth rate [1/s] (at) |",
                  "|---|---|---|---|---|"]
        for c in (self.main,) + self.overlays:
            cf = "n/a" if c.closed_form is None else ", ".join(f"{v:.10g}" for v in c.closed_form["critical_values"]) or "none"
            k = int(np.argmax(c.spectral_abscissa))
            lines.append(
                f"| {c.label} | {', '.join(f'{v:.10g}' for v in c.critical_values) or 'none'} | "
                f"{', '.join(f'[{a:.6g}, {b:.6g}]' for a, b in c.unstable_intervals) or 'none'} | {cf} | "
                f"{c.spectral_abscissa[k]:.4g} ({self.grid[k]:.4g}) |"
            )
        methods = {c.closed_form["method"] for c in (self.main,) + self.overlays if c.closed_form}
        if methods:
            lines += ["", "Closed forms: " + "; ".join(sorted(methods)) + "."]
        co = self.main.coalescence
        if co["merge"] or co["split"]:
            lines += ["", f"Frequencies merge at {', '.join(f'{x:.8g}' for x in co['merge']) or '-'} and split at "
                          f"{', '.join(f'{x:.8g}' for x in co['split']) or '-'} ({self.parameter})."]
        else:
            lines += ["", f"Frequencies do not merge; closest approach {co['closest_gap_rad_per_s']:.4g} rad/s at "
                          f"{self.parameter} = {co['closest_approach_at']:.6g}."]
        for c in self.seed_comparison():
            lines += ["", f"Seed's quoted value {c['seed']:g} ({c['source'] or 'seed'}) against the exact "
                          f"{c['exact']:.10g}: relative difference {100 * c['relative_difference']:+.3g} %."]
        lines += ["", f"![root locus {self.name}]({rel}/{fig.name})", ""]
        return "\n".join(lines)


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

    crit, intervals = critical_values(grid, sigma, sa, tol)
    gaps = np.min(np.diff(ev.imag, axis=1), axis=1) if ev.shape[1] > 1 else np.full(len(grid), np.inf)
    co = coalescence(grid, gaps, gap, gap_tol=1e3 * SQRT_EPS * float(radius)) if ev.shape[1] > 1 else {
        "merge": [], "split": [], "merged_at_start": False, "closest_approach_at": float("nan"), "closest_gap_rad_per_s": float("inf")}
    cf = closed_form_boundaries(space, parameter, float(grid[0]), float(grid[-1]), overrides)
    return Curve(label, dict(overrides), ev, sigma, tuple(crit), tuple(tuple(i) for i in intervals), co, cf, tol)


def run_sweep(space: ParameterSpace, spec) -> SweepResult:
    """Evaluate a :class:`~tmd_design.spec.studies.SweepSpec` on ``space``."""
    space.check(spec.parameter)
    grid = np.linspace(spec.range[0], spec.range[1], spec.points)
    main = _curve(space, spec.parameter, grid, spec.set, spec.label or "as specified")
    overlays = tuple(
        _curve(space, spec.parameter, grid, {**spec.set, **ov.set}, ov.label) for ov in spec.overlays
    )
    seed = tuple(spec.seed_critical_values) if spec.seed_critical_values else None
    return SweepResult(spec.name, spec.parameter, grid, main, overlays, spec.description, seed, spec.seed_source)
