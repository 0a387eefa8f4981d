"""summary.json, schema 2: the machine-readable interface (documented in the README).

Naming rule: a quantity with a unit carries it as the key's suffix (``_hz``, ``_rad_per_s``,
``_per_s`` for growth and decay rates, ``_s``, ``_kg``, ``_N_per_m``, ``_N_s_per_m``, ``_m``,
``_deg``); dimensionless quantities (ratios, factors, probabilities, counts) carry none; one word
per concept (``growth_rate_per_s``, ``decay_rate_per_s``, ``solver_status``, ``*_time_s``,
``random_seed``, ``reference_frequency_hz``).
"""

from __future__ import annotations

from pathlib import Path

from ..jsonsafe import json_safe
from . import render
from .provenance import git_revision, versions
from .verdict import verdict

SCHEMA_VERSION = 3


def model_summary(model) -> dict:
    return {"family": model.family, "variant": model.variant, "description": model.description,
            "dof_names": list(model.dof_names), "parameters": dict(model.parameters)}


def summary(result) -> dict:
    """The summary.json content of a :class:`~tmd_design.pipeline.ProblemResult`."""
    out = json_safe({
        "schema_version": SCHEMA_VERSION,
        "problem": result.name,
        "source": result.source,
        "status": result.status,
        "messages": list(result.messages),
        "versions": versions(),
        "git_revision": git_revision(Path(__file__).parent),
        "input": result.problem.model_dump(mode="json"),
        "model": model_summary(result.model),
        **{s.key: render.summary(s.result) for s in result.sections},
        "timings_s": result.timings_s,
    })
    v = verdict(out)
    if v is not None:
        out["verdict"] = json_safe(v)
    return out
