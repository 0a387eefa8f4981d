"""tmd_design: mode-coupling stability analysis and robust tuned-mass-damper design.

The pipeline runs one way: a problem (YAML, validated) builds a symbolic CasADi model, studies
evaluate it (LAPACK eigenvalues, IPOPT solves, integrators), results are frozen dataclasses, and the
report writes them out.
"""

from ._version import __version__  # noqa: F401  (one place for the version)


def __getattr__(name: str):
    # The API pulls in CasADi and matplotlib; load it on first use so `import tmd_design` stays cheap.
    if name in ("load", "from_dict", "save", "summary", "ProblemFile"):
        from . import api

        return getattr(api, name)
    if name in ("state_space", "second_order"):
        from . import export

        return getattr(export, name)
    if name == "load_result":
        from .report.result_file import load_result

        return load_result
    raise AttributeError(f"module 'tmd_design' has no attribute {name!r}")
