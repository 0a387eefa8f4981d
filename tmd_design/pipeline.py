"""The one-way pipeline: problem -> model -> (identify -> calibrate) -> studies -> design ->
certificates -> time domain -> results. Pure computation; writing is :mod:`tmd_design.report`."""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from .build import attach, build_host, host_values, tmd_attachments
from .parameters import ParameterSpace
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
    sections: tuple[tuple[str, str, Any], ...] = ()  # (summary key, report heading, result)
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
    from .identify import SignalError, identify_source

    source = problem.calibration.target.signal_source()
    try:
        return identify_source(source, base_dir)
    except SignalError as exc:
        raise ProblemError(f"calibration.target.signal: {exc}") from None


def run(problem: Problem, located: Located, options: RunOptions = RunOptions(), executor=None) -> ProblemResult:
    """Build the model and run every section of ``problem`` in pipeline order.

    ``executor`` (see :mod:`tmd_design.executors`) overrides the executors named in the problem.
    """
    name = problem.name or Path(located.source).stem
    base_dir = Path(located.source).resolve().parent
    r = _Run(name, options)
    t0 = time.perf_counter()
    host, drift_target = build_host(problem.model, base_dir)
    space = attach(host, list(problem.model.tmds), drift_target)
    check_names(problem, host, space, located)
    r.timings["build_model"] = time.perf_counter() - t0

    if problem.calibration is not None:
        from .calibration import calibrate

        target = (None, None)
        if problem.calibration.target.signal is not None:
            mode = r.step("identification", "Mode identified from the measured signal", _identify, problem, base_dir)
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
            args = (sspace, spec) if spec.kind == "sweep" else (sspace, spec, options)
            studies[i] = r.step(f"study:{spec.name}", "", fn, *args)

    designs = _named_designs(space)
    if problem.time_domain is not None and not r.failed:
        r.step("time_domain", "Time-domain verification", _time_domain, problem, host, designs, options)
    if problem.floquet and not r.failed:
        r.step("floquet", "Periodic drift: Floquet analysis", _floquet, problem, host, designs, options)

    if not r.failed:
        for i, spec in enumerate(problem.studies):
            if spec.kind == "monte_carlo":
                studies[i] = r.step(f"study:{spec.name}", "", _monte_carlo, spec, host, space, options, executor)

    if problem.nondimensional is not None and not r.failed:
        r.step("nondimensional", "Nondimensional form and Pi groups", _nondimensional, problem, space, options, name)

    return ProblemResult(name=name, problem=problem, source=located.source, space=space,
                         studies=tuple(studies[i] for i in sorted(studies)),
                         sections=tuple(r.sections), status="failed" if r.failed else "ok",
                         messages=tuple(r.messages), timings_s=r.timings)


def _monte_carlo(spec, host, space: ParameterSpace, options: RunOptions, executor):
    from .montecarlo import run_monte_carlo

    sspace = study_space(spec, host, space)
    bare = attach(host, [], space.drift_target) if sspace.tmds else None
    return run_monte_carlo(sspace, spec, options, designs=None, executor=executor, host_space=bare)


def _named_designs(space: ParameterSpace) -> dict:
    """Designs later stages may refer to by name: the model's own TMDs as ``model_tmds``."""
    from .timedomain.study import Design

    tmds = tmd_attachments(space)
    return {"model_tmds": Design("model_tmds", tuple(tmds))} if tmds else {}


def _time_domain(problem: Problem, host, designs: dict, options: RunOptions):
    from .timedomain.study import run_spec

    try:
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
