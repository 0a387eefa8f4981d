"""Executors: serial, local processes and a real Dask LocalCluster give bit-identical results."""

from __future__ import annotations

import os
import pickle

import numpy as np
import pytest

from tmd_design.build import attach
from tmd_design.executors import (
    DaskExecutor,
    ProcessExecutor,
    SerialExecutor,
    chunk_rows,
    make_executor,
    spectral_abscissa_batch,
)
from tmd_design.models import friction_oscillator, matrix_model
from tmd_design.montecarlo import run_monte_carlo
from tmd_design.parameters import ParameterSpace
from tmd_design.progress import RunOptions
from tmd_design.recipe import ModelRecipe, recipe_from_space
from tmd_design.report.render import monte_carlo as render
from tmd_design.seed_study.hosts import shipped_host
from tmd_design.spec.model import TMDSpec
from tmd_design.spec.montecarlo import MonteCarloSpec
from tmd_design.stability import neutral_tolerance, spectral_abscissa

HIGH_EDGE = shipped_host("brake_moan_260hz")

QUIET = RunOptions(quiet=True)
# Calibrated brake-moan host (contract): seed ratios 11:20:10 times s = 130154.097, 1 % damping at 260 Hz.
CALIBRATED = dict(HIGH_EDGE)
TMD = TMDSpec(mass_ratio=0.05, tuning_ratio=1.0, damping_ratio=0.1, reference_frequency_hz=260.0)


@pytest.fixture(scope="module")
def moan_space() -> ParameterSpace:
    return attach(friction_oscillator(CALIBRATED), [TMD])


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    c = distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None)
    yield c
    c.close()


@pytest.fixture(scope="module")
def executors(cluster):
    exs = {"serial": SerialExecutor(), "processes": ProcessExecutor(2), "dask": DaskExecutor(cluster=cluster)}
    yield exs
    for e in exs.values():
        e.close()


def _matrix_space() -> ParameterSpace:
    rng = np.random.default_rng(0)
    n = 3
    M = np.diag([1.0, 2.0, 0.5])
    D = 0.01 * np.eye(n)
    B = rng.standard_normal((n, n))
    K_s = B @ B.T + n * np.eye(n)
    K_f = np.zeros((n, n))
    K_f[0, 1] = 1.0
    return attach(matrix_model(M, D, K_s, K_f, mu=0.3, dof_names=["a", "b", "c"]),
                  [TMDSpec(name="t1", dof="b", m_kg=0.1, k_N_per_m=0.4, d_N_s_per_m=0.02)])


@pytest.mark.parametrize("make", [
    lambda: attach(friction_oscillator(CALIBRATED), [TMD]),
    lambda: ParameterSpace(friction_oscillator({"kn_N_per_m": 5.0, "mu": 0.2}, "contact")),
    _matrix_space,
])
def test_recipe_rebuilds_the_space_exactly(make):
    space = make()
    recipe = recipe_from_space(space)
    assert pickle.loads(pickle.dumps(recipe)) == recipe
    hash(recipe)
    rebuilt = recipe.build()
    assert rebuilt.names == space.names
    assert dict(rebuilt.model.nominal) == dict(space.model.nominal)
    assert rebuilt.tmds == space.tmds
    rng = np.random.default_rng(1)
    P = space.batch() * rng.uniform(0.8, 1.2, size=(50, len(space.model.parameter_names)))
    assert np.array_equal(rebuilt.model.state_matrices(P), space.model.state_matrices(P))


def test_recipe_rejects_unknown_families():
    base = friction_oscillator()
    from dataclasses import replace
    with pytest.raises(ValueError, match="cannot make a recipe"):
        recipe_from_space(ParameterSpace(replace(base, family="custom")))
    with pytest.raises(ValueError, match="unknown model family"):
        ModelRecipe("fem", ()).build()


def test_factory_and_chunks():
    assert isinstance(make_executor("serial"), SerialExecutor)
    p = make_executor("processes", 3)
    assert isinstance(p, ProcessExecutor) and p.n_workers == 3
    with pytest.raises(ValueError, match="needs executor kind 'dask'"):
        make_executor("processes", scheduler="tcp://127.0.0.1:1")
    with pytest.raises(ValueError, match="unknown executor kind"):
        make_executor("threads")
    with pytest.raises(ValueError, match=">= 1"):
        ProcessExecutor(0)
    assert chunk_rows(10, 4) == [slice(0, 4), slice(4, 8), slice(8, 10)]


def test_serial_batch_matches_the_stability_module(moan_space):
    P = moan_space.batch({"ky_drift": np.linspace(0.7, 1.3, 1001)})
    sigma, tol = spectral_abscissa_batch(moan_space, P, SerialExecutor(), chunk_size=128)
    A = moan_space.state_matrices({"ky_drift": np.linspace(0.7, 1.3, 1001)})
    np.testing.assert_allclose(sigma, spectral_abscissa(A), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(tol, neutral_tolerance(A), rtol=1e-12)


def test_batches_are_identical_on_every_executor(moan_space, executors):
    rng = np.random.default_rng(3)
    P = moan_space.batch({"ky_drift": rng.uniform(0.7, 1.3, 3000), "mu": rng.normal(0.37, 0.03, 3000)})
    out = {k: spectral_abscissa_batch(moan_space, P, e, chunk_size=400) for k, e in executors.items()}
    for k in ("processes", "dask"):
        assert np.array_equal(out[k][0], out["serial"][0]), k
        assert np.array_equal(out[k][1], out["serial"][1]), k
    assert executors["dask"].n_workers == 2


def test_monte_carlo_is_identical_on_every_executor(moan_space, executors, cluster):
    spec = MonteCarloSpec.model_validate({
        "kind": "monte_carlo", "name": "scatter", "samples": 3000, "random_seed": 1, "chunk_size": 500,
        "parameters": [
            {"parameter": "ky_drift", "distribution": "uniform", "low": 0.7, "high": 1.3},
            {"parameter": "mu", "distribution": "normal", "mean": 0.37, "std": 0.03},
            {"parameter": "tmd1_tuning_ratio", "distribution": "normal", "mean": 1.0, "std": 0.02, "relative": True},
        ],
        "correlation": [[1, 0.3, 0], [0.3, 1, 0], [0, 0, 1]],
        "designs": {"seed TMD": {}, "detuned": {"tmd1_tuning_ratio": 0.95}},
    })
    host = ParameterSpace(friction_oscillator(CALIBRATED))
    results = {k: run_monte_carlo(moan_space, spec, QUIET, executor=e, host_space=host) for k, e in executors.items()}
    # A Dask executor on the scheduler's address, built from the spec's own executor section.
    by_address = MonteCarloSpec.model_validate(
        {**spec.model_dump(), "executor": {"kind": "dask", "scheduler": cluster.scheduler_address}})
    results["dask address"] = run_monte_carlo(moan_space, by_address, QUIET, host_space=host)
    assert results["dask address"].run["executor"]["kind"] == "dask"
    ref = results["serial"]
    ref_summary = {k: v for k, v in render.summary(ref).items() if k != "run"}
    for name, r in results.items():
        assert {k: v for k, v in render.summary(r).items() if k != "run"} == ref_summary, name
        for a, b in zip(r.designs, ref.designs):
            assert np.array_equal(a.spectral_abscissa_per_s, b.spectral_abscissa_per_s), name
    assert ref.design("no TMD").n_valid == 3000


def test_forked_calls_return_in_order_and_raise_as_in_line():
    # The fork helpers promise the in-line answers: order kept, an exception raised in the parent.
    from tmd_design.forking import Background, fork_map

    assert fork_map([lambda k=k: k * k for k in range(5)]) == [0, 1, 4, 9, 16]
    job = Background(lambda: {"value": np.arange(3).sum()})
    assert job.result() == {"value": 3} and job.result() == {"value": 3}  # taken twice: the same answer

    def fails():
        raise ValueError("bad scenario")

    with pytest.raises(ValueError, match="bad scenario"):
        Background(fails).result()
    with pytest.raises(ValueError, match="bad scenario"):
        fork_map([lambda: 1, fails])


def test_forked_workers_share_the_cores_instead_of_each_taking_all():
    # Two workers on two cores with two LAPACK threads each (and OpenBLAS's own on top) contended:
    # a 64-DOF design's parallel starts varied from 7 to 30 s. Each worker gets cores // workers.
    from threadpoolctl import threadpool_info

    from tmd_design import stability
    from tmd_design.forking import cores, fork_map

    def threads():
        blas = [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]
        return stability._pool()._max_workers, max(blas)

    got = fork_map([threads, threads])
    if cores() < 2:
        pytest.skip("one core: the calls run in line")
    share = max(1, cores() // 2)
    assert got == [(share, share), (share, share)]
    assert stability._pool()._max_workers == min(len(os.sched_getaffinity(0)), 8)  # the parent keeps its own
