"""The free design variables mapped to the unit box, and the NLP objectives written on them."""

from __future__ import annotations

import casadi as ca
import numpy as np

from .space import DESIGN_VARIABLES, DesignSpace


class UnitBox:
    """u in [0, 1]^n_free <-> the design vector x (fixed variables at their value)."""

    def __init__(self, space: DesignSpace) -> None:
        self.space = space
        self.free = np.flatnonzero(space.free)
        self.lo = space.lower[self.free]
        self.span = (space.upper - space.lower)[self.free]

    def to_unit(self, x: np.ndarray) -> np.ndarray:
        return (np.asarray(x, dtype=float)[self.free] - self.lo) / self.span

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        x = self.space.lower.copy()
        x[self.free] = self.lo + self.span * np.clip(u, 0.0, 1.0)
        return x

    def objective(self, U, Z, objective: str, regularisation: float):
        """``min_max_growth``: Z + reg (unit mass + unit damping ratios), preferring lighter, less
        damped TMDs where the worst case is flat; ``min_mass``: unit total mass + reg Z, preferring
        the more stable of equal-mass designs (the factor form's tie-break, FormulationOptions)."""
        kinds = [DESIGN_VARIABLES[i % 3] for i in self.free]
        if objective == "min_max_growth":
            tie = [U[k] for k, kind in enumerate(kinds) if kind in ("mass_ratio", "damping_ratio")]
            return Z + regularisation * (ca.sum1(ca.vertcat(*tie)) if tie else 0)
        xs = [ca.MX(float(v)) for v in self.space.lower]
        for k, i in enumerate(self.free):
            xs[i] = self.lo[k] + self.span[k] * U[k]
        mass = self.space.kind_index("mass_ratio")
        return sum(xs[i] for i in mass) / float(np.sum(self.space.upper[mass])) + regularisation * Z
