"""Time-domain studies: scenarios x named TMD designs, and the seed's baseline verifications.

Entry points:

* :func:`run_designs` -- a host, named TMD designs (SI values) and scenarios -> :class:`TimeDomainStudy`;
* :func:`seed_robustness_study` -- the seed's three drift presets for given designs, with findings;
* :func:`seed_baselines` -- the seed's own time-domain studies on its base model (friction
  regimes, geometric nonlinearity, k_y(t) across the boundary), with findings that compare to the
  seed's text in numbers.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..floquet import floquet
from ..core import SEED_TMD_RATIOS, TMD, Design
from ..models import SymbolicModel, friction_oscillator, host_mass, with_tmds
from ..progress import RunOptions, progress
from ..stability import modes, spectral_abscissa
from .integrate import IntegratorOptions, simulate
from .nonlinear import GeometricOscillator, simulate_geometric
from .result import RunResult, TimeDomainStudy, analyse
from .scenarios import ParameterVariation, Scenario, seed_robustness_scenarios

NO_TMD = "no_tmd"


def seed_tmd_design(
    host: SymbolicModel, frequency_hz: float = 260.0, dof: str = "y", name: str = "seed_tmd",
    mass_ratio: float = SEED_TMD_RATIOS[0], tuning_ratio: float = SEED_TMD_RATIOS[1],
    damping_ratio: float = SEED_TMD_RATIOS[2], tmd_name: str = "tmd1",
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
    return TimeDomainStudy(name, tuple(runs), tuple(design_findings(runs)))


def design_findings(runs: Sequence[RunResult]) -> list[str]:
    """One sentence per run: diverged or not, when, and how fast."""
    out = []
    for r in runs:
        out.append(f"{r.scenario} / {r.design}: {r.headline()}; frozen-time sigma max "
                   f"{np.max(r.frozen_abscissa_per_s):.3g} 1/s, mean {np.mean(r.frozen_abscissa_per_s):.3g} 1/s.")
    return out


def seed_robustness_study(
    host: SymbolicModel,
    designs: Sequence[Design],
    parameter: str = "ky_N_per_m",
    options: RunOptions = RunOptions(),
    integrator: IntegratorOptions = IntegratorOptions(samples_per_period=24),
    duration_s: float = 4.0,
    floquet_check: bool = True,
) -> TimeDomainStudy:
    """The seed's three drift presets (factor on ``parameter``) for ``designs``, with findings.

    With ``floquet_check`` the constant-sinusoidal case also gets each design's Floquet exponent
    (the periodic-drift verdict the time series should agree with).
    """
    scenarios = seed_robustness_scenarios(parameter, duration_s)
    study = run_designs(host, designs, scenarios, options, integrator, name="seed_robustness")
    findings = list(study.findings)
    extras: dict[str, object] = {}
    for d in designs:
        model = with_tmds(host, list(d.tmds))
        sig0 = float(spectral_abscissa(np.array(model.state_function(model.parameter_vector()))))
        r = study.run("progressive", d.name)
        if sig0 > 0:
            t_pred = math.log(r.trajectory.divergence_factor) / sig0
            findings.append(
                f"{d.name}: unstable already at the nominal stiffness (sigma = {sig0:.4g} 1/s), so it diverges "
                f"without any drift: {r.trajectory.divergence_factor:g}x is reached after ln(factor)/sigma = "
                f"{t_pred:.3f} s at constant sigma; progressive run: "
                + (f"diverged at {r.divergence_time_s:.3f} s." if r.diverged else "did not diverge.")
                + " The seed attributes the no-TMD failure 'around t = 1 s' to the drift exceeding +-10 %; "
                "the nominal instability alone explains that time."
            )
        if floquet_check:
            fr = floquet(model, parameter, 1.0, 0.30, 1.0, "factor", rtol=1e-9)
            extras[f"floquet_{d.name}"] = fr
            rc = study.run("constant_sinusoidal", d.name)
            findings.append(
                f"{d.name}, constant sinusoidal r = 1 + 0.3 sin(2 pi t): Floquet exponent {fr.exponent_per_s:.4g} 1/s "
                f"(frozen-time max {fr.frozen_max_per_s:.4g}, mean {fr.frozen_mean_per_s:.4g} 1/s, frozen-unstable "
                f"{100 * fr.frozen_unstable_fraction:.0f} % of the period); time series "
                + (f"diverged at {rc.divergence_time_s:.3f} s" if rc.diverged else
                   f"bounded with fitted growth {rc.envelope.growth_rate:.4g} 1/s")
                + "."
            )
    return TimeDomainStudy(study.name, study.runs, tuple(findings), extras)


def _eig_report(model: SymbolicModel, values: Mapping[str, float]) -> tuple[complex, float]:
    """Dominant eigenvalue and the phase [deg] of y relative to x in its mode shape."""
    A = np.array(model.state_function(model.parameter_vector(values)))
    ev, V = np.linalg.eig(A)
    i = int(np.argmax(ev.real + 1e-12 * ev.imag))
    v = V[:2, i]
    return complex(ev[i]), float(np.degrees(np.angle(v[1] / v[0])))


def seed_baselines(
    options: RunOptions = RunOptions(),
    integrator: IntegratorOptions = IntegratorOptions(),
    regime_duration_s: float = 30.0,
    critical_duration_s: float = 200.0,
    nonlinear_duration_s: float = 60.0,
    anchor_distance_m: float = 1.0,
    initial_displacement_m: float = 0.01,
    ky_duration_s: float = 30.0,
) -> TimeDomainStudy:
    """The seed's time-domain studies on its base model (m = 1, kx = 11, ky = 20, kc = 10, undamped).

    Runs: mu = 0.2, 0.362 (the exact critical 181/500), 0.4 (stable, critical, unstable); the
    geometric nonlinear model at mu = 0.5 (both friction-normal variants, anchor at
    ``anchor_distance_m``) beside the linear one; k_y(t) = 25 + 5 sin(2 pi t) N/m at mu = 0.5. The
    initial perturbation is x(0) = ``initial_displacement_m``.
    """
    model = friction_oscillator()
    x0 = {"x": initial_displacement_m}
    runs: list[RunResult] = []
    findings: list[str] = []
    extras: dict[str, object] = {}
    jobs = ["mu_0.2", "mu_0.362", "mu_0.4", "geometric", "ky_oscillating"]
    for job in progress(jobs, "seed time-domain baselines", options, total=len(jobs)):
        if job.startswith("mu_"):
            mu = float(job[3:])
            dur = critical_duration_s if mu == 0.362 else regime_duration_s
            sc = Scenario(job, dur, parameters={"mu": mu}, initial_displacement_m=x0,
                          description=f"seed base model, mu = {mu:g}, x(0) = {initial_displacement_m:g} m")
            traj, ta, sig = simulate(model, sc, integrator)
            r = analyse(job, "no_tmd", traj, ta, sig, description=sc.description)
            runs.append(r)
            lam, phase = _eig_report(model, {"mu": mu})
            if mu == 0.2:
                findings.append(
                    f"mu = 0.2 (stable): undamped, eigenvalues on the imaginary axis (sigma = {lam.real:.1e} 1/s); "
                    f"fitted envelope growth {r.envelope.growth_rate:.2e} 1/s, peak amplitude ratio "
                    f"{r.amplitude_ratio.max():.3f} over {dur:g} s: bounded beating of two modes "
                    f"({', '.join(f'{f:.4f}' for f in modes(np.array(model.state_function(model.parameter_vector({'mu': mu})))).frequency_hz)} Hz), "
                    "as the seed says."
                )
            elif mu == 0.362:
                e = r.envelope
                T = dur / 4
                ratio = e.at(2 * T) / e.at(T)
                findings.append(
                    f"mu = 0.362 = 181/500 (critical, double defective eigenvalue {lam.imag:.6f}i rad/s): the "
                    f"envelope grows linearly, not exponentially: envelope({2 * T:g} s)/envelope({T:g} s) = "
                    f"{ratio:.4f} (2 for linear growth; exp growth at any fixed rate would make this ratio rise "
                    f"with T). The seed calls it 'the beginning of amplitude growth'. The coalesced mode shape has "
                    f"y/x phase {phase:.1f} deg, i.e. real: the motion locks onto a straight line as the seed says, "
                    "and the narrow loop around it comes from the Jordan (generalised) vector."
                )
            else:
                late = float(np.mean(r.envelope.finite_window_rates[len(r.envelope.finite_window_rates) // 2:]))
                findings.append(
                    f"mu = 0.4 (unstable): eigenvalue sigma = {lam.real:.6f} 1/s at {lam.imag / (2 * np.pi):.4f} Hz; "
                    f"fitted envelope growth {late:.6f} 1/s in the second half of the run "
                    f"({100 * (late / lam.real - 1):+.2f} %; whole run {r.envelope.growth_rate:.4f} 1/s, the decaying "
                    f"partner mode still present early); e-folding time {1 / lam.real:.2f} s "
                    f"= {lam.imag / (2 * np.pi) / lam.real:.1f} periods, so the growth is steady rather than "
                    f"'explosive within a short interval' (x {r.amplitude_ratio.max():.3g} over {dur:g} s). Mode "
                    f"shape phase of y relative to x: {phase:.1f} deg, so the portrait is an ellipse spiral, "
                    "not a 'straight diagonal' line."
                )
        elif job == "geometric":
            sc = Scenario("geometric_mu_0.5", nonlinear_duration_s, parameters={"mu": 0.5}, initial_displacement_m=x0,
                          description=f"geometric nonlinear model, mu = 0.5, anchor at L = {anchor_distance_m:g} m, "
                                      f"x(0) = {initial_displacement_m:g} m")
            res = {}
            for variant in ("consistent", "seed"):
                g = GeometricOscillator({}, anchor_distance_m, variant)
                traj, ta, sig = simulate_geometric(g, sc, integrator, name=f"geometric_{variant}")
                r = analyse(sc.name, f"geometric_{variant}", traj, ta, sig, description=sc.description)
                runs.append(r)
                res[variant] = r
            lin_traj, ta, sig = simulate(model, sc, integrator)
            rl = analyse(sc.name, "linear", lin_traj, ta, sig, description=sc.description)
            runs.append(rl)
            lam, _ = _eig_report(model, {"mu": 0.5})
            for variant, r in res.items():
                b = r.trajectory.extra["beta_deg"]
                peak_over_L = float(np.max(np.abs(r.trajectory.q))) / anchor_distance_m
                rates = r.envelope.finite_window_rates
                findings.append(
                    f"geometric nonlinear, mu = 0.5, friction normal '{variant}': "
                    + (f"diverged ({r.trajectory.divergence_factor:g}x) at {r.divergence_time_s:.3f} s"
                       if r.diverged else f"not diverged in {nonlinear_duration_s:g} s")
                    + f"; peak amplitude ratio {r.amplitude_ratio.max():.3g} (peak displacement {peak_over_L:.2f} L) "
                    f"against {rl.amplitude_ratio.max():.3g} for the linear model ({rl.headline()}); envelope growth "
                    f"{rates[0]:.4f} 1/s in the first window (linear eigenvalue {lam.real:.4f} 1/s), "
                    f"{rates[-1]:.4f} 1/s in the last (windows: {', '.join(f'{x:.2f}' for x in rates)}); beta ranged {b.min():.1f} .. {b.max():.1f} deg (seed: -40 .. +60 deg)."
                )
            findings.append(
                "Geometric nonlinearity: K(beta(q)) q depends on q / L only, so the outcome is set by the amplitude "
                f"relative to the anchor distance (here L = {anchor_distance_m:g} m, x(0) = {initial_displacement_m:g} m; "
                "the seed gives neither). While the amplitude is << L the response grows at the linear rate, as the "
                "seed reports for its time window; once it approaches L, the beta excursions move the frozen stiffness "
                "out of the flutter region and the growth stops: the envelope then rises and falls in bursts below a "
                "bound of order L (window growth rates change sign), so over a long enough "
                "window the geometric nonlinearity does act as a saturation mechanism, contrary to the seed's reading."
            )
        elif job == "ky_oscillating":
            sc = Scenario("ky_oscillating_mu_0.5", ky_duration_s,
                          variations=(ParameterVariation("ky_N_per_m", "25 + 5*sin(2*pi*t)", "absolute"),),
                          parameters={"mu": 0.5}, initial_displacement_m=x0,
                          description="k_y(t) = 25 + 5 sin(2 pi t) N/m at mu = 0.5 (crosses 16 + sqrt(85) = 25.2195 N/m)")
            traj, ta, sig = simulate(model, sc, integrator)
            r = analyse(sc.name, "no_tmd", traj, ta, sig, description=sc.description)
            runs.append(r)
            fr = floquet(model, "ky_N_per_m", 25.0, 5.0, 1.0, "absolute", {"mu": 0.5}, rtol=1e-10)
            extras["floquet_ky_oscillating"] = fr
            late = float(np.mean(r.envelope.finite_window_rates[len(r.envelope.finite_window_rates) // 2:]))
            findings.append(
                f"k_y(t) = 25 + 5 sin(2 pi t) N/m at mu = 0.5: Floquet exponent {fr.exponent_per_s:.6f} 1/s "
                f"(frozen-time max {fr.frozen_max_per_s:.4f}, mean {fr.frozen_mean_per_s:.4f} 1/s, frozen-unstable "
                f"{100 * fr.frozen_unstable_fraction:.0f} % of the period); the time series grows at {late:.4f} 1/s "
                "in its second half: divergent overall, as the seed says, at the Floquet rate and not at the "
                "frozen-time average."
            )
    return TimeDomainStudy("seed_baselines", tuple(runs), tuple(findings), extras)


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


def run_spec(
    spec,
    host: SymbolicModel,
    designs: Mapping[str, Design] | None = None,
    options: RunOptions = RunOptions(),
) -> TimeDomainStudy:
    """Run a validated ``TimeDomainSpec`` on ``host``.

    ``designs`` adds named designs computed elsewhere (e.g. ``"optimised"``); ``no_tmd`` and the
    section's own ``designs`` are always available. Unknown names raise with the known ones.
    """
    known = _known_designs(spec, host, designs)
    runs: list[RunResult] = []
    findings: list[str] = []
    for run in progress(spec.runs, "time-domain runs", options, total=len(spec.runs)):
        missing = [d for d in run.designs if d not in known]
        if missing:
            raise KeyError(f"time_domain run {run.name!r}: unknown design(s) {missing}; known: {', '.join(known)}")
        scen = scenario_from_spec(run)
        integ = IntegratorOptions(method=spec.method, rtol=spec.rtol, divergence_factor=run.divergence_factor,
                                  samples_per_period=run.samples_per_period, output_points=run.output_points)
        if run.model == "geometric_nonlinear":
            needed = {"kx_N_per_m", "ky_N_per_m", "kc_N_per_m", "mu", "m_kg"}
            if not needed <= set(host.parameter_names) or "kn_N_per_m" in host.parameter_names:
                raise ValueError(f"run {run.name!r}: geometric_nonlinear needs the friction_2dof 'springs' host")
            g = GeometricOscillator(dict(host.nominal), run.anchor_distance_m, run.friction_normal)
            traj, ta, sig = simulate_geometric(g, scen, integ, name=f"{run.name}:geometric")
            r = analyse(run.name, NO_TMD, traj, ta, sig, run.growth_window_s, run.description)
            runs.append(r)
            findings.append(f"{run.name} (geometric nonlinear, L = {run.anchor_distance_m:g} m): {r.headline()}.")
            continue
        for dname in run.designs:
            model = with_tmds(host, list(known[dname].tmds))
            traj, ta, sig = simulate(model, scen, integ, name=f"{run.name}:{dname}")
            runs.append(analyse(run.name, dname, traj, ta, sig, run.growth_window_s, run.description))
    findings += design_findings([r for r in runs if r.trajectory.extra.get("beta_deg") is None])
    return TimeDomainStudy("time_domain", tuple(runs), tuple(findings))


def run_floquet_spec(
    spec,
    host: SymbolicModel,
    designs: Mapping[str, Design] | None = None,
    options: RunOptions = RunOptions(),
):
    """Run one validated ``FloquetSpec``: returns (FloquetResult or None, FloquetMap or None)."""
    from ..floquet import FloquetSolver, floquet_map

    known = {NO_TMD: Design(NO_TMD), **(designs or {})}
    if spec.design not in known:
        raise KeyError(f"floquet {spec.name!r}: unknown design {spec.design!r}; known: {', '.join(known)}")
    model = with_tmds(host, list(known[spec.design].tmds))
    point = None
    if spec.point is not None:
        solver = FloquetSolver(model, spec.parameter, spec.kind, dict(spec.set), spec.rtol, spec.method)
        point = solver.solve(spec.r0, spec.point.amplitude, spec.point.frequency_hz)
    fmap = None
    if spec.amplitudes is not None:
        a = np.linspace(*spec.amplitudes.range, spec.amplitudes.points)
        f = np.linspace(*spec.frequencies_hz.range, spec.frequencies_hz.points)
        fmap = floquet_map(model, spec.parameter, spec.r0, a, f, spec.kind, dict(spec.set), options, spec.rtol,
                           spec.method, label=f"{spec.name} ({spec.design})")
    return point, fmap
