"""How many LAPACK checks a design affords, from the size of host + TMDs.

One eigendecomposition of the state matrix costs about (2 n)^3: 6 us at 3 DOFs, 6 ms at 65 DOFs
on this project's 2-core machine (benchmarks/RESULTS.md). The counts that default to ``auto``
keep their full value up to ``FULL_DOF`` DOFs (every shipped 2-DOF problem, the seed study's
numbers unchanged) and shrink like 1 / n^3 beyond, down to a floor that still resolves a
growth-rate curve between the optimisation samples: the dense verification grid (refined at its
worst local maxima by :mod:`.refine` in any case) and the box screening of the optimality
record. The counts used are reported with every design (``n_dense``, ``screened_points``).
"""

from __future__ import annotations

FULL_DOF = 8  # host + TMD DOFs up to which every count keeps its full default
DENSE_POINTS_FULL, DENSE_POINTS_FLOOR = 2001, 101
DENSE_POINTS_2D_FULL, DENSE_POINTS_2D_FLOOR = 201, 31
SCREEN_POINTS_FLOOR = 24  # plus 8 per free design variable


def _scale(n_dof: int) -> float:
    return min(1.0, (FULL_DOF / max(1, n_dof)) ** 3)


def _odd(x: float) -> int:
    n = int(round(x))
    return n if n % 2 else n + 1


def dense_points(requested: int | str, n_dof: int) -> int:
    """Points of the 1-D dense grid: ``requested``, or for ``"auto"`` 2001 scaled by the size."""
    if requested != "auto":
        return int(requested)
    return max(DENSE_POINTS_FLOOR, _odd(DENSE_POINTS_FULL * _scale(n_dof)))


def dense_points_2d(requested: int | str, n_dof: int) -> int:
    """Points per axis of a dense grid over two or more uncertain axes (``"auto"``: 201 scaled)."""
    if requested != "auto":
        return int(requested)
    return max(DENSE_POINTS_2D_FLOOR, _odd(DENSE_POINTS_2D_FULL * _scale(n_dof) ** 0.5))


def screening_points(full: int, n_dof: int, n_free: int) -> int:
    """Designs in the box screening: ``full`` scaled by the size, at least 24 + 8 per variable."""
    return int(min(full, max(SCREEN_POINTS_FLOOR + 8 * n_free, round(full * _scale(n_dof)))))


def screening_drift_stride(n_dof: int, n_samples: int) -> int:
    """Every k-th drift sample screens the box (a subset: the bound stays a lower bound)."""
    if n_dof <= FULL_DOF or n_samples <= 7:
        return 1
    return max(1, (n_samples - 1) // 6)
