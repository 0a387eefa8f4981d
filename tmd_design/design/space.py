"""The design space: per TMD (mass_ratio, tuning_ratio, damping_ratio), each bounded or fixed.

The TMDs being designed are :class:`~tmd_design.core.TMD` values at the centre of the box; they
carry what a design vector cannot: name, DOF, the host mass their mass ratio refers to and the
reference frequency of the tuning ratio (also the nondimensional time scale of the NLP).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..core import RATIOS, TMD, tmd_si
from ..models import SymbolicModel, host_mass, with_tmds

DESIGN_VARIABLES = RATIOS


@dataclass(frozen=True)
class DesignSpace:
    """Design vector x = [mass_ratio, tuning_ratio, damping_ratio] per TMD, in TMD order.

    Parameters
    ----------
    tmds
        The TMDs at the centre of the box (their ratios' references are what counts).
    lower, upper
        Bounds of x (lower == upper fixes a variable).
    """

    tmds: tuple[TMD, ...]
    lower: np.ndarray
    upper: np.ndarray

    @classmethod
    def build(cls, host: SymbolicModel, bounds: Sequence[tuple[str, str, tuple, tuple, tuple]],
              reference_frequency_hz: float) -> DesignSpace:
        """From (name, dof, mass_ratio bounds, tuning_ratio bounds, damping_ratio bounds) per TMD."""
        if not bounds:
            raise ValueError("at least one TMD is needed")
        lower = np.array([b[k][0] for b in bounds for k in (2, 3, 4)], dtype=float)
        upper = np.array([b[k][1] for b in bounds for k in (2, 3, 4)], dtype=float)
        centre = 0.5 * (lower + upper)
        tmds = tuple(TMD.from_ratios(name, dof, *centre[3 * i: 3 * i + 3], host_mass(host, dof), reference_frequency_hz)
                     for i, (name, dof, *_) in enumerate(bounds))
        return cls(tmds, lower, upper)

    @classmethod
    def fixed(cls, tmds: Sequence[TMD]) -> DesignSpace:
        """The space holding exactly these TMDs (every variable fixed at their ratios)."""
        x = np.array([r for t in tmds for r in t.ratios], dtype=float)
        return cls(tuple(tmds), x, x.copy())

    @property
    def n_tmd(self) -> int:
        return len(self.tmds)

    @property
    def host_mass_kg(self) -> tuple[float, ...]:
        return tuple(t.host_mass_kg for t in self.tmds)

    @property
    def reference_frequency_hz(self) -> float:
        return self.tmds[0].reference_frequency_hz

    @property
    def omega_ref_rad_per_s(self) -> float:
        return self.tmds[0].reference_omega_rad_per_s

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(f"{t.name}.{v}" for t in self.tmds for v in DESIGN_VARIABLES)

    @property
    def free(self) -> np.ndarray:
        """Boolean mask of the variables the optimiser moves."""
        return self.upper > self.lower

    def kind_index(self, kind: str) -> np.ndarray:
        """Positions of one variable kind (e.g. all mass ratios) in x."""
        j = DESIGN_VARIABLES.index(kind)
        return np.arange(self.n_tmd) * 3 + j

    def bounds_of(self, i: int, kind: str) -> tuple[float, float]:
        j = 3 * i + DESIGN_VARIABLES.index(kind)
        return float(self.lower[j]), float(self.upper[j])

    def clip(self, x: np.ndarray) -> np.ndarray:
        return np.clip(np.asarray(x, dtype=float), self.lower, self.upper)

    def expand(self, x_free: np.ndarray) -> np.ndarray:
        """Full design vector(s) from the free entries (fixed ones at their value)."""
        x_free = np.asarray(x_free, dtype=float)
        out = np.broadcast_to(self.lower, x_free.shape[:-1] + (self.lower.size,)).copy()
        out[..., self.free] = x_free
        return out

    def center(self) -> np.ndarray:
        return 0.5 * (self.lower + self.upper)

    def si(self, x: np.ndarray) -> list[tuple[float, float, float]]:
        """(m_kg, k_N_per_m, d_N_s_per_m) per TMD."""
        x = np.asarray(x, dtype=float)
        w = self.omega_ref_rad_per_s
        return [tuple(float(v) for v in tmd_si(*x[3 * i: 3 * i + 3], t.host_mass_kg, w)) for i, t in enumerate(self.tmds)]

    def tmds_at(self, x: np.ndarray) -> tuple[TMD, ...]:
        """The TMDs of design vector ``x``."""
        return tuple(t.with_si(*mkd) for t, mkd in zip(self.tmds, self.si(x)))

    def model(self, host: SymbolicModel, x: np.ndarray | None = None) -> SymbolicModel:
        """Host with these TMDs (nominal values from ``x``, default the box centre)."""
        return with_tmds(host, self.tmds_at(self.center() if x is None else x))

    def describe(self, x: np.ndarray) -> list[dict[str, float | str]]:
        """Per TMD: ratios and SI values (JSON-ready)."""
        x = np.asarray(x, dtype=float)
        rows = []
        for i, (t, (m, k, d)) in enumerate(zip(self.tmds, self.si(x))):
            rows.append({
                "name": t.name, "dof": t.dof,
                "mass_ratio": float(x[3 * i]), "tuning_ratio": float(x[3 * i + 1]), "damping_ratio": float(x[3 * i + 2]),
                "m_kg": m, "k_N_per_m": k, "d_N_s_per_m": d,
                "frequency_hz": float(x[3 * i + 1] * self.omega_ref_rad_per_s / (2 * np.pi)),
            })
        return rows
