"""Report sections that gather several results of one kind (per objective, per design)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class DesignSection:
    """Every objective's verified design; the first listed is the primary one."""

    results: tuple[Any, ...]  # DesignResult, one per objective

    @property
    def primary(self):
        return self.results[0]

    def to_summary(self) -> dict:
        out = dict(self.primary.to_summary())
        out["objectives"] = {r.objective: r.to_summary() for r in self.results}
        return out

    def report_markdown(self, fig_dir: Path, rel: str) -> str:
        return "\n\n".join(r.report_markdown(fig_dir, rel) for r in self.results)


@dataclass(frozen=True)
class CertificatesSection:
    """Certificates for each named design (optimised, baselines)."""

    entries: tuple[tuple[str, Any], ...]  # (design name, CertificatesResult)

    def to_summary(self) -> dict:
        return {name: r.to_summary() for name, r in self.entries}

    def report_markdown(self, fig_dir: Path, rel: str) -> str:
        parts = ["## Stability certificates", ""]
        rows = ["| design | frozen-time certified decay rate [1/s] | 20001-pt grid [1/s] | widest arbitrary-variation interval (LMI) | LMI statuses |",
                "|---|---|---|---|---|"]
        for name, r in self.entries:
            s = r.to_summary()
            f = r.frozen
            cert = f"{f.decay_rate_1_per_s:.6g}" if f.certified else f"not certified ({f.reason})"
            grid = "-" if f.grid is None else f"{f.grid.decay_rate_1_per_s:.6g} (r = {f.grid.worst_r:.4f})"
            L = r.lmi
            lmi = "-" if L is None else ("none" if L.widest_interval is None else
                                         f"[{L.widest_interval[0]:.4f}, {L.widest_interval[1]:.4f}], decay {L.widest_decay_rate_1_per_s:.4g} 1/s")
            st = "-" if L is None else ", ".join(f"{k}: {v}" for k, v in L.statuses.items())
            rows.append(f"| {name} | {cert} | {grid} | {lmi} | {st} |")
            del s
        parts += rows + ["", "A failed LMI is not a proof of instability; a frozen-time certificate says nothing "
                         "about fast time variation (see the Floquet analysis).", ""]
        for name, r in self.entries:
            parts.append(r.report_markdown(fig_dir, rel, stem=f"certificates_{name}", title=f"### Certificates: {name}"))
        return "\n".join(parts)
