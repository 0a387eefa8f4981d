"""The house rules of the code base (README, "Layout"), checked on the source itself.

- spec/ is pure pydantic: it imports only pydantic, yaml, the standard library and itself;
- report/ only reads and draws: no CasADi, no solver, no analysis module;
- no import cycles between files (an import inside a function counts too);
- no function over 80 lines outside the tests.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "tmd_design"
ANALYSES = ("calibration", "certificates", "design", "floquet", "identify", "montecarlo", "nondim", "studies",
            "timedomain", "seed_study", "pipeline", "models", "build", "context", "executors", "recipe")
SOLVERS = ("casadi", "cvxpy", "clarabel", "scipy.optimize", "dask", "distributed")


def _modules() -> dict[str, Path]:
    out = {}
    for p in PACKAGE.rglob("*.py"):
        parts = list(p.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


MODULES = _modules()


def _imports(name: str) -> set[str]:
    """Absolute names of everything module ``name`` imports (submodules of ``from x import y`` resolved)."""
    path = MODULES[name]
    is_pkg = path.name == "__init__.py"
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".")[: None if is_pkg else -1]
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module
            subs = [f"{mod}.{a.name}" for a in node.names]
            out.update(s for s in subs if s in MODULES)
            if not all(s in MODULES for s in subs):
                out.add(mod)
    return out


def _within(name: str, prefix: str) -> bool:
    return name == prefix or name.startswith(prefix + ".")


def test_spec_imports_only_pydantic_yaml_the_standard_library_and_itself():
    allowed_third_party = ("pydantic", "pydantic_core", "yaml")
    for name in (m for m in MODULES if _within(m, "tmd_design.spec")):
        for imp in _imports(name):
            top = imp.split(".")[0]
            ok = (_within(imp, "tmd_design.spec") or top in allowed_third_party
                  or top in sys.stdlib_module_names or top == "__future__")
            assert ok, f"{name} imports {imp}"


def test_report_never_solves_nor_imports_an_analysis():
    for name in (m for m in MODULES if _within(m, "tmd_design.report")):
        for imp in _imports(name):
            assert not any(_within(imp, s) for s in SOLVERS), f"{name} imports the solver {imp}"
            assert not any(_within(imp, f"tmd_design.{a}") for a in ANALYSES), f"{name} imports the analysis {imp}"


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, cycles = {}, {}, [], set(), []

    def visit(v: str) -> None:  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return cycles


def test_no_import_cycles_between_files():
    graph = {m: {i for i in _imports(m) if i in MODULES and i != m} for m in MODULES}
    assert not _cycles(graph), f"import cycles: {_cycles(graph)}"


@pytest.mark.parametrize("folder", ["tmd_design", "benchmarks", "problems"])
def test_no_function_over_80_lines(folder):
    long = []
    for p in (ROOT / folder).rglob("*.py"):
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > 80:
                    long.append(f"{p.relative_to(ROOT)}:{node.lineno} {node.name} ({n} lines)")
    assert not long, long


def test_the_checks_see_what_they_check():
    # Real imports are seen (the formulation imports CasADi; the renderer registry its modules),
    # and a cycle is found: a -> b -> c -> a beside an acyclic d -> a.
    assert "casadi" in _imports("tmd_design.design.formulation")
    assert "tmd_design.report.render.map2d" in _imports("tmd_design.report.render")
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
