"""Reversible nondimensionalisation of the 2-DOF friction oscillator (with TMDs), seed scales.

Scales (the seed's "Non-dimensional TMD" section): mass m (the host mass), stiffness k_y, frequency
w0 = sqrt(k_y / m), time tau = w0 t. Then

    M* = M / m,   D* = D / (m w0),   K* = K / (m w0^2) = K / k_y,   lambda_SI = w0 * lambda*,

so the nondimensional host has Kx = kx/ky, Ky = 1 (or the drift factor when w0 is held at a
reference k_y), Ks = kc/ky, KN = kn/ky (contact) or Ky + Ks sin^2 a (springs), D_i = d_i/(m w0),
and each TMD is given by m_R = m_t/m, gamma = sqrt(k_t/m_t)/w0 and zeta_t = d_t/(2 m_t w_t):
K_TMD* = m_R gamma^2, D_TMD* = 2 zeta_t gamma m_R. The stiffness matrix follows the mechanics of
:mod:`tmd_design.models.friction_2dof` (K12* = -Ks s c + mu KN, K21* = -Ks s c; the seed prints
+0.5 Ks in K12*, which is not symmetric at mu = 0).

TMDs are the one :class:`~tmd_design.core.TMD` type, in SI, referred to the problem's scales:
host_mass_kg = m and reference_frequency_hz = w0 / (2 pi). Their ratios (``TMD.ratios``) are then
exactly the groups m_R, gamma, zeta_t above, so no second, nondimensional TMD type is stored;
:meth:`ReferenceScales.tmd` builds one from its groups and :meth:`ReferenceScales.refer` re-refers
an SI TMD (same m, k, d) to the scales.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from types import MappingProxyType

import casadi as ca
import numpy as np

from ..core import TMD
from ..models import SymbolicModel, stamp_tmd, state_matrix
from ..models.friction_2dof import NORMAL_FORCE_MODELS

#: Host groups of the nondimensional model, in parameter-vector order (KN only for "contact").
HOST_GROUPS = ("Kx", "Ky", "Ks", "alpha_deg", "mu", "Dx", "Dy")
TMD_GROUPS = ("mass_ratio", "tuning_ratio", "damping_ratio")
DOFS = ("x", "y")
NONDIMENSIONAL_FAMILY = "friction_2dof_nondimensional"


@dataclass(frozen=True)
class ReferenceScales:
    """The three reference scales: mass [kg], stiffness [N/m] and w0 = sqrt(k/m) [rad/s]."""

    m_kg: float
    ky_N_per_m: float

    @property
    def omega0_rad_per_s(self) -> float:
        return float(np.sqrt(self.ky_N_per_m / self.m_kg))

    @property
    def damping_N_s_per_m(self) -> float:
        """Damping scale m w0."""
        return self.m_kg * self.omega0_rad_per_s

    @property
    def reference_frequency_hz(self) -> float:
        """w0 / (2 pi): the reference of the TMD tuning ratios."""
        return self.omega0_rad_per_s / (2.0 * math.pi)

    def tmd(self, name: str, dof: str, mass_ratio: float, tuning_ratio: float, damping_ratio: float) -> TMD:
        """The SI TMD with groups m_R = ``mass_ratio``, gamma = ``tuning_ratio`` (w_t / w0) and
        zeta_t = ``damping_ratio`` on these scales."""
        return TMD.from_ratios(name, dof, float(mass_ratio), float(tuning_ratio), float(damping_ratio), self.m_kg,
                               self.reference_frequency_hz)

    def refer(self, tmd: TMD) -> TMD:
        """``tmd`` (same SI m, k, d) with its ratios referred to these scales."""
        return replace(tmd, host_mass_kg=float(self.m_kg), reference_frequency_hz=self.reference_frequency_hz)

    def refers(self, tmd: TMD) -> bool:
        """Whether ``tmd``'s ratios are referred to these scales."""
        return tmd.host_mass_kg == self.m_kg and tmd.reference_frequency_hz == self.reference_frequency_hz


def tmd_stiffness_damping(tmd: TMD) -> tuple[float, float]:
    """(K_TMD*, D_TMD*) = (m_R gamma^2, 2 zeta gamma m_R) from the TMD's ratios."""
    mr, g, z = tmd.ratios
    return mr * g**2, 2.0 * z * g * mr


@dataclass(frozen=True)
class NondimensionalProblem:
    """A friction-oscillator problem in nondimensional variables, with the scales to invert it.

    ``family`` is the friction oscillator's normal-force variant (``"springs"`` or ``"contact"``).
    ``host`` maps the groups of :data:`HOST_GROUPS` (plus ``KN`` for ``family == "contact"``) to
    numbers; in the springs family KN = Ky + Ks sin^2 a is derived, not stored. ``tmds`` are SI
    TMDs referred to ``scales`` (see the module docstring; :meth:`ReferenceScales.refer`).
    """

    family: str
    scales: ReferenceScales
    host: Mapping[str, float]
    tmds: tuple[TMD, ...] = ()

    def __post_init__(self) -> None:
        if self.family not in NORMAL_FORCE_MODELS:
            raise ValueError(f"family must be one of {NORMAL_FORCE_MODELS}, got {self.family!r}")
        need = set(host_group_names(self.family))
        have = set(self.host)
        if need != have:
            raise ValueError(f"host groups of {self.family!r}: missing {sorted(need - have)}, "
                             f"unknown {sorted(have - need)}")
        for t in self.tmds:
            if t.dof not in DOFS:
                raise ValueError(f"TMD {t.name!r} on unknown DOF {t.dof!r}; DOFs: x, y")
            if not self.scales.refers(t):
                raise ValueError(f"TMD {t.name!r}: its ratios refer to host mass {t.host_mass_kg} kg and "
                                 f"{t.reference_frequency_hz} Hz, not to the scales (m = {self.scales.m_kg} kg, "
                                 f"w0 / 2 pi = {self.scales.reference_frequency_hz} Hz); use scales.refer(tmd)")
        object.__setattr__(self, "host", MappingProxyType({k: float(v) for k, v in self.host.items()}))
        object.__setattr__(self, "tmds", tuple(self.tmds))

    @property
    def omega0_rad_per_s(self) -> float:
        return self.scales.omega0_rad_per_s

    @property
    def KN(self) -> float:
        """Normal-force stiffness ratio (contact: kn/ky; springs: Ky + Ks sin^2 a)."""
        if self.family == "contact":
            return self.host["KN"]
        a = np.radians(self.host["alpha_deg"])
        return self.host["Ky"] + self.host["Ks"] * np.sin(a) ** 2

    def with_host(self, **groups: float) -> "NondimensionalProblem":
        """Copy with some host groups replaced (e.g. Kx, mu for a map slice)."""
        host = dict(self.host)
        for k in groups:
            if k not in host:
                raise KeyError(f"no host group {k!r}; known: {', '.join(host)}")
        host.update(groups)
        return replace(self, host=host)

    def with_tmds(self, tmds: Sequence[TMD]) -> "NondimensionalProblem":
        """Copy with other TMDs (referred to the same scales)."""
        return replace(self, tmds=tuple(tmds))

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Nondimensional (M*, D*, K*) as numpy arrays (host DOFs x, y then the TMDs)."""
        return nondimensional_matrices(self.family, self.host, self.tmds)

    def state_matrix(self) -> np.ndarray:
        return state_matrix(*self.matrices())

    def eigenvalues(self) -> np.ndarray:
        """Nondimensional eigenvalues lambda* (per unit tau); lambda_SI = w0 lambda*."""
        return np.linalg.eigvals(self.state_matrix())

    def growth_rate(self) -> float:
        """Nondimensional spectral abscissa max Re(lambda*) = sigma / w0."""
        return float(self.eigenvalues().real.max())

    def symbolic_model(self) -> SymbolicModel:
        """This problem as a :class:`SymbolicModel` whose parameters are the nondimensional groups."""
        return nondimensional_model(self.family, self.tmds, self.host)

    def parameter_values(self) -> dict[str, float]:
        """Values for :meth:`symbolic_model` parameters (host groups and TMD ratios)."""
        out = dict(self.host)
        for t in self.tmds:
            out.update(zip(tmd_group_names(t.name), t.ratios))
        return out


def host_group_names(family: str) -> tuple[str, ...]:
    return HOST_GROUPS + (("KN",) if family == "contact" else ())


def tmd_group_names(name: str) -> tuple[str, str, str]:
    return tuple(f"{name}_{g}" for g in TMD_GROUPS)  # type: ignore[return-value]


def _stiffness_entries(family, host, sin, cos):
    """(K11, K12, K21, K22) of the nondimensional host; works on floats, arrays and SX."""
    Ks, Ky = host["Ks"], host["Ky"]
    k11 = host["Kx"] + Ks * cos**2
    k22 = Ky + Ks * sin**2
    k21 = -Ks * sin * cos
    if family == "contact":
        kn = host["KN"]
        k22 = k22 + kn
    else:
        kn = k22
    return k11, k21 + host["mu"] * kn, k21, k22


def stiffness_entries(family: str, host: Mapping[str, float]) -> tuple[float, float, float, float]:
    """(K11*, K12*, K21*, K22*) of the host, with K12* = -Ks s c + mu KN and K21* = -Ks s c."""
    a = np.radians(host["alpha_deg"])
    return tuple(float(v) for v in _stiffness_entries(family, host, np.sin(a), np.cos(a)))  # type: ignore[return-value]


def nondimensional_matrices(
    family: str, host: Mapping[str, float], tmds: Sequence[TMD] = ()
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Numeric (M*, D*, K*) of the host groups plus TMDs (each one DOF, absolute coordinate).

    The TMDs enter through their ratios (m_R, gamma, zeta_t), whatever scales they refer to."""
    k11, k12, k21, k22 = stiffness_entries(family, host)
    n = 2 + len(tmds)
    M, D, K = np.eye(n), np.zeros((n, n)), np.zeros((n, n))
    K[:2, :2] = [[k11, k12], [k21, k22]]
    D[0, 0], D[1, 1] = host["Dx"], host["Dy"]
    for i, t in enumerate(tmds):
        stamp_tmd(M, D, K, DOFS.index(t.dof), 2 + i, t.mass_ratio, *tmd_stiffness_damping(t))
    return M, D, K


def nondimensional_model(
    family: str, tmds: Sequence[TMD] = (), nominal: Mapping[str, float] | None = None
) -> SymbolicModel:
    """The friction oscillator (+ TMDs) as a :class:`SymbolicModel` in nondimensional variables.

    Parameters are the host groups (``Kx, Ky, Ks, alpha_deg, mu, Dx, Dy`` and ``KN`` for contact)
    and ``{tmd}_mass_ratio``, ``{tmd}_tuning_ratio``, ``{tmd}_damping_ratio`` per TMD; time is tau.
    """
    names = list(host_group_names(family))
    for t in tmds:
        names.extend(tmd_group_names(t.name))
    values = {"Kx": 0.55, "Ky": 1.0, "Ks": 0.5, "alpha_deg": 45.0, "mu": 0.0, "Dx": 0.0, "Dy": 0.0, "KN": 0.0}
    values = {k: values[k] for k in host_group_names(family)}
    for t in tmds:
        values.update(zip(tmd_group_names(t.name), t.ratios))
    for key, val in (nominal or {}).items():
        if key not in values:
            raise KeyError(f"nondimensional {family} model has no parameter {key!r}")
        values[key] = float(val)
    p = ca.SX.sym("p", len(names))
    s = {nm: p[i] for i, nm in enumerate(names)}
    a = s["alpha_deg"] * ca.pi / 180.0
    k11, k12, k21, k22 = _stiffness_entries(family, s, ca.sin(a), ca.cos(a))
    n = 2 + len(tmds)
    M, D, K = ca.SX.eye(n), ca.SX.zeros(n, n), ca.SX.zeros(n, n)
    K[0, 0], K[0, 1], K[1, 0], K[1, 1] = k11, k12, k21, k22
    D[0, 0], D[1, 1] = s["Dx"], s["Dy"]
    for i, t in enumerate(tmds):
        mr, g, z = (s[nm] for nm in tmd_group_names(t.name))
        stamp_tmd(M, D, K, DOFS.index(t.dof), 2 + i, mr, mr * g**2, 2.0 * z * g * mr)
    # Its own family: the parameters are groups, not SI values, so no recipe or drift applies.
    return SymbolicModel(
        family=NONDIMENSIONAL_FAMILY,
        variant=family,
        tmd_names=tuple(t.name for t in tmds),
        dof_names=DOFS + tuple(t.name for t in tmds),
        parameter_names=tuple(names),
        nominal=values,
        p=p,
        M=M,
        D=D,
        K=K,
        description="nondimensional 2-DOF friction oscillator (tau = w0 t, w0 = sqrt(ky/m))",
    )


def nondimensionalise(
    model_values: Mapping[str, float],
    family: str = "springs",
    tmds: Sequence[TMD] = (),
    reference_ky_N_per_m: float | None = None,
) -> NondimensionalProblem:
    """SI friction-oscillator values (+ SI TMDs) -> :class:`NondimensionalProblem`.

    Parameters
    ----------
    model_values
        SI parameters of :func:`tmd_design.models.friction_oscillator` (``m_kg``, ``kx_N_per_m``,
        ..., ``kn_N_per_m`` for contact); missing ones take the seed defaults.
    family
        Normal-force model, ``"springs"`` or ``"contact"``.
    tmds
        SI TMDs on DOF ``"x"`` or ``"y"`` (referred to the scales: :meth:`ReferenceScales.refer`).
    reference_ky_N_per_m
        k_y defining w0; default the problem's own k_y (then Ky = 1). Give the nominal k_y to keep
        w0 fixed while k_y drifts (Ky = drift factor).
    """
    from ..models.friction_2dof import SEED_NOMINAL

    v = dict(SEED_NOMINAL)
    if family == "contact":
        v["kn_N_per_m"] = 0.0
    for key, val in model_values.items():
        if key not in v:
            raise KeyError(f"friction_2dof ({family}) has no parameter {key!r}")
        v[key] = float(val)
    ky_ref = float(v["ky_N_per_m"] if reference_ky_N_per_m is None else reference_ky_N_per_m)
    if not (v["m_kg"] > 0 and ky_ref > 0):
        raise ValueError("nondimensionalisation needs m_kg > 0 and a reference ky > 0")
    sc = ReferenceScales(v["m_kg"], ky_ref)
    dscale = sc.damping_N_s_per_m
    host = {
        "Kx": v["kx_N_per_m"] / ky_ref,
        "Ky": v["ky_N_per_m"] / ky_ref,
        "Ks": v["kc_N_per_m"] / ky_ref,
        "alpha_deg": v["alpha_deg"],
        "mu": v["mu"],
        "Dx": v["dx_N_s_per_m"] / dscale,
        "Dy": v["dy_N_s_per_m"] / dscale,
    }
    if family == "contact":
        host["KN"] = v["kn_N_per_m"] / ky_ref
    return NondimensionalProblem(family, sc, host, tuple(sc.refer(t) for t in tmds))


def dimensionalise(problem: NondimensionalProblem) -> tuple[dict[str, float], list[TMD]]:
    """Inverse of :func:`nondimensionalise`: SI model values and SI TMDs.

    The TMDs are rebuilt from their groups (m_R, gamma, zeta_t) on the scales, so a round trip
    measures the conversion both ways; they refer to the scales (host mass m, w0 / (2 pi))."""
    sc, h = problem.scales, problem.host
    ky, dscale = sc.ky_N_per_m, sc.damping_N_s_per_m
    values = {
        "m_kg": sc.m_kg,
        "kx_N_per_m": h["Kx"] * ky,
        "ky_N_per_m": h["Ky"] * ky,
        "kc_N_per_m": h["Ks"] * ky,
        "alpha_deg": h["alpha_deg"],
        "dx_N_s_per_m": h["Dx"] * dscale,
        "dy_N_s_per_m": h["Dy"] * dscale,
        "mu": h["mu"],
    }
    if problem.family == "contact":
        values["kn_N_per_m"] = h["KN"] * ky
    return values, [sc.tmd(t.name, t.dof, *t.ratios) for t in problem.tmds]


def dimensional_eigenvalues(lam_nondim: np.ndarray, scales: ReferenceScales) -> np.ndarray:
    """lambda_SI [1/s] = w0 lambda* (tau = w0 t)."""
    return scales.omega0_rad_per_s * np.asarray(lam_nondim)
