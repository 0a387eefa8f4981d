"""Everything that can be checked without a solve, before any computation (and by ``--validate``).

Input files (matrix and signal files, the seed study's problem files) are resolved against the
problem's folder and must stay inside its folder tree unless the user allows otherwise
(``--allow-outside-paths``): a problem file from elsewhere should not read ``/etc/...`` into a
report. Each file must be a regular file (a FIFO would hang, ``/dev/zero`` never ends) of bounded
size. Then the host is built (matrix files read and checked) and every parameter name checked.
"""

from __future__ import annotations

from pathlib import Path

from ..build import build_host
from ..context import Context
from ..models import SymbolicModel
from ..progress import RunOptions
from ..spec.loader import Located, ProblemError, check_regular_file, dotted
from ..spec.problem import Problem
from .validate import check_names

MAX_INPUT_FILE_BYTES = 500_000_000


def input_files(problem: Problem) -> list[tuple[tuple, str, str]]:
    """(key path, path as written, what it is) of every file the problem reads."""
    out: list[tuple[tuple, str, str]] = []
    model = problem.model
    for k in ("M", "D", "K_s", "K_f"):
        value = getattr(model, k, None)
        if isinstance(value, str):
            out.append((("model", k), value, "a matrix file"))
    if model.family == "fe":
        for k, v in model.files.model_dump(exclude_none=True).items():
            out.append((("model", "files", k), v, "a matrix file"))
        for k in ("dof_names", "coordinates"):
            if getattr(model, k) is not None:
                out.append((("model", k), getattr(model, k), "a text file"))
    for i, s in enumerate(problem.identify):
        out.append((("identify", i, "signal"), s.signal, "a signal file"))
    target = problem.calibration.target if problem.calibration is not None else None
    if target is not None and target.signal is not None:
        out.append((("calibration", "target", "signal"), target.signal, "a signal file"))
    if problem.claims is not None and problem.claims.enabled:
        for k in ("main_problem", "variant_problem"):
            out.append((("claims", k), getattr(problem.claims, k), "a YAML problem file"))
    return out


def check_paths(problem: Problem, located: Located, allow_outside_paths: bool = False) -> None:
    """Raise :class:`ProblemError` (file:line, key path) for a missing, special, oversize or
    out-of-tree input file."""
    root = located.source_dir.resolve()
    errors = []
    for path, written, what in input_files(problem):
        where = f"{located.where(path)}: {dotted(path)}"
        p = Path(written)
        full = (p if p.is_absolute() else located.source_dir / p)
        resolved = full.resolve()
        if not allow_outside_paths and root != resolved and root not in resolved.parents:
            errors.append(f"{where}: {written} is outside the problem's folder {root}; move the file next to "
                          "the problem or pass --allow-outside-paths")
            continue
        if not full.exists():
            errors.append(f"{where}: {what.removeprefix('a ')} not found: {full}")
            continue
        try:
            check_regular_file(full, MAX_INPUT_FILE_BYTES, what)
        except ProblemError as exc:
            errors.append(f"{where}: {exc}")
    if errors:
        raise ProblemError("\n".join(errors))


def preflight(problem: Problem, located: Located, options: RunOptions = RunOptions(),
              executor=None) -> tuple[SymbolicModel, Context]:
    """Paths, the built host and every name, checked; returns the host and the initial context."""
    check_paths(problem, located, options.allow_outside_paths)
    if problem.model.family == "fe":
        fe = _fe_host(problem, located)
        ctx = Context.initial(problem, located.source, fe.host, options, executor, fe)
        check_names(problem, ctx, located)
        return fe.host, ctx
    try:
        host = build_host(problem.model, located.source_dir)
    except ProblemError as exc:  # "model.M: ..." gets the file and line of that key
        head = str(exc).split(":", 1)[0]
        path = tuple(head.split(".")) if head.startswith("model") and " " not in head else ("model",)
        raise ProblemError(f"{located.where(path)}: {exc}") from None
    ctx = Context.initial(problem, located.source, host, options, executor)
    check_names(problem, ctx, located)
    return host, ctx


def attachment_dofs(problem: Problem) -> list[str]:
    """Every physical DOF a TMD of the problem may sit on (each gets its static attachment mode)."""
    dofs = [t.dof for t in problem.model.tmds]
    if problem.design is not None:
        dofs += [t.dof for t in problem.design.tmds]
    return list(dict.fromkeys(dofs))


def _fe_host(problem: Problem, located: Located):
    from ..fe.host import build_fe_host
    from ..fe.io import MatrixFileError

    try:
        return build_fe_host(problem.model, located.source_dir, attachment_dofs(problem))
    except (MatrixFileError, KeyError) as exc:
        raise ProblemError(f"{located.where(('model',))}: model: {exc.args[0] if exc.args else exc}") from None
