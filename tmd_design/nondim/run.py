"""Run the nondimensional study of one friction_2dof problem from its YAML section."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..core import TMD
from ..models import friction_oscillator, with_tmds
from ..progress import RunOptions, status
from ..spec.nondim import NondimensionalSpec
from ..stability import spectrum_distance
from .maps import collapse_check, design_map, pi_map
from .pi_groups import pi_groups
from .result import MarkedPoint, NondimensionalResult
from .scales import dimensionalise, nondimensionalise


def round_trip_errors(
    model_values: Mapping[str, float], family: str, tmds: Sequence[TMD]
) -> tuple[float, float]:
    """(eigenvalue, parameter) relative errors of SI -> nondimensional -> SI.

    Eigenvalues: the SI CasADi model's against w0 times the nondimensional ones (sorted)."""
    nd = nondimensionalise(model_values, family, tmds)
    model = with_tmds(friction_oscillator(model_values, family), tmds)
    A = model.state_matrices(model.parameter_vector()[None, :])[0]
    lam_si = np.linalg.eigvals(A)
    lam_nd = nd.omega0_rad_per_s * nd.eigenvalues()
    eig_err = spectrum_distance(lam_si, lam_nd) / float(np.max(np.abs(lam_si)))
    back, back_tmds = dimensionalise(nd)
    errs = [abs(back[k] - float(v)) / max(abs(float(v)), 1e-300) for k, v in model_values.items() if v != 0]
    for a, b in zip(tmds, back_tmds):
        errs += [abs(getattr(a, f) - getattr(b, f)) / abs(getattr(a, f))
                 for f in ("m_kg", "k_N_per_m", "d_N_s_per_m") if getattr(a, f) != 0]
    return eig_err, float(max(errs) if errs else 0.0)


def run_nondimensional(
    spec: NondimensionalSpec,
    model_values: Mapping[str, float],
    family: str,
    tmds: Sequence[TMD],
    options: RunOptions,
    label: str = "problem",
) -> NondimensionalResult:
    """Nondimensionalise, map and collapse-check one problem (SI friction_2dof values + SI TMDs)."""
    status(f"nondimensional study of {label}", options)
    problem = nondimensionalise(model_values, family, tmds)
    eig_err, par_err = round_trip_errors(model_values, family, tmds)
    marks = tuple(MarkedPoint(m.label, m.pi1, m.pi2) for m in spec.marks)
    pm = pi_map(problem, spec.pi1_range, spec.pi2_range, spec.pi1_points, spec.pi2_points,
                spec.boundary_points, options, marks, label)
    dm = design_map(problem, spec.mass_ratio_range, spec.damping_ratio_range, spec.design_points, options,
                    spec.tuning_ratio, spec.tmd_dof)
    col = collapse_check(problem, spec.collapse_samples, spec.collapse_random_seed, options,
                         spec.collapse_coupling_ratio_range, spec.collapse_alpha_deg_range,
                         spec.collapse_contact_ratio_range, tuple(spec.collapse_families))
    return NondimensionalResult(
        label=label,
        omega0_rad_per_s=problem.omega0_rad_per_s,
        groups=pi_groups(problem),
        round_trip_eigenvalue_error=eig_err,
        round_trip_parameter_error=par_err,
        pi_map=pm,
        design_map=dm,
        collapse=col,
    )

