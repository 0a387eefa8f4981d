"""Dimensionless groups of the friction oscillator: the seed's two and the ones it misses.

Seed groups (general coupling angle a, s = sin a, c = cos a, nondimensional K* = K / k_y):

    Pi1 = mu KN,    Pi2 = w1 / w2 = sqrt(K11* / K22*),
    K11* = Kx + Ks c^2,  K22* = Ky + Ks s^2 (+ KN for the contact model).

(The seed writes K22* = 1 + Ks s^2 + KN, the contact model; in the springs model the normal force
comes from the y springs, KN = Ky + Ks s^2 = K22*, and no KN is added.)

Why two groups are not enough. With diagonal M and D and TMDs hung from single DOFs, every term of
det(lambda^2 M + lambda D + K) that uses K12 also uses K21 (the only cycle through the x-y edge),
so the eigenvalues depend on the couplings only through the product

    K12* K21* = (-Ks s c + mu KN)(-Ks s c).

Scaling time by the uncoupled normal frequency w2 = sqrt(K22*) w0 turns K*/K22* into
[[Pi2^2, .], [., 1]] with the product

    kappa = K12* K21* / K22*^2 = Pi3 (Pi3 - Pi1 / K22*),   Pi3 = Ks s c / K22*,

so the growth rate sigma / w2 of the undamped 2-DOF is a function of (Pi2, kappa) only, and with
damping and TMDs of (Pi2, kappa, D_x / sqrt(K22*), D_y / sqrt(K22*), m_R, gamma / sqrt(K22*),
zeta_t). Pi1 alone is not: at fixed Pi1 and Pi2, Pi3 and K22* still move kappa (and K22* the time
scale and damping groups). The undamped boundaries are closed forms in kappa:

    flutter  (discriminant = 0): (Pi2^2 - 1)^2 + 4 kappa = 0,
    divergence (det K = 0):      Pi2^2 - kappa = 0,

i.e. in the seed's plane, Pi1_flutter = K22* [(Pi2^2 - 1)^2 + 4 Pi3^2] / (4 Pi3) and
Pi1_divergence = K22* (Pi3^2 - Pi2^2) / Pi3, for a slice with Pi3 and K22* held fixed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from ..core import TMD
from .scales import NondimensionalProblem, ReferenceScales, stiffness_entries


def canonical_tmd(tmd: TMD, frequency_scale: float) -> TMD:
    """``tmd`` in the w2 time scale: its tuning ratio refers to w2 = ``frequency_scale`` w0 (the
    reference frequency scaled), so ``tuning_ratio`` is w_t / w2; mass and damping ratios stay."""
    return replace(tmd, reference_frequency_hz=frequency_scale * tmd.reference_frequency_hz)


@dataclass(frozen=True)
class PiGroups:
    """The seed's groups, the missing ones, and the complete (canonical) set of one problem.

    ``tmds_seed`` are the problem's TMDs (ratios to m and w0); ``tmds_canonical`` the same TMDs
    with their tuning ratios referred to w2 (:func:`canonical_tmd`).
    """

    family: str
    pi1: float
    pi2: float
    pi3: float
    friction_ratio: float
    coupling_product: float
    frequency_scale: float
    K11: float
    K22: float
    KN: float
    Dx: float
    Dy: float
    delta_x: float
    delta_y: float
    tmds_seed: tuple[TMD, ...]
    tmds_canonical: tuple[TMD, ...]


def pi_groups(problem: NondimensionalProblem) -> PiGroups:
    """All groups of ``problem``; see the module docstring for the definitions."""
    k11, k12, k21, k22 = stiffness_entries(problem.family, problem.host)
    a = np.radians(problem.host["alpha_deg"])
    kn = problem.KN
    om2 = float(np.sqrt(k22))
    pi3 = problem.host["Ks"] * np.sin(a) * np.cos(a) / k22
    pi1 = problem.host["mu"] * kn
    return PiGroups(
        family=problem.family,
        pi1=float(pi1),
        pi2=float(np.sqrt(k11 / k22)),
        pi3=float(pi3),
        friction_ratio=float(pi1 / k22),
        coupling_product=float(k12 * k21 / k22**2),
        frequency_scale=om2,
        K11=k11,
        K22=k22,
        KN=float(kn),
        Dx=problem.host["Dx"],
        Dy=problem.host["Dy"],
        delta_x=problem.host["Dx"] / om2,
        delta_y=problem.host["Dy"] / om2,
        tmds_seed=problem.tmds,
        tmds_canonical=tuple(canonical_tmd(t, om2) for t in problem.tmds),
    )


def seed_pi2(Kx, Ks, alpha_deg, Ky=1.0, KN=0.0):
    """The seed's Pi2 for a general angle: sqrt((Kx + Ks c^2) / (Ky + Ks s^2 + KN)).

    Pass KN = 0 for the springs model (no contact spring in K22)."""
    a = np.radians(alpha_deg)
    return np.sqrt((Kx + Ks * np.cos(a) ** 2) / (Ky + Ks * np.sin(a) ** 2 + KN))


def critical_coupling_product(pi2):
    """Undamped flutter boundary: kappa_c = -(Pi2^2 - 1)^2 / 4 (flutter for kappa < kappa_c)."""
    pi2 = np.asarray(pi2, dtype=float)
    return -((pi2**2 - 1.0) ** 2) / 4.0


def divergence_coupling_product(pi2):
    """Undamped divergence boundary: kappa_d = Pi2^2 (divergence for kappa > kappa_d)."""
    return np.asarray(pi2, dtype=float) ** 2


def undamped_flutter_pi1(pi2, pi3: float, K22: float):
    """Pi1 on the undamped flutter boundary at fixed Pi3, K22*: K22 [(Pi2^2-1)^2 + 4 Pi3^2] / (4 Pi3).

    Infinite where Pi3 = 0 (no coupling spring: friction cannot couple the modes)."""
    pi2 = np.asarray(pi2, dtype=float)
    with np.errstate(divide="ignore"):
        return K22 * ((pi2**2 - 1.0) ** 2 + 4.0 * pi3**2) / (4.0 * pi3)


def undamped_divergence_pi1(pi2, pi3: float, K22: float):
    """Pi1 on the undamped divergence boundary (det K = 0) at fixed Pi3, K22*."""
    pi2 = np.asarray(pi2, dtype=float)
    with np.errstate(divide="ignore"):
        return K22 * (pi3**2 - pi2**2) / pi3


def undamped_growth_rate(pi2, kappa):
    """Closed-form spectral abscissa sigma / w2 of the undamped 2-DOF, a function of (Pi2, kappa).

    s = lambda^2 solves s^2 + (Pi2^2 + 1) s + (Pi2^2 - kappa) = 0. Complex s (flutter):
    sigma = sqrt((|s| + Re s) / 2) with |s| = sqrt(Pi2^2 - kappa); a positive real s (divergence):
    sigma = sqrt(s); otherwise 0.
    """
    p2 = np.asarray(pi2, dtype=float) ** 2
    kappa = np.asarray(kappa, dtype=float)
    tr, det = p2 + 1.0, p2 - kappa
    disc = (p2 - 1.0) ** 2 + 4.0 * kappa
    with np.errstate(invalid="ignore"):
        flutter = np.sqrt(np.maximum((np.sqrt(np.abs(det)) - tr / 2.0) / 2.0, 0.0))
        s_plus = (-tr + np.sqrt(np.maximum(disc, 0.0))) / 2.0
        diverge = np.sqrt(np.maximum(s_plus, 0.0))
    return np.where(disc < 0, flutter, diverge)


def slice_point(problem: NondimensionalProblem, pi1: float, pi2: float) -> NondimensionalProblem:
    """The problem moved to (Pi1, Pi2) by changing Kx and mu only (Pi3, K22*, KN and D fixed)."""
    a = np.radians(problem.host["alpha_deg"])
    _, _, _, k22 = stiffness_entries(problem.family, problem.host)
    kx = pi2**2 * k22 - problem.host["Ks"] * np.cos(a) ** 2
    return problem.with_host(Kx=float(kx), mu=float(pi1 / problem.KN))


def realise_seed_groups(
    family: str, pi1: float, pi2: float, Ks: float, alpha_deg: float, KN: float | None,
    Dx: float, Dy: float, tmds: Sequence[TMD], scales: ReferenceScales,
) -> NondimensionalProblem:
    """A problem with the seed's groups (Pi1, Pi2, D_i, m_R, gamma, zeta) and free Ks, alpha, KN.

    ``tmds`` refer to ``scales`` (e.g. :attr:`PiGroups.tmds_seed` of a problem on them)."""
    host = {"Kx": 0.0, "Ky": 1.0, "Ks": Ks, "alpha_deg": alpha_deg, "mu": 0.0, "Dx": Dx, "Dy": Dy}
    if family == "contact":
        host["KN"] = float(KN)
    base = NondimensionalProblem(family, scales, host, tuple(tmds))
    return slice_point(base, pi1, pi2)


def realise_canonical_groups(
    family: str, pi2: float, kappa: float, Ks: float, alpha_deg: float, KN: float | None,
    delta_x: float, delta_y: float, tmds: Sequence[TMD], scales: ReferenceScales,
) -> NondimensionalProblem:
    """A problem with the complete set (Pi2, kappa, delta_i, m_R, gamma/sqrt(K22), zeta) fixed.

    ``tmds`` are canonical (tuning ratios to w2, :attr:`PiGroups.tmds_canonical`); the new
    problem's TMDs keep their ratios m_R, w_t / w2 and zeta_t on its own w2. Ks, alpha (and KN)
    are free; mu follows from kappa = Pi3 (Pi3 - mu KN / K22), which needs Pi3 != 0."""
    host = {"Kx": 0.0, "Ky": 1.0, "Ks": Ks, "alpha_deg": alpha_deg, "mu": 0.0, "Dx": 0.0, "Dy": 0.0}
    if family == "contact":
        host["KN"] = float(KN)
    probe = NondimensionalProblem(family, scales, host)
    g = pi_groups(probe)
    if g.pi3 == 0.0:
        raise ValueError("kappa cannot be set without a coupling spring (Pi3 = 0)")
    om2 = g.frequency_scale
    friction_ratio = (g.pi3**2 - kappa) / g.pi3
    nd = tuple(scales.tmd(t.name, t.dof, t.mass_ratio, t.tuning_ratio * om2, t.damping_ratio) for t in tmds)
    moved = slice_point(probe, friction_ratio * g.K22, pi2)
    return moved.with_host(Dx=delta_x * om2, Dy=delta_y * om2).with_tmds(nd)
