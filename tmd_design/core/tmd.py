"""One tuned mass damper: where it sits, its SI values and what its ratios refer to.

A TMD adds one DOF (its mass, displacement measured absolutely) joined to its host DOF by a spring
k and a damper d. Its three ratios are defined once, here:

    mass_ratio    = m / m_host                 (m_host: host mass at the attachment DOF)
    tuning_ratio  = sqrt(k / m) / omega_ref    (omega_ref = 2 pi reference_frequency_hz)
    damping_ratio = d / (2 m sqrt(k / m))      (the TMD's own critical damping)

In a symbolic model the TMD's parameters are ``{name}_m_kg``, ``{name}_k_N_per_m`` and
``{name}_d_N_s_per_m`` (:func:`tmd_parameter_names`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

RATIOS = ("mass_ratio", "tuning_ratio", "damping_ratio")


def tmd_si(mass_ratio, tuning_ratio, damping_ratio, host_mass_kg, omega_ref_rad_per_s):
    """(m [kg], k [N/m], d [N s/m]) from ratios; accepts floats, arrays or CasADi expressions."""
    m = mass_ratio * host_mass_kg
    omega = tuning_ratio * omega_ref_rad_per_s
    return m, m * omega**2, 2.0 * damping_ratio * m * omega


def tmd_ratios(m_kg, k_N_per_m, d_N_s_per_m, host_mass_kg, omega_ref_rad_per_s):
    """(mass_ratio, tuning_ratio, damping_ratio) from SI values; inverse of :func:`tmd_si`."""
    omega = (k_N_per_m / m_kg) ** 0.5
    return m_kg / host_mass_kg, omega / omega_ref_rad_per_s, d_N_s_per_m / (2.0 * m_kg * omega)


def tmd_parameter_names(name: str) -> tuple[str, str, str]:
    """The symbolic parameter names of TMD ``name`` in a model (SI)."""
    return (f"{name}_m_kg", f"{name}_k_N_per_m", f"{name}_d_N_s_per_m")


@dataclass(frozen=True)
class TMD:
    """A TMD on host DOF ``dof``: SI values plus the references of its ratios.

    Parameters
    ----------
    name, dof
        TMD name (a parameter-name prefix) and the host DOF it is attached to.
    m_kg, k_N_per_m, d_N_s_per_m
        Mass, spring and damper.
    host_mass_kg
        Host mass at ``dof``, the reference of ``mass_ratio``.
    reference_frequency_hz
        The frequency ``tuning_ratio`` refers to (for a TMD given in SI without one: its own
        natural frequency, so its tuning ratio is 1).
    """

    name: str
    dof: str
    m_kg: float
    k_N_per_m: float
    d_N_s_per_m: float
    host_mass_kg: float
    reference_frequency_hz: float

    @classmethod
    def from_ratios(cls, name: str, dof: str, mass_ratio: float, tuning_ratio: float, damping_ratio: float,
                    host_mass_kg: float, reference_frequency_hz: float) -> TMD:
        """The TMD with the given ratios (see the module docstring for their definitions)."""
        w = 2.0 * math.pi * reference_frequency_hz
        m, k, d = tmd_si(mass_ratio, tuning_ratio, damping_ratio, host_mass_kg, w)
        return cls(name, dof, float(m), float(k), float(d), float(host_mass_kg), float(reference_frequency_hz))

    @property
    def reference_omega_rad_per_s(self) -> float:
        return 2.0 * math.pi * self.reference_frequency_hz

    @property
    def ratios(self) -> tuple[float, float, float]:
        """(mass_ratio, tuning_ratio, damping_ratio)."""
        r = tmd_ratios(self.m_kg, self.k_N_per_m, self.d_N_s_per_m, self.host_mass_kg, self.reference_omega_rad_per_s)
        return tuple(float(v) for v in r)

    @property
    def mass_ratio(self) -> float:
        return self.ratios[0]

    @property
    def tuning_ratio(self) -> float:
        return self.ratios[1]

    @property
    def damping_ratio(self) -> float:
        return self.ratios[2]

    @property
    def frequency_hz(self) -> float:
        """Natural frequency sqrt(k / m) / (2 pi) [Hz]."""
        return math.sqrt(self.k_N_per_m / self.m_kg) / (2.0 * math.pi)

    @property
    def si(self) -> tuple[float, float, float]:
        """(m_kg, k_N_per_m, d_N_s_per_m)."""
        return (self.m_kg, self.k_N_per_m, self.d_N_s_per_m)

    @property
    def parameter_names(self) -> tuple[str, str, str]:
        return tmd_parameter_names(self.name)

    def with_ratios(self, **ratios: float) -> TMD:
        """The same TMD with some ratios replaced (the others kept)."""
        unknown = set(ratios) - set(RATIOS)
        if unknown:
            raise KeyError(f"unknown TMD ratio(s) {sorted(unknown)}; known: {', '.join(RATIOS)}")
        r = dict(zip(RATIOS, self.ratios))
        r.update(ratios)
        return TMD.from_ratios(self.name, self.dof, r["mass_ratio"], r["tuning_ratio"], r["damping_ratio"],
                               self.host_mass_kg, self.reference_frequency_hz)

    def with_si(self, m_kg: float, k_N_per_m: float, d_N_s_per_m: float) -> TMD:
        return replace(self, m_kg=float(m_kg), k_N_per_m=float(k_N_per_m), d_N_s_per_m=float(d_N_s_per_m))

    def describe(self) -> dict:
        """Ratios and SI values (JSON-ready); the row every table of TMDs is made of."""
        mr, tr, zr = self.ratios
        return {"name": self.name, "dof": self.dof, "mass_ratio": mr, "tuning_ratio": tr, "damping_ratio": zr,
                "m_kg": float(self.m_kg), "k_N_per_m": float(self.k_N_per_m), "d_N_s_per_m": float(self.d_N_s_per_m),
                "frequency_hz": self.frequency_hz, "host_mass_kg": float(self.host_mass_kg),
                "reference_frequency_hz": float(self.reference_frequency_hz)}


def stamp_tmd(M, D, K, j: int, r: int, m, k, d) -> None:
    """Add a TMD (mass m at row r, spring k and damper d to host DOF j) to M, D, K in place.

    Works on CasADi SX, on numpy stacks and on torch tensors (the last two axes are the matrix axes), so the
    symbolic model and the numeric verification share one topology.
    """
    symbolic = type(M).__module__.startswith("casadi")  # CasADi SX indexes 2-D only; no import needed here

    def at(a: int, b: int) -> tuple:
        return (a, b) if symbolic else (..., a, b)

    M[at(r, r)] = m
    for X, c in ((K, k), (D, d)):
        X[at(j, j)] += c
        X[at(r, r)] += c
        X[at(j, r)] -= c
        X[at(r, j)] -= c
