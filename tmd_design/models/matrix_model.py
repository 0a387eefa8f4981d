"""A general linear model M q'' + D q' + (s K_s + mu K_f) q = 0 given by its matrices.

This serves reduced finite-element brake models: K_s is the structural stiffness, K_f the friction
stiffness per unit friction coefficient. Two parameters are symbolic: ``mu`` and
``stiffness_scale`` (multiplies K_s; the "scale all stiffnesses" calibration knob).
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca
import numpy as np

from .base import SymbolicModel


def matrix_model(
    M: np.ndarray,
    D: np.ndarray,
    K_s: np.ndarray,
    K_f: np.ndarray,
    mu: float = 0.0,
    dof_names: Sequence[str] | None = None,
    D_f: np.ndarray | None = None,
) -> SymbolicModel:
    """Build a model from numeric matrices; ``mu`` and ``stiffness_scale`` stay symbolic.

    ``D_f``: friction damping per unit friction coefficient (D = D + mu D_f), if any.
    """
    mats = [np.asarray(X, dtype=float) for X in (M, D, K_s, K_f)]
    n = mats[0].shape[0]
    for label, X in zip(("M", "D", "K_s", "K_f"), mats):
        if X.shape != (n, n):
            raise ValueError(f"matrix {label} has shape {X.shape}, expected ({n}, {n})")
        if not np.all(np.isfinite(X)):
            raise ValueError(f"matrix {label} has non-finite entries")
    names = ("mu", "stiffness_scale")
    p = ca.SX.sym("p", 2)
    Mx, Dx, Ks, Kf = (ca.SX(ca.DM(X)) for X in mats)
    if D_f is not None:
        Dx = Dx + p[0] * ca.SX(ca.DM(np.asarray(D_f, dtype=float)))
    dofs = tuple(dof_names) if dof_names else tuple(f"q{i + 1}" for i in range(n))
    if len(dofs) != n:
        raise ValueError(f"{len(dofs)} dof_names for {n} degrees of freedom")
    return SymbolicModel(
        family="matrix",
        variant="",
        dof_names=dofs,
        parameter_names=names,
        nominal={"mu": float(mu), "stiffness_scale": 1.0},
        p=p,
        M=Mx,
        D=Dx,
        K=p[1] * Ks + p[0] * Kf,
        description=f"general {n}-DOF linear model K = stiffness_scale K_s + mu K_f",
    )
