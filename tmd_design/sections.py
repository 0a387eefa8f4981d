"""Report sections that gather several results of one kind (per objective, per design)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .core import SEED_TMD_RATIOS


@dataclass(frozen=True)
class DesignSection:
    """Every objective's verified design; the first listed is the primary one."""

    results: tuple[Any, ...]  # DesignResult, one per objective
    equal_mass: Any = None  # DesignResult at the fixed mass ratio, or None
    equal_mass_seed: Any = None  # the seed TMD's BaselineResult under the same verification

    @property
    def primary(self):
        return self.results[0]

    def equal_mass_summary(self) -> dict | None:
        if self.equal_mass is None:
            return None
        e, b = self.equal_mass, self.equal_mass_seed
        return {"mass_ratio": e.variables[0]["mass_ratio"], "optimised": e.to_summary(),
                "seed_tmd_worst_case_growth_rate": None if b is None else b.worst_case_growth_rate,
                "improvement_per_s": None if b is None else b.worst_case_growth_rate - e.worst_case_growth_rate}

    def to_summary(self) -> dict:
        out = dict(self.primary.to_summary())
        out["objectives"] = {r.objective: r.to_summary() for r in self.results}
        out["equal_mass_comparison"] = self.equal_mass_summary()
        return out

    def report_markdown(self, fig_dir: Path, rel: str) -> str:
        parts = [r.report_markdown(fig_dir, rel) for r in self.results]
        s = self.equal_mass_summary()
        if s is not None:
            v = self.equal_mass.variables[0]
            parts.append(
                f"### At equal mass: optimised against the seed's TMD ({100 * s['mass_ratio']:.3g} % mass)\n\n"
                "| design | tuning ratio | damping ratio | f [Hz] | verified worst case [1/s] |\n|---|---|---|---|---|\n"
                f"| seed TMD | {SEED_TMD_RATIOS[1]:.4f} | {SEED_TMD_RATIOS[2]:.4f} | - | "
                f"{s['seed_tmd_worst_case_growth_rate']:+.4g} |\n"
                f"| optimised (tuning, damping free) | {v['tuning_ratio']:.4f} | {v['damping_ratio']:.4f} | "
                f"{v['frequency_hz']:.2f} | {self.equal_mass.worst_case_growth_rate:+.4g} |\n\n"
                f"At the same mass the optimised TMD lowers the worst-case growth rate by "
                f"{s['improvement_per_s']:.4g} 1/s over the drift range (same scenarios and dense verification).\n")
        return "\n\n".join(parts)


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
class BranchEntry:
    """The design on one calibration branch."""

    index: int
    label: str
    parameters: dict
    side: str | None
    design: Any  # DesignResult (primary objective)
    certified_decay_rate_1_per_s: float | None


@dataclass(frozen=True)
class BranchesSection:
    """Designs on every calibration branch side by side, with a warning when they disagree."""

    entries: tuple[BranchEntry, ...]
    selected: int

    def disagreements(self) -> list[str]:
        out = []
        ref = next(e for e in self.entries if e.index == self.selected)
        rv = ref.design.variables
        for e in self.entries:
            if e.index == self.selected:
                continue
            for a, b in zip(rv, e.design.variables):
                for key, tol in (("mass_ratio", 0.2), ("tuning_ratio", 0.05), ("damping_ratio", 0.3)):
                    x, y = a[key], b[key]
                    if abs(x - y) > tol * max(abs(x), abs(y), 1e-12):
                        out.append(f"{e.label}: {a['name']}.{key} {y:.4g} vs {x:.4g} on the selected branch "
                                   f"(differs by more than {100 * tol:.0f} %)")
            sel_seed = ref.design.baseline("seed_tmd").worst_case_growth_rate if ref.design.baselines else None
            oth_seed = e.design.baseline("seed_tmd").worst_case_growth_rate if e.design.baselines else None
            if sel_seed is not None and oth_seed is not None and (sel_seed < 0) != (oth_seed < 0):
                out.append(f"{e.label}: the seed's TMD is {'stable' if oth_seed < 0 else 'unstable'} here "
                           f"({oth_seed:+.4g} 1/s) but {'stable' if sel_seed < 0 else 'unstable'} on the selected "
                           f"branch ({sel_seed:+.4g} 1/s)")
            if e.design.worst_case_growth_rate >= 0 > ref.design.worst_case_growth_rate:
                out.append(f"{e.label}: no robustly stable design in the box (worst {e.design.worst_case_growth_rate:+.4g} 1/s)")
        return out

    def to_summary(self) -> dict:
        return {
            "selected": self.selected,
            "branches": [
                {"index": e.index, "label": e.label, "side_of_crossing": e.side,
                 "parameters": dict(e.parameters),
                 "design": {k: v for k, v in e.design.to_summary().items() if k in (
                     "objective", "variables", "worst_case_growth_rate", "worst_case_at", "verified", "feasible",
                     "solver_status", "baselines")},
                 "certified_decay_rate_1_per_s": e.certified_decay_rate_1_per_s}
                for e in self.entries
            ],
            "disagreements": self.disagreements(),
        }

    def report_markdown(self, fig_dir: Path, rel: str) -> str:
        lines = ["## Calibration branches: the design on each", "",
                 "The calibration has more than one verified solution within its bounds. Each branch is an "
                 "equally good fit to the measured mode, and the TMD recommendation can differ between them.", "",
                 "| branch | side of crossing | kx / ky / kc [N/m] | mu | TMD mass / tuning / damping ratio | f_TMD [Hz] | "
                 "verified worst case [1/s] | certified decay [1/s] | seed TMD worst [1/s] |",
                 "|---|---|---|---|---|---|---|---|---|"]
        for e in self.entries:
            p = e.parameters
            v = e.design.variables[0]
            seed = e.design.baseline("seed_tmd").worst_case_growth_rate if e.design.baselines else float("nan")
            mark = " (selected)" if e.index == self.selected else ""
            cert = "n/a" if e.certified_decay_rate_1_per_s is None else f"{e.certified_decay_rate_1_per_s:.4g}"
            lines.append(
                f"| {e.label}{mark} | {e.side or '-'} | {p.get('kx_N_per_m', float('nan')):.6g} / "
                f"{p.get('ky_N_per_m', float('nan')):.6g} / {p.get('kc_N_per_m', float('nan')):.6g} | "
                f"{p.get('mu', float('nan')):.6g} | {v['mass_ratio']:.4f} / {v['tuning_ratio']:.4f} / "
                f"{v['damping_ratio']:.4f} | {v['frequency_hz']:.2f} | {e.design.worst_case_growth_rate:+.4g} | {cert} | "
                f"{seed:+.4g} |")
        warn = self.disagreements()
        lines.append("")
        if warn:
            lines += ["**Warning: the branches disagree.** Which branch the real brake is on decides the design; "
                      "measure a second quantity (e.g. the stable partner mode's frequency, or the growth-rate "
                      "trend under a known stiffness change) to tell them apart.", ""]
            lines += [f"- {w}" for w in warn]
        else:
            lines.append("The branches agree on the recommendation.")
        return "\n".join(lines) + "\n"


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
