"""TRANSITION: stage results still being moved into their packages (removed when done)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any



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
            f = r.frozen
            cert = f"{f.decay_rate_1_per_s:.6g}" if f.certified else f"not certified ({f.reason})"
            grid = "-" if f.grid is None else f"{f.grid.decay_rate_1_per_s:.6g} (r = {f.grid.worst_r:.4f})"
            L = r.lmi
            lmi = "-" if L is None else ("none" if L.widest_interval is None else
                                         f"[{L.widest_interval[0]:.4f}, {L.widest_interval[1]:.4f}], decay {L.widest_decay_rate_1_per_s:.4g} 1/s")
            st = "-" if L is None else ", ".join(f"{k}: {v}" for k, v in L.statuses.items())
            rows.append(f"| {name} | {cert} | {grid} | {lmi} | {st} |")
        parts += rows + ["", "A failed LMI is not a proof of instability; a frozen-time certificate says nothing "
                         "about fast time variation (see the Floquet analysis).", ""]
        for name, r in self.entries:
            parts.append(r.report_markdown(fig_dir, rel, stem=f"certificates_{name}", title=f"### Certificates: {name}"))
        return "\n".join(parts)


@dataclass(frozen=True)
class IdentificationSection:
    """Modes identified from measured signals, compared with the calibration target if any."""

    modes: tuple[Any, ...]  # IdentifiedMode
    target_frequency_hz: float | None = None
    target_growth_rate: float | None = None

    def comparisons(self) -> list[dict]:
        out = []
        if self.target_frequency_hz is None:
            return out
        for m in self.modes:
            df = m.frequency_hz - self.target_frequency_hz
            dg = m.growth_rate - self.target_growth_rate
            zf = abs(df) / m.frequency_std_hz if m.frequency_std_hz > 0 else float("inf")
            zg = abs(dg) / m.growth_rate_std if m.growth_rate_std > 0 else float("inf")
            out.append({"source": m.source, "frequency_difference_hz": df, "growth_rate_difference_per_s": dg,
                        "frequency_difference_in_std": zf, "growth_rate_difference_in_std": zg,
                        "consistent": bool(zf <= 4 and zg <= 4)})
        return out

    def to_summary(self) -> dict:
        return {"modes": [m.to_summary() for m in self.modes], "target_comparison": self.comparisons()}

    def report_markdown(self, fig_dir: Path, rel: str) -> str:
        parts = []
        for i, m in enumerate(self.modes):  # one figure per signal
            parts.append(m.report_markdown(fig_dir, rel, stem=f"identification_{i}" if i else "identification",
                                           title=f"### Signal `{Path(m.source).name}`"))
        for c in self.comparisons():
            verdict = "consistent with" if c["consistent"] else "**inconsistent with**"
            parts.append(
                f"The mode identified from `{Path(c['source']).name}` is {verdict} the calibration target: "
                f"frequency {c['frequency_difference_hz']:+.4g} Hz ({c['frequency_difference_in_std']:.2f} std), "
                f"growth rate {c['growth_rate_difference_per_s']:+.4g} 1/s ({c['growth_rate_difference_in_std']:.2f} std)."
            )
        return "## Mode identified from the measured signal\n\n" + "\n\n".join(parts) + "\n"
