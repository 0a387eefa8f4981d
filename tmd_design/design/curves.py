"""The curves and maps of a design report, computed once with LAPACK after the design.

* drift curves: the worst growth rate over the tolerance corners against the first uncertain axis
  (601 points; the other axes at mid-range), for the optimum and every baseline;
* the optimum's root locus against that axis (301 points, nominal corner);
* with one TMD, two stability maps over (mass ratio, damping ratio): at the optimum's tuning and
  at tuning ratio 1 (41 x 41 designs, worst over the optimisation drift samples, nominal corner).

Those counts hold up to :data:`.budget.FULL_DOF` DOFs of host and TMDs (the maps' up to
:data:`.budget.MAP_FULL_DOF`); a larger host gets fewer points (:func:`.budget.curve_points`,
:func:`.budget.map_points`), so that its figures cost about what they cost at that size instead of
growing with the cube of the host. Every value drawn is still an exact LAPACK value; the report
states each map's grid.
"""

from __future__ import annotations

import numpy as np

from ..models import state_matrix
from ..stability import sorted_eigenvalues
from . import budget
from .baselines import single_tmd_space
from .result import DesignCurves, DesignResult, DriftCurve, StabilityMap
from .scenarios import scenario_product, tolerance_corners
from .verify import Evaluator, host_growth


def _size(s, result: DesignResult) -> int:
    return s.host.n_dof + result.space.n_tmd


def _line(s, n: int, corners: np.ndarray):
    """Scenarios along the first uncertain axis (n points), the others at mid-range."""
    counts = [n] + [1] * (len(s.axes) - 1)
    return scenario_product(s.host, s.axes, corners, counts=counts, sampling="uniform")


def drift_curves(s, result: DesignResult, n: int | None = None) -> tuple[DriftCurve, ...]:
    """The optimum's and every baseline's worst growth rate along the first uncertain axis."""
    n = n or budget.curve_points(budget.DRIFT_CURVE_POINTS_FULL, _size(s, result))

    def curve(label, x, space, corners, dashed=False):
        scen = _line(s, n, corners)
        g = Evaluator(s.host, space).growth(x, scen)[0].reshape(n, -1).max(axis=1)
        return DriftCurve(label, scen.uncertain[:: corners.shape[0], 0], g, dashed)

    out = [curve(f"optimum ({result.objective})", result.x, result.space, s.corners)]
    for b in result.baselines:
        if b.x is None:
            scen = _line(s, n, np.ones((1, 0)))
            out.append(DriftCurve("no TMD", scen.uncertain[:, 0], host_growth(s.host, scen), dashed=True))
            continue
        sp = b.space or result.space
        corners = s.corners if sp.n_tmd == result.space.n_tmd else tolerance_corners({}, sp.n_tmd)
        out.append(curve(b.name, b.x, sp, corners))
    return tuple(out)


def root_locus(s, result: DesignResult, n: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(r, eigenvalues (N, n_dof)) of the optimum at the nominal tolerance corner."""
    n = n or budget.curve_points(budget.ROOT_LOCUS_POINTS_FULL, _size(s, result))
    scen = _line(s, n, np.ones((1, 3 * result.space.n_tmd)))
    M, D, K = (Z[0] for Z in Evaluator(s.host, result.space).matrices(result.x, scen))
    return scen.uncertain[:, 0], sorted_eigenvalues(state_matrix(M, D, K))


def stability_map(s, result: DesignResult, tuning_ratio: float, title: str, n: int | None = None) -> StabilityMap:
    """Worst case over the optimisation drift samples on a (mass, damping) grid at one tuning ratio."""
    sp, x = result.space, result.x
    scen = scenario_product(s.host, s.axes, np.ones((1, 3)))
    n = n or budget.map_points(_size(s, result), len(scen))
    m_lo, m_hi = sp.bounds_of(0, "mass_ratio")
    mr = np.linspace(m_lo, max(m_hi, 1.2 * x[0]), n)
    zr = np.linspace(*sp.bounds_of(0, "damping_ratio"), n)
    Mg, Zg = np.meshgrid(mr, zr, indexing="ij")
    X = np.stack([Mg.ravel(), np.full(Mg.size, tuning_ratio), Zg.ravel()], axis=1)
    W = Evaluator(s.host, single_tmd_space(sp, x[:3])).worst(X, scen).reshape(n, n)
    return StabilityMap(title, float(tuning_ratio), mr, zr, W, drift_samples=len(scen),
                        full_points=budget.MAP_POINTS_FULL)


def design_curves(s, result: DesignResult) -> DesignCurves:
    """Everything the report draws for ``result`` (``s``: the design's prepared setup)."""
    if not s.axes:  # nothing uncertain: no axis to draw along
        return DesignCurves("", (), np.zeros(0), np.zeros((0, 0)))
    r, lam = root_locus(s, result)
    maps, markers = (), ()
    if result.space.n_tmd == 1:
        maps = (stability_map(s, result, float(result.x[1]), "optimal tuning"),
                stability_map(s, result, 1.0, "tuning ratio 1"))
        markers = (("optimum", *map(float, result.x[:3])),) + tuple(
            (b.name, *map(float, b.x[:3])) for b in result.baselines if b.x is not None)
    return DesignCurves(s.axes[0].parameter, drift_curves(s, result), r, lam, maps, markers)
