"""Renderer of the seed's claims check: one summary row per claim and per alternative, the claims
table, the alternatives table and the TMD maps of the hosts the TMD claims are checked on."""

from __future__ import annotations

from . import map2d

KINDS = ("claims",)
VERDICTS = ("yes", "partly", "depends", "no")
CLAIM_COLUMNS = ("seed section", "claim", "seed's value", "tmd_design's value", "model", "holds", "note")
ALTERNATIVE_COLUMNS = ("choice", "setting", "model", "result", "conclusion")


def claim_row(c) -> dict:
    return {"section": c.section, "claim": c.claim_text, "seed_value": c.seed_value, "tmd_value": c.tmd_value,
            "holds": c.holds, "model": c.model, "note": c.note}


def alternative_row(a) -> dict:
    return {"choice": a.choice, "setting": a.setting, "model": a.model, "result": a.result,
            "conclusion": a.conclusion}


def summary(r) -> list[dict]:
    """One dict per claim, then one per alternative, each marked ``kind`` (JSON-ready)."""
    rows = [{"kind": "claim", **claim_row(c)} for c in r.claims]
    rows += [{"kind": "alternative", **alternative_row(a)} for a in r.alternatives]
    return rows


def _cell(text: str) -> str:
    """Markdown table cell: pipes escaped, no line breaks."""
    return str(text).replace("|", "\\|").replace("\n", " ")


def _table(columns, rows) -> list[str]:
    out = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    return out + ["| " + " | ".join(_cell(x) for x in row) + " |" for row in rows]


def _counts(counts: dict) -> str:
    return ", ".join(f"{counts.get(v, 0)} {v}" for v in VERDICTS)


def draw_tmd_map(m, ax=None):
    """The TMD stability map of one host (seed's design marked); returns the figure."""
    return map2d.draw_map(m, ax)


def _intro(r) -> list[str]:
    lines = [
        "Every quantitative or qualitative statement of the seed, beside the value tmd_design computes under the "
        "stated model (`tmd_design.seed_study`). Verdicts: yes (holds), no (contradicted), partly (direction or part "
        "holds, number or rest does not), depends (on a choice the seed does not state). Where the TMD hosts "
        "disagree, there is one row per host; the model column starts with the host's name.", "",
    ]
    if r.hosts:
        lines += ["**The hosts.**", "", *[f"- `{name}`: {text}" for name, text in r.hosts], ""]
    lines += ["**Modelling choices made.**", "", *[f"- {c}" for c in r.choices], ""]
    return lines


def markdown(r, figures) -> str:
    lines = _intro(r)
    lines += [f"{len(r.claims)} rows over {len(r.sections)} seed sections: {_counts(r.verdict_counts())} "
              f"(computed in {r.runtime_s:.1f} s).", ""]
    lines += ["### The claims", "", *_table(CLAIM_COLUMNS, [(c.section, c.claim_text, c.seed_value, c.tmd_value,
                                                              c.model, f"**{c.holds}**", c.note) for c in r.claims])]
    for name, _ in r.maps:
        counts = r.verdict_counts(name)
        if counts:
            lines += ["", f"Rows on {name} only: " + ", ".join(f"{counts.get(v, 0)} {v}" for v in ("yes", "partly", "no"))
                      + "."]
    if r.alternatives:
        lines += ["", "### The unknown choices, and how the conclusions change", "",
                  *_table(ALTERNATIVE_COLUMNS, [(a.choice, a.setting, a.model, a.result, a.conclusion)
                                                for a in r.alternatives])]
    for name, m in r.maps:
        link = figures.add(f"claims_tmd_map_{name}", draw_tmd_map(m), f"TMD map {name}")
        lines += ["", f"### TMD map of {name}", "", f"{m.description} Seed's design 5 %/10 % marked; stable fraction "
                  f"{100 * m.stable_fraction:.1f} %.", "", link]
    lines.append("")
    return "\n".join(lines)
