"""The frozen result of the claims check: summary rows and a Markdown report section."""

from __future__ import annotations

import dataclasses
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from ..studies.map2d import MapResult
from .alternatives import Alternative
from .catalogue import Claim


def _cell(text: str) -> str:
    """Markdown table cell: pipes escaped, no line breaks."""
    return str(text).replace("|", "\\|").replace("\n", " ")


@dataclass(frozen=True)
class ClaimsResult:
    """Every checked claim, the alternatives, the modelling choices and the TMD maps shown."""

    claims: tuple[Claim, ...]
    alternatives: tuple[Alternative, ...]
    choices: tuple[str, ...]
    maps: Mapping[str, MapResult] = field(default_factory=dict, repr=False)
    runtime_s: float = 0.0

    @property
    def sections(self) -> tuple[str, ...]:
        """Seed sections covered, in order of first appearance."""
        return tuple(dict.fromkeys(c.section for c in self.claims))

    def verdict_counts(self) -> dict[str, int]:
        return dict(Counter(c.holds for c in self.claims))

    def to_summary(self) -> list[dict]:
        """One dict per claim (then one per alternative, marked ``kind``), JSON-serialisable."""
        rows = [{"kind": "claim", **c.to_summary()} for c in self.claims]
        rows += [{"kind": "alternative", **a.to_summary()} for a in self.alternatives]
        return rows

    def report_markdown(self, fig_dir: Path, rel: str) -> str:
        fig_dir = Path(fig_dir)
        lines = [
            "## The seed's claims, checked",
            "",
            "Every quantitative or qualitative statement of the seed, beside the value tmd_design computes "
            "under the stated model (`tmd_design.claims`). Verdicts: yes (holds), no (contradicted), partly "
            "(direction or part holds, number or rest does not), depends (on a choice the seed does not state). "
            "Where the main calibrated model and the low-k_y-edge variant disagree, there is one row per model.",
            "",
            "**Modelling choices made.**",
            "",
        ]
        lines += [f"- {c}" for c in self.choices]
        counts = self.verdict_counts()
        lines += ["", f"{len(self.claims)} rows over {len(self.sections)} seed sections: "
                      + ", ".join(f"{counts.get(v, 0)} {v}" for v in ("yes", "partly", "depends", "no"))
                      + f" (computed in {self.runtime_s:.1f} s).", ""]
        lines += ["| seed section | claim | seed's value | tmd_design's value | model | holds | note |",
                  "|---|---|---|---|---|---|---|"]
        for c in self.claims:
            lines.append("| " + " | ".join(_cell(x) for x in (c.section, c.claim_text, c.seed_value, c.tmd_value,
                                                                 c.model, f"**{c.holds}**", c.note)) + " |")
        for key, prefix in (("main", "main"), ("variant", "low-k_y")):
            by = Counter(c.holds for c in self.claims if c.model.startswith(prefix))
            if by:
                lines += ["", f"Rows on the {key} model only: " + ", ".join(f"{by.get(v, 0)} {v}"
                                                                            for v in ("yes", "partly", "no"))
                          + "."]
        if self.alternatives:
            lines += ["", "### The unknown choices, and how the conclusions change", "",
                      "| choice | setting | model | result | conclusion |", "|---|---|---|---|---|"]
            for a in self.alternatives:
                lines.append("| " + " | ".join(_cell(x) for x in (a.choice, a.setting, a.model, a.result,
                                                                     a.conclusion)) + " |")
        for key, m in self.maps.items():
            fig = dataclasses.replace(m, name=f"claims_{key}_tmd", markers=(("seed 5 %/10 %", 0.05, 0.10),)).plot(fig_dir / f"claims_tmd_map_{key}.png")
            lines += ["", f"TMD map of the {key} model (TMD on y tuned to 260 Hz; seed's design 5 %/10 %): stable "
                          f"fraction {100 * m.stable_fraction:.1f} %.", "", f"![TMD map {key}]({rel}/{fig.name})"]
        lines.append("")
        return "\n".join(lines)
