"""Safe expressions of time ``t`` (YAML strings) parsed into CasADi SX, never ``eval``-ed.

Grammar: numbers, the names ``t`` and ``pi`` (plus any extra symbols the caller declares), the
functions ``sin cos exp sqrt abs min max`` and the operators ``+ - * / **`` with parentheses.
Everything else (attributes, subscripts, keywords, comparisons, strings, lambdas, ...) is
rejected with a message naming the offending piece, so a YAML file cannot run code.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping

import casadi as ca
import numpy as np

_FUNCTIONS: Mapping[str, tuple[Callable[..., ca.SX], int]] = {
    "sin": (ca.sin, 1),
    "cos": (ca.cos, 1),
    "exp": (ca.exp, 1),
    "sqrt": (ca.sqrt, 1),
    "abs": (ca.fabs, 1),
    "min": (ca.fmin, 2),
    "max": (ca.fmax, 2),
}
_BINARY = {
    ast.Add: lambda a, b: a + b,
    ast.Sub: lambda a, b: a - b,
    ast.Mult: lambda a, b: a * b,
    ast.Div: lambda a, b: a / b,
    ast.Pow: lambda a, b: a**b,
}
ALLOWED_NAMES = ("t", "pi", *_FUNCTIONS)


class ExpressionError(ValueError):
    """An expression string outside the whitelisted grammar."""


def _fail(text: str, node: ast.AST, why: str) -> ExpressionError:
    seg = ast.get_source_segment(text, node) or type(node).__name__
    return ExpressionError(
        f"expression {text!r}: {why} ({seg!r}); allowed: numbers, {', '.join(ALLOWED_NAMES)}, "
        "+ - * / ** and parentheses"
    )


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
    if not isinstance(text, str) or not text.strip():
        raise ExpressionError(f"expression must be a non-empty string, found {text!r}")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ExpressionError(f"expression {text!r}: syntax error: {exc.msg}") from None
    src = text.strip()
    names: dict[str, ca.SX | float] = {"t": t, "pi": math.pi}
    for key, val in (symbols or {}).items():
        if key in _FUNCTIONS or key in ("t", "pi"):
            raise ExpressionError(f"symbol name {key!r} is reserved")
        names[key] = val

    def visit(node: ast.AST):
        if isinstance(node, ast.Expression):
            return visit(node.body)
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise _fail(src, node, "only numeric constants are allowed")
            return float(node.value)
        if isinstance(node, ast.Name):
            if node.id in names:
                return names[node.id]
            if node.id in _FUNCTIONS:
                raise _fail(src, node, f"function {node.id!r} must be called")
            raise _fail(src, node, f"unknown name {node.id!r}")
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.UAdd, ast.USub)):
            val = visit(node.operand)
            return -val if isinstance(node.op, ast.USub) else val
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            return _BINARY[type(node.op)](visit(node.left), visit(node.right))
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in _FUNCTIONS:
                raise _fail(src, node, "only the whitelisted functions may be called")
            if node.keywords:
                raise _fail(src, node, "keyword arguments are not allowed")
            fn, arity = _FUNCTIONS[node.func.id]
            if len(node.args) != arity:
                raise _fail(src, node, f"{node.func.id} takes {arity} argument(s), got {len(node.args)}")
            return fn(*(visit(a) for a in node.args))
        raise _fail(src, node, f"{type(node).__name__} is not allowed")

    out = visit(tree)
    return ca.SX(out) if not isinstance(out, ca.SX) else out


def expression_function(text: str) -> Callable[[np.ndarray], np.ndarray]:
    """Numeric vectorised evaluation of an expression of ``t`` (for plots and checks)."""
    t = ca.SX.sym("t")
    f = ca.Function("expr", [t], [parse_expression(text, t)])

    def evaluate(times: np.ndarray) -> np.ndarray:
        times = np.atleast_1d(np.asarray(times, dtype=float))
        return np.array(f.map(times.size)(times.reshape(1, -1))).ravel()

    return evaluate
