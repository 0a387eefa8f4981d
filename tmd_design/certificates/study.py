"""Run the certificates of a :class:`~tmd_design.spec.certificates.CertificatesSpec` on one design."""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import replace

from ..core import Drift
from ..models.base import SymbolicModel
from ..progress import RunOptions, status
from ..spec.certificates import CertificatesSpec
from .interval import (
    decay_rate_bisection,
    drift_family,
    grid_decay_rate,
    prepare_interval,
    widest_stable_half_width,
)
from .lmi import LMISettings, widest_certified_interval
from .polynomial import drift_polynomial
from .result import CertificatesResult


def run_certificates(
    model: SymbolicModel,
    spec: CertificatesSpec,
    values: Mapping[str, float] | None = None,
    reference_omega_rad_per_s: float | None = None,
    options: RunOptions = RunOptions(),
) -> CertificatesResult:
    """Frozen-time certificate (with grid reference and timing) and the LMI certificates.

    ``spec.reference_omega_rad_per_s`` wins over ``reference_omega_rad_per_s`` (the problem's default).
    """
    w = spec.reference_omega_rad_per_s or reference_omega_rad_per_s
    drift = Drift.resolve(spec.parameter, model.drift_target)
    fam = drift_family(model, drift, values, w)
    status(f"certificates: frozen-time interval {spec.range} of {drift.parameter}", options)
    t0 = time.perf_counter()
    poly = drift_polynomial(fam)
    frozen = decay_rate_bisection(prepare_interval(fam, spec.range, poly), spec.decay_rate_rtol)
    t_cert = time.perf_counter() - t0
    t_grid = None
    if spec.grid_points:
        t0 = time.perf_counter()
        frozen = replace(frozen, grid=grid_decay_rate(fam, spec.range, spec.grid_points))
        t_grid = time.perf_counter() - t0
    widest = widest_stable_half_width(fam, spec.frozen_max_half_width, polynomial=poly)
    lmi = None
    if spec.lmi.enabled:
        settings = LMISettings(
            max_condition=spec.lmi.max_condition,
            rtol_decay=spec.lmi.decay_rate_rtol,
            width_tolerance=spec.lmi.width_tolerance,
            max_half_width=spec.lmi.max_half_width,
        )
        lmi = widest_certified_interval(
            model, drift, spec.range, values, fam.reference_omega_rad_per_s,
            spec.lmi.min_decay_rate_per_s, settings, options,
        )
    return CertificatesResult(
        frozen=frozen, lmi=lmi, frozen_widest_half_width=widest,
        certificate_time_s=t_cert, grid_time_s=t_grid, frozen_max_half_width=spec.frozen_max_half_width,
    )
