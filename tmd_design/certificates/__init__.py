"""Stability certificates over a drift interval: frozen-time (exact, polynomial) and arbitrary
time variation (common quadratic Lyapunov function, cvxpy + Clarabel)."""

from .drift import DriftFamily, default_reference_omega
from .interval import (
    PreparedInterval,
    certified_decay_rate,
    certify_interval,
    decay_rate_bisection,
    drift_family,
    grid_decay_rate,
    prepare_interval,
    widest_stable_half_width,
)
from .lmi import LMISettings, lyapunov_certificate, solve_vertex_lmi, widest_certified_interval
from .polynomial import (
    DriftPolynomial,
    drift_polynomial,
    hurwitz_matrices,
    hurwitz_minors,
    numeric_coefficients,
    shift_matrix,
)
from .result import (
    NOT_A_PROOF,
    CertificatesResult,
    CertificatesStudy,
    DecayRateCertificate,
    GridDecayRate,
    IntervalCertificate,
    LMICertificate,
    LMISolve,
    RootSummary,
)
from .study import run_certificates

__all__ = [
    "NOT_A_PROOF",
    "CertificatesResult",
    "CertificatesStudy",
    "DecayRateCertificate",
    "DriftFamily",
    "DriftPolynomial",
    "GridDecayRate",
    "IntervalCertificate",
    "LMICertificate",
    "LMISettings",
    "LMISolve",
    "PreparedInterval",
    "RootSummary",
    "certified_decay_rate",
    "certify_interval",
    "decay_rate_bisection",
    "default_reference_omega",
    "drift_family",
    "drift_polynomial",
    "grid_decay_rate",
    "hurwitz_matrices",
    "hurwitz_minors",
    "lyapunov_certificate",
    "numeric_coefficients",
    "prepare_interval",
    "run_certificates",
    "shift_matrix",
    "solve_vertex_lmi",
    "widest_certified_interval",
    "widest_stable_half_width",
]
