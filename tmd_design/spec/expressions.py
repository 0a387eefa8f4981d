"""Safe expressions of time ``t`` (YAML strings): validated as text here, never ``eval``-ed.

Grammar: numbers, the names ``t`` and ``pi`` (plus any extra symbols the caller declares), the
functions ``sin cos exp sqrt abs min max`` and the operators ``+ - * / **`` with parentheses.
Everything else (attributes, subscripts, keywords, comparisons, strings, lambdas, ...) is rejected
with a message naming the offending piece, so a YAML file cannot run code. :func:`build` walks a
validated expression with a caller's arithmetic (CasADi in :mod:`tmd_design.timedomain.expressions`).
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping
from typing import Any

FUNCTION_ARITY: Mapping[str, int] = {"sin": 1, "cos": 1, "exp": 1, "sqrt": 1, "abs": 1, "min": 2, "max": 2}
BINARY_OPERATORS = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)
ALLOWED_NAMES = ("t", "pi", *FUNCTION_ARITY)


class ExpressionError(ValueError):
    """An expression string outside the whitelisted grammar."""


def _fail(text: str, node: ast.AST, why: str) -> ExpressionError:
    seg = ast.get_source_segment(text, node) or type(node).__name__
    return ExpressionError(
        f"expression {text!r}: {why} ({seg!r}); allowed: numbers, {', '.join(ALLOWED_NAMES)}, "
        "+ - * / ** and parentheses"
    )


# An input expression is a forcing law of a few terms; these bounds keep a hostile one (a 5000-term
# sum, deep parentheses) from exhausting the parser's recursion or the CasADi graph.
MAX_CHARS = 2000
MAX_NODES = 400


def _parse(text: str) -> tuple[str, ast.Expression]:
    if not isinstance(text, str) or not text.strip():
        raise ExpressionError(f"expression must be a non-empty string, found {text!r}")
    src = text.strip()
    if len(src) > MAX_CHARS:
        raise ExpressionError(f"expression of {len(src)} characters: at most {MAX_CHARS} are allowed")
    try:
        tree = ast.parse(src, mode="eval")
    except SyntaxError as exc:
        raise ExpressionError(f"expression {src[:60]!r}: syntax error: {exc.msg}") from None
    except (RecursionError, MemoryError):
        raise ExpressionError(f"expression {src[:60]!r}...: nested too deeply") from None
    n = sum(1 for _ in ast.walk(tree))
    if n > MAX_NODES:
        raise ExpressionError(f"expression {src[:60]!r}...: {n} terms, at most {MAX_NODES} are allowed")
    return src, tree


def build(text: str, names: Mapping[str, Any], functions: Mapping[str, Callable], binary: Callable[[type, Any, Any], Any]):
    """Evaluate ``text`` with the caller's arithmetic.

    ``names`` maps every allowed name (``t``, ``pi``, declared symbols) to a value, ``functions`` the
    names of :data:`FUNCTION_ARITY` to callables, ``binary(op_type, a, b)`` applies an operator of
    :data:`BINARY_OPERATORS`. Raises :class:`ExpressionError` for anything outside the grammar.
    """
    src, tree = _parse(text)

    def visit(node: ast.AST):
        if isinstance(node, ast.Expression):
            return visit(node.body)
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise _fail(src, node, "only numeric constants are allowed")
            try:
                value = float(node.value)
            except OverflowError:
                raise _fail(src, node, "number too large for a float") from None
            if not math.isfinite(value):
                raise _fail(src, node, "number too large for a float")
            return value
        if isinstance(node, ast.Name):
            if node.id in names:
                return names[node.id]
            if node.id in FUNCTION_ARITY:
                raise _fail(src, node, f"function {node.id!r} must be called")
            raise _fail(src, node, f"unknown name {node.id!r}")
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.UAdd, ast.USub)):
            val = visit(node.operand)
            return -val if isinstance(node.op, ast.USub) else val
        if isinstance(node, ast.BinOp) and isinstance(node.op, BINARY_OPERATORS):
            return binary(type(node.op), visit(node.left), visit(node.right))
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTION_ARITY:
                raise _fail(src, node, "only the whitelisted functions may be called")
            if node.keywords:
                raise _fail(src, node, "keyword arguments are not allowed")
            arity = FUNCTION_ARITY[node.func.id]
            if len(node.args) != arity:
                raise _fail(src, node, f"{node.func.id} takes {arity} argument(s), got {len(node.args)}")
            return functions[node.func.id](*(visit(a) for a in node.args))
        raise _fail(src, node, f"{type(node).__name__} is not allowed")

    return visit(tree)


class _Shape:
    """A placeholder value: validation checks the structure, not the numbers."""

    def __neg__(self) -> _Shape:
        return self


_FOLD = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b, ast.Mult: lambda a, b: a * b,
         ast.Div: lambda a, b: a / b, ast.Pow: lambda a, b: a ** b}


def check_expression(text: str, symbols: tuple[str, ...] = ()) -> str:
    """Validate ``text`` against the grammar (names ``t``, ``pi`` and ``symbols``); returns it.

    Constant parts are folded in floating point, so ``1/0``, ``10**400`` or ``9**9**9`` are input
    errors here rather than an infinite forcing (or an overflow) at run time.
    """
    shape = _Shape()
    names = {"t": shape, "pi": math.pi, **{s: shape for s in symbols}}

    def binary(op, a, b):
        if isinstance(a, _Shape) or isinstance(b, _Shape):
            return shape
        try:
            value = _FOLD[op](a, b)
        except (ZeroDivisionError, OverflowError) as exc:
            raise ExpressionError(f"expression {text[:60]!r}: a constant part fails ({exc})") from None
        if isinstance(value, complex) or not math.isfinite(value):
            raise ExpressionError(f"expression {text[:60]!r}: a constant part is not a finite real number")
        return value

    build(text, names, {f: (lambda *a: shape) for f in FUNCTION_ARITY}, binary)
    return text
