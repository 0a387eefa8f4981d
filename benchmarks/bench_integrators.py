"""Benchmark: CasADi integrators (CVODES Adams / BDF, fixed-step RK4) against scipy solve_ivp
(DOP853, LSODA, RK45) on the project's models, same formulation, same tolerances.

Problems (all in nondimensional time tau = omega_ref t with state z = [q, q'/omega_ref], outputs at
30 samples per period of the fastest mode):

* ``seed_2dof_lti``: seed base model, mu = 0.4, 20 s; reference: matrix exponential;
* ``tmd_260Hz_lti``: low-k_y-edge brake-moan host + seed TMD (5 %, tuned 260 Hz, 10 %), 1 s;
  reference: matrix exponential;
* ``seed_2dof_ky_t``: seed base model, mu = 0.5, ky(t) = 25 + 5 sin(2 pi t), 20 s;
* ``tmd_260Hz_progressive``: the TMD model under the progressive drift preset, 1 s;
  time-varying references: scipy DOP853 at rtol 1e-13.

Timing: median wall time over repeats of the integration call; for CasADi the one-off set-up
(building the integrator) is reported separately. scipy evaluates the right-hand side through a
compiled-graph CasADi Function (the same expression), so both sides use the same model code; scipy
also runs as a strong user would write it, with a numpy right-hand side (a matrix-vector product;
for the time-varying problems A(t) = A0 + c(t) A1, exact because A is affine in the varying
stiffness) and the exact Jacobian for LSODA: ``scipy ... (numpy rhs)``.

Run: ``python benchmarks/bench_integrators.py [--repeats 5] [--rtol 1e-8]``; writes
benchmarks/results_integrators.json and prints a table.
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
import statistics
import time

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from tmd_design.core import TMD, tmd_si
from tmd_design.models import friction_oscillator, with_tmds
from tmd_design.seed_study.hosts import shipped_host
from tmd_design.timedomain.integrate import parameter_expressions
from tmd_design.timedomain.scenarios import ParameterVariation, preset_expression

LOW_EDGE = shipped_host("seed_tmd_variant")

EDGE = dict(LOW_EDGE)


def _tmd_model():
    host = friction_oscillator(EDGE)
    m, k, d = tmd_si(0.05, 1.0, 0.10, 1.0, 2 * math.pi * 260)
    return with_tmds(host, [TMD("tmd1", "y", m, k, d, 1.0, 260.0)])


def problems():
    seed = friction_oscillator()
    ky_t = ParameterVariation("ky_N_per_m", "25 + 5*sin(2*pi*t)", "absolute")
    prog = ParameterVariation("ky_N_per_m", preset_expression("progressive"), "factor")
    return [
        ("seed_2dof_lti", seed, {"mu": 0.4}, (), 20.0),
        ("tmd_260Hz_lti", _tmd_model(), {}, (), 1.0),
        ("seed_2dof_ky_t", seed, {"mu": 0.5}, (ky_t,), 20.0),
        ("tmd_260Hz_progressive", _tmd_model(), {}, (prog,), 1.0),
    ]


def scaled_system(model, values, variations):
    """(tau symbol, A_s(tau) SX, omega_ref, time-invariant?) for z' = A_s z in tau."""
    t = ca.SX.sym("t")
    p = parameter_expressions(model, t, values, variations)
    A = ca.substitute(model.state_matrix_expr, model.p, p)
    A0 = np.array(ca.Function("A0", [t], [A])(0.0))
    w = float(np.abs(np.linalg.eigvals(A0)).max())
    n = model.n_dof
    S = np.diag(np.r_[np.ones(n), np.full(n, 1 / w)])
    tau = ca.SX.sym("tau")
    As = ca.substitute(ca.mtimes(ca.mtimes(ca.DM(S), A), ca.DM(np.linalg.inv(S))) / w, t, tau / w)
    return tau, As, w, A0, S, len(variations) == 0


def run_problem(name, model, values, variations, duration, rtol, repeats):
    tau, As, w, A0, S, lti = scaled_system(model, values, variations)
    n2 = 2 * model.n_dof
    z = ca.SX.sym("z", n2)
    f = ca.Function("f", [tau, z], [ca.mtimes(As, z)])
    z0 = np.zeros(n2)
    z0[0] = 1e-3
    n_out = int(math.ceil(duration * w / (2 * math.pi) * 30)) + 1
    t_out = np.linspace(0, duration, n_out)
    tau_out = t_out * w
    atol = rtol * 1e-3  # absolute tolerance relative to the initial amplitude 1e-3

    if lti:
        Ad = S @ A0 @ np.linalg.inv(S) / w  # scaled, in tau
        step = expm(Ad * (tau_out[1] - tau_out[0]))
        ref = np.empty((n_out, n2))
        ref[0] = z0
        for k in range(1, n_out):  # exact up to rounding: repeated exact one-step propagator
            ref[k] = step @ ref[k - 1]
        ref_kind = "matrix exponential"
    else:
        sol = solve_ivp(lambda s, y: np.array(f(s, y)).ravel(), (0, tau_out[-1]), z0, method="DOP853",
                        t_eval=tau_out, rtol=1e-13, atol=1e-19)
        ref = sol.y.T
        ref_kind = "DOP853 rtol 1e-13"
    scale = np.abs(ref).max()

    rows = []

    def record(method, setup_s, times, zs, extra=""):
        err = float(np.abs(zs - ref).max() / scale)
        rows.append({"problem": name, "method": method, "setup_s": setup_s, "median_s": statistics.median(times),
                     "min_s": min(times), "max_s": max(times), "repeats": len(times),
                     "rel_error": err, "reference": ref_kind, "note": extra})

    dae = {"x": z, "t": tau, "ode": ca.mtimes(As, z)}
    for meth in ("adams", "bdf"):
        t0 = time.perf_counter()
        F = ca.integrator(f"cv_{meth}", "cvodes", dae, 0.0, list(tau_out[1:]),
                          {"abstol": atol, "reltol": rtol, "linear_multistep_method": meth, "max_num_steps": 10**7})
        setup = time.perf_counter() - t0
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            out = np.array(F(x0=z0)["xf"]).T
            times.append(time.perf_counter() - t0)
        record(f"casadi cvodes {meth}", setup, times, np.vstack([z0, out]), f"rtol {rtol:g}")
    for steps in (4, 8):
        t0 = time.perf_counter()
        F = ca.integrator("rk4", "rk", dae, 0.0, list(tau_out[1:]), {"number_of_finite_elements": steps * (n_out - 1)})
        setup = time.perf_counter() - t0
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            out = np.array(F(x0=z0)["xf"]).T
            times.append(time.perf_counter() - t0)
        record(f"casadi rk4 {steps}/sample", setup, times, np.vstack([z0, out]), f"{steps * 30} steps per period")
    rhs = lambda s, y: np.array(f(s, y)).ravel()  # noqa: E731
    for meth in ("DOP853", "LSODA", "RK45"):
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            sol = solve_ivp(rhs, (0, tau_out[-1]), z0, method=meth, t_eval=tau_out, rtol=rtol, atol=atol)
            times.append(time.perf_counter() - t0)
        record(f"scipy {meth}", 0.0, times, sol.y.T, f"rtol {rtol:g}, nfev {sol.nfev}")
    # What a strong scipy user writes: a numpy right-hand side (matrix-vector product; a time-varying
    # system as A(t) = A0 + c(t) A1, exact because A is affine in the varying stiffness) and, for
    # LSODA, the exact Jacobian A(t).
    matrix_of = numpy_system(model, values, variations, S, w)
    for meth in ("DOP853", "LSODA", "RK45"):
        kw = {"jac": lambda s, y: matrix_of(s)} if meth == "LSODA" else {}
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            sol = solve_ivp(lambda s, y: matrix_of(s) @ y, (0, tau_out[-1]), z0, method=meth, t_eval=tau_out,
                            rtol=rtol, atol=atol, **kw)
            times.append(time.perf_counter() - t0)
        record(f"scipy {meth} (numpy rhs)", 0.0, times, sol.y.T,
               f"rtol {rtol:g}, nfev {sol.nfev}" + (", exact Jacobian" if kw else ""))
    return rows


def numpy_system(model, values, variations, S, w):
    """tau -> scaled A(tau) in numpy: constant, or A0 + (p(t) - p0) A1 for one varying parameter
    (p(t) from the variation's expression evaluated with the math module)."""
    A_of = model.state_function
    P0 = model.parameter_vector(values)
    Sinv = np.linalg.inv(S)

    def scaled(P):
        return S @ np.array(A_of(P)) @ Sinv / w

    A0 = scaled(P0)
    if not variations:
        return lambda tau: A0
    (var,) = variations
    drift = var.drift(model.drift_target)
    i = model.index(drift.parameter)
    p0 = P0[i]
    P1, P2 = P0.copy(), P0.copy()
    P1[i], P2[i] = p0 + 1.0, p0 - 1.0
    A1 = scaled(P1) - A0
    if not np.allclose(scaled(P2), A0 - A1, rtol=1e-12, atol=1e-12 * np.abs(A0).max()):
        raise ValueError(f"A is not affine in {drift.parameter}; the numpy right-hand side assumes it")
    code = compile(var.expression, "<variation>", "eval")
    env = {"sin": math.sin, "cos": math.cos, "pi": math.pi, "min": min, "max": max}
    return lambda tau: A0 + (drift.value(eval(code, env, {"t": tau / w}), p0) - p0) * A1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--out", type=pathlib.Path, default=pathlib.Path(__file__).with_name("results_integrators.json"))
    ap.add_argument("--quick", action="store_true", help="2 repeats")
    args = ap.parse_args()
    if args.quick:
        args.repeats = 2
    rows = []
    for prob in problems():
        rows += run_problem(*prob, rtol=args.rtol, repeats=args.repeats)
    args.out.write_text(json.dumps({"rtol": args.rtol, "repeats": args.repeats, "rows": rows}, indent=2))
    print(f"{'problem':24s} {'method':24s} {'setup [ms]':>10s} {'median [ms]':>12s} {'rel. error':>11s}  reference")
    for r in rows:
        print(f"{r['problem']:24s} {r['method']:24s} {1e3 * r['setup_s']:10.1f} {1e3 * r['median_s']:12.2f} "
              f"{r['rel_error']:11.2e}  {r['reference']}")
    print(f"written {args.out}")


if __name__ == "__main__":
    main()
