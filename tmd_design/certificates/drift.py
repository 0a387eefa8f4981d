"""One-parameter drift family of a model, in nondimensional, mass-normalised coordinates.

The drift factor r multiplies one model parameter (a factor :class:`~tmd_design.core.Drift`):
``parameter = r * base`` with ``base`` its value in ``values`` (or the model's nominal).
Everything the certificates compute lives in nondimensional time tau = omega_ref t and
mass-normalised coordinates q~ = L^T q (M = L L^T):

    Kh(r) = L^-1 K(r) L^-T / omega_ref^2,   Dh(r) = L^-1 D(r) L^-T / omega_ref,
    Ah(r) = [[0, I], [-Kh, -Dh]],

a constant similarity transform of A / omega_ref, so eigenvalues are lambda / omega_ref and a
Lyapunov function found for Ah is one for A. This keeps characteristic-polynomial coefficients and
LMI entries O(1) (in SI at 1600 rad/s they would span 1e19).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType

import casadi as ca
import numpy as np

from ..core import Drift
from ..models.base import SymbolicModel
from ..stability import spectral_abscissa


@dataclass(frozen=True)
class DriftFamily:
    """A model with all parameters fixed except one, which is ``r * base_value``.

    Parameters
    ----------
    model
        The symbolic model.
    drift
        The drifting parameter, a factor drift (e.g. ``Drift("ky_N_per_m")``); the certificates'
        intervals are in factors of its base value.
    values
        Values overriding the model's nominal ones (e.g. a TMD's SI values).
    reference_omega_rad_per_s
        Reference frequency of the nondimensional time.
    """

    model: SymbolicModel = field(repr=False)
    drift: Drift
    values: Mapping[str, float]
    reference_omega_rad_per_s: float

    def __post_init__(self) -> None:
        if self.drift.kind != "factor":
            # the intervals, the widest [1 - w, 1 + w] and r = 1 as nominal all assume a factor
            raise ValueError(f"certificates need a factor drift, got kind {self.drift.kind!r}")
        self.model.index(self.parameter)
        object.__setattr__(self, "values", MappingProxyType({k: float(v) for k, v in self.values.items()}))
        for key in self.values:
            self.model.index(key)
        w = self.reference_omega_rad_per_s
        if not (np.isfinite(w) and w > 0):
            raise ValueError(f"reference_omega_rad_per_s must be finite and > 0, got {w}")

    @property
    def parameter(self) -> str:
        """Name of the drifting SI parameter (e.g. ``"ky_N_per_m"``)."""
        return self.drift.parameter

    @property
    def base_value(self) -> float:
        """Value of the drifting parameter at r = 1."""
        return float(self.values.get(self.parameter, self.model.nominal[self.parameter]))

    @property
    def n_dof(self) -> int:
        return self.model.n_dof

    def parameter_batch(self, r: np.ndarray) -> np.ndarray:
        """(N, n_p) parameter vectors at drift factors ``r``."""
        r = np.atleast_1d(np.asarray(r, dtype=float))
        P = np.tile(self.model.parameter_vector(self.values), (r.size, 1))
        P[:, self.model.index(self.parameter)] = self.drift.value(r, self.base_value)
        return P

    @cached_property
    def _substituted(self) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
        """(r, M, D, K) as SX of the drift factor alone; raises ValueError if M depends on r."""
        r = ca.SX.sym("r")
        subs: dict[str, ca.SX | float] = {
            n: float(self.values.get(n, self.model.nominal[n])) for n in self.model.parameter_names
        }
        subs[self.parameter] = self.drift.value(r, self.base_value)
        M, D, K = self.model.substitute(subs)
        if ca.depends_on(ca.vec(M), r):
            raise ValueError(f"the mass matrix depends on {self.parameter!r}: certificates need constant M")
        return r, M, D, K

    @cached_property
    def _mass_factor(self) -> np.ndarray:
        """L^-1 with M = L L^T; M must be constant in r, symmetric and positive definite."""
        M = np.array(ca.Function("M", [], [self._substituted[1]])()["o0"], dtype=float)
        if not np.allclose(M, M.T, rtol=1e-12, atol=0.0):
            raise ValueError("mass matrix is not symmetric")
        try:
            L = np.linalg.cholesky(M)
        except np.linalg.LinAlgError:
            raise ValueError("mass matrix is not positive definite") from None
        return np.linalg.inv(L)

    @cached_property
    def symbolic(self) -> tuple[ca.SX, ca.SX, ca.SX]:
        """(r, Dh(r), Kh(r)) as SX; raises ValueError unless M is constant and D, K affine in r."""
        r, _, D, K = self._substituted
        for label, X in (("damping", D), ("stiffness", K)):
            # Checked before any polynomial manipulation: ca.poly_coeff does not terminate on
            # non-polynomial expressions (e.g. 1/r).
            if ca.depends_on(ca.jacobian(ca.vec(X), r), r):
                raise ValueError(
                    f"the {label} matrix is not affine in {self.parameter!r}; the interval and "
                    "Lyapunov certificates need D and K affine in the drift parameter"
                )
        Li = ca.DM(self._mass_factor)
        w = self.reference_omega_rad_per_s
        Dh = ca.mtimes([Li, D, Li.T]) / w
        Kh = ca.mtimes([Li, K, Li.T]) / w**2
        return r, Dh, Kh

    def scaled_matrices(self, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(Dh, Kh) stacks of shape (N, n, n) at drift factors ``r`` (M must not depend on r)."""
        Li = self._mass_factor
        _, D, K = self.model.matrices_batch(self.parameter_batch(r))
        w = self.reference_omega_rad_per_s
        return Li @ D @ Li.T / w, Li @ K @ Li.T / w**2

    def state_matrices(self, r: np.ndarray) -> np.ndarray:
        """Nondimensional state matrices Ah(r), shape (N, 2n, 2n)."""
        Dh, Kh = self.scaled_matrices(r)
        N, n = Dh.shape[0], self.n_dof
        # the mass factor made M = I: no solve (models.state_matrix would do two per point)
        A = np.zeros((N, 2 * n, 2 * n))
        A[:, :n, n:] = np.eye(n)
        A[:, n:, :n] = -Kh
        A[:, n:, n:] = -Dh
        return A

    def spectral_abscissa(self, r: np.ndarray) -> np.ndarray:
        """Nondimensional spectral abscissa max Re(lambda) / omega_ref at each r (LAPACK)."""
        return np.atleast_1d(spectral_abscissa(self.state_matrices(r)))

    def affine_state_matrix(self, interval: tuple[float, float], rtol: float = 1e-10) -> tuple[np.ndarray, np.ndarray]:
        """(A0, A1) with Ah(r) = A0 + r A1, checked numerically on the interval.

        Raises ValueError if Ah is not affine in r (relative residual above ``rtol``).
        """
        r1, r2 = map(float, interval)
        Av = self.state_matrices(np.array([r1, r2]))
        A1 = (Av[1] - Av[0]) / (r2 - r1)
        A0 = Av[0] - r1 * A1
        probe = r1 + (r2 - r1) * np.array([0.5, 0.3, 0.9])
        Ap = self.state_matrices(probe)
        resid = np.abs(Ap - (A0 + probe[:, None, None] * A1)).max()
        scale = max(np.abs(Av).max(), 1.0)
        if resid > rtol * scale:
            raise ValueError(
                f"state matrix is not affine in {self.parameter!r} (relative residual {resid / scale:.2e}); "
                "the common-Lyapunov vertex test needs A(r) = A0 + r A1"
            )
        return A0, A1


def default_reference_omega(model: SymbolicModel, values: Mapping[str, float] | None = None) -> float:
    """Largest undamped natural frequency sqrt(eig(M^-1 K)) at the given values, rad/s.

    A fallback for models without a stated reference frequency; problems should pass theirs.
    """
    M, _, K = model.evaluate(values)
    ev = np.linalg.eigvals(np.linalg.solve(M, K))
    return float(np.sqrt(np.abs(ev).max()))
