"""Floquet analysis of a periodically drifting parameter, with CasADi (CVODES) integrators.

For p(t) = r(t) * p_nominal (``kind="factor"``, the drift convention) or p(t) = r(t)
(``kind="absolute"``; both through :class:`tmd_design.core.Drift`, so ``ky_drift`` names the
factor on the model's drift target) with r(t) = r0 + a sin(2 pi f t), the linear system z' = A(t) z has period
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
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property, partial
from typing import Literal

import casadi as ca
import numpy as np

from ..core import Drift
from ..core.drift import Kind
from ..forking import can_fork, cores, fork_map
from ..models import SymbolicModel
from ..progress import RunOptions, progress
from ..stability import abscissa_and_tolerance, time_scale
from .result import FloquetMap, FloquetResult

Method = Literal["adams", "bdf"]


@dataclass(frozen=True)
class FloquetSolver:
    """Monodromy integrator for one model and drifting parameter, reusable over (r0, a, f).

    Parameters
    ----------
    model
        Any :class:`SymbolicModel`.
    parameter
        The drifting parameter's name (``ky_drift``: the factor on the model's drift target).
    kind
        ``"factor"`` or ``"absolute"`` (resolved with the name by :meth:`tmd_design.core.Drift.resolve`).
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
        self.model.index(self.drift.parameter)  # fail early on an unknown parameter or kind
        object.__setattr__(self, "values", dict(self.values))

    @cached_property
    def drift(self) -> Drift:
        """The drifting SI parameter and how r(t) sets it."""
        return Drift.resolve(self.parameter, self.model.drift_target, self.kind)

    @cached_property
    def _base(self) -> np.ndarray:
        return self.model.parameter_vector(self.values)

    @cached_property
    def omega_ref(self) -> float:
        return time_scale(np.array(self.model.state_function(self._base)))

    def _p_of(self, r: ca.SX) -> ca.SX:
        i = self.model.index(self.drift.parameter)
        entries = [float(x) for x in self._base]
        entries[i] = self.drift.value(r, entries[i])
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
        i = self.model.index(self.drift.parameter)
        P = np.tile(self._base, (r.size, 1))
        P[:, i] = self.drift.value(r, self._base[i])
        return abscissa_and_tolerance(self.model.state_matrices(P))

    def solve(self, r0: float, amplitude: float, frequency_hz: float) -> FloquetResult:
        """Multipliers, exponent and frozen-time predictions for one (r0, a, f)."""
        if not frequency_hz > 0:
            raise ValueError(f"frequency_hz must be > 0, got {frequency_hz}")
        sig, tol = self.frozen(r0, amplitude)
        segments = _segments(sig, frequency_hz)
        Phi = self.monodromy(r0, amplitude, frequency_hz, segments)
        rho = np.linalg.eigvals(Phi)
        exponent = _exponent(rho, frequency_hz)
        # Each segment is accurate to rtol relative to its own norm, so the product carries an
        # error of about segments x rtol x ||Phi|| (LAPACK adds n eps ||Phi||): a multiplier
        # smaller than that is rounding of the dominant ones, not a property of the system.
        resolution = float(np.linalg.norm(Phi, 2)) * max(segments * self.rtol, Phi.shape[0] * np.finfo(float).eps)
        return FloquetResult(
            drift=self.drift,
            r0=float(r0),
            amplitude=float(amplitude),
            frequency_hz=float(frequency_hz),
            multipliers=rho,
            exponent_per_s=exponent,
            frozen_max_per_s=float(sig.max()),
            frozen_mean_per_s=float(sig.mean()),
            frozen_unstable_fraction=float(np.mean(sig > tol)),
            neutral_tolerance_per_s=self.neutral_tolerance(frequency_hz),
            multiplier_resolution=resolution,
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
        Name of the drifting parameter, e.g. ``"ky_N_per_m"`` or ``"ky_drift"`` (the factor on the
        model's drift target).
    r0, amplitude, frequency_hz
        Mean, amplitude and frequency [Hz] of r(t); a factor on the nominal value for
        ``kind="factor"``, SI values for ``kind="absolute"``.
    values
        Fixed overrides of other parameters (e.g. ``{"mu": 0.5}``).
    """
    solver = FloquetSolver(host, parameter, kind, dict(values or {}), rtol, method)
    return solver.solve(r0, amplitude, frequency_hz)


def _segments(frozen_abscissa: np.ndarray, frequency_hz: float) -> int:
    """Segments per period so that none grows or decays by more than e^2 (see ``segments``)."""
    rate = float(np.max(np.abs(frozen_abscissa)))
    return int(min(4096, max(1, np.ceil(rate / frequency_hz / 2.0))))


def _exponent(multipliers: np.ndarray, frequency_hz: float) -> float:
    """Floquet exponent [1/s]: max log |rho| per period times the frequency."""
    with np.errstate(divide="ignore"):
        return float(np.max(np.log(np.abs(multipliers)))) * frequency_hz


PARALLEL_MIN_CELLS = 8  # below this a map is quicker in one process than forked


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

    def exponents(chunk):
        return [_exponent(np.linalg.eigvals(solver.monodromy(r0, a[j], f[i], _segments(frozen[j][0], f[i]))), f[i])
                for i, j in chunk]

    # cells are independent integrations: interleaved chunks in forked workers, else one by one
    n = cores() if can_fork() and len(cells) >= PARALLEL_MIN_CELLS else 1
    if n > 1:
        chunks = [cells[k::n] for k in range(n)]
        for chunk, values in zip(chunks, fork_map([partial(exponents, c) for c in chunks])):
            for (i, j), e in zip(chunk, values):
                ex[i, j] = e
    else:
        for i, j in progress(cells, "Floquet map", options, total=len(cells)):
            ex[i, j] = exponents([(i, j)])[0]
    tol = np.array([solver.neutral_tolerance(fi) for fi in f])[:, None] * np.ones((1, a.size))
    return FloquetMap(solver.drift, float(r0), a, f, ex, fmax, fmean, label, tol)
