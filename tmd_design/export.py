"""The designed system out of tmd_design: M, D, K of the host with a design's TMDs, and its state space.

>>> ss = state_space(result, "min_max_growth")          # doctest: +SKIP
>>> ss.to_control()                                 # python-control StateSpace, if installed
>>> ss.to_scipy()                                   # scipy.signal.StateSpace

States are the DOF displacements [m] then velocities [m/s] (named ``x_<dof>`` and ``v_<dof>``);
inputs a force [N] at every DOF (``f_<dof>``); outputs the displacements then the velocities, so
``C`` is the identity and ``D`` zero. Frequencies of the eigenvalues of ``A`` are in rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .core.tmd import stamp_tmd
from .spec.problem import design_aliases


@dataclass(frozen=True)
class SecondOrder:
    """M q'' + D q' + K q = f with named DOFs (SI)."""

    M: np.ndarray = field(repr=False)
    D: np.ndarray = field(repr=False)
    K: np.ndarray = field(repr=False)
    dof_names: tuple[str, ...]


@dataclass(frozen=True)
class StateSpace:
    """x' = A x + B u, y = C x + D u with named states, inputs and outputs."""

    A: np.ndarray = field(repr=False)
    B: np.ndarray = field(repr=False)
    C: np.ndarray = field(repr=False)
    D: np.ndarray = field(repr=False)
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]

    def to_scipy(self):
        """A ``scipy.signal.StateSpace``."""
        from scipy.signal import StateSpace as SciPySS

        return SciPySS(self.A, self.B, self.C, self.D)

    def to_control(self):
        """A python-control ``StateSpace`` with the state, input and output names (ImportError if absent)."""
        import control

        return control.ss(self.A, self.B, self.C, self.D, states=list(self.states), inputs=list(self.inputs),
                          outputs=list(self.outputs))


def second_order(result, design: str = "no_tmd") -> SecondOrder:
    """The host of a :class:`~tmd_design.pipeline.ProblemResult` with the TMDs of ``design`` (a design
    name or an alias such as ``optimised``)."""
    design = design_aliases(result.problem).get(design, design) if design not in result.designs else design
    if design not in result.designs:
        raise KeyError(f"unknown design '{design}'; this run has: {', '.join(result.designs)}")
    host = result.host if result.host is not None else result.model
    tmds = result.designs[design]
    n, a = len(host.dof_names), len(tmds)
    M, D, K = (np.zeros((n + a, n + a)) for _ in range(3))
    M[:n, :n], D[:n, :n], K[:n, :n] = host.M, host.D, host.K
    for i, t in enumerate(tmds):
        stamp_tmd(M, D, K, host.dof_names.index(t["dof"]), n + i, t["m_kg"], t["k_N_per_m"], t["d_N_s_per_m"])
    return SecondOrder(M, D, K, tuple(host.dof_names) + tuple(t["name"] for t in tmds))


def state_space(result, design: str = "no_tmd") -> StateSpace:
    """The first-order form of :func:`second_order` (forces in, displacements and velocities out)."""
    s = second_order(result, design)
    n = len(s.dof_names)
    Minv = np.linalg.inv(s.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ s.K, -Minv @ s.D]])
    B = np.vstack([np.zeros((n, n)), Minv])
    states = tuple(f"x_{d}" for d in s.dof_names) + tuple(f"v_{d}" for d in s.dof_names)
    return StateSpace(A, B, np.eye(2 * n), np.zeros((2 * n, n)), states, tuple(f"f_{d}" for d in s.dof_names), states)


def write_exports(result, folder: Path) -> list[Path]:
    """``designs/<name>.npz`` (M, D, K, A, B, C, D_ss, names) for the host and every design."""
    out = []
    target = Path(folder) / "designs"
    target.mkdir(exist_ok=True)
    for name in result.designs:
        s, ss = second_order(result, name), state_space(result, name)
        p = target / f"{name}.npz"
        np.savez(p, M=s.M, D=s.D, K=s.K, A=ss.A, B=ss.B, C=ss.C, D_ss=ss.D, dof_names=np.array(s.dof_names),
                 states=np.array(ss.states), inputs=np.array(ss.inputs))
        out.append(p)
    return out
