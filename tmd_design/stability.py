"""Complex-eigenvalue stability analysis with LAPACK (numpy), batched.

Conventions, labelled wherever printed:
* growth rate sigma = Re(lambda) [1/s]; the spectral abscissa is max sigma over all modes;
* frequency = Im(lambda) / (2 pi) [Hz] (the damped frequency);
* ``damping_ratio_classical`` = -Re(lambda) / |lambda|;
* ``damping_ratio_squeal`` = -2 Re(lambda) / |Im(lambda)| (complex eigenvalue analysis
  convention, about twice the classical value; negative means unstable).

Near mode coalescence A is defective and LAPACK eigenvalues carry errors of order
sqrt(eps) * |lambda|: :func:`neutral_tolerance` gives the threshold below which a growth rate is
indistinguishable from zero.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
from threadpoolctl import ThreadpoolController

SQRT_EPS = float(np.sqrt(np.finfo(float).eps))


# Stacks are split over the cores from about this much LAPACK work (matrices x size^3): numpy
# releases the GIL around each call, so threads give the same numbers faster. OpenBLAS's own
# threads are limited to one meanwhile (two levels of threads on 2 cores contend: 130x130 eig
# took 9.5 ms per matrix split, 9.0 ms not split, 4.5-5.8 ms split with one BLAS thread).
# Measured on 2 cores: 1.9x for 20000 6x6 matrices, 1.4-1.9x for 42 66x66 or 130x130; none for
# 42 34x34 (below the threshold the thread hand-off costs more than it saves).
PARALLEL_MIN_WORK = 2_000_000
# numpy releases the GIL around a stacked LAPACK loop only when matrices x size exceeds 500
# (measured on 2 threads: 4 130x130 matrices per thread ran 1.85x faster than in one thread, 3 per
# thread or a single matrix no faster, 6 34x34 no faster): smaller parts are not split off.
GIL_RELEASE_SIZE = 501
_POOL: ThreadPoolExecutor | None = None
_BLAS: ThreadpoolController | None = None


_THREADS: int | None = None  # set_threads: this process's share of the cores (forked workers)
_BLAS_LIMIT = None  # the BLAS limit set by set_threads, kept alive for the process's life


def _forget_pool() -> None:
    # A forked child inherits the pool object but not its threads: it must make its own.
    global _POOL, _BLAS
    _POOL, _BLAS = None, None


os.register_at_fork(after_in_child=_forget_pool)


def set_threads(count: int) -> None:
    """Use at most ``count`` threads for LAPACK batches in this process (and as many BLAS threads).

    For forked workers that share the cores with their siblings: two workers with two threads
    each (and OpenBLAS's spinning threads on top) made a 64-DOF design's parallel starts take
    7-30 s from run to run; one thread each, 7 s every time.
    """
    global _THREADS, _POOL, _BLAS_LIMIT
    _THREADS, _POOL = max(1, int(count)), None
    _BLAS_LIMIT = _blas().limit(limits=_THREADS, user_api="blas")


def _pool() -> ThreadPoolExecutor:
    global _POOL
    if _POOL is None:
        _POOL = ThreadPoolExecutor(_THREADS or max(1, min(len(os.sched_getaffinity(0)), 8)))
    return _POOL


def _blas() -> ThreadpoolController:
    global _BLAS
    if _BLAS is None:
        _BLAS = ThreadpoolController()
    return _BLAS


def batched(fn, A: np.ndarray):
    """``fn`` (a LAPACK routine over the last two axes) on a stack, in parallel chunks."""
    A = np.asarray(A)
    n = A.reshape(-1, *A.shape[-2:]).shape[0] if A.ndim >= 2 else 1
    if A.ndim < 3 or n < 2 or n * A.shape[-1] ** 3 < PARALLEL_MIN_WORK:
        return fn(A)
    # numpy's loop over a stack releases the GIL only above GIL_RELEASE_SIZE matrices x size:
    # a thread's part below it runs one thread at a time
    workers = min(_pool()._max_workers, n * A.shape[-1] // GIL_RELEASE_SIZE)
    if workers < 2:
        return fn(A)
    flat = A.reshape(-1, *A.shape[-2:])
    with _blas().limit(limits=1, user_api="blas"):
        parts = list(_pool().map(fn, np.array_split(flat, workers)))
    if isinstance(parts[0], tuple):
        return tuple(np.concatenate(p).reshape(A.shape[:-2] + p[0].shape[1:]) for p in zip(*parts))
    return np.concatenate(parts).reshape(A.shape[:-2] + parts[0].shape[1:])


def eigenvalues(A: np.ndarray) -> np.ndarray:
    """Eigenvalues of one (n, n) or a stack (N, n, n) of state matrices."""
    return batched(np.linalg.eigvals, np.asarray(A, dtype=float))


def spectral_abscissa(A: np.ndarray) -> np.ndarray | float:
    """max Re(lambda) of one state matrix (float) or of each in a stack (array)."""
    out = eigenvalues(A).real.max(axis=-1)
    return float(out) if np.ndim(out) == 0 else out


def neutral_tolerance_of(ev: np.ndarray) -> np.ndarray:
    """10 sqrt(eps) times the spectral radius of each eigenvalue set (last axis)."""
    return 10.0 * SQRT_EPS * np.abs(ev).max(axis=-1)


def first_extreme(values: np.ndarray, tol: float, which: str = "min") -> int:
    """Flat index of the first value (in grid order) within ``tol`` of the minimum (``"min"``) or
    maximum (``"max"``).

    A plain argmin picks among values equal up to rounding by their rounding: a growth-rate
    plateau (modes that do not interact share one damping), or a frequency gap that is zero over
    a whole flutter interval, moved a reported location by tens of grid cells between two CPUs'
    LAPACK kernels. Ties within the numerical tolerance go to the first point instead.
    """
    v = np.ravel(np.asarray(values, dtype=float))
    if which == "min":
        return int(np.flatnonzero(v <= v.min() + tol)[0])
    if which == "max":
        return int(np.flatnonzero(v >= v.max() - tol)[0])
    raise ValueError(f"which must be 'min' or 'max', got {which!r}")


def neutral_tolerance(A: np.ndarray) -> np.ndarray | float:
    """Growth rates below this are numerically zero: 10 sqrt(eps) times the spectral radius."""
    out = neutral_tolerance_of(eigenvalues(A))
    return float(out) if np.ndim(out) == 0 else out


def time_scale(A: np.ndarray) -> float:
    """Spectral radius [rad/s] of one state matrix, the nondimensional time scale (1 if it is 0)."""
    w = float(np.abs(eigenvalues(A)).max())
    return w if w > 0 else 1.0


def abscissa_and_tolerance(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(spectral abscissa, neutral tolerance) of a stack from one LAPACK pass."""
    ev = eigenvalues(A)
    return np.atleast_1d(ev.real.max(axis=-1)), np.atleast_1d(neutral_tolerance_of(ev))


@dataclass(frozen=True)
class Modes:
    """The modes of one state matrix: one entry per conjugate pair (or real eigenvalue).

    Sorted by ascending frequency; real eigenvalues (overdamped or divergent) have frequency 0.
    """

    eigenvalues: np.ndarray
    frequency_hz: np.ndarray
    omega_rad_per_s: np.ndarray
    growth_rate: np.ndarray
    damping_ratio_classical: np.ndarray
    damping_ratio_squeal: np.ndarray

    @property
    def spectral_abscissa(self) -> float:
        return float(self.growth_rate.max())

    @property
    def dominant(self) -> int:
        """Index of the mode with the largest growth rate."""
        return int(np.argmax(self.growth_rate))


def modes(A: np.ndarray) -> Modes:
    """Modes of one state matrix: keep Im >= 0 (one of each conjugate pair), sort by frequency."""
    ev = eigenvalues(A)
    tol = 10.0 * SQRT_EPS * max(1.0, float(np.abs(ev).max()))
    keep = ev[ev.imag >= -tol]
    # A real eigenvalue appears once; a pair once (its upper member). Real ones with tiny negative
    # imaginary noise were kept above; drop duplicates of pairs whose imag is ~0.
    keep = np.where(np.abs(keep.imag) <= tol, keep.real + 0j, keep)
    order = np.lexsort((keep.real, keep.imag))
    lam = keep[order]
    omega = np.abs(lam.imag)
    with np.errstate(divide="ignore", invalid="ignore"):
        zc = -lam.real / np.abs(lam)
        zs = np.where(omega > 0, -2.0 * lam.real / omega, np.copysign(np.inf, -lam.real))
    return Modes(
        eigenvalues=lam,
        frequency_hz=omega / (2 * np.pi),
        omega_rad_per_s=omega,
        growth_rate=lam.real,
        damping_ratio_classical=zc,
        damping_ratio_squeal=zs,
    )


def sorted_eigenvalues(A: np.ndarray) -> np.ndarray:
    """Eigenvalues of a stack with Im >= 0 kept and sorted by imaginary part, shape (N, n).

    Each row holds one eigenvalue per DOF (upper half-plane); for plotting root loci as the seed
    does (imaginary and real parts against the parameter). Real eigenvalue pairs (overdamped
    modes) are kept with Im = 0.
    """
    return upper_sorted(eigenvalues(A))


def upper_sorted(ev: np.ndarray) -> np.ndarray:
    """The Im >= 0 half of each eigenvalue set, sorted by imaginary part (see sorted_eigenvalues)."""
    ev = np.atleast_2d(ev)
    n = ev.shape[-1] // 2
    # Sort by imag descending; the upper n are the Im >= 0 members (real pairs split evenly).
    order = np.argsort(-ev.imag, axis=-1, kind="stable")
    top = np.take_along_axis(ev, order[:, :n], axis=-1)
    order2 = np.argsort(top.imag, axis=-1, kind="stable")
    return np.take_along_axis(top, order2, axis=-1)


def spectrum_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Hausdorff distance between two eigenvalue sets (order-free, unlike sorting complex numbers,
    whose order flips when real parts tie to rounding)."""
    a, b = np.asarray(a).ravel(), np.asarray(b).ravel()
    d = np.abs(a[:, None] - b[None, :])
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))
