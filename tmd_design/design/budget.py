"""How many LAPACK checks a design affords, from the size of host + TMDs.

One eigendecomposition of the state matrix costs about (2 n)^3: 6 us at 3 DOFs, 6 ms at 65 DOFs
on this project's 2-core machine (benchmarks/RESULTS.md). The counts that default to ``auto``
keep their full value up to ``FULL_DOF`` DOFs (every shipped 2-DOF problem, the seed study's
numbers unchanged) and shrink like 1 / n^3 beyond, down to a floor that still resolves a
growth-rate curve between the optimisation samples: the dense verification grid (refined at its
worst local maxima by :mod:`.refine` in any case) and the box screening of the optimality
record. The counts used are reported with every design (``n_dense``, ``screened_points``). The
report's drift curves, root locus and stability maps (:mod:`.curves`) shrink beyond their own
sizes; the report states each map's grid.
"""

from __future__ import annotations

import math

FULL_DOF = 8  # host + TMD DOFs up to which every count keeps its full default
DENSE_POINTS_FULL, DENSE_POINTS_FLOOR = 2001, 101
DENSE_POINTS_2D_FULL, DENSE_POINTS_2D_FLOOR = 201, 31
SCREEN_POINTS_FLOOR = 24  # plus 8 per free design variable
# The report's curves along the drift axis (:mod:`.curves`): drift curves and root locus.
DRIFT_CURVE_POINTS_FULL, ROOT_LOCUS_POINTS_FULL, CURVE_POINTS_FLOOR = 601, 301, 101
# The report's (mass ratio, damping ratio) stability maps: points per axis. The full map, over 21
# drift samples at MAP_FULL_DOF DOFs, is the LAPACK work every larger host's map is given (measured
# before this budget: the two 41 x 41 maps took 6.2 s on a 16-DOF chain host, 30 s on a 32-DOF
# one, five and eighteen times the design itself). At FULL_DOF the FE disc's thin stable band
# (mass ratio 0.02-0.06 of 0.01-0.36) kept one or two rows of a 13 x 13 map: too coarse to read.
MAP_POINTS_FULL, MAP_POINTS_FLOOR, MAP_FULL_DOF, MAP_REFERENCE_SAMPLES = 41, 9, 12, 21
# The grid baseline (``baselines.grid_resolution: auto``): the one-TMD grid of 21 points per
# variable at FULL_DOF is the work every grid is given, so a grid over more variables or a larger
# host has fewer points per variable (at least 2, the box corners). Before, 21 per variable was
# the default for any TMD count: 21^6 designs with two TMDs, 3.8 GiB for the grid alone.
GRID_RESOLUTION_FULL, GRID_RESOLUTION_FLOOR = 21, 2
# differential_evolution: auto runs it where its LAPACK work (free variables x scenarios x
# size^3, with scipy's population and generations as set) is at most that of one TMD on a 16-DOF
# host with 105 scenarios, where it took 24 s (benchmarks/RESULTS.md section 8; 82 s at 32 DOFs).
DE_AUTO_MAX_WORK = 3 * 105 * 16**3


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


def curve_points(full: int, n_dof: int) -> int:
    """Points of a report curve along the drift axis: ``full`` up to ``FULL_DOF`` DOFs, scaled by
    the size beyond, at least 101."""
    return min(full, max(CURVE_POINTS_FLOOR, _odd(full * _scale(n_dof))))


def map_points(n_dof: int, n_samples: int) -> int:
    """Points per axis of a report's stability map over ``n_samples`` drift samples: 41 up to
    ``MAP_FULL_DOF`` DOFs; beyond, as many as keep the map's LAPACK work (points^2 x samples x
    size^3) at that of the 41 x 41 map over 21 samples at ``MAP_FULL_DOF``, at least 9."""
    if n_dof <= MAP_FULL_DOF:
        return MAP_POINTS_FULL
    work = (MAP_FULL_DOF / n_dof) ** 3 * MAP_REFERENCE_SAMPLES / max(1, n_samples)
    p = MAP_POINTS_FULL * math.sqrt(work)
    return int(min(MAP_POINTS_FULL, max(MAP_POINTS_FLOOR, _odd(p))))


def grid_resolution(requested: int | str, n_dof: int, n_free: int) -> int:
    """Points per free variable of the grid baseline: ``requested``, or for ``"auto"`` 21 for one
    TMD up to ``FULL_DOF`` DOFs, fewer for more variables or a larger host, at least 2."""
    if requested != "auto":
        return int(requested)
    designs = GRID_RESOLUTION_FULL**3 * _scale(n_dof)
    p = int(designs ** (1.0 / max(1, n_free)) + 1e-9)
    return max(GRID_RESOLUTION_FLOOR, min(GRID_RESOLUTION_FULL, p))


def de_work(n_dof: int, n_free: int, n_scenarios: int) -> int:
    """The LAPACK work of a differential-evolution run, up to its population and generations."""
    return n_free * n_scenarios * n_dof**3


def de_enabled(requested: bool | str, n_dof: int, n_free: int, n_scenarios: int) -> bool:
    """Whether the differential-evolution baseline runs: ``requested``, or for ``"auto"`` where
    its work is at most ``DE_AUTO_MAX_WORK``."""
    if requested != "auto":
        return bool(requested)
    return de_work(n_dof, n_free, n_scenarios) <= DE_AUTO_MAX_WORK
