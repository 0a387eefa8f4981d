"""A picklable description of a :class:`ParameterSpace`, rebuilt inside worker processes.

CasADi ``SX`` graphs do not pickle reliably, so work shipped to another process (or to a Dask
worker on another machine) carries a :class:`ModelRecipe` of plain floats and strings; the worker
calls :meth:`ModelRecipe.build` once and caches the result (:func:`cached_space`).

Families covered: ``friction_2dof`` (both normal-force variants) and ``matrix`` (the numeric
matrices are stored), each with any number of TMDs.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .core import TMD
from .models import friction_oscillator, matrix_model
from .parameters import ParameterSpace

Matrix = tuple[tuple[float, ...], ...]


@dataclass(frozen=True)
class ModelRecipe:
    """Everything needed to rebuild a :class:`ParameterSpace`; hashable, so usable as a cache key.

    Parameters
    ----------
    family, variant
        The model family (``"friction_2dof"`` or ``"matrix"``) and its variant (normal force).
    host_nominal
        (name, value) pairs of the host's nominal SI parameters, in model order.
    matrices
        (M, D, K_s, K_f) as nested tuples (matrix family only).
    dof_names
        Host DOF names (matrix family only; the friction family's are fixed).
    tmds
        The TMDs, in model order, at their nominal values.
    """

    family: str
    host_nominal: tuple[tuple[str, float], ...]
    variant: str = "springs"
    matrices: tuple[Matrix, Matrix, Matrix, Matrix] | None = None
    dof_names: tuple[str, ...] | None = None
    tmds: tuple[TMD, ...] = ()
    D_f: Matrix | None = None  # friction damping per unit mu (matrix family, FE hosts)
    reference_masses: tuple[tuple[str, float], ...] = ()

    def build(self) -> ParameterSpace:
        """The symbolic model with its TMDs and ratio references."""
        nominal = dict(self.host_nominal)
        if self.family == "friction_2dof":
            host = friction_oscillator(nominal, self.variant)
        elif self.family == "matrix":
            if self.matrices is None:
                raise ValueError("a matrix-family recipe needs its matrices")
            M, D, K_s, K_f = (np.array(X, dtype=float) for X in self.matrices)
            D_f = None if self.D_f is None else np.array(self.D_f, dtype=float)
            host = matrix_model(M, D, K_s, K_f, nominal.get("mu", 0.0), self.dof_names, D_f=D_f)
            if self.reference_masses:
                host = host.with_reference_masses(dict(self.reference_masses))
        else:
            raise ValueError(f"unknown model family {self.family!r}; known: friction_2dof, matrix")
        if any(host.nominal[k] != v for k, v in nominal.items()):
            # e.g. a matrix model whose nominal stiffness_scale is not 1
            host = dataclasses.replace(host, nominal={**host.nominal, **nominal})
        return ParameterSpace.attach(host, self.tmds)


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
    tmd_params = {n for t in space.tmds for n in t.parameter_names}
    host_names = [n for n in model.parameter_names if n not in tmd_params]
    host_nominal = tuple((n, float(model.nominal[n])) for n in host_names)
    tmds = space.nominal_tmds()
    n_host = model.n_dof - len(space.tmds)
    if model.family == "friction_2dof":
        return ModelRecipe("friction_2dof", host_nominal, model.variant, tmds=tmds)
    if model.family == "matrix":
        # With every TMD parameter zero the host block is the host's own matrices; K_s and K_f
        # follow from K = stiffness_scale K_s + mu K_f at (1, 0) and (0, 1).
        zero_tmds = {n: 0.0 for n in tmd_params}
        M, D, K_s = model.evaluate({**zero_tmds, "mu": 0.0, "stiffness_scale": 1.0})
        _, D1, K_f = model.evaluate({**zero_tmds, "mu": 1.0, "stiffness_scale": 0.0})
        mats = tuple(_as_tuple(X[:n_host, :n_host]) for X in (M, D, K_s, K_f))
        D_f = D1 - D
        D_f = _as_tuple(D_f[:n_host, :n_host]) if np.any(D_f) else None
        return ModelRecipe("matrix", host_nominal, "", matrices=mats, dof_names=model.dof_names[:n_host], tmds=tmds,
                           D_f=D_f, reference_masses=model.reference_masses)
    raise ValueError(f"cannot make a recipe for model family {model.family!r} (known: friction_2dof, matrix)")


@lru_cache(maxsize=16)
def cached_space(recipe: ModelRecipe) -> ParameterSpace:
    """``recipe.build()``, built once per process (workers evaluate many chunks of one model)."""
    return recipe.build()
