"""Expressions of time ``t`` (YAML strings) built into CasADi SX; the grammar and its checks are
:mod:`tmd_design.spec.expressions` (never ``eval``-ed)."""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping

import casadi as ca
import numpy as np

from ..casadi_batch import dense_batch, densified
from ..spec.expressions import ALLOWED_NAMES, ExpressionError, build

__all__ = ["ALLOWED_NAMES", "ExpressionError", "expression_function", "parse_expression"]

_FUNCTIONS: Mapping[str, Callable[..., ca.SX]] = {
    "sin": ca.sin, "cos": ca.cos, "exp": ca.exp, "sqrt": ca.sqrt, "abs": ca.fabs, "min": ca.fmin, "max": ca.fmax,
}
_BINARY = {
    ast.Add: lambda a, b: a + b,
    ast.Sub: lambda a, b: a - b,
    ast.Mult: lambda a, b: a * b,
    ast.Div: lambda a, b: a / b,
    ast.Pow: lambda a, b: a**b,
}


def parse_expression(text: str, t: ca.SX, symbols: Mapping[str, ca.SX | float] | None = None) -> ca.SX:
    """Parse ``text`` into an SX expression of the symbol ``t`` (and declared ``symbols``).

    Parameters
    ----------
    text
        E.g. ``"2215240.6 * (1 + 0.3*sin(2*pi*1.0*t))"``.
    t
        The SX time symbol [s].
    symbols
        Extra names allowed in the expression, mapped to SX expressions or numbers.

    Raises
    ------
    ExpressionError
        Syntax error, unknown name or a construct outside the grammar.
    """
    names: dict[str, ca.SX | float] = {"t": t, "pi": math.pi}
    for key, val in (symbols or {}).items():
        if key in _FUNCTIONS or key in ("t", "pi"):
            raise ExpressionError(f"symbol name {key!r} is reserved")
        names[key] = val
    out = build(text, names, _FUNCTIONS, lambda op, a, b: _BINARY[op](a, b))
    return ca.SX(out) if not isinstance(out, ca.SX) else out


def expression_function(text: str) -> Callable[[np.ndarray], np.ndarray]:
    """Numeric vectorised evaluation of an expression of ``t`` (for plots and checks)."""
    t = ca.SX.sym("t")
    dense = densified(ca.Function("expr", [t], [parse_expression(text, t)]))

    def evaluate(times: np.ndarray) -> np.ndarray:
        times = np.atleast_1d(np.asarray(times, dtype=float))
        return dense_batch(dense, times)[0].ravel()

    return evaluate
