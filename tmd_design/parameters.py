"""Named parameters a study may vary: the model's SI symbols plus derived ("virtual") ones.

Virtual names, resolved to SI before evaluation:
* ``ky_drift``: the stiffness drift factor r on the model family's drift target (see
  :mod:`tmd_design.core.drift`);
* ``{tmd}_mass_ratio``, ``{tmd}_tuning_ratio``, ``{tmd}_damping_ratio`` of each TMD (see
  :mod:`tmd_design.core.tmd`), the others of that TMD held at their nominal ratios.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .core import DRIFT, RATIOS, TMD, Drift, tmd_ratios, tmd_si
from .models import SymbolicModel, with_tmds


@dataclass(frozen=True)
class ParameterSpace:
    """A model (host with its TMDs) and the TMDs' ratio references, to resolve virtual names."""

    model: SymbolicModel
    tmds: tuple[TMD, ...] = ()

    @classmethod
    def attach(cls, host: SymbolicModel, tmds: tuple[TMD, ...] | list[TMD] = ()) -> ParameterSpace:
        """The host with ``tmds`` attached (their SI values become the model's nominal ones)."""
        return cls(with_tmds(host, list(tmds)), tuple(tmds))

    @property
    def drift(self) -> Drift:
        """What ``ky_drift`` scales."""
        return Drift.resolve(DRIFT, self.model.drift_target)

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

    def nominal_tmds(self) -> tuple[TMD, ...]:
        """The TMDs at the model's nominal values (equal to ``tmds``)."""
        nominal = self.model.nominal
        return tuple(t.with_si(*(nominal[n] for n in t.parameter_names)) for t in self.tmds)

    def host_values(self) -> dict[str, float]:
        """Nominal SI values of the host's own parameters (TMD parameters left out)."""
        tmd = {n for t in self.tmds for n in t.parameter_names}
        return {k: v for k, v in self.model.nominal.items() if k not in tmd}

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
            names = t.parameter_names
            given = {r: layer[f"{t.name}_{r}"] for layer in layered for r in RATIOS if f"{t.name}_{r}" in layer}
            if not given:
                continue
            w = t.reference_omega_rad_per_s
            ratios = dict(zip(RATIOS, tmd_ratios(*(si[n] for n in names), t.host_mass_kg, w)))
            ratios.update({r: np.broadcast_to(v, (N,)) for r, v in given.items()})
            for n, v in zip(names, tmd_si(*(ratios[r] for r in RATIOS), t.host_mass_kg, w)):
                si[n] = np.asarray(v, dtype=float) * np.ones(N)
        drift = [layer[DRIFT] for layer in layered if DRIFT in layer]
        if drift:
            d = self.drift
            si[d.parameter] = d.value(np.broadcast_to(drift[-1], (N,)), si[d.parameter])
        return np.column_stack([si[n] for n in self.model.parameter_names])

    def state_matrices(self, columns=None, overrides=None) -> np.ndarray:
        return self.model.state_matrices(self.batch(columns, overrides))
