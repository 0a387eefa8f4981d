"""Tuned mass dampers attached to named degrees of freedom of a host model (CasADi SX).

Each TMD adds one DOF (its mass, displacement measured absolutely) joined to its host DOF by a
spring k and a damper d; in the combined model the TMD DOFs follow the host's, in the order given.
The symbolic parameters are SI (``{name}_m_kg``, ``{name}_k_N_per_m``, ``{name}_d_N_s_per_m``);
the TMD type and its ratios are defined in :mod:`tmd_design.core.tmd`.
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca

from ..core.tmd import TMD, stamp_tmd, tmd_parameter_names  # stamp_tmd re-exported for the models
from .base import SymbolicModel


def with_tmds(host: SymbolicModel, tmds: Sequence[TMD]) -> SymbolicModel:
    """Host model extended by one DOF per TMD; the host's parameters keep their names."""
    if not tmds:
        return host
    if host.tmd_names:
        raise ValueError(f"model {host.name} already carries TMDs {host.tmd_names}: attach to the bare host")
    names = [t.name for t in tmds]
    if len(set(names)) != len(names):
        raise ValueError(f"TMD names must be unique, got {names}")
    n_host, n = host.n_dof, host.n_dof + len(tmds)
    q = ca.SX.sym("q", 3 * len(tmds))
    M, D, K = ca.SX.zeros(n, n), ca.SX.zeros(n, n), ca.SX.zeros(n, n)
    M[:n_host, :n_host] = host.M
    D[:n_host, :n_host] = host.D
    K[:n_host, :n_host] = host.K
    extra_names: list[str] = []
    nominal = dict(host.nominal)
    for i, t in enumerate(tmds):
        if t.dof not in host.dof_names:
            raise KeyError(f"TMD {t.name!r}: host has no DOF {t.dof!r}; DOFs: {', '.join(host.dof_names)}")
        stamp_tmd(M, D, K, host.dof_names.index(t.dof), n_host + i, q[3 * i], q[3 * i + 1], q[3 * i + 2])
        pn = tmd_parameter_names(t.name)
        extra_names.extend(pn)
        nominal.update(zip(pn, t.si))
    return SymbolicModel(
        family=host.family,
        variant=host.variant,
        dof_names=host.dof_names + tuple(names),
        parameter_names=host.parameter_names + tuple(extra_names),
        nominal=nominal,
        p=ca.vertcat(host.p, q),
        M=M,
        D=D,
        K=K,
        description=host.description + f", with {len(tmds)} TMD(s) on " + ", ".join(t.dof for t in tmds),
        tmd_names=tuple(names),
        reference_masses=host.reference_masses,
    )


def host_mass(host: SymbolicModel, dof: str) -> float:
    """The reference of a mass ratio at ``dof``: the host's stated reference mass there (an FE
    host: the target mode's effective mass), else the nominal diagonal entry of M."""
    stated = dict(host.reference_masses)
    if dof in stated:
        return stated[dof]
    M, _, _ = host.evaluate()
    return float(M[host.dof_names.index(dof), host.dof_names.index(dof)])
