"""Time-domain studies: scenarios x named TMD designs.

Entry points:

* :func:`run_designs` -- a host, named TMD designs (SI values) and scenarios -> :class:`TimeDomainStudy`;
* :func:`drift_scenarios_study` -- the seed's three drift presets for given designs, with the
  nominal stability and the Floquet exponent of each design beside the time series;
* :func:`run_spec` -- a problem's ``time_domain`` section.

The sentences that compare these numbers (findings) are written by the report
(:mod:`tmd_design.report.render.time_domain`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from ..core import DRIFT, REFERENCE_TMD_RATIOS, TMD, Design
from ..core.design import NO_TMD
from ..floquet import floquet
from ..models import SymbolicModel, host_mass, with_tmds
from ..progress import RunOptions, progress
from ..stability import spectral_abscissa
from .integrate import IntegratorOptions, simulate
from .nonlinear import GeometricOscillator, simulate_geometric
from .result import RunResult, TimeDomainStudy, analyse
from .scenarios import ParameterVariation, Scenario, drift_scenarios

__all__ = ["NO_TMD", "design_from_spec", "run_designs", "run_spec", "scenario_from_spec", "drift_scenarios_study",
           "reference_tmd_design"]


def reference_tmd_design(
    host: SymbolicModel, frequency_hz: float = 260.0, dof: str = "y", name: str = "reference_tmd",
    mass_ratio: float = REFERENCE_TMD_RATIOS[0], tuning_ratio: float = REFERENCE_TMD_RATIOS[1],
    damping_ratio: float = REFERENCE_TMD_RATIOS[2], tmd_name: str = "tmd1",
) -> Design:
    """The seed's TMD: 5 % mass ratio, 10 % damping ratio, tuned to the 260 Hz moan, on y."""
    tmd = TMD.from_ratios(tmd_name, dof, mass_ratio, tuning_ratio, damping_ratio, host_mass(host, dof), frequency_hz)
    return Design(name, (tmd,))


def run_designs(
    host: SymbolicModel,
    designs: Sequence[Design],
    scenarios: Sequence[Scenario],
    options: RunOptions = RunOptions(),
    integrator: IntegratorOptions = IntegratorOptions(),
    name: str = "designs",
    window_s: float | None = None,
) -> TimeDomainStudy:
    """Integrate every scenario for every design (host + its TMDs), with envelope analysis.

    Scenario ``parameters`` and variations refer to host parameters; TMD DOFs start at rest.
    """
    models = {d.name: with_tmds(host, list(d.tmds)) for d in designs}
    jobs = [(s, d) for s in scenarios for d in designs]
    runs = []
    for s, d in progress(jobs, "time domain", options, total=len(jobs)):
        traj, ta, sig = simulate(models[d.name], s, integrator, name=f"{s.name}:{d.name}")
        runs.append(analyse(s.name, d.name, traj, ta, sig, window_s, s.description))
    return TimeDomainStudy(name, tuple(runs))


def drift_scenarios_study(
    host: SymbolicModel,
    designs: Sequence[Design],
    parameter: str = DRIFT,
    options: RunOptions = RunOptions(),
    integrator: IntegratorOptions = IntegratorOptions(samples_per_period=24),
    duration_s: float = 4.0,
    floquet_check: bool = True,
    initial_displacement_m: dict[str, float] | None = None,
) -> TimeDomainStudy:
    """The seed's three drift presets (factor on ``parameter``) for ``designs``, from an initial
    displacement of 1 mm at ``initial_displacement_m`` (default: on the host's DOF ``y`` if it has
    one, else on its first DOF).

    Each design's spectral abscissa at the nominal stiffness is kept beside the runs (a design
    unstable without drift diverges whatever the drift). With ``floquet_check`` each design also
    gets the Floquet exponent of the constant-sinusoidal drift r = 1 + 0.3 sin(2 pi t) (the
    periodic-drift verdict its time series should agree with).
    """
    if initial_displacement_m is None:
        initial_displacement_m = {"y" if "y" in host.dof_names else host.dof_names[0]: 1e-3}
    scenarios = drift_scenarios(parameter, duration_s, initial_displacement_m)
    study = run_designs(host, designs, scenarios, options, integrator, name="drift_scenarios")
    nominal, checks = [], []
    for d in designs:
        model = with_tmds(host, list(d.tmds))
        nominal.append((d.name, float(spectral_abscissa(np.array(model.state_function(model.parameter_vector()))))))
        if floquet_check:
            checks.append((d.name, floquet(model, parameter, 1.0, 0.30, 1.0, "factor", rtol=1e-9)))
    return TimeDomainStudy(study.name, study.runs, tuple(checks), tuple(nominal))


def design_from_spec(spec, host: SymbolicModel) -> Design:
    """A :class:`Design` from a ``DesignSpec`` (TMDs in SI or as ratios), SI values resolved."""
    tmds = []
    for t in spec.tmds:
        if t.dof not in host.dof_names:
            raise KeyError(f"design {spec.name!r}: TMD {t.name!r} on unknown DOF {t.dof!r}; DOFs: {', '.join(host.dof_names)}")
        m_host = host_mass(host, t.dof)
        if t.m_kg is not None:
            f_ref = t.reference_frequency_hz or math.sqrt(t.k_N_per_m / t.m_kg) / (2 * math.pi)
            tmds.append(TMD(t.name, t.dof, float(t.m_kg), float(t.k_N_per_m), float(t.d_N_s_per_m), m_host, f_ref))
        else:
            tmds.append(TMD.from_ratios(t.name, t.dof, t.mass_ratio, t.tuning_ratio, t.damping_ratio, m_host,
                                        t.reference_frequency_hz))
    return Design(spec.name, tuple(tmds))


def _known_designs(spec, host: SymbolicModel, designs: Mapping[str, Design] | None) -> dict[str, Design]:
    known = {NO_TMD: Design(NO_TMD)}
    known.update(designs or {})
    for d in spec.designs:
        known[d.name] = design_from_spec(d, host)
    return known


def scenario_from_spec(run) -> Scenario:
    """A :class:`Scenario` from a ``TimeDomainRunSpec``."""
    variations = tuple(
        ParameterVariation(v.parameter, v.expression_text(), v.kind,
                           f"{v.parameter}: {v.preset or v.expression}" + (f" {v.preset_options}" if v.preset_options else ""))
        for v in run.variations
    )
    return Scenario(run.name, run.duration_s, variations, dict(run.set), dict(run.initial_displacement_m),
                    dict(run.initial_velocity_m_per_s), run.description)


def _geometric_run(run, host: SymbolicModel, scenario: Scenario, integrator: IntegratorOptions) -> RunResult:
    """A run of the geometric nonlinear model on the host's nominal values (no TMD variant)."""
    if host.family != "friction_2dof" or host.variant != "springs":
        raise ValueError(f"run {run.name!r}: geometric_nonlinear needs the friction_2dof 'springs' host")
    g = GeometricOscillator(dict(host.nominal), run.anchor_distance_m, run.friction_normal)
    traj, ta, sig = simulate_geometric(g, scenario, integrator, name=f"{run.name}:geometric")
    return analyse(run.name, NO_TMD, traj, ta, sig, run.growth_window_s, run.description, run.anchor_distance_m)


def run_spec(
    spec,
    host: SymbolicModel,
    designs: Mapping[str, Design] | None = None,
    options: RunOptions = RunOptions(),
) -> TimeDomainStudy:
    """Run a validated ``TimeDomainSpec`` on ``host``.

    ``designs`` adds named designs computed elsewhere (e.g. ``"min_max_growth"``; an alias may map to
    a design of another name, whose own name the results carry); ``no_tmd`` and the section's own
    ``designs`` are always available. Unknown names raise with the known ones.
    """
    known = _known_designs(spec, host, designs)
    runs: list[RunResult] = []
    for run in progress(spec.runs, "time-domain runs", options, total=len(spec.runs)):
        missing = [d for d in run.designs if d not in known]
        if missing:
            raise KeyError(f"time_domain run {run.name!r}: unknown design(s) {missing}; known: {', '.join(known)}")
        scen = scenario_from_spec(run)
        integ = IntegratorOptions(method=spec.method, rtol=spec.rtol, divergence_factor=run.divergence_factor,
                                  samples_per_period=run.samples_per_period, output_points=run.output_points)
        if run.model == "geometric_nonlinear":
            runs.append(_geometric_run(run, host, scen, integ))
            continue
        for dname in run.designs:
            model = with_tmds(host, list(known[dname].tmds))
            traj, ta, sig = simulate(model, scen, integ, name=f"{run.name}:{dname}")
            runs.append(analyse(run.name, known[dname].name, traj, ta, sig, run.growth_window_s, run.description))
    return TimeDomainStudy("time_domain", tuple(runs))
