"""CasADi functions evaluated at many points into numpy buffers: the same numbers as CasADi's own
call point by point, bit for bit, for any count of points (chunked, the last chunk padded)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from tmd_design.casadi_batch import CHUNK, dense_batch, densified
from tmd_design.core import TMD
from tmd_design.models import friction_oscillator, with_tmds


@pytest.mark.parametrize("n_points", [1, CHUNK - 1, CHUNK, CHUNK + 1, 3 * CHUNK + 5])
def test_model_batches_equal_casadis_call_at_each_point(n_points):
    model = with_tmds(friction_oscillator(), [TMD.from_ratios("t", "y", 0.05, 1.0, 0.1, 1.0, 260.0)])
    rng = np.random.default_rng(n_points)
    P = model.parameter_vector() * rng.uniform(0.5, 1.5, (n_points, len(model.parameter_names)))
    A = model.state_matrices(P)
    M, D, K = model.matrices_batch(P)
    assert A.shape == (n_points, 2 * model.n_dof, 2 * model.n_dof)
    for k, p in enumerate(P):
        np.testing.assert_array_equal(A[k], np.array(model.state_function(p)))
        for got, want in zip((M[k], D[k], K[k]), model.matrices_function(p)):
            np.testing.assert_array_equal(got, np.array(want))


def test_several_inputs_scalar_inputs_and_sparse_outputs():
    z, t = ca.SX.sym("z", 3), ca.SX.sym("t")
    # a sparse output (one structural zero) made dense; two outputs of different shapes
    f = ca.Function("f", [z, t], [ca.vertcat(z[0] * t, 0, z[2] ** 2), ca.horzcat(z[1], t)])
    Z = np.arange(21.0).reshape(7, 3)
    T = np.linspace(0.0, 1.0, 7)
    out, row = dense_batch(densified(f), Z, T)
    assert out.shape == (7, 3, 1) and row.shape == (7, 1, 2)
    for k in range(7):
        a, b = f(Z[k], T[k])
        np.testing.assert_array_equal(out[k], np.array(ca.densify(a)))
        np.testing.assert_array_equal(row[k], np.array(b))
    with pytest.raises(ValueError, match="takes 2 inputs"):
        dense_batch(densified(f), Z)
