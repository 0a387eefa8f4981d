"""A picklable description of a :class:`ParameterSpace`, rebuilt inside worker processes.

CasADi ``SX`` graphs do not pickle reliably, so work shipped to another process (or to a Dask
worker on another machine) carries a :class:`ModelRecipe` of plain floats and strings; the worker
calls :meth:`ModelRecipe.build` once and caches the result (:func:`cached_space`).

Families covered: ``friction_2dof_springs``, ``friction_2dof_contact`` and ``matrix`` (the numeric
matrices are stored), each with any number of TMDs and their ratio references.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .models import TMDAttachment, friction_oscillator, matrix_model, tmd_parameter_names, with_tmds
from .parameters import ParameterSpace, TMDReference

FRICTION_PREFIX = "friction_2dof_"
Matrix = tuple[tuple[float, ...], ...]


@dataclass(frozen=True)
class TMDRecipe:
    """One TMD: attachment DOF, nominal SI values and the references of its ratios."""

    name: str
    dof: str
    m_kg: float
    k_N_per_m: float
    d_N_s_per_m: float
    host_mass_kg: float
    omega_ref_rad_per_s: float


@dataclass(frozen=True)
class ModelRecipe:
    """Everything needed to rebuild a :class:`ParameterSpace`; hashable, so usable as a cache key.

    Parameters
    ----------
    family
        ``"friction_2dof"`` or ``"matrix"``.
    host_nominal
        (name, value) pairs of the host's nominal SI parameters, in model order.
    normal_force
        ``"springs"`` or ``"contact"`` (friction family only).
    matrices
        (M, D, K_s, K_f) as nested tuples (matrix family only).
    dof_names
        Host DOF names (matrix family only; the friction family's are fixed).
    tmds
        The TMDs, in model order.
    drift_target
        The parameter ``ky_drift`` scales.
    """

    family: str
    host_nominal: tuple[tuple[str, float], ...]
    normal_force: str = "springs"
    matrices: tuple[Matrix, Matrix, Matrix, Matrix] | None = None
    dof_names: tuple[str, ...] | None = None
    tmds: tuple[TMDRecipe, ...] = ()
    drift_target: str = "ky_N_per_m"

    def build(self) -> ParameterSpace:
        """The symbolic model with its TMDs and ratio references."""
        nominal = dict(self.host_nominal)
        if self.family == "friction_2dof":
            host = friction_oscillator(nominal, self.normal_force)
        elif self.family == "matrix":
            if self.matrices is None:
                raise ValueError("a matrix-family recipe needs its matrices")
            M, D, K_s, K_f = (np.array(X, dtype=float) for X in self.matrices)
            host = matrix_model(M, D, K_s, K_f, nominal.get("mu", 0.0), self.dof_names)
        else:
            raise ValueError(f"unknown model family {self.family!r}; known: friction_2dof, matrix")
        if any(host.nominal[k] != v for k, v in nominal.items()):
            # e.g. a matrix model whose nominal stiffness_scale is not 1
            host = dataclasses.replace(host, nominal={**host.nominal, **nominal})
        attachments = [TMDAttachment(t.name, t.dof, t.m_kg, t.k_N_per_m, t.d_N_s_per_m) for t in self.tmds]
        refs = tuple(TMDReference(t.name, t.dof, t.host_mass_kg, t.omega_ref_rad_per_s) for t in self.tmds)
        return ParameterSpace(with_tmds(host, attachments), refs, self.drift_target)


def _as_tuple(X: np.ndarray) -> Matrix:
    return tuple(tuple(float(v) for v in row) for row in np.asarray(X, dtype=float))


def recipe_from_space(space: ParameterSpace) -> ModelRecipe:
    """The recipe that rebuilds ``space`` (same parameters, nominal values and matrices).

    Raises
    ------
    ValueError
        For a model family this module cannot rebuild.
    """
    model = space.model
    family = model.name.split("+")[0]
    tmd_names = {n for t in space.tmds for n in tmd_parameter_names(t.name)}
    host_names = [n for n in model.parameter_names if n not in tmd_names]
    host_nominal = tuple((n, float(model.nominal[n])) for n in host_names)
    tmds = tuple(
        TMDRecipe(t.name, t.dof, *(float(model.nominal[n]) for n in tmd_parameter_names(t.name)),
                  float(t.host_mass_kg), float(t.omega_ref_rad_per_s))
        for t in space.tmds
    )
    n_host = model.n_dof - len(space.tmds)
    if family.startswith(FRICTION_PREFIX):
        return ModelRecipe("friction_2dof", host_nominal, family[len(FRICTION_PREFIX):], tmds=tmds,
                           drift_target=space.drift_target)
    if family == "matrix":
        # With every TMD parameter zero the host block is the host's own matrices; K_s and K_f
        # follow from K = stiffness_scale K_s + mu K_f at (1, 0) and (0, 1).
        zero_tmds = {n: 0.0 for n in tmd_names}
        M, D, K_s = model.evaluate({**zero_tmds, "mu": 0.0, "stiffness_scale": 1.0})
        _, _, K_f = model.evaluate({**zero_tmds, "mu": 1.0, "stiffness_scale": 0.0})
        mats = tuple(_as_tuple(X[:n_host, :n_host]) for X in (M, D, K_s, K_f))
        return ModelRecipe("matrix", host_nominal, matrices=mats, dof_names=model.dof_names[:n_host],
                           tmds=tmds, drift_target=space.drift_target)
    raise ValueError(f"cannot make a recipe for model family {family!r} (known: friction_2dof_*, matrix)")


@lru_cache(maxsize=16)
def cached_space(recipe: ModelRecipe) -> ParameterSpace:
    """``recipe.build()``, built once per process (workers evaluate many chunks of one model)."""
    return recipe.build()
