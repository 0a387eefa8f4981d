"""Frozen result objects of the stability certificates, with summaries and report sections."""

from __future__ import annotations

import pathlib
from dataclasses import dataclass

import numpy as np

from ..jsonsafe import json_float as _f

NOT_A_PROOF = (
    "A failed LMI (infeasible or unverified) is not a proof of instability: a common quadratic "
    "Lyapunov function is sufficient, not necessary, for stability under arbitrary time variation."
)


@dataclass(frozen=True)
class RootSummary:
    """Real roots in r of one certificate polynomial (constant coefficient or Delta_{N-1})."""

    root_free: bool
    roots: tuple[float, ...]
    min_signed_value: float
    tolerance: float
    degree_bound: int

    def to_summary(self) -> dict:
        return {
            "root_free": self.root_free,
            "roots_r": [float(r) for r in self.roots],
            "min_signed_value": _f(self.min_signed_value),
            "tolerance": float(self.tolerance),
            "degree_bound": int(self.degree_bound),
        }


@dataclass(frozen=True)
class IntervalCertificate:
    """Frozen-time certificate: spectral abscissa <= -decay_rate for every r in the interval.

    ``certified`` holds iff the shifted polynomial is Hurwitz at ``point_r`` (LAPACK and the
    Hurwitz minors agree) and neither its constant coefficient nor Delta_{N-1} has a real root
    in the interval (no root can cross Re lambda = -decay_rate without one of them vanishing).
    """

    parameter: str
    interval: tuple[float, float]
    omega_ref_rad_per_s: float
    decay_rate_1_per_s: float
    certified: bool
    reason: str
    point_r: float
    point_spectral_abscissa_1_per_s: float
    constant_coefficient: RootSummary
    hurwitz_determinant: RootSummary

    def to_summary(self) -> dict:
        return {
            "parameter": self.parameter,
            "interval_factor": list(map(float, self.interval)),
            "omega_ref_rad_per_s": float(self.omega_ref_rad_per_s),
            "decay_rate_1_per_s": float(self.decay_rate_1_per_s),
            "certified": self.certified,
            "reason": self.reason,
            "point_r": float(self.point_r),
            "point_spectral_abscissa_1_per_s": float(self.point_spectral_abscissa_1_per_s),
            "constant_coefficient": self.constant_coefficient.to_summary(),
            "hurwitz_determinant": self.hurwitz_determinant.to_summary(),
        }


@dataclass(frozen=True)
class GridDecayRate:
    """Sampled reference: -max over an r grid of the LAPACK spectral abscissa."""

    n_points: int
    decay_rate_1_per_s: float
    worst_r: float
    r: np.ndarray
    spectral_abscissa_1_per_s: np.ndarray

    def to_summary(self) -> dict:
        return {
            "n_points": int(self.n_points),
            "decay_rate_1_per_s": float(self.decay_rate_1_per_s),
            "worst_r": float(self.worst_r),
        }


@dataclass(frozen=True)
class DecayRateCertificate:
    """Certified frozen-time decay rate over an interval by bisection on the shift beta.

    ``decay_rate_1_per_s`` is the largest certified beta found (a lower bound of
    -max_r spectral abscissa); ``upper_bound_1_per_s`` the smallest rejected one.
    """

    parameter: str
    interval: tuple[float, float]
    omega_ref_rad_per_s: float
    certified: bool
    decay_rate_1_per_s: float | None
    upper_bound_1_per_s: float | None
    iterations: int
    rtol: float
    reason: str
    certificate: IntervalCertificate
    grid: GridDecayRate | None = None

    @property
    def grid_relative_difference(self) -> float | None:
        """(grid - certified) / grid; >= 0 up to rounding since a grid can only overestimate."""
        if self.grid is None or self.decay_rate_1_per_s is None:
            return None
        g = self.grid.decay_rate_1_per_s
        return float((g - self.decay_rate_1_per_s) / abs(g)) if g != 0 else None

    def to_summary(self) -> dict:
        return {
            "parameter": self.parameter,
            "interval_factor": list(map(float, self.interval)),
            "omega_ref_rad_per_s": float(self.omega_ref_rad_per_s),
            "certified": self.certified,
            "decay_rate_1_per_s": _f(self.decay_rate_1_per_s),
            "upper_bound_1_per_s": _f(self.upper_bound_1_per_s),
            "iterations": int(self.iterations),
            "rtol": float(self.rtol),
            "reason": self.reason,
            "grid": None if self.grid is None else self.grid.to_summary(),
            "grid_relative_difference": self.grid_relative_difference,
        }


@dataclass(frozen=True)
class LMISolve:
    """One cvxpy/Clarabel solve of the vertex Lyapunov LMIs, with an independent numpy check.

    ``vertex_margins`` are max eig((A_v + beta I)^T P + P (A_v + beta I)) / max eig(P) in
    nondimensional time (must be < 0); ``p_min_eig`` must be > 0.
    """

    interval: tuple[float, float]
    decay_rate_1_per_s: float
    status: str
    verified: bool
    p_min_eig: float | None
    p_condition: float | None
    vertex_margins: tuple[float, ...]
    solve_seconds: float

    @property
    def certified(self) -> bool:
        return self.status in ("optimal", "optimal_inaccurate") and self.verified

    def to_summary(self) -> dict:
        return {
            "interval_factor": list(map(float, self.interval)),
            "decay_rate_1_per_s": float(self.decay_rate_1_per_s),
            "status": self.status,
            "verified": self.verified,
            "certified": self.certified,
            "p_min_eig": _f(self.p_min_eig),
            "p_condition": _f(self.p_condition),
            "vertex_margins": [_f(m) for m in self.vertex_margins],
            "solve_seconds": float(self.solve_seconds),
        }


@dataclass(frozen=True)
class LMICertificate:
    """Common quadratic Lyapunov certificates for arbitrarily fast variation of r.

    ``interval_decay_rate_1_per_s`` is certified on the requested interval (None if no beta >= 0
    was certified there); the widest symmetric interval [1 - w, 1 + w] certified with decay rate
    ``min_decay_rate_1_per_s`` and the decay rate certified on it follow.
    """

    parameter: str
    solver: str
    omega_ref_rad_per_s: float
    interval: tuple[float, float]
    interval_certified: bool
    interval_decay_rate_1_per_s: float | None
    min_decay_rate_1_per_s: float
    widest_half_width: float | None
    widest_interval: tuple[float, float] | None
    widest_decay_rate_1_per_s: float | None
    max_half_width: float
    width_tolerance: float
    solves: tuple[LMISolve, ...]

    @property
    def statuses(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for s in self.solves:
            out[s.status] = out.get(s.status, 0) + 1
        return out

    def to_summary(self) -> dict:
        certified = [s for s in self.solves if s.certified]
        return {
            "parameter": self.parameter,
            "solver": self.solver,
            "omega_ref_rad_per_s": float(self.omega_ref_rad_per_s),
            "interval_factor": list(map(float, self.interval)),
            "interval_certified": self.interval_certified,
            "interval_decay_rate_1_per_s": _f(self.interval_decay_rate_1_per_s),
            "min_decay_rate_1_per_s": float(self.min_decay_rate_1_per_s),
            "widest_half_width": _f(self.widest_half_width),
            "widest_interval_factor": None if self.widest_interval is None else list(self.widest_interval),
            "widest_decay_rate_1_per_s": _f(self.widest_decay_rate_1_per_s),
            "max_half_width": float(self.max_half_width),
            "width_tolerance": float(self.width_tolerance),
            "status_counts": self.statuses,
            "n_solves": len(self.solves),
            "worst_certified_vertex_margin": (
                None if not certified else float(max(max(s.vertex_margins) for s in certified))
            ),
            "solves": [s.to_summary() for s in self.solves],
            "note": NOT_A_PROOF,
        }


@dataclass(frozen=True)
class CertificatesResult:
    """Everything the certificates section of summary.json and the report need."""

    frozen: DecayRateCertificate
    lmi: LMICertificate | None
    frozen_widest_half_width: float | None
    certificate_seconds: float
    grid_seconds: float | None
    frozen_max_half_width: float = 0.9  # search cap of frozen_widest_half_width

    def to_summary(self) -> dict:
        return {
            "frozen_time": self.frozen.to_summary(),
            "frozen_widest_half_width": _f(self.frozen_widest_half_width),
            "frozen_widest_at_search_cap": self.frozen_widest_half_width == self.frozen_max_half_width,
            "certificate_seconds": float(self.certificate_seconds),
            "grid_seconds": _f(self.grid_seconds),
            "arbitrary_variation": None if self.lmi is None else self.lmi.to_summary(),
        }

    def plot(self, path: pathlib.Path) -> None:
        """Grid spectral abscissa against r with the certified bound and the LMI interval."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7.0, 4.0))
        g = self.frozen.grid
        if g is not None:
            ax.plot(g.r, g.spectral_abscissa_1_per_s, lw=1.2, label=f"LAPACK grid ({g.n_points} points)")
        if self.frozen.decay_rate_1_per_s is not None:
            ax.axhline(-self.frozen.decay_rate_1_per_s, color="C1", ls="--",
                       label="certified bound -beta (frozen time)")
        if self.lmi is not None and self.lmi.widest_interval is not None:
            lo, hi = self.lmi.widest_interval
            ax.axvspan(lo, hi, color="C2", alpha=0.15, label="LMI: arbitrary variation certified")
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlabel(f"drift factor r ({self.frozen.parameter} = r x nominal)")
        ax.set_ylabel("spectral abscissa max Re(lambda) [1/s]")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(path, dpi=120)
        plt.close(fig)

    def report_markdown(self, fig_dir: pathlib.Path, rel: str, stem: str = "certificates",
                        title: str = "## Stability certificates") -> str:
        """Markdown section; writes ``{stem}.png`` into ``fig_dir``."""
        fig_dir = pathlib.Path(fig_dir)
        fig_dir.mkdir(parents=True, exist_ok=True)
        self.plot(fig_dir / f"{stem}.png")
        f = self.frozen
        lo, hi = f.interval
        lines = [title, ""]
        lines.append(
            f"Drift: {f.parameter} = r x nominal, r in [{lo:g}, {hi:g}]; nondimensional time with "
            f"omega_ref = {f.omega_ref_rad_per_s:.6g} rad/s."
        )
        lines.append("")
        if f.certified:
            lines.append(
                f"- Frozen-time interval certificate: spectral abscissa <= -{f.decay_rate_1_per_s:.8g} 1/s "
                f"for every r in the interval (rejected at {f.upper_bound_1_per_s:.8g} 1/s; "
                "constant coefficient and Hurwitz determinant Delta_(N-1) root-free)."
            )
        else:
            lines.append(f"- Frozen-time interval certificate: **not certified** ({f.reason}).")
        if f.grid is not None:
            d = f.grid_relative_difference
            lines.append(
                f"- {f.grid.n_points}-point LAPACK grid: decay rate {f.grid.decay_rate_1_per_s:.8g} 1/s "
                f"(worst r = {f.grid.worst_r:.5f})"
                + ("" if d is None else f", relative difference to the certificate {d:.2e}")
                + "."
            )
        lines.append(
            f"- Certificate time {1e3 * self.certificate_seconds:.2f} ms"
            + ("" if self.grid_seconds is None else f" vs grid {1e3 * self.grid_seconds:.2f} ms")
            + "."
        )
        if self.frozen_widest_half_width is not None:
            w = self.frozen_widest_half_width
            cap = " (the search cap; wider may hold)" if w == self.frozen_max_half_width else ""
            lines.append(f"- Widest frozen-time stable interval around nominal: r in [{1 - w:.4f}, {1 + w:.4f}]{cap}.")
        L = self.lmi
        if L is not None:
            lines.append(f"- Arbitrarily fast variation (common quadratic Lyapunov function, {L.solver}):")
            if L.interval_certified:
                lines.append(f"  on [{lo:g}, {hi:g}] decay rate {L.interval_decay_rate_1_per_s:.6g} 1/s certified.")
            else:
                lines.append(f"  on [{lo:g}, {hi:g}] no decay rate >= 0 certified.")
            if L.widest_interval is not None:
                a, b = L.widest_interval
                lines.append(
                    f"  widest certified interval r in [{a:.4f}, {b:.4f}] (half width {L.widest_half_width:.4f}, "
                    f"tolerance {L.width_tolerance:g}), decay rate there {L.widest_decay_rate_1_per_s:.4g} 1/s."
                )
            else:
                lines.append("  no interval around nominal certified.")
            counts = ", ".join(f"{k}: {v}" for k, v in L.statuses.items())
            lines.append(f"  Solver statuses ({len(L.solves)} solves): {counts}; every P checked with eigvalsh.")
            lines.append(f"  {NOT_A_PROOF}")
        lines += ["", f"![certificates]({rel}/{stem}.png)", ""]
        return "\n".join(lines)
