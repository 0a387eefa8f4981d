"""Frozen results of the nondimensional study, with summary data and a Markdown report section."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .pi_groups import PiGroups
from ..jsonsafe import json_float as _f


def _list(a) -> list:
    return [_f(v) for v in np.asarray(a, dtype=float).ravel()]


def _spread(a) -> float:
    a = np.asarray(a, dtype=float)
    a = a[np.isfinite(a)]
    return float(a.max() - a.min()) if a.size else float("nan")


@dataclass(frozen=True)
class MarkedPoint:
    label: str
    x: float
    y: float

    def to_summary(self) -> dict:
        return {"label": self.label, "x": _f(self.x), "y": _f(self.y)}


@dataclass(frozen=True)
class PiMap:
    """sigma / w0 over the (Pi1, Pi2) slice (rows: Pi2, columns: Pi1) and the boundaries."""

    family: str
    pi3: float
    K22: float
    KN: float
    Dx: float
    Dy: float
    pi1: np.ndarray
    pi2: np.ndarray
    growth_rate_damped: np.ndarray
    growth_rate_undamped: np.ndarray
    boundary_pi2: np.ndarray
    flutter_pi1_closed_form: np.ndarray
    divergence_pi1_closed_form: np.ndarray
    onset_pi1_undamped_numeric: np.ndarray
    onset_pi1_damped_numeric: np.ndarray
    onset_pi1_tmd_numeric: np.ndarray | None
    max_boundary_error: float
    boundary_rows_compared: int
    boundary_count_mismatches: int
    marks: tuple[MarkedPoint, ...]

    def to_summary(self) -> dict:
        return {
            "slice_held_fixed": {"pi3": self.pi3, "K22": self.K22, "KN": self.KN, "Dx": self.Dx, "Dy": self.Dy},
            "pi1_range": [float(self.pi1[0]), float(self.pi1[-1])],
            "pi2_range": [float(self.pi2[0]), float(self.pi2[-1])],
            "boundary_max_abs_error_closed_form_vs_numeric": _f(self.max_boundary_error),
            "boundary_rows_compared": self.boundary_rows_compared,
            "boundary_rows_with_crossing_count_mismatch": self.boundary_count_mismatches,
            "boundary_pi2": _list(self.boundary_pi2),
            "flutter_pi1_closed_form": _list(self.flutter_pi1_closed_form),
            "onset_pi1_damped_numeric": _list(self.onset_pi1_damped_numeric),
            "onset_pi1_tmd_numeric": None if self.onset_pi1_tmd_numeric is None else _list(self.onset_pi1_tmd_numeric),
            "marks": [m.to_summary() for m in self.marks],
        }


@dataclass(frozen=True)
class DesignMap:
    """sigma / w0 over (m_R, zeta) (rows: zeta, columns: m_R) at fixed tuning."""

    tuning_ratio: float
    tuning_ratio_w2: float
    dof: str
    mass_ratio: np.ndarray
    damping_ratio: np.ndarray
    growth_rate: np.ndarray
    host_growth_rate: float
    best_mass_ratio: float
    best_damping_ratio: float
    best_growth_rate: float
    stable_fraction: float
    marks: tuple[MarkedPoint, ...]

    def to_summary(self) -> dict:
        return {
            "tuning_ratio_w0": self.tuning_ratio,
            "tuning_ratio_w2": self.tuning_ratio_w2,
            "dof": self.dof,
            "mass_ratio_range": [float(self.mass_ratio[0]), float(self.mass_ratio[-1])],
            "damping_ratio_range": [float(self.damping_ratio[0]), float(self.damping_ratio[-1])],
            "host_growth_rate_nondim": self.host_growth_rate,
            "best": {"mass_ratio": self.best_mass_ratio, "damping_ratio": self.best_damping_ratio,
                     "growth_rate_nondim": self.best_growth_rate},
            "stable_fraction": self.stable_fraction,
            "marks": [m.to_summary() for m in self.marks],
        }


@dataclass(frozen=True)
class CollapseCase:
    """Samples of one case; columns of the arrays: sigma/w0, sigma/w2, onset (Pi1 or kappa)."""

    label: str
    base_growth_rate: float
    base_growth_rate_w2: float
    base_onset_pi1: float
    base_onset_kappa: float
    two_groups: np.ndarray
    canonical: np.ndarray

    def verdict_changes(self, tol: float = 1e-6) -> int:
        """Samples with the seed's groups whose stable/unstable verdict differs from the problem's."""
        base = self.base_growth_rate > tol
        return int(np.sum((self.two_groups[:, 0] > tol) != base))

    def to_summary(self) -> dict:
        t, c = self.two_groups, self.canonical
        return {
            "label": self.label,
            "base_growth_rate_nondim": self.base_growth_rate,
            "base_growth_rate_w2": self.base_growth_rate_w2,
            "base_onset_pi1": _f(self.base_onset_pi1),
            "base_onset_kappa": _f(self.base_onset_kappa),
            "two_groups": {
                "growth_rate_nondim_range": [_f(np.nanmin(t[:, 0])), _f(np.nanmax(t[:, 0]))],
                "growth_rate_nondim_spread": _f(_spread(t[:, 0])),
                "growth_rate_w2_spread": _f(_spread(t[:, 1])),
                "onset_pi1_range": [_f(np.nanmin(t[:, 2])), _f(np.nanmax(t[:, 2]))],
                "onset_pi1_spread": _f(_spread(t[:, 2])),
                "verdict_changes": self.verdict_changes(),
            },
            "canonical": {
                "growth_rate_w2_spread": _f(_spread(c[:, 1])),
                "growth_rate_nondim_spread": _f(_spread(c[:, 0])),
                "onset_kappa_spread": _f(_spread(c[:, 2])),
            },
        }


@dataclass(frozen=True)
class CollapseCheck:
    n_samples: int
    seed: int
    coupling_ratio_range: tuple[float, float]
    alpha_deg_range: tuple[float, float]
    contact_ratio_range: tuple[float, float]
    families: tuple[str, ...]
    cases: tuple[CollapseCase, ...]

    @property
    def claim_holds(self) -> bool:
        """True if fixing (Pi1, Pi2) pins the growth rate to 1e-9 in every case."""
        return all(_spread(c.two_groups[:, 0]) < 1e-9 for c in self.cases)

    def to_summary(self) -> dict:
        return {
            "n_samples": self.n_samples,
            "seed": self.seed,
            "varied": {"Ks": list(self.coupling_ratio_range), "alpha_deg": list(self.alpha_deg_range),
                       "KN_contact": list(self.contact_ratio_range), "families": list(self.families)},
            "two_groups_determine_stability": self.claim_holds,
            "cases": [c.to_summary() for c in self.cases],
        }


@dataclass(frozen=True)
class NondimensionalResult:
    """Everything the nondimensional study produced for one problem."""

    label: str
    omega0_rad_per_s: float
    groups: PiGroups
    round_trip_eigenvalue_error: float
    round_trip_parameter_error: float
    pi_map: PiMap
    design_map: DesignMap
    collapse: CollapseCheck

    def to_summary(self) -> dict:
        return {
            "label": self.label,
            "omega0_rad_per_s": self.omega0_rad_per_s,
            "groups": self.groups.to_summary(),
            "round_trip": {"eigenvalue_rel_error": self.round_trip_eigenvalue_error,
                           "parameter_rel_error": self.round_trip_parameter_error},
            "pi_map": self.pi_map.to_summary(),
            "design_map": self.design_map.to_summary(),
            "collapse": self.collapse.to_summary(),
        }

    def report_markdown(self, fig_dir: Path, rel: str) -> str:
        from .plots import plot_collapse, plot_design_map, plot_pi_map

        fig_dir = Path(fig_dir)
        fig_dir.mkdir(parents=True, exist_ok=True)
        plot_pi_map(self.pi_map, fig_dir / "nondim_pi_map.png")
        plot_design_map(self.design_map, fig_dir / "nondim_design_map.png")
        plot_collapse(self.collapse, fig_dir / "nondim_collapse.png")
        g, pm, dm = self.groups, self.pi_map, self.design_map
        lines = [
            "## Nondimensional form, Pi groups and design maps",
            "",
            f"Scales (seed): m = host mass, w0 = sqrt(k_y/m) = {self.omega0_rad_per_s:.6g} rad/s, tau = w0 t; "
            f"lambda_SI = w0 lambda*. Round trip SI -> nondimensional -> SI: eigenvalues agree to "
            f"{self.round_trip_eigenvalue_error:.2e} (relative), parameters to {self.round_trip_parameter_error:.2e}.",
            "",
            "Stiffness matrix from the mechanics: K12* = -Ks sin a cos a + mu KN, K21* = -Ks sin a cos a. "
            "The seed's nondimensional matrix prints K12* = +0.5 Ks + mu KN, which is not symmetric at mu = 0 "
            "(a circulatory term without friction) and contradicts its own dimensional matrix: a sign error.",
            "",
            f"### Groups of {self.label} ({g.family} normal-force model)",
            "",
            "| group | definition | value |",
            "|---|---|---|",
            f"| Pi1 | mu KN | {g.pi1:.6g} |",
            f"| Pi2 | sqrt(K11*/K22*) | {g.pi2:.6g} |",
            f"| Pi3 (missing) | Ks sin a cos a / K22* | {g.pi3:.6g} |",
            f"| K22* = (w2/w0)^2 | time scale | {g.K22:.6g} |",
            f"| kappa | K12* K21* / K22*^2 = Pi3 (Pi3 - Pi1/K22*) | {g.coupling_product:.6g} |",
            f"| D_x, D_y | d/(m w0) | {g.Dx:.6g}, {g.Dy:.6g} |",
            f"| delta_x, delta_y | D/sqrt(K22*) | {g.delta_x:.6g}, {g.delta_y:.6g} |",
        ]
        for t, c in zip(g.tmds_seed, g.tmds_canonical):
            lines.append(f"| TMD {t.name} on {t.dof} | m_R, gamma (w0), gamma (w2), zeta | "
                         f"{t.mass_ratio:.4g}, {t.tuning_ratio:.6g}, {c.tuning_ratio:.6g}, {t.damping_ratio:.4g} |")
        lines += [
            "",
            "Pi2 follows the normal-force model: K22* = Ky + Ks sin^2 a in the springs model (the seed's general-angle "
            "formula adds KN, which holds for the contact model only). In the springs model KN = K22*, so "
            "Pi1/K22* = mu.",
            "",
            "The characteristic polynomial depends on the couplings only through K12* K21* (diagonal M, D; TMDs "
            "on single DOFs), so in the time scale w2 = sqrt(K22*) w0 the undamped growth rate sigma/w2 is a "
            "function of (Pi2, kappa) alone; damping and TMDs add D/sqrt(K22*), m_R, gamma/sqrt(K22*), zeta. "
            "Undamped flutter: (Pi2^2 - 1)^2 + 4 kappa = 0; divergence: kappa = Pi2^2.",
            "",
            "### Stability map in the Pi1-Pi2 plane",
            "",
            f"Slice through the problem: Kx and mu vary, Pi3 = {pm.pi3:.4g}, K22* = {pm.K22:.4g}, KN = {pm.KN:.4g} "
            f"and D held. Closed-form boundary Pi1 = K22* [(Pi2^2-1)^2 + 4 Pi3^2] / (4 Pi3) against brentq roots "
            f"of the spectral abscissa: max |error| = {pm.max_boundary_error:.2e} over {pm.boundary_rows_compared} "
            f"rows with crossings ({pm.boundary_count_mismatches} rows where the number of crossings differs).",
            "",
            f"![Pi1-Pi2 map]({rel}/nondim_pi_map.png)",
            "",
            "### TMD design map (m_R, zeta)",
            "",
            f"Tuning gamma = {dm.tuning_ratio:.6g} (w_t/w0) = {dm.tuning_ratio_w2:.6g} (w_t/w2), TMD on {dm.dof}. "
            f"Host sigma/w0 = {dm.host_growth_rate:.4g}; best on the grid m_R = {dm.best_mass_ratio:.4g}, "
            f"zeta = {dm.best_damping_ratio:.4g}, sigma/w0 = {dm.best_growth_rate:.4g}; "
            f"stable fraction {dm.stable_fraction:.2f}."
            + (" No (m_R, zeta) on the grid stabilises at this tuning." if dm.stable_fraction == 0 else ""),
            "",
            f"![design map]({rel}/nondim_design_map.png)",
            "",
            "### Does (Pi1, Pi2) determine stability?",
            "",
            self._collapse_text(),
            "",
            f"![collapse]({rel}/nondim_collapse.png)",
            "",
        ]
        return "\n".join(lines)

    def _collapse_text(self) -> str:
        col = self.collapse
        rows = [
            f"{col.n_samples} brakes sampled (families {', '.join(col.families)}; Ks in {list(col.coupling_ratio_range)} "
            f"log-uniform, alpha in {list(col.alpha_deg_range)} deg, KN in {list(col.contact_ratio_range)}; seed "
            f"{col.seed}). 'Two groups' holds the seed's Pi1, Pi2, D_i, m_R, gamma, zeta at the problem's values; "
            "'complete set' holds Pi2, kappa, D/sqrt(K22*), m_R, gamma/sqrt(K22*), zeta.",
            "",
            "| case | set held | sigma/w0 range | spread sigma/w0 | spread sigma/w2 | onset spread | verdict changes |",
            "|---|---|---|---|---|---|---|",
        ]
        for c in col.cases:
            s = c.to_summary()
            t, k = s["two_groups"], s["canonical"]
            lo, hi = t["growth_rate_nondim_range"]
            rows.append(f"| {c.label} | Pi1, Pi2 | [{lo:.4g}, {hi:.4g}] | {t['growth_rate_nondim_spread']:.3g} | "
                        f"{t['growth_rate_w2_spread']:.3g} | Pi1: {_fmt(t['onset_pi1_spread'])} | "
                        f"{t['verdict_changes']} of {col.n_samples} |")
            rows.append(f"| {c.label} | complete | - | {k['growth_rate_nondim_spread']:.3g} | "
                        f"{k['growth_rate_w2_spread']:.3g} | kappa: {_fmt(k['onset_kappa_spread'])} | - |")
        verdict = ("The seed's claim holds." if col.claim_holds else
                   "The seed's claim does not hold: at fixed Pi1 and Pi2 the growth rate and the boundary move and "
                   "the stability verdict flips for some brakes. With the complete set the growth rate sigma/w2 "
                   "collapses to rounding error. Note sigma/w0 does not collapse even then: the seed's time scale "
                   "w0 = sqrt(ky/m) is not the modal one, sqrt(K22*) is a group of its own.")
        return "\n".join(rows + ["", verdict])


def _fmt(x) -> str:
    return "n/a" if x is None else f"{x:.3g}"
