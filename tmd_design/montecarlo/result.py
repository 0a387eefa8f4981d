"""Results of a Monte Carlo robustness study: P(unstable) with its interval per design.

Plain frozen data (numbers, strings, tuples, dicts, numpy arrays): results pickle and the report
(:mod:`tmd_design.report.render.monte_carlo`) only reads them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from .statistics import Influence


@dataclass(frozen=True)
class DesignOutcome:
    """One design under the scatter.

    ``spectral_abscissa_per_s`` is max Re(lambda) [1/s] per sample with numerically-zero values
    (|sigma| <= the sample's neutral tolerance) set to 0; ``unstable`` marks sigma > tolerance.
    Samples whose eigenvalues are not finite (e.g. a sampled mass of 0) are ``invalid`` and count
    neither way. ``distribution_per_s`` summarises the valid spectral abscissae (mean, std, min,
    max, quantiles q01 ... q99 [1/s]; empty without valid samples).
    """

    name: str
    overrides: dict[str, float]
    parameters: tuple[str, ...]  # scattered parameters that apply to this design's model
    spectral_abscissa_per_s: np.ndarray = field(repr=False)
    unstable: np.ndarray = field(repr=False)
    valid: np.ndarray = field(repr=False)
    p_unstable: float
    interval: tuple[float, float]
    nominal_spectral_abscissa_per_s: float
    influence: tuple[Influence, ...]
    distribution_per_s: dict[str, float] = field(default_factory=dict)
    time_s: float = 0.0

    @property
    def n_samples(self) -> int:
        return int(self.valid.size)

    @property
    def n_valid(self) -> int:
        return int(np.count_nonzero(self.valid))

    @property
    def n_unstable(self) -> int:
        return int(np.count_nonzero(self.unstable))

    @property
    def valid_spectral_abscissa_per_s(self) -> np.ndarray:
        """The spectral abscissae of the valid samples [1/s]."""
        return self.spectral_abscissa_per_s[self.valid]


@dataclass(frozen=True)
class MonteCarloResult:
    """A Monte Carlo study: the samples, the settings, and one :class:`DesignOutcome` per design.

    ``run`` holds how it ran (executor, wall time): the only part that depends on the executor.
    """

    kind: ClassVar[str] = "monte_carlo_study"

    def plot(self, ax=None):
        """Histograms of the spectral abscissa of each design on the given axis or a new figure; returns the figure."""
        from ..report.render.monte_carlo import draw_histograms

        return draw_histograms(self, ax)

    name: str
    parameters: tuple[dict, ...]  # the scattered parameters' specifications
    correlation: np.ndarray = field(repr=False)
    samples: np.ndarray = field(repr=False)  # (N, n) in the order of ``parameters``
    random_seed: int = 0
    confidence: float = 0.95
    interval_method: str = "wilson"
    designs: tuple[DesignOutcome, ...] = ()
    run: dict = field(default_factory=dict)
    description: str = ""
    histogram_bins: int = 60

    @property
    def n_samples(self) -> int:
        return int(self.samples.shape[0])

    def rows(self) -> list[dict]:
        """One row per sample: the scattered parameters and each design's spectral abscissa [1/s]."""
        names = [p["parameter"] for p in self.parameters]
        cols = {n: self.samples[:, k] for k, n in enumerate(names)}
        for d in self.designs:
            cols[f"spectral_abscissa_per_s_{d.name}"] = d.spectral_abscissa_per_s
            cols[f"unstable_{d.name}"] = d.unstable
        keys = list(cols)
        return [{k: (bool(cols[k][i]) if k.startswith("unstable_") else float(cols[k][i])) for k in keys}
                for i in range(self.n_samples)]

    def to_dataframe(self):
        """:meth:`rows` as a pandas DataFrame (pandas optional)."""
        from ..tabular import to_dataframe

        return to_dataframe(self.rows())

    def design(self, name: str) -> DesignOutcome:
        for d in self.designs:
            if d.name == name:
                return d
        raise KeyError(f"no design {name!r}; designs: {', '.join(d.name for d in self.designs)}")
