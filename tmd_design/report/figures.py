"""Figures: one look for every figure of a report, drawn on matplotlib ``Figure`` objects.

No pyplot and no backend switch: a ``Figure`` made here saves itself with the Agg canvas, so
importing the report never changes a notebook's backend.
"""

from __future__ import annotations

import os
from functools import partial
from pathlib import Path

import matplotlib as mpl
from matplotlib.figure import Figure

from ..forking import fork_map

STYLE = {
    "figure.dpi": 110,
    "savefig.dpi": 110,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "font.size": 9,
    "legend.fontsize": 8,
}


def figure(nrows: int = 1, ncols: int = 1, size: tuple[float, float] = (6.4, 3.6), **kw):
    """(Figure, axes) in the report style, with constrained layout."""
    with mpl.rc_context(STYLE):
        fig = Figure(figsize=size, layout="constrained")
        return fig, fig.subplots(nrows, ncols, **kw)


# zlib level 1 (default 6): the shipped report's 20 figures saved in 9.0 s instead of 10.4 s on one
# core, 2.1 MB instead of 1.9 MB (measured)
PNG_OPTIONS = {"compress_level": 1}


def save(fig: Figure, path: Path | str, dpi: int | None = None) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with mpl.rc_context(STYLE):
        fig.savefig(path, dpi=dpi or STYLE["savefig.dpi"], pil_kwargs=PNG_OPTIONS)
    return path


def mark_zero(ax, label: str = "σ = 0") -> None:
    """The stability boundary sigma = 0 on a growth-rate axis."""
    ax.axhline(0.0, color="k", lw=0.8, ls="--", label=label)


def pretty(name: str) -> str:
    """Axis label with unit for a parameter name like ``kx_N_per_m``."""
    units = {"_N_per_m": " [N/m]", "_N_s_per_m": " [N s/m]", "_kg": " [kg]", "_deg": " [deg]", "_hz": " [Hz]"}
    for suffix, unit in units.items():
        if name.endswith(suffix):
            return name[: -len(suffix)] + unit
    if name in ("mu",):
        return "friction coefficient μ [-]"
    if name == "ky_drift":
        return "stiffness drift factor r = k_y / k_y,nominal [-]"
    if name == "stiffness_scale":
        return "stiffness scale (K_s factor) [-]"
    for ratio in ("mass_ratio", "tuning_ratio", "damping_ratio"):  # a TMD's design variable
        if name.endswith("_" + ratio):
            return f"{name[: -len(ratio) - 1]} {ratio.replace('_', ' ')} [-]"
    return name + " [-]"


class Figures:
    """The figures of one report: renderers draw, this names, saves and links them.

    ``folder`` None draws nothing to disk (the Markdown still links the names). With ``deferred``
    the figures are saved by :meth:`flush`, in forked workers where the platform forks (they
    inherit the figures, so nothing is pickled): rasterising is most of a report's writing time
    (about 0.5 s a figure) and each figure is independent; otherwise each is saved when added.
    """

    def __init__(self, folder: Path | None, rel: str = "figures", workers: int | None = None,
                 deferred: bool = False) -> None:
        self.deferred = deferred
        self.folder = None if folder is None else Path(folder)
        self.rel = rel
        self.names: list[str] = []
        self.workers = workers if workers is not None else min(2, len(os.sched_getaffinity(0)))
        self._pending: list[tuple[Figure, Path, int | None]] = []

    def add(self, stem: str, fig: Figure, caption: str, dpi: int | None = None) -> str:
        """Save (or, deferred, queue) ``fig`` as ``stem.png``; returns the Markdown image line."""
        name = f"{stem}.png"
        if name in self.names:
            raise ValueError(f"figure {name} written twice in one report")
        self.names.append(name)
        if self.folder is not None:
            self._pending.append((fig, self.folder / name, dpi))
            if not self.deferred:
                self.flush()
        return f"![{caption}]({self.rel}/{name})"

    def flush(self) -> list[Path]:
        """Save every queued figure; returns their paths."""
        jobs, self._pending = self._pending, []
        if not jobs:
            return []
        self.folder.mkdir(parents=True, exist_ok=True)
        calls = [partial(save, f, path, dpi) for f, path, dpi in jobs]
        if self.workers > 1 and len(jobs) > 2:
            fork_map(calls, workers=self.workers)  # in line where the platform cannot fork
        else:
            for call in calls:
                call()
        return [path for _, path, _ in jobs]
