"""Run a Monte Carlo robustness study on one or more designs, on any executor."""

from __future__ import annotations

import time
from collections.abc import Mapping

import numpy as np

from ..core import tmd_parameter_names, tmd_ratios
from ..executors import (
    Executor,
    ProcessExecutor,
    SerialExecutor,
    make_executor,
    spectral_abscissa_batch,
)
from ..parameters import DRIFT, RATIOS, ParameterSpace
from ..progress import RunOptions, status
from ..recipe import cached_space, recipe_from_space
from ..spec.loader import ProblemError
from ..spec.montecarlo import MonteCarloSpec
from ..stability import neutral_tolerance, spectral_abscissa
from .result import DesignOutcome, MonteCarloResult
from .sampling import Samples, correlation_matrix, draw
from .statistics import distribution_summary, influence, proportion_interval

NO_TMD = "no TMD"


def design_value(space: ParameterSpace, name: str, overrides: Mapping[str, float]) -> float:
    """Value of ``name`` (SI or virtual) at the design point ``overrides``, before any drift."""
    if name == DRIFT:
        return float(overrides.get(DRIFT, 1.0))
    if name in space.model.parameter_names:
        return float(overrides.get(name, space.model.nominal[name]))
    P = space.batch(None, overrides)[0]
    si = dict(zip(space.model.parameter_names, P))
    for t in space.tmds:
        for r, v in zip(RATIOS, tmd_ratios(*(si[n] for n in tmd_parameter_names(t.name)), t.host_mass_kg,
                                           t.reference_omega_rad_per_s)):
            if name == f"{t.name}_{r}":
                return float(v)
    space.check(name)
    raise KeyError(name)


def _executor(spec: MonteCarloSpec, options: RunOptions) -> Executor:
    if spec.executor is not None:
        e = spec.executor
        try:
            return make_executor(e.kind, e.workers, e.scheduler)
        except (OSError, ValueError) as exc:
            raise ProblemError(f"studies '{spec.name}'.executor: {exc}") from None
    return ProcessExecutor(options.processes) if options.processes > 1 else SerialExecutor()


def _check_recipe(space: ParameterSpace, recipe) -> None:
    """The rebuilt model must reproduce the original at the nominal point (guards the recipe)."""
    P = space.batch()
    A0 = space.model.state_matrices(P)
    A1 = cached_space(recipe).model.state_matrices(P)  # also warms the serial path's cache
    if not np.allclose(A0, A1, rtol=1e-12, atol=0.0):
        raise ValueError(f"the recipe of model {space.model.name!r} does not reproduce it")


def _outcome(name: str, space: ParameterSpace, overrides: Mapping[str, float], samples: Samples,
             spec: MonteCarloSpec, executor: Executor, options: RunOptions) -> DesignOutcome:
    t0 = time.perf_counter()
    use = [j for j, n in enumerate(samples.names) if n in space.names]
    columns = {}
    for j in use:
        n = samples.names[j]
        x = samples.values[:, j]
        columns[n] = x * design_value(space, n, overrides) if samples.relative[j] else x
    P = space.batch(columns, overrides)
    recipe = recipe_from_space(space)
    _check_recipe(space, recipe)
    sigma, tol = spectral_abscissa_batch(recipe, P, executor, spec.chunk_size, options, desc=f"monte carlo {name}")
    valid = np.isfinite(sigma) & np.isfinite(tol)
    unstable = valid & (sigma > tol)
    sigma = np.where(valid & (np.abs(sigma) <= tol), 0.0, sigma)
    n_valid, k = int(valid.sum()), int(unstable.sum())
    p = k / n_valid if n_valid else float("nan")
    A = space.state_matrices(None, overrides)[0]
    s0 = float("nan")
    if np.isfinite(A).all():
        s0 = float(spectral_abscissa(A))
        s0 = 0.0 if abs(s0) <= neutral_tolerance(A) else s0
    names = [samples.names[j] for j in use]
    infl = (influence(samples.values[valid][:, use], names, sigma[valid], unstable[valid], float(tol[valid].max()))
            if n_valid else ())
    return DesignOutcome(name, dict(overrides), tuple(names), sigma, unstable, valid, p,
                         proportion_interval(k, n_valid, spec.confidence, spec.interval), s0, infl,
                         distribution_summary(sigma[valid]), time.perf_counter() - t0)


def run_monte_carlo(
    space: ParameterSpace,
    spec: MonteCarloSpec,
    options: RunOptions = RunOptions(),
    designs: Mapping[str, Mapping[str, float] | tuple[ParameterSpace, Mapping[str, float]]] | None = None,
    executor: Executor | None = None,
    host_space: ParameterSpace | None = None,
) -> MonteCarloResult:
    """P(unstable) of each design under the scatter of ``spec``; all designs see the same samples.

    Parameters
    ----------
    space
        The model with its TMD(s).
    spec
        The study (:class:`~tmd_design.spec.montecarlo.MonteCarloSpec`).
    options
        Quiet flag; ``options.processes > 1`` selects local processes when neither ``executor``
        nor ``spec.executor`` is given (otherwise serial).
    designs
        Name -> parameter overrides (SI or virtual names, on top of ``spec.set``), or name ->
        (space, overrides) for a design on another model (e.g. a different number of TMDs; the
        scattered parameters that model lacks do not apply to it); default ``spec.designs``, or
        the model as specified.
    executor
        Where to evaluate (not closed here); default from ``spec.executor``, created and closed here.
    host_space
        The host without TMDs: adds a design "no TMD", to which only the scattered parameters
        the host knows apply.
    """
    t0 = time.perf_counter()
    designs = dict(designs if designs is not None else spec.designs) or {"as specified": {}}
    for d in spec.parameters:
        space.check(d.parameter)
    for n in spec.set:
        space.check(n)
    cases = []
    for name, d in designs.items():
        s, ov = d if isinstance(d, tuple) else (space, d)
        common = {k: v for k, v in spec.set.items() if k in s.names}
        for n in ov:
            s.check(n)
        cases.append((name, s, {**common, **dict(ov)}))
    if host_space is not None:
        cases.append((NO_TMD, host_space, {k: v for k, v in spec.set.items() if k in host_space.names}))
    samples = draw(spec.parameters, spec.samples, spec.random_seed, correlation_matrix(spec))
    own = executor is None
    ex = _executor(spec, options) if own else executor
    try:
        status(f"monte carlo {spec.name}: {spec.samples} samples x {len(cases)} design(s) on {ex.describe()}", options)
        outcomes = tuple(_outcome(n, s, ov, samples, spec, ex, options) for n, s, ov in cases)
        described = ex.describe()
    finally:
        if own:
            ex.close()
    params = tuple(d.model_dump() for d in spec.parameters)
    run = {"executor": described, "time_s": time.perf_counter() - t0,
           "evaluations": int(spec.samples * len(cases)), "design_time_s": [o.time_s for o in outcomes]}
    return MonteCarloResult(spec.name, params, correlation_matrix(spec), samples.values, spec.random_seed,
                            spec.confidence, spec.interval, outcomes, run, spec.description, spec.histogram_bins)
