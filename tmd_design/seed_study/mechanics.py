"""Small computations the claims share: closed-form critical friction, mode phases, sweeps.

Everything here is a thin use of the public API (models, stability, studies); no results of its own.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ..models import SymbolicModel
from ..parameters import ParameterSpace
from ..spec.studies import SweepSpec
from ..stability import spectral_abscissa
from ..studies.closed_form import critical_friction
from ..studies.sweep import SweepResult, run_sweep


def friction_terms(model: SymbolicModel, values: Mapping[str, float] | None = None) -> dict[str, float]:
    """Entries of the 2-DOF stiffness matrix split as K12 = K12_0 + mu N (for critical_friction)."""
    values = dict(values or {})
    M, D, K0 = model.evaluate({**values, "mu": 0.0})
    _, _, K1 = model.evaluate({**values, "mu": 1.0})
    return {"m": float(M[0, 0]), "K11": float(K0[0, 0]), "K22": float(K0[1, 1]), "K12_0": float(K0[0, 1]),
            "K21": float(K0[1, 0]), "N_stiffness": float(K1[0, 1] - K0[0, 1]),
            "dx": float(D[0, 0]), "dy": float(D[1, 1])}


def mu_crit(model: SymbolicModel, dx: float = 0.0, dy: float = 0.0) -> float:
    """Closed-form critical friction (discriminant undamped, Hurwitz H3 damped)."""
    t = friction_terms(model)
    return critical_friction(t["m"], t["K11"], t["K22"], t["K12_0"], t["K21"], t["N_stiffness"], dx, dy)


def state_matrix_at(model: SymbolicModel, values: Mapping[str, float] | None = None) -> np.ndarray:
    """The first-order state matrix at the nominal point with ``values`` overriding it."""
    return np.array(model.state_function(model.parameter_vector(dict(values) if values else None)))


def dominant_mode_phase_deg(model: SymbolicModel, values: Mapping[str, float]) -> tuple[complex, float]:
    """Dominant eigenvalue and the phase of y relative to x in its mode shape [deg]."""
    ev, V = np.linalg.eig(state_matrix_at(model, values))
    i = int(np.argmax(ev.real + 1e-12 * ev.imag))
    return complex(ev[i]), float(np.degrees(np.angle(V[1, i] / V[0, i])))


def nominal_eigenvalue(model: SymbolicModel) -> complex:
    """Dominant eigenvalue of a host at its nominal point."""
    lam = np.linalg.eigvals(state_matrix_at(model))
    return complex(max(lam, key=lambda e: (e.real, e.imag)))


def natural_frequencies_hz(host: SymbolicModel) -> np.ndarray:
    """Undamped natural frequencies without friction (mu = 0), ascending [Hz]."""
    A = state_matrix_at(host, {"mu": 0.0, "dx_N_s_per_m": 0.0, "dy_N_s_per_m": 0.0})
    w = np.sort(np.abs(np.linalg.eigvals(A).imag))[::2]
    return w / (2 * math.pi)


def growth_rate(space: ParameterSpace, overrides: Mapping[str, float] | None = None) -> float:
    """Spectral abscissa [1/s] at the nominal point of ``space`` with ``overrides``."""
    return float(spectral_abscissa(space.state_matrices(None, dict(overrides or {}))[0]))


def sweep(space: ParameterSpace, name: str, parameter: str, lo: float, hi: float, points: int,
          overrides: Mapping[str, float] | None = None) -> SweepResult:
    """A root-locus sweep of ``parameter`` over [lo, hi] on ``space``."""
    spec = SweepSpec.model_validate({"kind": "sweep", "name": name, "parameter": parameter, "range": [lo, hi],
                                     "points": points, "set": dict(overrides or {})})
    return run_sweep(space, spec)


def stable_from(result: SweepResult) -> float:
    """Smallest swept value above which the rest of the range is stable (nan if never; lo if always)."""
    ivs = result.unstable_intervals
    hi = float(result.grid[-1])
    if not ivs:
        return float(result.grid[0])
    last = ivs[-1]
    return float("nan") if last[1] >= hi else float(last[1])


def divergence_time_at_constant_rate(sigma: float, factor: float = 1e6) -> float:
    """Time [s] for an amplitude to grow by ``factor`` at constant growth rate ``sigma``."""
    return math.log(factor) / sigma if sigma > 0 else float("inf")
