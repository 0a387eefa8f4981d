"""The seed's geometric nonlinear 2-DOF oscillator: the coupling angle beta follows the mass.

Geometry (ours; the seed does not give it). The mass rests at the origin; x is the belt
direction, y the normal. The coupling spring runs from the mass to a fixed anchor
A = (-L sin beta0, L cos beta0) at distance L (``anchor_distance_m``) on the housing side,
beta being the spring's angle from the normal (y) axis. With the mass at (x, y):

    beta(x, y) = atan2(L sin beta0 + x, L cos beta0 - y).

The spring's stiffness along its current axis e = (sin beta, -cos beta) enters as the seed's
state-dependent ("secant") stiffness matrix K(beta) q with

    K(beta) = [[kx + k sin^2 b, -k sin b cos b + mu N(b)], [-k sin b cos b, ky + k cos^2 b]].

beta0 = 90 deg - alpha_deg, so at small amplitude K(beta0) is exactly the linear
:func:`tmd_design.models.friction_oscillator` matrix (alpha from the x axis there).

Friction normal stiffness N(b): the seed writes mu (ky + k sin b cos b), which is not the
normal-direction stiffness ky + k cos^2 b (the K22 entry that the linear "springs" model uses)
except at beta = 45 deg. ``friction_normal="consistent"`` (default) uses ky + k cos^2 b, in line
with the linear model at every beta0; ``"seed"`` reproduces the seed's expression. At beta0 = 45
deg both linearise to the same matrix, so they differ only through the beta excursions.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

import casadi as ca
import numpy as np

from ..casadi_batch import dense_batch, densified
from ..models import SymbolicModel, friction_oscillator, state_matrix
from ..stability import spectral_abscissa
from .integrate import (
    IntegratorOptions,
    Trajectory,
    initial_state,
    integrate_second_order,
    parameter_expressions,
    reference_frequency,
)
from .scenarios import Scenario

FrictionNormal = Literal["consistent", "seed"]


@dataclass(frozen=True)
class GeometricOscillator:
    """2-DOF friction oscillator with a coupling angle beta(x, y) (module docstring).

    Parameters
    ----------
    values
        Parameters of :func:`friction_oscillator` (``m_kg``, ``kx_N_per_m``, ...), seed base values
        where missing; ``alpha_deg`` fixes beta0 = 90 - alpha.
    anchor_distance_m
        Distance L from the mass's rest position to the coupling spring's anchor [m].
    friction_normal
        ``"consistent"`` or ``"seed"`` (module docstring).
    """

    values: Mapping[str, float] = field(default_factory=dict)
    anchor_distance_m: float = 1.0
    friction_normal: FrictionNormal = "consistent"

    def __post_init__(self) -> None:
        if not self.anchor_distance_m > 0:
            raise ValueError(f"anchor_distance_m must be > 0, got {self.anchor_distance_m}")
        if self.friction_normal not in ("consistent", "seed"):
            raise ValueError(f"friction_normal must be 'consistent' or 'seed', got {self.friction_normal!r}")
        object.__setattr__(self, "values", dict(self.values))

    @property
    def linear(self) -> SymbolicModel:
        """The linear model it reduces to at small amplitude (exact for ``consistent``)."""
        return friction_oscillator(self.values)

    @property
    def beta0_rad(self) -> float:
        return float(np.deg2rad(90.0 - self.linear.nominal["alpha_deg"]))

    def beta(self, q):
        """Coupling angle [rad] from the normal axis for displacement(s) q = (x, y) (SX or numpy)."""
        L, b0 = self.anchor_distance_m, self.beta0_rad
        if isinstance(q, (ca.SX, ca.MX)):
            return ca.atan2(L * np.sin(b0) + q[0], L * np.cos(b0) - q[1])
        q = np.asarray(q, dtype=float)
        return np.arctan2(L * np.sin(b0) + q[..., 0], L * np.cos(b0) - q[..., 1])

    def stiffness(self, beta, p: Mapping[str, object]):
        """K(beta) (SX) for parameter values ``p`` (numbers or SX, by name)."""
        sb, cb = ca.sin(beta), ca.cos(beta)
        k = p["kc_N_per_m"]
        if self.friction_normal == "consistent":
            normal = p["ky_N_per_m"] + k * cb**2
        else:
            normal = p["ky_N_per_m"] + k * sb * cb
        return ca.vertcat(
            ca.horzcat(p["kx_N_per_m"] + k * sb**2, -k * sb * cb + p["mu"] * normal),
            ca.horzcat(-k * sb * cb, p["ky_N_per_m"] + k * cb**2),
        )

    def frozen_abscissa(self, beta_rad: np.ndarray, values: Mapping[str, float] | None = None) -> np.ndarray:
        """Spectral abscissa [1/s] of the linear system frozen at each angle ``beta_rad``."""
        lin = self.linear
        pv = lin.parameter_vector(values)
        p = {n: float(pv[i]) for i, n in enumerate(lin.parameter_names)}
        b = ca.SX.sym("b")
        fK = ca.Function("K", [b], [self.stiffness(b, p)])
        beta_rad = np.atleast_1d(np.asarray(beta_rad, dtype=float))
        K = dense_batch(densified(fK), beta_rad)[0]
        M = np.broadcast_to(p["m_kg"] * np.eye(2), K.shape)
        D = np.broadcast_to(np.diag([p["dx_N_s_per_m"], p["dy_N_s_per_m"]]), K.shape)
        return np.atleast_1d(spectral_abscissa(state_matrix(M, D, K)))


def simulate_geometric(
    model: GeometricOscillator,
    scenario: Scenario,
    options: IntegratorOptions = IntegratorOptions(),
    name: str | None = None,
) -> tuple[Trajectory, np.ndarray, np.ndarray]:
    """Integrate the geometric nonlinear oscillator; ``extra["beta_deg"]`` holds beta(t).

    Returns
    -------
    trajectory, t_s, frozen_abscissa_per_s
        The frozen-time abscissa is that of K(beta(t)) along the computed trajectory.
    """
    lin = model.linear
    vals = dict(scenario.parameters)
    q0, v0 = initial_state(lin.dof_names, scenario.initial_displacement_m, scenario.initial_velocity_m_per_s)
    # chunk sizing: K(beta) stays within the range spanned by all angles, so bound the growth by
    # the worst frozen abscissa over beta in [-pi, pi]
    bound = float(max(np.max(model.frozen_abscissa(np.linspace(-np.pi, np.pi, 721), vals)), 0.0)) * 1.2 + 1e-12
    idx = {n: i for i, n in enumerate(lin.parameter_names)}

    def accel(q, v, t):
        pt = parameter_expressions(lin, t, vals, scenario.variations)
        p = {n: pt[i] for n, i in idx.items()}
        K = model.stiffness(model.beta(q), p)
        D = ca.diag(ca.vertcat(p["dx_N_s_per_m"], p["dy_N_s_per_m"]))
        return -(ca.mtimes(D, v) + ca.mtimes(K, q)) / p["m_kg"]

    signals = {"beta_deg": lambda q, v, t: model.beta(q) * 180.0 / np.pi}
    w = reference_frequency(lin, vals)
    traj = integrate_second_order(
        name or f"{scenario.name}:geometric", lin.dof_names, accel, q0, v0, scenario.duration_s, w, options,
        bound, signals,
    )
    sig = model.frozen_abscissa(np.deg2rad(traj.extra["beta_deg"]), vals)
    return traj, traj.t_s, sig
