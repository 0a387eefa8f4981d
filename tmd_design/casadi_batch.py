"""A CasADi function evaluated at many points, written straight into numpy arrays.

Why not ``np.array(fn.map(N)(X.T))``: building ``map(N)`` costs time like the size of its
output's sparsity and converting a large DM result costs more than the evaluation (measured, a
66 x 66 state matrix at 2001 points: 0.5 s to build the map, 0.7 s to convert, against 0.02 s
for the whole evaluation here, bit-identical). A map of a fixed chunk of points is built once
(CasADi keeps it) and its buffers are pointed at each chunk in turn.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

CHUNK = 16  # points per mapped call: its map builds in 3 ms for that state matrix, once


def dense_batch(fn: ca.Function, *inputs: np.ndarray) -> list[np.ndarray]:
    """Every output of ``fn`` at N points, as stacks (N, rows, cols).

    ``inputs``: one array (N, n_i) per input of ``fn`` (dense column vectors of n_i entries; a
    1-D array is one scalar per point). Every output of ``fn`` must be dense (:func:`densified`):
    the buffers receive nonzeros only.
    """
    xs = [np.ascontiguousarray(np.asarray(x, dtype=float).reshape(len(x), -1)) for x in inputs]
    if len(xs) != fn.n_in():
        raise ValueError(f"{fn.name()} takes {fn.n_in()} inputs; {len(xs)} given")
    N = xs[0].shape[0]
    if N == 0:
        return [np.zeros((0, fn.size1_out(i), fn.size2_out(i))) for i in range(fn.n_out())]
    C = min(CHUNK, N)
    if N % C:  # the last chunk repeats the last point; its extra rows are dropped below
        xs = [np.vstack([x, np.repeat(x[-1:], C - N % C, axis=0)]) for x in xs]
    buf, run = fn.map(C, "serial").buffer()
    flat = [x.ravel() for x in xs]  # row k is column k of the mapped input (column-major)
    widths = [x.shape[1] for x in xs]
    shapes = [(fn.size1_out(i), fn.size2_out(i)) for i in range(fn.n_out())]
    ys = [np.empty(len(xs[0]) * r * c) for r, c in shapes]
    for k in range(0, len(xs[0]), C):
        for i, (x, w) in enumerate(zip(flat, widths)):
            buf.set_arg(i, memoryview(x[k * w : (k + C) * w]))
        for i, (y, (r, c)) in enumerate(zip(ys, shapes)):
            buf.set_res(i, memoryview(y[k * r * c : (k + C) * r * c]))
        run()
    # column-major blocks side by side: entry (i, j) of block k at y[(k cols + j) rows + i]
    return [y.reshape(-1, c, r)[:N].transpose(0, 2, 1) for y, (r, c) in zip(ys, shapes)]


def densified(fn: ca.Function) -> ca.Function:
    """``fn`` with every output dense."""
    args = [ca.SX.sym(f"x{i}", fn.sparsity_in(i)) for i in range(fn.n_in())]
    outs = fn.call(args)
    return ca.Function(fn.name() + "_dense", args, [ca.densify(o) for o in outs])
