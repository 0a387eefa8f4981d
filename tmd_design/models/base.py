"""The symbolic model: M, D, K as CasADi SX expressions of one parameter vector."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType

import casadi as ca
import numpy as np

from ..casadi_batch import dense_batch, densified


# ky_drift multiplies k_y of the friction oscillator, and the structural stiffness of a matrix model.
DRIFT_TARGETS = {"friction_2dof": "ky_N_per_m", "matrix": "stiffness_scale"}


def state_matrix_sx(M: ca.SX, D: ca.SX, K: ca.SX) -> ca.SX:
    """First-order state matrix A = [[0, I], [-M^-1 K, -M^-1 D]] for z = [q, q']."""
    n = M.shape[0]
    MinvKD = ca.solve(M, ca.horzcat(K, D))
    top = ca.horzcat(ca.SX.zeros(n, n), ca.SX.eye(n))
    bottom = -MinvKD
    return ca.vertcat(top, bottom)


def state_matrix(M: np.ndarray, D: np.ndarray, K: np.ndarray) -> np.ndarray:
    """Numeric state matrix; works on stacks of matrices (..., n, n)."""
    M = np.asarray(M, dtype=float)
    n = M.shape[-1]
    MinvK = np.linalg.solve(M, K)
    MinvD = np.linalg.solve(M, D)
    batch = MinvK.shape[:-2]
    A = np.zeros(batch + (2 * n, 2 * n))
    A[..., :n, n:] = np.eye(n)
    A[..., n:, :n] = -MinvK
    A[..., n:, n:] = -MinvD
    return A


@dataclass(frozen=True)
class SymbolicModel:
    """A linear structural model whose matrices are SX expressions of the symbol vector ``p``.

    Parameters
    ----------
    family
        Model family: ``"friction_2dof"`` or ``"matrix"`` (a field, never parsed from a name).
    variant
        Variant within the family (``"springs"`` / ``"contact"`` normal force for the friction
        oscillator; empty otherwise).
    dof_names
        One name per degree of freedom, in matrix order.
    parameter_names
        One name (with its SI unit) per entry of ``p``.
    nominal
        Nominal value of every parameter.
    p, M, D, K
        The symbol vector and the matrices as expressions of it.
    tmd_names
        Names of the TMDs attached (their DOFs are the last ``len(tmd_names)``).
    """

    family: str
    variant: str
    dof_names: tuple[str, ...]
    parameter_names: tuple[str, ...]
    nominal: Mapping[str, float]
    p: ca.SX = field(repr=False)
    M: ca.SX = field(repr=False)
    D: ca.SX = field(repr=False)
    K: ca.SX = field(repr=False)
    description: str = ""
    tmd_names: tuple[str, ...] = ()
    # (dof, kg) pairs overriding the diagonal mass as the reference of a TMD's mass ratio (an FE
    # host: the target mode's effective mass at that DOF); empty for the other families.
    reference_masses: tuple[tuple[str, float], ...] = ()

    def with_reference_masses(self, masses: Mapping[str, float], description: str | None = None) -> SymbolicModel:
        """The same model with mass-ratio reference masses at some DOFs."""
        import dataclasses

        return dataclasses.replace(self, nominal=dict(self.nominal),
                                   reference_masses=tuple((k, float(v)) for k, v in masses.items()),
                                   description=self.description if description is None else description)

    def __post_init__(self) -> None:
        object.__setattr__(self, "nominal", MappingProxyType(dict(self.nominal)))
        missing = set(self.parameter_names) - set(self.nominal)
        if missing:
            raise ValueError(f"nominal values missing for {sorted(missing)}")
        if self.p.numel() != len(self.parameter_names):
            raise ValueError("p and parameter_names differ in length")

    @property
    def n_dof(self) -> int:
        return len(self.dof_names)

    @property
    def name(self) -> str:
        """Display name, e.g. ``friction_2dof (springs) + 1 TMD``."""
        base = self.family + (f" ({self.variant})" if self.variant else "")
        return base + (f" + {len(self.tmd_names)} TMD" if self.tmd_names else "")

    @property
    def host_dof_names(self) -> tuple[str, ...]:
        return self.dof_names[: self.n_dof - len(self.tmd_names)]

    @property
    def drift_target(self) -> str:
        """The parameter the drift factor ``ky_drift`` scales (see :mod:`tmd_design.core.drift`)."""
        return DRIFT_TARGETS[self.family]

    def index(self, parameter: str) -> int:
        """Position of ``parameter`` in ``p``; KeyError with the known names otherwise."""
        try:
            return self.parameter_names.index(parameter)
        except ValueError:
            raise KeyError(
                f"model {self.name} has no parameter {parameter!r}; "
                f"known: {', '.join(self.parameter_names)}"
            ) from None

    @cached_property
    def matrices_function(self) -> ca.Function:
        """``casadi.Function`` p -> (M, D, K)."""
        return ca.Function("mdk", [self.p], [self.M, self.D, self.K], ["p"], ["M", "D", "K"])

    @cached_property
    def state_matrix_expr(self) -> ca.SX:
        return state_matrix_sx(self.M, self.D, self.K)

    @cached_property
    def state_function(self) -> ca.Function:
        """``casadi.Function`` p -> A."""
        return ca.Function("A", [self.p], [self.state_matrix_expr], ["p"], ["A"])

    def parameter_vector(self, values: Mapping[str, float] | None = None) -> np.ndarray:
        """Nominal parameter vector with ``values`` overriding some entries."""
        values = dict(values or {})
        for key in values:
            self.index(key)
        return np.array([float(values.get(n, self.nominal[n])) for n in self.parameter_names])

    def parameter_batch(self, columns: Mapping[str, Sequence[float] | np.ndarray]) -> np.ndarray:
        """(N, n_p) batch: nominal everywhere except the given columns (all of length N)."""
        lengths = {len(np.atleast_1d(v)) for v in columns.values()} or {1}
        if len(lengths) != 1:
            raise ValueError(f"columns differ in length: {sorted(lengths)}")
        N = lengths.pop()
        P = np.tile(self.parameter_vector(), (N, 1))
        for key, vals in columns.items():
            P[:, self.index(key)] = np.atleast_1d(np.asarray(vals, dtype=float))
        return P

    def evaluate(self, values: Mapping[str, float] | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Numeric (M, D, K) at the nominal point with ``values`` overriding."""
        M, D, K = self.matrices_function(self.parameter_vector(values))
        return np.array(M), np.array(D), np.array(K)

    @cached_property
    def _dense_state_function(self) -> ca.Function:
        return densified(self.state_function)

    @cached_property
    def _dense_matrices_function(self) -> ca.Function:
        return densified(self.matrices_function)

    def state_matrices(self, P: np.ndarray) -> np.ndarray:
        """State matrices of a batch of parameter vectors, shape (N, 2n, 2n), in one CasADi call."""
        return dense_batch(self._dense_state_function, np.atleast_2d(P))[0]

    def matrices_batch(self, P: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M, D, K) stacks of shape (N, n, n) for a batch of parameter vectors."""
        M, D, K = dense_batch(self._dense_matrices_function, np.atleast_2d(P))
        return M, D, K

    def substitute(self, values: Mapping[str, ca.SX | float]) -> tuple[ca.SX, ca.SX, ca.SX]:
        """M, D, K with some parameters replaced by expressions (e.g. design variables)."""
        args = [values.get(n, self.nominal[n]) for n in self.parameter_names]
        for key in values:
            self.index(key)
        M, D, K = self.matrices_function(ca.vertcat(*args))
        return M, D, K
