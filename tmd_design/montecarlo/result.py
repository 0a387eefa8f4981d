"""Results of a Monte Carlo robustness study: P(unstable) with its interval per design."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..report.figures import figure, pretty, save
from .statistics import Influence, _num, distribution_summary


@dataclass(frozen=True)
class DesignOutcome:
    """One design under the scatter.

    ``spectral_abscissa`` is max Re(lambda) [1/s] per sample with numerically-zero values
    (|sigma| <= the sample's neutral tolerance) set to 0; ``unstable`` marks sigma > tolerance.
    Samples whose eigenvalues are not finite (e.g. a sampled mass of 0) are ``invalid`` and count
    neither way.
    """

    name: str
    overrides: Mapping[str, float]
    parameters: tuple[str, ...]  # scattered parameters that apply to this design's model
    spectral_abscissa: np.ndarray = field(repr=False)
    unstable: np.ndarray = field(repr=False)
    valid: np.ndarray = field(repr=False)
    p_unstable: float
    interval: tuple[float, float]
    nominal_spectral_abscissa: float
    influence: tuple[Influence, ...]
    time_s: float = 0.0

    @property
    def n_valid(self) -> int:
        return int(np.count_nonzero(self.valid))

    @property
    def n_unstable(self) -> int:
        return int(np.count_nonzero(self.unstable))

    def to_summary(self) -> dict:
        return {
            "name": self.name,
            "set": dict(self.overrides),
            "parameters": list(self.parameters),
            "samples": int(self.valid.size),
            "valid_samples": self.n_valid,
            "unstable_samples": self.n_unstable,
            "p_unstable": _num(self.p_unstable),
            "p_unstable_interval": [_num(v) for v in self.interval],
            "nominal_spectral_abscissa": _num(self.nominal_spectral_abscissa),
            "spectral_abscissa": distribution_summary(self.spectral_abscissa[self.valid]),
            "influence": [i.to_summary() for i in self.influence],
        }


@dataclass(frozen=True)
class MonteCarloResult:
    """A Monte Carlo study: the samples, the settings, and one :class:`DesignOutcome` per design.

    ``run`` holds how it ran (executor, wall time): the only part that depends on the executor.
    """

    name: str
    parameters: tuple[dict, ...]  # the scattered parameters' specifications
    correlation: np.ndarray = field(repr=False)
    samples: np.ndarray = field(repr=False)  # (N, n) in the order of ``parameters``
    seed: int = 0
    confidence: float = 0.95
    interval_method: str = "wilson"
    designs: tuple[DesignOutcome, ...] = ()
    run: Mapping[str, object] = field(default_factory=dict)
    description: str = ""
    histogram_bins: int = 60

    @property
    def n_samples(self) -> int:
        return int(self.samples.shape[0])

    def design(self, name: str) -> DesignOutcome:
        for d in self.designs:
            if d.name == name:
                return d
        raise KeyError(f"no design {name!r}; designs: {', '.join(d.name for d in self.designs)}")

    def to_summary(self) -> dict:
        return {
            "name": self.name,
            "kind": "monte_carlo",
            "samples": self.n_samples,
            "seed": int(self.seed),
            "parameters": [dict(p) for p in self.parameters],
            "correlation": self.correlation.tolist(),
            "confidence": float(self.confidence),
            "interval_method": self.interval_method,
            "designs": [d.to_summary() for d in self.designs],
            "run": dict(self.run),
            "critical_values": [],
            "unstable_intervals": [],
        }

    def plot_histograms(self, path: Path) -> Path:
        """Histogram of the spectral abscissa of each design, sigma = 0 marked."""
        fig, ax = figure(size=(6.4, 3.8))
        valid = [d.spectral_abscissa[d.valid] for d in self.designs]
        allv = np.concatenate(valid + [np.zeros(0)])
        lo, hi = (float(allv.min()), float(allv.max())) if allv.size else (0.0, 0.0)
        if lo == hi:
            lo, hi = lo - 1.0, hi + 1.0
        bins = np.linspace(lo, hi, self.histogram_bins + 1)
        for d, v in zip(self.designs, valid):
            ax.hist(v, bins=bins, histtype="step", lw=1.5,
                    label=f"{d.name}: P(unstable) = {100 * d.p_unstable:.2f} %")
        ax.axvline(0.0, color="k", lw=0.9, ls="--", label="σ = 0")
        ax.set_xlabel("spectral abscissa max Re λ [1/s]")
        ax.set_ylabel("samples")
        ax.set_title(f"Monte Carlo {self.name}: {self.n_samples} samples per design")
        ax.legend(loc="best")
        return save(fig, path)

    def plot_influence(self, path: Path) -> Path:
        """Spearman rank correlation and quartile P(unstable) difference of each parameter."""
        names = [p["parameter"] for p in self.parameters]
        fig, (ax_r, ax_q) = figure(1, 2, size=(8.4, 0.5 * len(names) + 2.2), sharey=True)
        y = np.arange(len(names))
        h = 0.8 / max(1, len(self.designs))
        for k, d in enumerate(self.designs):
            by = {i.parameter: i for i in d.influence}
            rho = [by[n].spearman_rho if n in by else np.nan for n in names]
            dq = [by[n].quartile_difference if n in by else np.nan for n in names]
            off = y - 0.4 + h * (k + 0.5)
            ax_r.barh(off, np.nan_to_num(rho), height=h, label=d.name)
            ax_q.barh(off, np.nan_to_num(dq), height=h, label=d.name)
        ax_r.set_yticks(y, [pretty(n) for n in names])
        ax_r.invert_yaxis()
        for ax in (ax_r, ax_q):
            ax.axvline(0.0, color="k", lw=0.8)
        ax_r.set_xlabel("Spearman ρ with spectral abscissa [-]")
        ax_q.set_xlabel("P(unstable | top quartile) − P(unstable | bottom quartile) [-]")
        ax_r.legend(loc="best")
        fig.suptitle(f"Influence of the scattered parameters: {self.name}")
        return save(fig, path)

    def report_markdown(self, fig_dir: Path, rel: str) -> str:
        hist = self.plot_histograms(fig_dir / f"{self.name}_mc_histogram.png")
        infl = self.plot_influence(fig_dir / f"{self.name}_mc_influence.png")
        conf = f"{100 * self.confidence:g} %"
        method = {"wilson": "Wilson score", "clopper_pearson": "Clopper-Pearson exact"}[self.interval_method]
        lines = [f"### Monte Carlo `{self.name}`: {self.n_samples} samples, seed {self.seed}", ""]
        if self.description:
            lines += [self.description, ""]
        lines += ["| parameter | distribution | mode |", "|---|---|---|"]
        for p in self.parameters:
            dist = ", ".join(f"{k} = {v:g}" for k, v in p.items() if k not in ("parameter", "distribution", "relative"))
            lines.append(f"| {p['parameter']} | {p['distribution']} ({dist}) | "
                         f"{'factor on the design value' if p['relative'] else 'value'} |")
        if not np.array_equal(self.correlation, np.eye(len(self.parameters))):
            lines += ["", "Correlation of the normal scores (Gaussian copula): "
                      + "; ".join("[" + ", ".join(f"{v:g}" for v in row) + "]" for row in self.correlation) + "."]
        lines += ["", f"| design | P(unstable) | {conf} interval ({method}) | unstable / valid | nominal σ [1/s] | "
                      "σ median [1/s] | σ 1 % .. 99 % [1/s] |", "|---|---|---|---|---|---|---|"]
        for d in self.designs:
            s = distribution_summary(d.spectral_abscissa[d.valid])
            lines.append(
                f"| {d.name} | {100 * d.p_unstable:.3g} % | [{100 * d.interval[0]:.3g} %, {100 * d.interval[1]:.3g} %] | "
                f"{d.n_unstable} / {d.n_valid} | {d.nominal_spectral_abscissa:.4g} | {s.get('q50', float('nan')):.4g} | "
                f"{s.get('q01', float('nan')):.4g} .. {s.get('q99', float('nan')):.4g} |"
            )
        lines += ["", "Unstable means a spectral abscissa above the sample's numerical-zero tolerance "
                      "(10 sqrt(eps) times the spectral radius).", ""]
        for d in self.designs:
            lines += [f"Most influential parameters for **{d.name}** (Spearman ρ with σ; P(unstable) in the top "
                      "minus the bottom quartile of the parameter):", "",
                      "| parameter | Spearman ρ | ΔP(unstable) top − bottom quartile |", "|---|---|---|"]
            for i in d.influence:
                rho = "n/a" if not np.isfinite(i.spearman_rho) else f"{i.spearman_rho:+.3f}"
                lines.append(f"| {i.parameter} | {rho} | {100 * i.quartile_difference:+.3g} % |")
            lines.append("")
        run = dict(self.run)
        ex = run.get("executor", {})
        if ex:
            lines += [f"Evaluated on the `{ex.get('kind')}` executor ({ex.get('workers')} worker(s)) in "
                      f"{run.get('time_s', float('nan')):.3g} s; results do not depend on the executor.", ""]
        lines += [f"![Monte Carlo histogram {self.name}]({rel}/{hist.name})", "",
                  f"![Monte Carlo influence {self.name}]({rel}/{infl.name})", ""]
        return "\n".join(lines)
