"""The 2-DOF friction oscillator of Hoffmann/Gaul and Schroth, in two normal-force variants.

Geometry (documented once, used everywhere): the mass m moves in x (belt direction) and y (normal
to the belt). Springs kx and ky act along the axes; the coupling spring kc lies in the x-y plane at
angle alpha from the x axis, oriented so that its stiffness contribution is

    kc * [[cos^2 a, -sin a cos a], [-sin a cos a, sin^2 a]]

(alpha = 45 deg gives the seed's -k/2 off-diagonal terms). Friction mu * N acts along x, and N
varies with y only:

* ``normal_force="springs"`` (the seed's dimensional model): N = F_N + (ky + kc sin^2 a) y, the
  force of the y-direction springs, so K12 gains mu (ky + kc sin^2 a). Like the seed, it ignores
  the x-part -kc sin a cos a x of the coupling spring's normal-direction force.
* ``normal_force="contact"`` (the seed's nondimensional model): a contact spring kn carries the
  normal force, N = F_N + kn y, adding kn to K22 and mu kn to K12.

At mu = 0 both stiffness matrices are symmetric. (The seed's nondimensional matrix prints
K12* = +0.5 Ks + mu KN, which is not symmetric at mu = 0; the mechanics gives -0.5 Ks.)
"""

from __future__ import annotations

from collections.abc import Mapping

import casadi as ca

from .base import SymbolicModel

# The seed's base parameters (table "Base Model Parameters"): m = 1 kg, kx = 11, ky = 20, k = 10 N/m.
SEED_NOMINAL: Mapping[str, float] = {
    "m_kg": 1.0,
    "kx_N_per_m": 11.0,
    "ky_N_per_m": 20.0,
    "kc_N_per_m": 10.0,
    "alpha_deg": 45.0,
    "dx_N_s_per_m": 0.0,
    "dy_N_s_per_m": 0.0,
    "mu": 0.0,
}

NORMAL_FORCE_MODELS = ("springs", "contact")


def friction_oscillator(
    nominal: Mapping[str, float] | None = None, normal_force: str = "springs"
) -> SymbolicModel:
    """Build the 2-DOF friction oscillator with every physical parameter symbolic.

    Parameters
    ----------
    nominal
        Values overriding :data:`SEED_NOMINAL` (and ``kn_N_per_m`` for the contact variant).
    normal_force
        ``"springs"`` or ``"contact"``, see the module docstring.
    """
    if normal_force not in NORMAL_FORCE_MODELS:
        raise ValueError(f"normal_force must be one of {NORMAL_FORCE_MODELS}, got {normal_force!r}")
    names = list(SEED_NOMINAL)
    values = dict(SEED_NOMINAL)
    if normal_force == "contact":
        names.append("kn_N_per_m")
        values["kn_N_per_m"] = 0.0
    for key, val in (nominal or {}).items():
        if key not in values:
            raise KeyError(f"friction_2dof ({normal_force}) has no parameter {key!r}")
        values[key] = float(val)

    p = ca.SX.sym("p", len(names))
    s = {n: p[i] for i, n in enumerate(names)}
    a = s["alpha_deg"] * ca.pi / 180.0
    c, sn = ca.cos(a), ca.sin(a)
    kc = s["kc_N_per_m"]
    k11 = s["kx_N_per_m"] + kc * c**2
    k22 = s["ky_N_per_m"] + kc * sn**2
    k12 = -kc * sn * c
    if normal_force == "springs":
        normal_stiffness = k22
    else:
        normal_stiffness = s["kn_N_per_m"]
        k22 = k22 + s["kn_N_per_m"]
    K = ca.vertcat(
        ca.horzcat(k11, k12 + s["mu"] * normal_stiffness),
        ca.horzcat(k12, k22),
    )
    M = s["m_kg"] * ca.SX.eye(2)
    D = ca.diag(ca.vertcat(s["dx_N_s_per_m"], s["dy_N_s_per_m"]))
    return SymbolicModel(
        family="friction_2dof",
        variant=normal_force,
        dof_names=("x", "y"),
        parameter_names=tuple(names),
        nominal=values,
        p=p,
        M=M,
        D=D,
        K=K,
        description=(
            "2-DOF friction oscillator (Hoffmann/Gaul, Schroth); normal force from "
            + ("the y-direction springs" if normal_force == "springs" else "a contact spring kn")
        ),
    )
