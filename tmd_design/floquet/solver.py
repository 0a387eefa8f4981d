"""Floquet analysis of a periodically drifting parameter, with CasADi (CVODES) integrators.

For p(t) = r(t) * p_nominal (``kind="factor"``, the drift convention) or p(t) = r(t)
(``kind="absolute"``) with r(t) = r0 + a sin(2 pi f t), the linear system z' = A(t) z has period
T = 1/f. The monodromy matrix Phi(T) (Phi' = A Phi, Phi(0) = I) has the Floquet multipliers rho as
eigenvalues; the Floquet exponent max log|rho| / T [1/s] is the mean growth rate of the worst
solution, the time-periodic counterpart of the spectral abscissa. The frozen-time predictions (the
spectral abscissa of A(t) at fixed t) are reported beside it: their maximum over the period and
their time average. Neither decides stability; the multipliers do.

Numerics: the period is integrated in normalised time s = f t in [0, 1], and the state scaled as
[q, q' / omega_ref] so that Phi has entries of comparable size (multipliers are invariant under
this similarity).
"""

from __future__ import annotations

import math
import pathlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

import casadi as ca
import numpy as np

from ..models import SymbolicModel
from ..progress import RunOptions, progress
from ..stability import abscissa_and_tolerance, time_scale

Kind = Literal["factor", "absolute"]
Method = Literal["adams", "bdf"]


@dataclass(frozen=True)
class FloquetResult:
    """Floquet multipliers and exponent of one periodic drift, with the frozen-time predictions."""

    parameter: str
    kind: str
    r0: float
    amplitude: float
    frequency_hz: float
    multipliers: np.ndarray
    exponent_per_s: float
    frozen_max_per_s: float
    frozen_mean_per_s: float
    frozen_unstable_fraction: float
    neutral_tolerance_per_s: float = 0.0

    @property
    def period_s(self) -> float:
        return 1.0 / self.frequency_hz

    @property
    def stable(self) -> bool:
        """Multipliers inside the unit circle up to the integration tolerance (neutral counts as stable)."""
        return bool(self.exponent_per_s <= self.neutral_tolerance_per_s)

    def to_summary(self) -> dict:
        return {
            "parameter": self.parameter,
            "kind": self.kind,
            "r0": float(self.r0),
            "amplitude": float(self.amplitude),
            "frequency_hz": float(self.frequency_hz),
            "period_s": float(self.period_s),
            "floquet_exponent_per_s": float(self.exponent_per_s),
            "multipliers_abs": [float(x) for x in np.sort(np.abs(self.multipliers))[::-1]],
            "frozen_max_growth_rate_per_s": float(self.frozen_max_per_s),
            "frozen_mean_growth_rate_per_s": float(self.frozen_mean_per_s),
            "frozen_unstable_fraction": float(self.frozen_unstable_fraction),
            "neutral_tolerance_per_s": float(self.neutral_tolerance_per_s),
            "stable": self.stable,
        }

    def report_markdown(self, fig_dir: pathlib.Path, rel: str) -> str:
        lab = _drift_label(self.parameter, self.kind, self.r0, self.amplitude, self.frequency_hz)
        return "\n".join(
            [
                f"**Floquet analysis**, {lab}:",
                "",
                "| quantity | value |",
                "|---|---|",
                f"| Floquet exponent max log abs(rho) / T | {self.exponent_per_s:.6g} 1/s |",
                f"| largest abs multiplier | {np.abs(self.multipliers).max():.6g} |",
                f"| frozen-time max spectral abscissa | {self.frozen_max_per_s:.6g} 1/s |",
                f"| frozen-time mean spectral abscissa | {self.frozen_mean_per_s:.6g} 1/s |",
                f"| fraction of the period frozen-unstable | {self.frozen_unstable_fraction:.3f} |",
                f"| verdict (multipliers) | {'stable' if self.stable else 'unstable'} |",
                "",
            ]
        )


def _drift_label(parameter: str, kind: str, r0: float, a: float, f: float) -> str:
    core = f"{r0:g} + {a:g} sin(2 pi {f:g} t)"
    return f"{parameter} = ({core}) x nominal" if kind == "factor" else f"{parameter}(t) = {core}"


@dataclass(frozen=True)
class FloquetSolver:
    """Monodromy integrator for one model and drifting parameter, reusable over (r0, a, f).

    Parameters
    ----------
    model
        Any :class:`SymbolicModel`.
    parameter
        The drifting parameter's name.
    kind
        ``"factor"`` or ``"absolute"``.
    values
        Fixed overrides of the other parameters.
    rtol
        CVODES relative tolerance (absolute tolerance ``rtol`` on the unit-scaled monodromy).
    method
        CVODES ``"adams"`` (default, for lightly damped oscillators) or ``"bdf"``.
    frozen_points
        Samples over one period for the frozen-time predictions.
    """

    model: SymbolicModel
    parameter: str
    kind: Kind = "factor"
    values: Mapping[str, float] = field(default_factory=dict)
    rtol: float = 1e-11
    method: Method = "adams"
    frozen_points: int = 256

    def __post_init__(self) -> None:
        self.model.index(self.parameter)
        if self.kind not in ("factor", "absolute"):
            raise ValueError(f"kind must be 'factor' or 'absolute', got {self.kind!r}")
        object.__setattr__(self, "values", dict(self.values))

    @cached_property
    def _base(self) -> np.ndarray:
        return self.model.parameter_vector(self.values)

    @cached_property
    def omega_ref(self) -> float:
        return time_scale(np.array(self.model.state_function(self._base)))

    def _p_of(self, r: ca.SX) -> ca.SX:
        i = self.model.index(self.parameter)
        entries = [float(x) for x in self._base]
        entries[i] = r * entries[i] if self.kind == "factor" else r
        return ca.vertcat(*entries)

    @cached_property
    def _integrator(self) -> ca.Function:
        n2 = 2 * self.model.n_dof
        w = self.omega_ref
        u = ca.SX.sym("u")
        # r0, a, f, and the segment [s0, s0 + h] of the period (in periods) that u in [0, 1] spans.
        prm = ca.SX.sym("prm", 5)
        s = prm[3] + prm[4] * u
        r = prm[0] + prm[1] * ca.sin(2 * ca.pi * s)
        A = ca.substitute(self.model.state_matrix_expr, self.model.p, self._p_of(r))
        S = np.diag(np.r_[np.ones(n2 // 2), np.full(n2 // 2, 1.0 / w)])
        As = ca.mtimes(ca.mtimes(ca.DM(S), A), ca.DM(np.linalg.inv(S)))
        Phi = ca.SX.sym("Phi", n2, n2)
        ode = ca.mtimes(As, Phi) * prm[4] / prm[2]
        dae = {"x": ca.vec(Phi), "t": u, "p": prm, "ode": ca.vec(ode)}
        opts = {
            "abstol": self.rtol,
            "reltol": self.rtol,
            "linear_multistep_method": self.method,
            "max_num_steps": 10**7,
        }
        return ca.integrator("monodromy", "cvodes", dae, 0.0, [1.0], opts)

    def neutral_tolerance(self, frequency_hz: float) -> float:
        """Exponents below this [1/s] are indistinguishable from 0 at the integration tolerance."""
        return 1e3 * self.rtol * frequency_hz

    def segments(self, r0: float, amplitude: float, frequency_hz: float) -> int:
        """Sub-intervals of the period, so that no segment grows or decays by more than e^2.

        Each segment starts from the identity, so its entries stay O(1) and the absolute tolerance
        never swamps a strongly decaying (or growing) monodromy matrix; the product of the
        segment matrices is then accurate in relative terms.
        """
        return _segments(self.frozen(r0, amplitude)[0], frequency_hz)

    def monodromy(self, r0: float, amplitude: float, frequency_hz: float, n_segments: int | None = None) -> np.ndarray:
        """Phi(T) in the scaled state [q, q'/omega_ref] (same eigenvalues as in SI); ``n_segments``
        as :meth:`segments` gives, when already known."""
        n2 = 2 * self.model.n_dof
        K = self.segments(r0, amplitude, frequency_hz) if n_segments is None else n_segments
        Phi = np.eye(n2)
        for k in range(K):
            res = self._integrator(x0=np.eye(n2).ravel(order="F"), p=[r0, amplitude, frequency_hz, k / K, 1.0 / K])
            Phi = np.array(res["xf"]).reshape(n2, n2, order="F") @ Phi
        return Phi

    def frozen(self, r0: float, amplitude: float) -> tuple[np.ndarray, np.ndarray]:
        """Frozen-time spectral abscissa [1/s] at ``frozen_points`` phases of one period, and the
        neutral tolerance below which each is numerically zero."""
        phase = np.arange(self.frozen_points) / self.frozen_points
        r = r0 + amplitude * np.sin(2 * np.pi * phase)
        i = self.model.index(self.parameter)
        P = np.tile(self._base, (r.size, 1))
        P[:, i] = r * self._base[i] if self.kind == "factor" else r
        return abscissa_and_tolerance(self.model.state_matrices(P))

    def solve(self, r0: float, amplitude: float, frequency_hz: float) -> FloquetResult:
        """Multipliers, exponent and frozen-time predictions for one (r0, a, f)."""
        if not frequency_hz > 0:
            raise ValueError(f"frequency_hz must be > 0, got {frequency_hz}")
        sig, tol = self.frozen(r0, amplitude)
        rho = np.linalg.eigvals(self.monodromy(r0, amplitude, frequency_hz, _segments(sig, frequency_hz)))
        exponent = _exponent(rho, frequency_hz)
        return FloquetResult(
            parameter=self.parameter,
            kind=self.kind,
            r0=float(r0),
            amplitude=float(amplitude),
            frequency_hz=float(frequency_hz),
            multipliers=rho,
            exponent_per_s=exponent,
            frozen_max_per_s=float(sig.max()),
            frozen_mean_per_s=float(sig.mean()),
            frozen_unstable_fraction=float(np.mean(sig > tol)),
            neutral_tolerance_per_s=self.neutral_tolerance(frequency_hz),
        )


def floquet(
    host: SymbolicModel,
    parameter: str,
    r0: float,
    amplitude: float,
    frequency_hz: float,
    kind: Kind = "factor",
    values: Mapping[str, float] | None = None,
    rtol: float = 1e-11,
    method: Method = "adams",
) -> FloquetResult:
    """Floquet multipliers and exponent of ``parameter`` drifting as r0 + a sin(2 pi f t).

    Parameters
    ----------
    host
        The model (with or without TMDs).
    parameter
        Name of the drifting parameter, e.g. ``"ky_N_per_m"``.
    r0, amplitude, frequency_hz
        Mean, amplitude and frequency [Hz] of r(t); a factor on the nominal value for
        ``kind="factor"``, SI values for ``kind="absolute"``.
    values
        Fixed overrides of other parameters (e.g. ``{"mu": 0.5}``).
    """
    solver = FloquetSolver(host, parameter, kind, dict(values or {}), rtol, method)
    return solver.solve(r0, amplitude, frequency_hz)


@dataclass(frozen=True)
class FloquetMap:
    """Floquet exponent and frozen-time predictions over an (amplitude, frequency) grid.

    Arrays have shape (n_frequency, n_amplitude).
    """

    parameter: str
    kind: str
    r0: float
    amplitudes: np.ndarray
    frequencies_hz: np.ndarray
    exponent_per_s: np.ndarray
    frozen_max_per_s: np.ndarray
    frozen_mean_per_s: np.ndarray
    label: str = ""
    neutral_tolerance_per_s: np.ndarray | None = None

    @property
    def unstable(self) -> np.ndarray:
        tol = 0.0 if self.neutral_tolerance_per_s is None else self.neutral_tolerance_per_s
        return self.exponent_per_s > tol

    def to_summary(self) -> dict:
        unstable = self.unstable
        disagree_mean = unstable != (self.frozen_mean_per_s > 0)
        disagree_max = unstable != (self.frozen_max_per_s > 0)
        return {
            "parameter": self.parameter,
            "kind": self.kind,
            "r0": float(self.r0),
            "amplitudes": [float(x) for x in self.amplitudes],
            "frequencies_hz": [float(x) for x in self.frequencies_hz],
            "floquet_exponent_per_s": self.exponent_per_s.tolist(),
            "frozen_max_growth_rate_per_s": self.frozen_max_per_s.tolist(),
            "frozen_mean_growth_rate_per_s": self.frozen_mean_per_s.tolist(),
            "unstable_fraction_of_grid": float(unstable.mean()),
            "frozen_mean_misclassified_fraction": float(disagree_mean.mean()),
            "frozen_max_misclassified_fraction": float(disagree_max.mean()),
            "max_floquet_exponent_per_s": float(self.exponent_per_s.max()),
        }

    def plot(self, path: pathlib.Path) -> None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 4.8))
        a, f = self.amplitudes, self.frequencies_hz
        lim = float(np.nanmax(np.abs(self.exponent_per_s))) or 1.0
        mesh = ax.pcolormesh(a, f, self.exponent_per_s, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto")
        fig.colorbar(mesh, ax=ax, label="Floquet exponent max log|rho| / T [1/s]")
        if len(a) > 1 and len(f) > 1:
            for grid, style, lab in (
                (self.exponent_per_s, "k-", "Floquet exponent = 0"),
                (self.frozen_mean_per_s, "g--", "frozen mean sigma = 0"),
                (self.frozen_max_per_s, "m:", "frozen max sigma = 0"),
            ):
                if np.nanmin(grid) < 0 < np.nanmax(grid):
                    ls = {"-": "solid", "--": "dashed", ":": "dotted"}[style[1:]]
                    ax.contour(a, f, grid, levels=[0.0], colors=style[0], linestyles=ls)
                    ax.plot([], [], style, label=lab)  # legend proxy for the contour
        ax.set_xlabel("drift amplitude a" + (" [-]" if self.kind == "factor" else " [SI]"))
        ax.set_ylabel("drift frequency f [Hz]")
        ax.set_title(self.label or f"Floquet stability map, {self.parameter}")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper right", fontsize=8)
        fig.tight_layout()
        fig.savefig(path, dpi=120)
        plt.close(fig)

    def report_markdown(self, fig_dir: pathlib.Path, rel: str, stem: str | None = None) -> str:
        fig_dir.mkdir(parents=True, exist_ok=True)
        name = f"floquet_map_{stem or self.parameter}.png"
        self.plot(fig_dir / name)
        s = self.to_summary()
        return "\n".join(
            [
                f"**Floquet stability map** ({self.label or self.parameter}; r0 = {self.r0:g}):",
                "",
                f"![Floquet map]({rel}/{name})",
                "",
                f"- unstable (Floquet exponent > 0) on {100 * s['unstable_fraction_of_grid']:.1f} % of the grid; "
                f"max exponent {s['max_floquet_exponent_per_s']:.4g} 1/s",
                f"- frozen-time mean abscissa misclassifies {100 * s['frozen_mean_misclassified_fraction']:.1f} %, "
                f"frozen-time max {100 * s['frozen_max_misclassified_fraction']:.1f} % of the grid points",
                "",
            ]
        )


def _segments(frozen_abscissa: np.ndarray, frequency_hz: float) -> int:
    """Segments per period so that none grows or decays by more than e^2 (see ``segments``)."""
    rate = float(np.max(np.abs(frozen_abscissa)))
    return int(min(4096, max(1, np.ceil(rate / frequency_hz / 2.0))))


def _exponent(multipliers: np.ndarray, frequency_hz: float) -> float:
    """Floquet exponent [1/s]: max log |rho| per period times the frequency."""
    with np.errstate(divide="ignore"):
        return float(np.max(np.log(np.abs(multipliers)))) * frequency_hz


def floquet_map(
    host: SymbolicModel,
    parameter: str,
    r0: float,
    amplitudes: Sequence[float],
    frequencies_hz: Sequence[float],
    kind: Kind = "factor",
    values: Mapping[str, float] | None = None,
    options: RunOptions = RunOptions(),
    rtol: float = 1e-9,
    method: Method = "adams",
    label: str = "",
) -> FloquetMap:
    """Floquet exponent over an (amplitude, frequency) grid, beside the frozen-time predictions."""
    solver = FloquetSolver(host, parameter, kind, dict(values or {}), rtol, method)
    a = np.asarray(amplitudes, dtype=float)
    f = np.asarray(frequencies_hz, dtype=float)
    ex = np.full((f.size, a.size), math.nan)
    fmax = np.full_like(ex, math.nan)
    fmean = np.full_like(ex, math.nan)
    frozen = [solver.frozen(r0, ai) for ai in a]  # frozen predictions do not depend on f
    for j, (sig, tol) in enumerate(frozen):
        sig = np.where(np.abs(sig) <= tol, 0.0, sig)  # LAPACK noise on neutral modes is not growth
        fmax[:, j], fmean[:, j] = sig.max(), sig.mean()
    cells = [(i, j) for i in range(f.size) for j in range(a.size)]
    for i, j in progress(cells, "Floquet map", options, total=len(cells)):
        rho = np.linalg.eigvals(solver.monodromy(r0, a[j], f[i], _segments(frozen[j][0], f[i])))
        ex[i, j] = _exponent(rho, f[i])
    tol = np.array([solver.neutral_tolerance(fi) for fi in f])[:, None] * np.ones((1, a.size))
    return FloquetMap(parameter, kind, float(r0), a, f, ex, fmax, fmean, label, tol)


@dataclass(frozen=True)
class FloquetStudies:
    """The ``floquet`` studies of a problem: per study a point result and/or a map."""

    entries: tuple[tuple[str, str, FloquetResult | None, FloquetMap | None], ...]  # (name, design, point, map)

    def to_summary(self) -> list[dict]:
        return [
            {"name": n, "design": d, "point": None if p is None else p.to_summary(),
             "map": None if m is None else m.to_summary()}
            for n, d, p, m in self.entries
        ]

    def report_markdown(self, fig_dir: pathlib.Path, rel: str) -> str:
        parts = [
            "A periodic drift r(t) = r0 + a sin(2 pi f t) is decided by the Floquet multipliers of the "
            "monodromy matrix over one period (CasADi integrator), not by the frozen-time growth rate "
            "or by the fraction of the period spent frozen-unstable; both frozen-time predictions are "
            "shown beside the exact answer.",
            "",
        ]
        for n, d, p, m in self.entries:
            parts += [f"### Floquet `{n}` (design: {d})", ""]
            if p is not None:
                parts.append(p.report_markdown(fig_dir, rel))
            if m is not None:
                parts.append(m.report_markdown(fig_dir, rel, stem=n))
        return "\n".join(parts)
