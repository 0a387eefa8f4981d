"""The design space: per TMD (mass_ratio, tuning_ratio, damping_ratio), each bounded or fixed."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..core import TMD, tmd_si
from ..models import SymbolicModel, host_mass, with_tmds
from .scenarios import DESIGN_VARIABLES


@dataclass(frozen=True)
class TMDBounds:
    """Bounds of one TMD's ratios; low == high fixes the variable."""

    name: str
    dof: str
    mass_ratio: tuple[float, float]
    tuning_ratio: tuple[float, float]
    damping_ratio: tuple[float, float]


@dataclass(frozen=True)
class DesignSpace:
    """Design vector x = [mass_ratio, tuning_ratio, damping_ratio] per TMD, in TMD order.

    ``omega_ref_rad_per_s`` is the reference frequency of the tuning ratio and of the
    nondimensional time; ``host_mass_kg`` the mass each TMD's mass ratio refers to.
    """

    tmds: tuple[TMDBounds, ...]
    host_mass_kg: tuple[float, ...]
    omega_ref_rad_per_s: float

    @classmethod
    def build(cls, host: SymbolicModel, tmds: Sequence[TMDBounds], reference_frequency_hz: float) -> "DesignSpace":
        if not tmds:
            raise ValueError("at least one TMD is needed")
        return cls(tuple(tmds), tuple(host_mass(host, t.dof) for t in tmds), 2.0 * np.pi * reference_frequency_hz)

    @property
    def n_tmd(self) -> int:
        return len(self.tmds)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(f"{t.name}.{v}" for t in self.tmds for v in DESIGN_VARIABLES)

    @property
    def lower(self) -> np.ndarray:
        return np.array([getattr(t, v)[0] for t in self.tmds for v in DESIGN_VARIABLES], dtype=float)

    @property
    def upper(self) -> np.ndarray:
        return np.array([getattr(t, v)[1] for t in self.tmds for v in DESIGN_VARIABLES], dtype=float)

    @property
    def free(self) -> np.ndarray:
        """Boolean mask of the variables the optimiser moves."""
        return self.upper > self.lower

    def kind_index(self, kind: str) -> np.ndarray:
        """Positions of one variable kind (e.g. all mass ratios) in x."""
        j = DESIGN_VARIABLES.index(kind)
        return np.arange(self.n_tmd) * 3 + j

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
        return [
            tuple(float(v) for v in tmd_si(*x[3 * i : 3 * i + 3], self.host_mass_kg[i], self.omega_ref_rad_per_s))
            for i in range(self.n_tmd)
        ]

    def attachments(self, x: np.ndarray) -> list[TMD]:
        f_ref = self.omega_ref_rad_per_s / (2 * np.pi)
        return [TMD(t.name, t.dof, *mkd, m_host, f_ref) for t, mkd, m_host in zip(self.tmds, self.si(x), self.host_mass_kg)]

    def model(self, host: SymbolicModel, x: np.ndarray | None = None) -> SymbolicModel:
        """Host with these TMDs (nominal values from ``x``, default the box centre)."""
        return with_tmds(host, self.attachments(self.center() if x is None else x))

    def describe(self, x: np.ndarray) -> list[dict[str, float | str]]:
        """Per TMD: ratios and SI values (JSON-ready)."""
        x = np.asarray(x, dtype=float)
        rows = []
        for i, (t, (m, k, d)) in enumerate(zip(self.tmds, self.si(x))):
            rows.append(
                {
                    "name": t.name,
                    "dof": t.dof,
                    "mass_ratio": float(x[3 * i]),
                    "tuning_ratio": float(x[3 * i + 1]),
                    "damping_ratio": float(x[3 * i + 2]),
                    "m_kg": m,
                    "k_N_per_m": k,
                    "d_N_s_per_m": d,
                    "frequency_hz": float(x[3 * i + 1] * self.omega_ref_rad_per_s / (2 * np.pi)),
                }
            )
        return rows
