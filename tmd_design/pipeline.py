"""The one-way pipeline: problem -> model -> (identify -> calibrate) -> studies -> design ->
certificates -> time domain -> results. Pure computation; writing is :mod:`tmd_design.report`."""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from .build import attach, build_host, host_values, tmd_attachments
from .models import with_tmds
from .parameters import ParameterSpace, TMDReference
from .progress import RunOptions, status
from .spec.loader import Located, ProblemError
from .spec.problem import Problem
from .studies.map2d import run_map
from .studies.sweep import run_sweep


class Section(Protocol):
    """What every result contributes to a report."""

    def to_summary(self) -> dict: ...

    def report_markdown(self, fig_dir: Path, rel: str) -> str: ...


@dataclass(frozen=True)
class ProblemResult:
    """Everything a run computed, ready to be written."""

    name: str
    problem: Problem
    source: str
    space: ParameterSpace = field(repr=False)
    studies: tuple[Any, ...] = ()
    sections: tuple[tuple[str, str, Section], ...] = ()  # (summary key, report heading, result)
    status: str = "ok"
    messages: tuple[str, ...] = ()
    timings_s: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def section(self, key: str) -> Any | None:
        return next((r for k, _, r in self.sections if k == key), None)


def study_space(spec, host, space: ParameterSpace) -> ParameterSpace:
    """The space a study runs on: the model's, or the host with the study's own TMDs."""
    tmds = getattr(spec, "tmds", None)
    return space if tmds is None else attach(host, list(tmds), space.drift_target)


def _study_names(i: int, s) -> list[tuple[tuple, str]]:
    """(key path, parameter name) of every parameter a study refers to."""
    if s.kind == "monte_carlo":
        out = [(("studies", i, "parameters", j, "parameter"), u.parameter) for j, u in enumerate(s.parameters)]
        out += [(("studies", i, "designs", d, k), k) for d, ov in s.designs.items() for k in ov]
    elif s.kind == "sweep":
        out = [(("studies", i, "parameter"), s.parameter)]
        out += [(("studies", i, "overlays", j, "set", k), k) for j, ov in enumerate(s.overlays) for k in ov.set]
    else:
        out = [(("studies", i, ax, "parameter"), getattr(s, ax).parameter) for ax in ("x", "y")]
    return out + [(("studies", i, "set", k), k) for k in s.set]


def check_names(problem: Problem, host, space: ParameterSpace, located: Located) -> None:
    """Every parameter a study names must exist in the model (with a did-you-mean)."""
    errors = []
    for i, s in enumerate(problem.studies):
        try:
            sspace = study_space(s, host, space)
        except ProblemError as exc:
            errors.append(f"{located.where(('studies', i, 'tmds'))}: studies[{i}].tmds: {exc}")
            continue
        for path, name in _study_names(i, s):
            try:
                sspace.check(name)
            except KeyError as exc:
                errors.append(f"{located.where(path)}: {'.'.join(str(p) for p in path)}: {exc.args[0]}")
    if errors:
        raise ProblemError("\n".join(errors))


class _Run:
    """Mutable bookkeeping of one run; only the frozen :class:`ProblemResult` leaves it."""

    def __init__(self, name: str, options: RunOptions):
        self.name, self.options = name, options
        self.sections: list[tuple[str, str, Any]] = []
        self.messages: list[str] = []
        self.timings: dict[str, float] = {}
        self.failed = False

    def step(self, key: str, heading: str, fn, *args):
        status(f"[{self.name}] {heading or key}", self.options)
        t = time.perf_counter()
        result = fn(*args)
        self.timings[key] = time.perf_counter() - t
        if heading:
            self.sections.append((key, heading, result))
        return result

    def fail(self, message: str) -> None:
        self.failed = True
        self.messages.append(message)


def _identify(problem: Problem, base_dir: Path):
    """Every ``identify`` signal, then the calibration's signal target (last) if it has one."""
    from .identify import SignalError, identify_source
    from .sections import IdentificationSection

    sources = [(f"identify[{i}]", s) for i, s in enumerate(problem.identify)]
    target = problem.calibration.target if problem.calibration is not None else None
    if target is not None and target.signal is not None:
        sources.append(("calibration.target.signal", target.signal_source()))
    modes = []
    for where, source in sources:
        try:
            modes.append(identify_source(source, base_dir))
        except SignalError as exc:
            raise ProblemError(f"{where}: {exc}") from None
    f = g = None
    if target is not None and target.signal is None:
        f, g = target.resolved()
    return IdentificationSection(tuple(modes), f, g)


def run(problem: Problem, located: Located, options: RunOptions = RunOptions(), executor=None) -> ProblemResult:
    """Build the model and run every section of ``problem`` in pipeline order.

    ``executor`` (see :mod:`tmd_design.executors`) overrides the executors named in the problem.
    """
    name = problem.name or Path(located.source).stem
    base_dir = Path(located.source).parent  # relative paths in a report read better than absolute
    r = _Run(name, options)
    t0 = time.perf_counter()
    host, drift_target = build_host(problem.model, base_dir)
    space = attach(host, list(problem.model.tmds), drift_target)
    check_names(problem, host, space, located)
    r.timings["build_model"] = time.perf_counter() - t0

    cal = None
    if problem.identify or (problem.calibration is not None and problem.calibration.target.signal is not None):
        ident = r.step("identification", "Mode identified from the measured signal", _identify, problem, base_dir)
    if problem.calibration is not None:
        from .calibration import calibrate

        target = (None, None)
        if problem.calibration.target.signal is not None:
            mode = ident.modes[-1]
            target = (mode.frequency_hz, mode.growth_rate)
        cal = r.step("calibration", "Calibration to the measured mode", calibrate, host, problem.calibration,
                     options, *target)
        if not cal.ok:
            r.fail(f"calibration {cal.status}: {cal.message}")
        else:
            host = dataclasses.replace(host, nominal=cal.calibrated_nominal)
            space = attach(host, list(problem.model.tmds), drift_target)

    studies: dict[int, Any] = {}
    if not r.failed:
        for i, spec in enumerate(problem.studies):
            if spec.kind == "monte_carlo":
                continue  # after the design, so the optimised TMD can be compared
            sspace = study_space(spec, host, space)
            fn = run_sweep if spec.kind == "sweep" else run_map
            args = (sspace, spec) if spec.kind == "sweep" else (sspace, spec, options, executor)
            studies[i] = r.step(f"study:{spec.name}", "", fn, *args)

    stop = r.failed  # a failed calibration leaves no model to work on; a failed design still informs
    designs = _named_designs(space)
    if problem.design is not None and not stop:
        section = r.step("design", "Robust TMD design", _design, problem, host, options)
        for res in section.results:
            if not res.verified:
                r.fail(f"design {res.objective}: the optimum was NOT verified (IPOPT {res.solver_status}); "
                       f"dense worst case {res.worst_case_growth_rate:.4g} 1/s")
            elif not res.feasible:
                r.fail(f"design {res.objective}: no design within the bounds meets spectral abscissa <= "
                       f"-{res.margin_per_s:g} 1/s in every scenario; best found {res.worst_case_growth_rate:.4g} 1/s")
        designs.update(_designs_from(section, host, problem))
        if (cal is not None and problem.calibration.design_branches == "all"
                and sum(sol.status == "ok" for sol in cal.solutions) > 1):
            r.step("branches", "Calibration branches", _branches, problem, host, cal, section, options)
    if problem.certificates is not None and problem.certificates.enabled and not stop:
        r.step("certificates", "Stability certificates", _certificates, problem, host, space, designs, options)
    if not stop and (problem.time_domain is not None or problem.design is not None):
        r.step("time_domain", "Time-domain verification", _time_domain, problem, host, space.drift_target, designs,
               options)
    if problem.floquet and not stop:
        r.step("floquet", "Periodic drift: Floquet analysis", _floquet, problem, host, designs, options)

    if not stop:
        for i, spec in enumerate(problem.studies):
            if spec.kind == "monte_carlo":
                studies[i] = r.step(f"study:{spec.name}", "", _monte_carlo, spec, host, space, designs, options,
                                    executor)

    if problem.nondimensional is not None and not stop:
        r.step("nondimensional", "Nondimensional form and Pi groups", _nondimensional, problem, space, options, name)

    if problem.claims is not None and problem.claims.enabled and not stop:
        from .claims import run_claims

        r.step("claims", "The seed's claims, checked", run_claims, problem.claims, options)

    return ProblemResult(name=name, problem=problem, source=located.source, space=space,
                         studies=tuple(studies[i] for i in sorted(studies)),
                         sections=tuple(r.sections), status="failed" if r.failed else "ok",
                         messages=tuple(r.messages), timings_s=r.timings)


def _monte_carlo(spec, host, space: ParameterSpace, designs: dict, options: RunOptions, executor):
    """Monte Carlo on the study's model, plus every named TMD design (optimised, seed) when the
    study does not list its own designs; scattered TMD parameters apply to designs with that TMD."""
    from .montecarlo import run_monte_carlo

    sspace = study_space(spec, host, space)
    bare = attach(host, [], space.drift_target)
    cases = None
    if not spec.designs and designs:
        cases = {"as specified": {}} if sspace.tmds else {}
        for name, d in designs.items():
            if d.tmds:
                cases[name] = (ParameterSpace(with_tmds(host, list(d.tmds)), _refs(host, d, _ratio_reference(sspace)),
                                              space.drift_target), {})
    return run_monte_carlo(sspace, spec, options, designs=cases, executor=executor,
                           host_space=bare if (sspace.tmds or cases) else None)


def _ratio_reference(space: ParameterSpace) -> float | None:
    """Reference frequency [rad/s] for TMD ratios of named designs: that of the space's TMDs."""
    return space.tmds[0].omega_ref_rad_per_s if space.tmds else None


def _refs(host, design, omega_ref: float | None):
    """Ratio references for a named design's TMDs (ratios relative to their own frequency if unknown)."""
    import math

    from .models import host_mass

    out = []
    for t in design.tmds:
        w = omega_ref if omega_ref else math.sqrt(t.k_N_per_m / t.m_kg)
        out.append(TMDReference(t.name, t.dof, host_mass(host, t.dof), w))
    return tuple(out)


def reference_omega(problem: Problem, space: ParameterSpace) -> float:
    """Reference frequency [rad/s]: the design's, else the calibration target's, else the dominant mode's."""
    import math

    import numpy as np

    from .stability import modes

    if problem.design is not None:
        return 2 * math.pi * problem.design.reference_frequency_hz
    if problem.calibration is not None and problem.calibration.target.frequency_hz:
        return 2 * math.pi * problem.calibration.target.frequency_hz
    md = modes(np.array(space.model.state_function(space.model.parameter_vector())))
    return float(md.omega_rad_per_s[md.dominant]) or float(np.max(md.omega_rad_per_s))


def _design(problem: Problem, host, options: RunOptions):
    from .design import design_tmd, design_tmd_all
    from .sections import DesignSection

    try:
        results = design_tmd_all(host, problem.design, options)
        spec = problem.design
        if spec.equal_mass_comparison is None:
            return DesignSection(results)
        fixed = spec.model_copy(update={
            "objective": "min_max_growth",
            "tmds": tuple(t.model_copy(update={"mass_ratio": spec.equal_mass_comparison}) for t in spec.tmds),
            "baselines": spec.baselines.model_copy(update={"grid_resolution": 2, "differential_evolution": False}),
        })
        status(f"  equal-mass comparison at mass ratio {spec.equal_mass_comparison:g}", options)
        eq = design_tmd(host, fixed, options, "min_max_growth", with_baselines=True)
        return DesignSection(results, eq, eq.baseline("seed_tmd"))
    except (KeyError, ValueError) as exc:
        raise ProblemError(f"design: {exc.args[0] if exc.args else exc}") from None


def _branches(problem: Problem, host, cal, section, options: RunOptions):
    """The design (with baselines) and its frozen-time certificate on every verified branch."""
    from .certificates import run_certificates
    from .design import design_tmd
    from .sections import BranchEntry, BranchesSection

    entries = []
    for k, sol in enumerate(cal.solutions):
        if sol.status != "ok":
            continue
        side = sol.window.side_of_crossing if sol.window is not None else None
        label = f"branch {k}"
        if k == cal.selected:
            res = section.primary
        else:
            status(f"  design on {label} ({side})", options)
            res = design_tmd(dataclasses.replace(host, nominal=dict(sol.parameters)), problem.design, options)
        cert = None
        if problem.certificates is not None and problem.certificates.enabled:
            bhost = dataclasses.replace(host, nominal=dict(sol.parameters))
            tm = _designs_from(type(section)((res,)), bhost, problem)["optimised"]
            spec = problem.certificates.model_copy(update={"lmi": problem.certificates.lmi.model_copy(update={"enabled": False})})
            c = run_certificates(with_tmds(bhost, list(tm.tmds)), spec, None, reference_omega(problem, ParameterSpace(bhost)), options)
            cert = c.frozen.decay_rate_1_per_s if c.frozen.certified else None
        entries.append(BranchEntry(k, label, dict(sol.parameters), side, res, cert))
    return BranchesSection(tuple(entries), cal.selected)


def _designs_from(section, host, problem: Problem) -> dict:
    """Named SI designs for later stages: ``optimised`` (first objective), every objective by its
    name, and ``seed_tmd`` (5 % mass, tuning ratio 1, 10 % damping at the reference frequency)."""
    from .models import TMDAttachment
    from .timedomain.study import Design, seed_tmd_design

    def design(name, variables):
        return Design(name, tuple(TMDAttachment(v["name"], v["dof"], v["m_kg"], v["k_N_per_m"], v["d_N_s_per_m"])
                                  for v in variables))

    out = {"optimised": design("optimised", section.primary.variables)}
    for res in section.results:
        out[res.objective] = design(res.objective, res.variables)
    tmd = problem.design.tmds[0]
    out["seed_tmd"] = seed_tmd_design(host, problem.design.reference_frequency_hz, tmd.dof, tmd_name=tmd.name)
    return out


def _certificates(problem: Problem, host, space: ParameterSpace, designs: dict, options: RunOptions):
    from .certificates import run_certificates
    from .sections import CertificatesSection

    w = reference_omega(problem, space)
    chosen = ["no_tmd"] + [n for n in ("optimised", "min_mass", "seed_tmd", "model_tmds") if n in designs]
    entries = []
    for name in chosen:
        model = host if name == "no_tmd" else with_tmds(host, list(designs[name].tmds))
        try:
            entries.append((name, run_certificates(model, problem.certificates, None, w, options)))
        except (KeyError, ValueError) as exc:
            raise ProblemError(f"certificates ({name}): {exc.args[0] if exc.args else exc}") from None
    return CertificatesSection(tuple(entries))


def _named_designs(space: ParameterSpace) -> dict:
    """Designs later stages may refer to by name: the model's own TMDs as ``model_tmds``."""
    from .timedomain.study import Design

    tmds = tmd_attachments(space)
    return {"model_tmds": Design("model_tmds", tuple(tmds))} if tmds else {}


def _time_domain(problem: Problem, host, drift_target: str, designs: dict, options: RunOptions):
    """The problem's runs; with a design and no runs of its own, the seed's three drift scenarios
    for no TMD, the seed's TMD and the optimised design."""
    from .timedomain.study import Design, run_spec, seed_robustness_study

    try:
        if problem.time_domain is None:
            chosen = [Design("no_tmd")] + [designs[n] for n in ("seed_tmd", "optimised") if n in designs]
            return seed_robustness_study(host, chosen, drift_target, options)
        return run_spec(problem.time_domain, host, designs, options)
    except (KeyError, ValueError) as exc:
        raise ProblemError(f"time_domain: {exc.args[0] if exc.args else exc}") from None


def _floquet(problem: Problem, host, designs: dict, options: RunOptions):
    from .floquet import FloquetStudies
    from .timedomain.study import run_floquet_spec

    entries = []
    for spec in problem.floquet:
        try:
            point, fmap = run_floquet_spec(spec, host, designs, options)
        except (KeyError, ValueError) as exc:
            raise ProblemError(f"floquet {spec.name}: {exc.args[0] if exc.args else exc}") from None
        entries.append((spec.name, spec.design, point, fmap))
    return FloquetStudies(tuple(entries))


def _nondimensional(problem: Problem, space: ParameterSpace, options: RunOptions, label: str):
    from .nondim.run import run_nondimensional

    if not space.model.name.startswith("friction_2dof"):
        raise ProblemError("nondimensional: only the friction_2dof model family has a nondimensional form")
    family = "contact" if "contact" in space.model.name else "springs"
    return run_nondimensional(problem.nondimensional, host_values(space), family, tmd_attachments(space), options, label)
