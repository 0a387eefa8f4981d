"""Tuned mass dampers attached to named degrees of freedom of a host model.

Each TMD adds one DOF (its mass, displacement measured absolutely) joined to its host DOF by a
spring k and a damper d. In the state of the combined model the TMD DOFs follow the host's, in the
order given. The symbolic parameters are SI: ``{name}_m_kg``, ``{name}_k_N_per_m``,
``{name}_d_N_s_per_m``. Ratio parameterisations convert with :func:`tmd_si` / :func:`tmd_ratios`:

    mass_ratio    = m / m_host                 (m_host: host mass at the attachment DOF)
    tuning_ratio  = sqrt(k / m) / omega_ref    (omega_ref: reference frequency, rad/s)
    damping_ratio = d / (2 m sqrt(k / m))      (the TMD's own critical damping)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import casadi as ca

from .base import SymbolicModel


@dataclass(frozen=True)
class TMDAttachment:
    """Where a TMD sits and its nominal SI values."""

    name: str
    dof: str
    m_kg: float
    k_N_per_m: float
    d_N_s_per_m: float


# The seed's recommended TMD: (mass ratio, tuning ratio, damping ratio) = 5 %, tuned to the
# reference frequency, 10 % damping.
SEED_TMD_RATIOS = (0.05, 1.0, 0.10)


def tmd_si(mass_ratio, tuning_ratio, damping_ratio, host_mass_kg, omega_ref_rad_per_s):
    """(m [kg], k [N/m], d [N s/m]) from ratios; accepts floats or CasADi expressions."""
    m = mass_ratio * host_mass_kg
    omega = tuning_ratio * omega_ref_rad_per_s
    return m, m * omega**2, 2.0 * damping_ratio * m * omega


def tmd_ratios(m_kg, k_N_per_m, d_N_s_per_m, host_mass_kg, omega_ref_rad_per_s):
    """(mass_ratio, tuning_ratio, damping_ratio) from SI values; inverse of :func:`tmd_si`."""
    omega = (k_N_per_m / m_kg) ** 0.5
    return m_kg / host_mass_kg, omega / omega_ref_rad_per_s, d_N_s_per_m / (2.0 * m_kg * omega)


def tmd_parameter_names(name: str) -> tuple[str, str, str]:
    return (f"{name}_m_kg", f"{name}_k_N_per_m", f"{name}_d_N_s_per_m")


def with_tmds(host: SymbolicModel, tmds: Sequence[TMDAttachment]) -> SymbolicModel:
    """Host model extended by one DOF per TMD; the host's parameters keep their names."""
    if not tmds:
        return host
    names = [t.name for t in tmds]
    if len(set(names)) != len(names):
        raise ValueError(f"TMD names must be unique, got {names}")
    n_host, n = host.n_dof, host.n_dof + len(tmds)
    q = ca.SX.sym("q", 3 * len(tmds))
    M = ca.SX.zeros(n, n)
    D = ca.SX.zeros(n, n)
    K = ca.SX.zeros(n, n)
    M[:n_host, :n_host] = host.M
    D[:n_host, :n_host] = host.D
    K[:n_host, :n_host] = host.K
    extra_names: list[str] = []
    nominal = dict(host.nominal)
    for i, t in enumerate(tmds):
        if t.dof not in host.dof_names:
            raise KeyError(f"TMD {t.name!r}: host has no DOF {t.dof!r}; DOFs: {', '.join(host.dof_names)}")
        j, r = host.dof_names.index(t.dof), n_host + i
        m, k, d = q[3 * i], q[3 * i + 1], q[3 * i + 2]
        M[r, r] = m
        for X, c in ((K, k), (D, d)):
            X[j, j] += c
            X[r, r] += c
            X[j, r] -= c
            X[r, j] -= c
        pn = tmd_parameter_names(t.name)
        extra_names.extend(pn)
        nominal.update(zip(pn, (t.m_kg, t.k_N_per_m, t.d_N_s_per_m)))
    return SymbolicModel(
        name=f"{host.name}+{len(tmds)}tmd",
        dof_names=host.dof_names + tuple(names),
        parameter_names=host.parameter_names + tuple(extra_names),
        nominal=nominal,
        p=ca.vertcat(host.p, q),
        M=M,
        D=D,
        K=K,
        description=host.description + f", with {len(tmds)} TMD(s) on " + ", ".join(t.dof for t in tmds),
    )


def host_mass(host: SymbolicModel, dof: str) -> float:
    """Nominal host mass at ``dof`` (diagonal entry of M), the reference for mass ratios."""
    M, _, _ = host.evaluate()
    return float(M[host.dof_names.index(dof), host.dof_names.index(dof)])
