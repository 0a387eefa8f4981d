"""Named parameters a study may vary: the model's SI symbols plus derived ("virtual") ones.

Virtual names, resolved to SI before evaluation:
* ``ky_drift``: the stiffness drift factor r, applied as ky = r * ky (``stiffness_scale`` for the
  matrix family), so k_y/k_x scales by r;
* ``{tmd}_mass_ratio``, ``{tmd}_tuning_ratio``, ``{tmd}_damping_ratio`` of each TMD (see
  :mod:`tmd_design.models.tmd`), the others of that TMD held at their nominal ratios.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .models import SymbolicModel, tmd_parameter_names, tmd_ratios, tmd_si

DRIFT = "ky_drift"
RATIOS = ("mass_ratio", "tuning_ratio", "damping_ratio")


@dataclass(frozen=True)
class TMDReference:
    """What a TMD's ratios refer to."""

    name: str
    dof: str
    host_mass_kg: float
    omega_ref_rad_per_s: float


@dataclass(frozen=True)
class ParameterSpace:
    """A model with the references needed to resolve virtual parameter names."""

    model: SymbolicModel
    tmds: tuple[TMDReference, ...] = ()
    drift_target: str = "ky_N_per_m"

    @property
    def names(self) -> tuple[str, ...]:
        virtual = [DRIFT] + [f"{t.name}_{r}" for t in self.tmds for r in RATIOS]
        return self.model.parameter_names + tuple(virtual)

    def check(self, name: str) -> None:
        """KeyError naming the closest known parameter if ``name`` is unknown."""
        if name not in self.names:
            close = difflib.get_close_matches(name, self.names, n=1, cutoff=0.6)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            raise KeyError(f"unknown parameter '{name}'{hint} Known: {', '.join(self.names)}")

    def batch(
        self,
        columns: Mapping[str, np.ndarray | float] | None = None,
        overrides: Mapping[str, float] | None = None,
    ) -> np.ndarray:
        """(N, n_p) SI parameter vectors: nominal <- overrides <- columns, virtual names resolved."""
        overrides = dict(overrides or {})
        columns = {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in (columns or {}).items()}
        for name in list(overrides) + list(columns):
            self.check(name)
        N = max([len(v) for v in columns.values()] or [1])
        si = {n: np.full(N, self.model.nominal[n], dtype=float) for n in self.model.parameter_names}
        layered = [overrides, columns]
        for layer in layered:
            for name, val in layer.items():
                if name in si:
                    si[name] = np.broadcast_to(val, (N,)).astype(float).copy()
        for t in self.tmds:
            names = tmd_parameter_names(t.name)
            given = {r: layer[f"{t.name}_{r}"] for layer in layered for r in RATIOS if f"{t.name}_{r}" in layer}
            if not given:
                continue
            ratios = dict(zip(RATIOS, tmd_ratios(*(si[n] for n in names), t.host_mass_kg, t.omega_ref_rad_per_s)))
            ratios.update({r: np.broadcast_to(v, (N,)) for r, v in given.items()})
            for n, v in zip(names, tmd_si(*(ratios[r] for r in RATIOS), t.host_mass_kg, t.omega_ref_rad_per_s)):
                si[n] = np.asarray(v, dtype=float) * np.ones(N)
        drift = [layer[DRIFT] for layer in layered if DRIFT in layer]
        if drift:
            si[self.drift_target] = si[self.drift_target] * np.broadcast_to(drift[-1], (N,))
        return np.column_stack([si[n] for n in self.model.parameter_names])

    def state_matrices(self, columns=None, overrides=None) -> np.ndarray:
        return self.model.state_matrices(self.batch(columns, overrides))
