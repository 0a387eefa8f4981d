"""Frozen result objects of the stability certificates: plain data, rendered by
:mod:`tmd_design.report.render.certificates`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

NOT_A_PROOF = (
    "A failed LMI (infeasible or unverified) is not a proof of instability: a common quadratic "
    "Lyapunov function is sufficient, not necessary, for stability under arbitrary time variation."
)


@dataclass(frozen=True)
class RootSummary:
    """Real roots in r of one certificate polynomial (constant coefficient or Delta_{N-1})."""

    root_free: bool
    roots: tuple[float, ...]
    min_signed_value: float
    tolerance: float
    degree_bound: int


@dataclass(frozen=True)
class IntervalCertificate:
    """Frozen-time certificate: spectral abscissa <= -decay_rate for every r in the interval.

    ``certified`` holds iff the shifted polynomial is Hurwitz at ``point_r`` (LAPACK and the
    Hurwitz minors agree) and neither its constant coefficient nor Delta_{N-1} has a real root
    in the interval (no root can cross Re lambda = -decay_rate without one of them vanishing).
    """

    parameter: str
    interval: tuple[float, float]
    reference_omega_rad_per_s: float
    decay_rate_per_s: float
    certified: bool
    reason: str
    point_r: float
    point_spectral_abscissa_per_s: float
    constant_coefficient: RootSummary
    hurwitz_determinant: RootSummary


@dataclass(frozen=True)
class GridDecayRate:
    """Sampled reference: -max over an r grid of the LAPACK spectral abscissa."""

    n_points: int
    decay_rate_per_s: float
    worst_r: float
    r: np.ndarray = field(repr=False)
    spectral_abscissa_per_s: np.ndarray = field(repr=False)


@dataclass(frozen=True)
class DecayRateCertificate:
    """Certified frozen-time decay rate over an interval by bisection on the shift beta.

    ``decay_rate_per_s`` is the largest certified beta found, a lower bound of the true decay rate
    -max_r spectral abscissa. ``upper_bound_per_s`` is a proven upper bound: minus the LAPACK
    spectral abscissa at ``upper_bound_at_r``, the worst point found by a grid and a bounded local
    maximisation over the interval, so the bracket [decay_rate, upper_bound] contains the truth.
    ``rejected_per_s`` is where the root-free test first failed in the bisection: not a proof (the
    test is conservative near a root of the Hurwitz determinant), only where the bisection stopped.
    A certified decay rate above the proven upper bound contradicts itself and is reported as not
    certified.
    """

    parameter: str
    interval: tuple[float, float]
    reference_omega_rad_per_s: float
    certified: bool
    decay_rate_per_s: float | None
    upper_bound_per_s: float | None
    iterations: int
    rtol: float
    reason: str
    certificate: IntervalCertificate
    grid: GridDecayRate | None = None
    upper_bound_at_r: float | None = None
    rejected_per_s: float | None = None

    @property
    def grid_relative_difference(self) -> float | None:
        """(grid - certified) / grid; >= 0 up to rounding since a grid can only overestimate."""
        if self.grid is None or self.decay_rate_per_s is None:
            return None
        g = self.grid.decay_rate_per_s
        return float((g - self.decay_rate_per_s) / abs(g)) if g != 0 else None


@dataclass(frozen=True)
class LMISolve:
    """One cvxpy/Clarabel solve of the vertex Lyapunov LMIs, with an independent numpy check.

    ``vertex_margins`` are max eig((A_v + beta I)^T P + P (A_v + beta I)) / max eig(P) in
    nondimensional time (must be < 0); ``p_min_eig`` must be > 0.
    """

    interval: tuple[float, float]
    decay_rate_per_s: float
    status: str
    verified: bool
    p_min_eig: float | None
    p_condition: float | None
    vertex_margins: tuple[float, ...]
    solve_time_s: float

    @property
    def certified(self) -> bool:
        return self.status in ("optimal", "optimal_inaccurate") and self.verified


@dataclass(frozen=True)
class LMICertificate:
    """Common quadratic Lyapunov certificates for arbitrarily fast variation of r.

    ``interval_decay_rate_per_s`` is certified on the requested interval (None if no beta >= 0
    was certified there); the widest symmetric interval [1 - w, 1 + w] certified with decay rate
    ``min_decay_rate_per_s`` and the decay rate certified on it follow. ``note`` says what a
    failure does not prove.
    """

    parameter: str
    solver: str
    reference_omega_rad_per_s: float
    interval: tuple[float, float]
    interval_certified: bool
    interval_decay_rate_per_s: float | None
    min_decay_rate_per_s: float
    widest_half_width: float | None
    widest_interval: tuple[float, float] | None
    widest_decay_rate_per_s: float | None
    max_half_width: float
    width_tolerance: float
    solves: tuple[LMISolve, ...]
    note: str = NOT_A_PROOF

    @property
    def statuses(self) -> dict[str, int]:
        """Number of solves per solver status, in order of first appearance."""
        out: dict[str, int] = {}
        for s in self.solves:
            out[s.status] = out.get(s.status, 0) + 1
        return out

    @property
    def worst_certified_vertex_margin(self) -> float | None:
        """Largest (least negative) vertex margin over the certified solves; None if none certified."""
        certified = [s for s in self.solves if s.certified]
        return None if not certified else float(max(max(s.vertex_margins) for s in certified))


@dataclass(frozen=True)
class CertificatesResult:
    """The certificates of one design: frozen time (with the grid reference), the LMIs, timings."""

    kind: ClassVar[str] = "certificate"

    def plot(self, ax=None):
        """The certified bound against the drift with the LAPACK grid on the given axis or a new figure; returns the figure."""
        from ..report.render.certificates import draw_certificate

        return draw_certificate(self, ax)

    frozen: DecayRateCertificate
    lmi: LMICertificate | None
    frozen_widest_half_width: float | None
    certificate_time_s: float
    grid_time_s: float | None
    frozen_max_half_width: float = 0.9  # search cap of frozen_widest_half_width

    @property
    def frozen_widest_at_search_cap(self) -> bool:
        """The widest frozen-time interval reached the search cap (wider may hold)."""
        return self.frozen_widest_half_width == self.frozen_max_half_width


@dataclass(frozen=True)
class CertificatesStudy:
    """Result of the ``certificates`` stage: the certificates of each named design, in order."""

    kind: ClassVar[str] = "certificates"
    entries: tuple[tuple[str, CertificatesResult], ...]

    def get(self, name: str) -> CertificatesResult:
        """The certificates of design ``name``."""
        for n, r in self.entries:
            if n == name:
                return r
        raise KeyError(f"no certificates for design {name!r}; designs: {', '.join(n for n, _ in self.entries)}")
