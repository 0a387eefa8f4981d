"""Command line: ``python -m tmd_design PROBLEM.yaml [...]`` and ``python -m tmd_design identify FILE``.

Exit codes: 0 success; 1 a run failed (solver failure, infeasible design, target not met);
2 bad input (the message names file, line and key).
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from pathlib import Path

from .progress import RunOptions

EXIT_OK, EXIT_FAILED, EXIT_INPUT = 0, 1, 2


def _problem_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="tmd-design",
        description="Mode-coupling stability analysis and robust TMD design. Runs each YAML problem and "
        "writes results/NAME/ (report.md, summary.json, figures). Also: 'tmd-design identify FILE'.",
    )
    from ._version import __version__

    p.add_argument("--version", action="version", version=f"tmd_design {__version__}")
    p.add_argument("problems", nargs="+", type=Path, help="YAML problem file(s)")
    p.add_argument("--json", action="store_true", help="print each problem's summary.json on stdout (one JSON "
                   "document per line) instead of the one-line result")
    p.add_argument("--out", type=Path, default=Path("results"), help="results root folder (default: results)")
    p.add_argument("--quiet", action="store_true", help="no progress output on stderr")
    p.add_argument("--validate", action="store_true",
                   help="check the problem file(s) without solving: schema, files, the built model, every name")
    p.add_argument("--allow-outside-paths", action="store_true",
                   help="let matrix and signal paths point outside the problem file's folder tree")
    p.add_argument("--executor", choices=("serial", "processes", "dask"),
                   help="where maps and Monte Carlo studies evaluate (overrides the YAML); with several "
                   "problems and --workers > 1, the problems themselves run in parallel there")
    p.add_argument("--workers", type=int, default=None, help="worker processes for --executor (default: all cores)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="a Dask distributed scheduler (implies --executor dask)")
    return p


def run_one(path: Path, args: argparse.Namespace) -> int:
    from .pipeline import run
    from .pipeline.preflight import preflight
    from .report.write import write_report_data
    from .spec.loader import ProblemError
    from .spec.problem import load_problem, physics_warnings

    options = RunOptions(quiet=args.quiet, allow_outside_paths=getattr(args, "allow_outside_paths", False))
    try:
        problem, located = load_problem(path)
        for key_path, msg in physics_warnings(problem):
            print(f"{located.where(key_path)}: warning: {msg}", file=sys.stderr)
        if args.validate:
            preflight(problem, located, options)  # files, the built model and every name, no solve
            if not args.quiet:
                print(f"{path}: valid", file=sys.stderr)
            return EXIT_OK
        result = run(problem, located, options, executor=args.executor)
    except ProblemError as exc:
        print(str(exc), file=sys.stderr)
        return EXIT_INPUT
    except (MemoryError, RecursionError, OverflowError) as exc:
        print(f"{path}: the problem is too large for this machine or its numbers overflow "
              f"({type(exc).__name__}); reduce points, samples or ranges. Earlier reports are kept.", file=sys.stderr)
        return EXIT_FAILED
    folder, data = write_report_data(result, args.out)
    for msg in result.messages:
        print(f"{path}: {msg}", file=sys.stderr)
    if getattr(args, "json", False):
        print(json.dumps(data, separators=(",", ":")), flush=True)
    else:
        print(result_line(path, data, folder), flush=True)
    return EXIT_OK if result.ok else EXIT_FAILED


def result_line(path: Path, data: dict, folder: Path) -> str:
    """``PROBLEM: STATUS[, verdict, worst case]: FOLDER/report.md`` (one line on stdout per problem)."""
    parts = [data["status"]]
    v = data.get("verdict")
    if v:
        parts.append("robustly stable" if v["robustly_stable"] else "NOT robustly stable")
        parts.append(f"worst case {v['worst_case_growth_rate_per_s']:+.4g} 1/s"
                     + ("" if v["verified"] else " (NOT verified)"))
        o = v.get("optimality")
        gap = o.get("gap_to_screened_per_s") if o else None
        if gap is not None:
            parts.append(f"gap to best screened {gap:+.3g} 1/s, optimality {'passed' if o['passed'] else 'FAILED'}")
    return f"{path}: {', '.join(parts)}: {folder}/report.md"


def run_guarded(path: Path, args: argparse.Namespace) -> int:
    """:func:`run_one`, with an unexpected error turned into one line and exit 1, so one broken
    problem neither prints a traceback nor stops the rest of a batch (``TMD_DESIGN_DEBUG=1`` re-raises)."""
    import os

    try:
        return run_one(path, args)
    except KeyboardInterrupt:
        raise
    except Exception as exc:
        if os.environ.get("TMD_DESIGN_DEBUG"):
            raise
        text = str(exc).splitlines()[0][:300] if str(exc) else ""
        print(f"{path}: internal error, run failed: {type(exc).__name__}: {text} "
              "(earlier reports are kept; TMD_DESIGN_DEBUG=1 shows the traceback)", file=sys.stderr)
        return EXIT_FAILED


def _run_task(task: tuple[str, str, bool, bool, bool]) -> int:
    """One problem of a parallel batch (a module-level function, so workers can unpickle it)."""
    path, out, quiet, validate, outside = task
    ns = argparse.Namespace(out=Path(out), quiet=quiet, validate=validate, executor=None, allow_outside_paths=outside,
                            json=False)
    return run_guarded(Path(path), ns)


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    warnings.filterwarnings("ignore", category=DeprecationWarning, module="casadi")
    if argv and argv[0] == "identify":
        from .identify_cli import main_identify

        return main_identify(argv[1:])
    args = _problem_parser().parse_args(argv)
    if args.workers is not None and args.workers < 1:
        print(f"--workers: expected a positive number of workers; found {args.workers}", file=sys.stderr)
        return EXIT_INPUT
    if not args.validate:
        from .report.output import check_writable

        try:  # before any computation: a run must not end in an unwritable folder
            check_writable(args.out)
        except OSError as exc:
            print(f"--out {args.out}: cannot write reports there ({exc.strerror or exc})", file=sys.stderr)
            return EXIT_INPUT
    kind = "dask" if args.scheduler else args.executor
    executor = None
    if kind is not None:
        from .executors import make_executor

        try:
            executor = make_executor(kind, n_workers=args.workers, scheduler=args.scheduler)
        except (ValueError, OSError) as exc:
            print(f"--executor {kind}: {exc}", file=sys.stderr)
            return EXIT_INPUT
    try:
        if executor is not None and len(args.problems) > 1 and kind != "serial":
            # Whole problems are the tasks; inside each, work runs serially (no nested pools).
            tasks = [(str(p), str(args.out), args.quiet, args.validate, args.allow_outside_paths) for p in args.problems]
            codes = executor.map(_run_task, tasks, None, "problems")
        else:
            args.executor = executor
            codes = [run_guarded(path, args) for path in args.problems]
    finally:
        if executor is not None:
            executor.close()
    if len(codes) > 1:
        failed = [str(p) for p, c in zip(args.problems, codes) if c != EXIT_OK]
        print(f"{len(codes) - len(failed)} of {len(codes)} problems succeeded" +
              (f"; failed: {', '.join(failed)}" if failed else ""), file=sys.stderr)
    if all(c == EXIT_OK for c in codes):
        return EXIT_OK
    return EXIT_INPUT if all(c in (EXIT_OK, EXIT_INPUT) for c in codes) else EXIT_FAILED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
