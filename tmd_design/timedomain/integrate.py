"""CasADi integrators (CVODES) for the structural models, in chunks that stop once diverged.

Why these choices:

* CVODES with the **Adams** (non-stiff, ``linear_multistep_method: adams``) method: the models
  are lightly damped oscillators without stiff decaying modes, where Adams keeps phase error low at
  large steps; BDF (the default) adds numerical damping and was about 40x less accurate at the same
  tolerances on this problem (see benchmarks/bench_integrators.py). ``method="bdf"`` and ``"rk"``
  stay available.
* **Nondimensional time** tau = omega_ref t and state z = [q, q' / omega_ref]: both halves of the
  state have the same magnitude, so one absolute tolerance (relative to the initial amplitude)
  serves every component, and the 260 Hz model integrates like the 1 rad/s one.
* **Chunks**: the horizon is integrated in pieces short enough that the amplitude can grow at most
  ``chunk_growth`` times within one (from the frozen-time spectral abscissa bound); after each
  chunk the amplitude ||z|| is compared with ``divergence_factor`` times its initial value, and the
  run stops there. Divergence is a result (time, factor), never an overflow.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal

import casadi as ca
import numpy as np

from ..casadi_batch import dense_batch, densified
from ..models import SymbolicModel
from ..stability import spectral_abscissa, time_scale
from .scenarios import ParameterVariation, Scenario

Method = Literal["adams", "bdf", "rk"]


@dataclass(frozen=True)
class IntegratorOptions:
    """Accuracy and stopping rules of a time integration.

    Parameters
    ----------
    method
        ``"adams"`` (CVODES Adams-Moulton, default), ``"bdf"`` (CVODES BDF) or ``"rk"`` (CasADi
        fixed-step RK4, ``rk_steps_per_sample`` steps between outputs).
    rtol, atol_relative
        CVODES relative tolerance and absolute tolerance as a fraction of the initial amplitude.
    divergence_factor
        The run is declared diverged (and stopped) when ||z|| exceeds this times ||z(0)||.
    samples_per_period
        Output points per period of the fastest frozen mode at t = 0 (ignored if ``output_points``).
    output_points
        Total number of output times (including t = 0), overriding ``samples_per_period``.
    chunk_growth
        Largest amplitude growth allowed within one chunk (sets the chunk length).
    max_chunk_samples
        Upper bound of output samples per chunk (bounds memory and integrator set-up size).
    """

    method: Method = "adams"
    rtol: float = 1e-10
    atol_relative: float = 1e-12
    divergence_factor: float = 1e6
    samples_per_period: int = 30
    output_points: int | None = None
    chunk_growth: float = 1e3
    max_chunk_samples: int = 20000
    max_num_steps: int = 200000
    rk_steps_per_sample: int = 4


@dataclass(frozen=True)
class Trajectory:
    """Sampled response of one integration.

    ``q``, ``v``: (N, n_dof) displacements [m] and velocities [m/s]; ``amplitude`` (N,) is the
    scaled-state norm ||[q, q'/omega_ref]|| [m], the quantity divergence refers to, with omega_ref
    = ``reference_omega_rad_per_s``. ``extra`` holds additional sampled signals (e.g. the parameter
    histories by SI parameter name, the coupling angle ``beta_deg``).
    """

    name: str
    dof_names: tuple[str, ...]
    t_s: np.ndarray
    q: np.ndarray
    v: np.ndarray
    amplitude: np.ndarray
    reference_omega_rad_per_s: float
    duration_s: float
    divergence_factor: float
    diverged: bool
    divergence_time_s: float | None
    message: str
    wall_time_s: float
    method: str
    extra: Mapping[str, np.ndarray] = field(default_factory=dict)
    # CVODES's absolute tolerance on the scaled state [m] (0 for fixed-step RK): a decaying response
    # levels off near it (growth-rate fits stop above it, see timedomain.result.resolution)
    absolute_tolerance_m: float = 0.0

    @property
    def amplitude0(self) -> float:
        return float(self.amplitude[0])

    @property
    def completed(self) -> bool:
        """True when the whole requested horizon was integrated."""
        return bool(self.t_s[-1] >= self.duration_s * (1 - 1e-12))

    def dof(self, name: str) -> np.ndarray:
        return self.q[:, self.dof_names.index(name)]


def _integrator(name: str, dae: dict, grid: np.ndarray, opts: IntegratorOptions, scale: float) -> ca.Function:
    if opts.method == "rk":
        return ca.integrator(
            name, "rk", dae, 0.0, list(grid),
            {"number_of_finite_elements": int(len(grid) * opts.rk_steps_per_sample)},
        )
    plugin_opts = {
        "abstol": opts.atol_relative * scale,
        "reltol": opts.rtol,
        "linear_multistep_method": opts.method,
        "max_num_steps": opts.max_num_steps,
    }
    return ca.integrator(name, "cvodes", dae, 0.0, list(grid), plugin_opts)


def integrate_second_order(
    name: str,
    dof_names: Sequence[str],
    accel: Callable[[ca.SX, ca.SX, ca.SX], ca.SX],
    q0: np.ndarray,
    v0: np.ndarray,
    duration_s: float,
    reference_omega_rad_per_s: float,
    options: IntegratorOptions = IntegratorOptions(),
    growth_bound_per_s: float = 0.0,
    signals: Mapping[str, Callable[[ca.SX, ca.SX, ca.SX], ca.SX]] | None = None,
) -> Trajectory:
    """Integrate q'' = accel(q, q', t) from (q0, v0) with divergence stop.

    Parameters
    ----------
    accel
        Builds the acceleration SX (n,) from SX q (n,), v (n,), t (scalar, seconds).
    reference_omega_rad_per_s
        Time scale: the solver runs in tau = omega_ref t with velocities divided by omega_ref.
    growth_bound_per_s
        Upper estimate of the amplitude growth rate, used only to size the chunks.
    signals
        Extra scalar outputs f(q, v, t) sampled on the output grid (stored in ``extra``).
    """
    t_start = time.perf_counter()
    n = len(dof_names)
    w = float(reference_omega_rad_per_s)
    q0 = np.asarray(q0, dtype=float).reshape(n)
    v0 = np.asarray(v0, dtype=float).reshape(n)
    z0 = np.concatenate([q0, v0 / w])
    t_grid = _output_grid(duration_s, w, options)
    dae, sig_fns = _scaled_system(n, w, accel, signals)
    run = _Run(name, tuple(dof_names), w, float(duration_s), options, t_start, sig_fns)
    if not np.any(z0):
        zs = np.zeros((len(t_grid), 2 * n))
        return run.finish(t_grid, zs, False, None, "zero initial state: the response is identically zero")
    zs, diverged, t_div, message = _march(dae, z0, t_grid, w, options, growth_bound_per_s, duration_s)
    return run.finish(t_grid[: len(zs)], zs, diverged, t_div, message)


def _output_grid(duration_s: float, w: float, options: IntegratorOptions) -> np.ndarray:
    """Output times [s]: ``output_points`` or ``samples_per_period`` of the time scale w."""
    if options.output_points is not None:
        n_out = int(options.output_points)
    else:
        periods = duration_s * w / (2 * math.pi)
        if not math.isfinite(periods) or periods * options.samples_per_period > MAX_OUTPUT_POINTS:
            raise ValueError(
                f"duration_s {duration_s:g} s is {periods:.3g} periods at {w / (2 * math.pi):.4g} Hz: "
                f"{periods * options.samples_per_period:.3g} output points would need about "
                f"{periods * options.samples_per_period * 8 * 2 * 8 / 2**30:.3g} GiB; at most {MAX_OUTPUT_POINTS:.0e} "
                "points (shorten duration_s or lower samples_per_period)")
        n_out = int(math.ceil(periods * options.samples_per_period)) + 1
    return np.linspace(0.0, duration_s, max(n_out, 2))


# Output points of one integration (the states at every output time are kept for the report).
MAX_OUTPUT_POINTS = 5_000_000


def _scaled_system(n: int, w: float, accel, signals) -> tuple[dict, dict[str, ca.Function]]:
    """The DAE in tau = w t (time since the chunk start, the chunk's start tau as parameter) for
    z = [q, q'/w], and the signal functions f(z, t)."""
    z = ca.SX.sym("z", 2 * n)
    s = ca.SX.sym("s")  # tau since chunk start
    tau0 = ca.SX.sym("tau0")
    t_sym = (tau0 + s) / w
    qs, vs = z[:n], z[n:] * w
    acc = accel(qs, vs, t_sym)
    ode = ca.vertcat(z[n:], acc / w**2)
    dae = {"x": z, "t": s, "p": tau0, "ode": ode}
    sig_fns = {}
    for key, fn in (signals or {}).items():
        tt = ca.SX.sym("tt")
        sig_fns[key] = ca.Function(key, [z, tt], [fn(z[:n], z[n:] * w, tt)])
    return dae, sig_fns


def _march(dae: dict, z0: np.ndarray, t_grid: np.ndarray, w: float, options: IntegratorOptions,
           growth_bound_per_s: float, duration_s: float) -> tuple[np.ndarray, bool, float | None, str]:
    """Integrate chunk by chunk until the end or divergence: (states, diverged, t_div, message)."""
    n_out = len(t_grid)
    dt = t_grid[1] - t_grid[0]
    a0 = float(np.linalg.norm(z0))
    chunk_s = math.log(options.chunk_growth) / growth_bound_per_s if growth_bound_per_s > 0 else duration_s
    chunk_n = int(min(max(1, round(chunk_s / dt)), options.max_chunk_samples, n_out - 1))
    cache: dict[int, ca.Function] = {}
    rows = [z0]
    k = 0  # index of the last computed sample
    limit = options.divergence_factor * a0
    while k < n_out - 1:
        m = min(chunk_n, n_out - 1 - k)
        if m not in cache:
            cache[m] = _integrator(f"chunk{m}", dae, dt * w * np.arange(1, m + 1), options, a0)
        try:
            res = cache[m](x0=rows[-1], p=t_grid[k] * w)
        except RuntimeError as exc:
            return np.array(rows), False, None, f"integrator failed at t = {t_grid[k]:.6g} s: {str(exc).splitlines()[0][:200]}"
        block = np.array(res["xf"]).T
        norms = np.linalg.norm(block, axis=1)
        over = np.nonzero(~(norms <= limit))[0]  # NaN counts as over
        if over.size:
            j = int(over[0])
            rows.extend(block[: j + 1])
            t_div = _crossing(float(np.linalg.norm(rows[-2])), float(norms[j]), limit, t_grid[k + j], t_grid[k + j + 1])
            message = f"diverged: amplitude passed {options.divergence_factor:g} x initial at t = {t_div:.6g} s"
            return np.array(rows), True, t_div, message
        rows.extend(block)
        k += m
    return np.array(rows), False, None, "completed"


def _crossing(a_prev: float, a_next: float, limit: float, t_prev: float, t_next: float) -> float:
    """When the amplitude passed ``limit`` between two samples (log-linear), the later sample if
    it is not finite or not growing."""
    if np.isfinite(a_next) and a_next > a_prev > 0:
        frac = (math.log(limit) - math.log(a_prev)) / (math.log(a_next) - math.log(a_prev))
        return float(t_prev + min(max(frac, 0.0), 1.0) * (t_next - t_prev))
    return float(t_next)


@dataclass(frozen=True)
class _Run:
    """What :meth:`finish` needs besides the states to build the :class:`Trajectory`."""

    name: str
    dof_names: tuple[str, ...]
    w: float
    duration_s: float
    options: IntegratorOptions
    t_start: float
    sig_fns: Mapping[str, ca.Function]

    def finish(self, t: np.ndarray, zs: np.ndarray, diverged: bool, t_div: float | None, message: str) -> Trajectory:
        n = len(self.dof_names)
        extra = {key: dense_batch(densified(f), zs, t)[0].ravel() for key, f in self.sig_fns.items()}
        return Trajectory(
            name=self.name,
            dof_names=self.dof_names,
            t_s=t,
            q=zs[:, :n].copy(),
            v=zs[:, n:] * self.w,
            amplitude=np.linalg.norm(zs, axis=1),
            reference_omega_rad_per_s=self.w,
            duration_s=self.duration_s,
            divergence_factor=float(self.options.divergence_factor),
            diverged=diverged,
            divergence_time_s=t_div,
            message=message,
            wall_time_s=time.perf_counter() - self.t_start,
            method=self.options.method,
            extra=extra,
            absolute_tolerance_m=(0.0 if self.options.method == "rk"
                                  else float(self.options.atol_relative * np.linalg.norm(zs[0]))),
        )


def parameter_expressions(
    model: SymbolicModel,
    t: ca.SX,
    values: Mapping[str, float] | None = None,
    variations: Sequence[ParameterVariation] = (),
) -> ca.SX:
    """The model's parameter vector as an SX expression of ``t`` (numeric except the variations)."""
    base = model.parameter_vector(values)
    entries: list = [float(x) for x in base]
    for var in variations:
        drift = var.drift(model.drift_target)
        i = model.index(drift.parameter)
        entries[i] = drift.value(var.sx(t), entries[i])
    return ca.vertcat(*entries)


def parameter_history(
    model: SymbolicModel,
    times: np.ndarray,
    values: Mapping[str, float] | None = None,
    variations: Sequence[ParameterVariation] = (),
) -> np.ndarray:
    """(N, n_p) numeric parameter vectors at ``times``."""
    t = ca.SX.sym("t")
    f = ca.Function("p_of_t", [t], [parameter_expressions(model, t, values, variations)])
    times = np.atleast_1d(np.asarray(times, dtype=float))
    return dense_batch(densified(f), times)[0][:, :, 0]


def frozen_abscissa(
    model: SymbolicModel,
    times: np.ndarray,
    values: Mapping[str, float] | None = None,
    variations: Sequence[ParameterVariation] = (),
) -> np.ndarray:
    """Frozen-time spectral abscissa max Re lambda(A(p(t))) [1/s] at each of ``times``."""
    P = parameter_history(model, times, values, variations)
    return np.atleast_1d(spectral_abscissa(model.state_matrices(P)))


def reference_frequency(model: SymbolicModel, values: Mapping[str, float] | None = None) -> float:
    """Largest |lambda| [rad/s] of the nominal state matrix (the time scale), 1 if all vanish."""
    return time_scale(np.array(model.state_function(model.parameter_vector(values))))


def initial_state(dof_names: Sequence[str], displacement: Mapping[str, float], velocity: Mapping[str, float]):
    """(q0, v0) arrays from DOF-name mappings; unknown DOF names raise with the known ones."""
    for key in list(displacement) + list(velocity):
        if key not in dof_names:
            raise KeyError(f"initial state names DOF {key!r}; DOFs: {', '.join(dof_names)}")
    q0 = np.array([float(displacement.get(d, 0.0)) for d in dof_names])
    v0 = np.array([float(velocity.get(d, 0.0)) for d in dof_names])
    return q0, v0


def simulate(
    model: SymbolicModel,
    scenario: Scenario,
    options: IntegratorOptions = IntegratorOptions(),
    values: Mapping[str, float] | None = None,
    name: str | None = None,
    abscissa_points: int = 2001,
) -> tuple[Trajectory, np.ndarray, np.ndarray]:
    """Integrate the linear model M q'' + D q' + K q = 0 with the scenario's parameter histories.

    Parameters
    ----------
    model
        Any :class:`SymbolicModel` (host or host + TMDs).
    scenario
        Duration, parameter overrides, variations and initial state.
    values
        Further overrides (applied under the scenario's ``parameters``), e.g. the TMD design.

    Returns
    -------
    trajectory, t_abscissa_s, frozen_abscissa_per_s
        The response and the frozen-time spectral abscissa along the scenario.
    """
    vals = {**(values or {}), **scenario.parameters}
    q0, v0 = initial_state(model.dof_names, scenario.initial_displacement_m, scenario.initial_velocity_m_per_s)
    t_abs = np.linspace(0.0, scenario.duration_s, abscissa_points)
    sig = frozen_abscissa(model, t_abs, vals, scenario.variations)
    bound = float(max(np.max(sig), 0.0)) * 1.2 + 1e-12

    def accel(q, v, t):
        M, D, K = model.matrices_function(parameter_expressions(model, t, vals, scenario.variations))
        rhs = -(ca.mtimes(D, v) + ca.mtimes(K, q))
        if M.is_constant():
            Minv = np.linalg.inv(np.array(ca.DM(M)))
            return ca.mtimes(ca.DM(Minv), rhs)
        return ca.solve(M, rhs)

    signals = {}  # the varied parameters' SI histories, by SI name (ky_drift resolved)
    for var in scenario.variations:
        key = var.drift(model.drift_target).parameter
        signals[key] = _history_signal(model, vals, var, key)
    A0 = model.state_matrices(parameter_history(model, [0.0], vals, scenario.variations))[0]
    w = time_scale(A0)  # from the system at t = 0
    traj = integrate_second_order(
        name or f"{scenario.name}:{model.name}", model.dof_names, accel, q0, v0, scenario.duration_s, w,
        options, bound, signals,
    )
    return traj, t_abs, sig


def _history_signal(model: SymbolicModel, values: Mapping[str, float], var: ParameterVariation, parameter: str):
    """The signal f(q, v, t) recording the SI value of the varied ``parameter``."""
    i = model.index(parameter)
    return lambda q, v, t: parameter_expressions(model, t, values, (var,))[i]
