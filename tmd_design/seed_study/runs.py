"""The seed's own time-domain runs on its base model, defined with the public time-domain API.

* ``mu_0.2``, ``mu_0.362``, ``mu_0.4``: the linear model in the stable, critical (the exact
  critical friction is 181/500) and unstable regimes;
* ``geometric_mu_0.5``: the geometric nonlinear model at mu = 0.5 with both friction-normal
  variants (designs ``geometric_consistent``, ``geometric_seed``) beside the linear model
  (design ``linear``);
* ``ky_oscillating``: k_y(t) = 25 + 5 sin(2 pi t) N/m at mu = 0.5, with its Floquet exponent.

The initial perturbation is x(0) = ``initial_displacement_m``; the seed gives neither it nor the
anchor distance L of the geometric model (ours: 0.01 m and 1 m). The durations are shorter than
the seed's plots: long enough for the claims (regimes 20 s, critical 100 s, nonlinear 40 s).
"""

from __future__ import annotations

from ..core import Design
from ..core.design import NO_TMD
from ..floquet import FloquetResult, floquet
from ..models import SymbolicModel
from ..progress import RunOptions, progress
from ..timedomain import (
    GeometricOscillator,
    IntegratorOptions,
    ParameterVariation,
    RunResult,
    Scenario,
    TimeDomainStudy,
    analyse,
    run_designs,
    simulate,
    simulate_geometric,
)

CRITICAL_MU = 0.362
REGIMES = (0.2, CRITICAL_MU, 0.4)
GEOMETRIC = "geometric_mu_0.5"
KY_OSCILLATING = "ky_oscillating"
FRICTION_NORMALS = ("consistent", "seed")


def _check_springs(base: SymbolicModel) -> None:
    if base.family != "friction_2dof" or base.variant != "springs":
        raise ValueError("the seed's time-domain runs need the friction_2dof 'springs' model (the seed's base model)")


def regime_runs(base: SymbolicModel, options: RunOptions = RunOptions(),
                integrator: IntegratorOptions = IntegratorOptions(), regime_duration_s: float = 20.0,
                critical_duration_s: float = 100.0, initial_displacement_m: float = 0.01) -> tuple[RunResult, ...]:
    """The linear model at mu = 0.2, 0.362 (``critical_duration_s``) and 0.4, undamped as given."""
    runs = []
    for mu in progress(REGIMES, "seed regimes", options, total=len(REGIMES)):
        name = f"mu_{mu:g}"
        sc = Scenario(name, critical_duration_s if mu == CRITICAL_MU else regime_duration_s, parameters={"mu": mu},
                      initial_displacement_m={"x": initial_displacement_m},
                      description=f"seed base model, mu = {mu:g}, x(0) = {initial_displacement_m:g} m")
        traj, ta, sig = simulate(base, sc, integrator)
        runs.append(analyse(name, NO_TMD, traj, ta, sig, description=sc.description))
    return tuple(runs)


def geometric_runs(base: SymbolicModel, options: RunOptions = RunOptions(),
                   integrator: IntegratorOptions = IntegratorOptions(), duration_s: float = 40.0,
                   anchor_distance_m: float = 1.0, initial_displacement_m: float = 0.01) -> tuple[RunResult, ...]:
    """The geometric nonlinear model at mu = 0.5 (both friction normals), then the linear model."""
    _check_springs(base)
    sc = Scenario(GEOMETRIC, duration_s, parameters={"mu": 0.5}, initial_displacement_m={"x": initial_displacement_m},
                  description=f"geometric nonlinear model, mu = 0.5, anchor at L = {anchor_distance_m:g} m, "
                              f"x(0) = {initial_displacement_m:g} m")
    runs = []
    for normal in progress(FRICTION_NORMALS, "seed geometric model", options, total=len(FRICTION_NORMALS)):
        g = GeometricOscillator(dict(base.nominal), anchor_distance_m, normal)
        traj, ta, sig = simulate_geometric(g, sc, integrator, name=f"geometric_{normal}")
        runs.append(analyse(sc.name, f"geometric_{normal}", traj, ta, sig, description=sc.description,
                            anchor_distance_m=anchor_distance_m))
    traj, ta, sig = simulate(base, sc, integrator)
    runs.append(analyse(sc.name, "linear", traj, ta, sig, description=sc.description))
    return tuple(runs)


def seed_time_domain(base: SymbolicModel, options: RunOptions = RunOptions(),
                     integrator: IntegratorOptions = IntegratorOptions(), anchor_distance_m: float = 1.0,
                     initial_displacement_m: float = 0.01) -> TimeDomainStudy:
    """The regime runs and the geometric runs (module docstring) as one study."""
    runs = regime_runs(base, options, integrator, initial_displacement_m=initial_displacement_m)
    runs += geometric_runs(base, options, integrator, anchor_distance_m=anchor_distance_m,
                           initial_displacement_m=initial_displacement_m)
    return TimeDomainStudy("seed_time_domain", runs)


def ky_oscillation_run(base: SymbolicModel, options: RunOptions = RunOptions(),
                       duration_s: float = 30.0) -> RunResult:
    """k_y(t) = 25 + 5 sin(2 pi t) N/m at mu = 0.5 from x(0) = 1 mm, no TMD."""
    sc = Scenario(KY_OSCILLATING, duration_s, (ParameterVariation("ky_N_per_m", "25 + 5*sin(2*pi*t)", "absolute"),),
                  {"mu": 0.5}, {"x": 0.001})
    return run_designs(base, [Design(NO_TMD)], [sc], options, name=KY_OSCILLATING).runs[0]


def ky_oscillation_floquet(base: SymbolicModel) -> FloquetResult:
    """Floquet exponent of k_y(t) = 25 + 5 sin(2 pi t) N/m at mu = 0.5."""
    return floquet(base, "ky_N_per_m", 25.0, 5.0, 1.0, "absolute", {"mu": 0.5})
