"""Renderer of the nondimensional study: Pi groups, the Pi1-Pi2 map, the TMD design map and the
collapse check of the seed's two-group claim."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import TwoSlopeNorm

from ...jsonsafe import json_float as _f
from ..figures import figure

KINDS = ("nondimensional",)

# Columns of the collapse arrays (see tmd_design.nondim.result.CollapseCase).
GROWTH_RATE_W0, GROWTH_RATE_W2, ONSET = 0, 1, 2


def _list(a) -> list:
    return [_f(v) for v in np.asarray(a, dtype=float).ravel()]


def _mark(m) -> dict:
    return {"label": m.label, "x": _f(m.x), "y": _f(m.y)}


def groups_summary(g) -> dict:
    """The Pi groups (a :class:`~tmd_design.nondim.pi_groups.PiGroups`)."""
    return {
        "family": g.family,
        "pi1_mu_KN": g.pi1,
        "pi2_frequency_ratio": g.pi2,
        "pi3_coupling_spring_ratio": g.pi3,
        "friction_ratio_pi1_over_K22": g.friction_ratio,
        "coupling_product_kappa": g.coupling_product,
        "frequency_scale_w2_over_w0": g.frequency_scale,
        "K11": g.K11,
        "K22": g.K22,
        "KN": g.KN,
        "Dx": g.Dx,
        "Dy": g.Dy,
        "delta_x_Dx_over_sqrtK22": g.delta_x,
        "delta_y_Dy_over_sqrtK22": g.delta_y,
        "tmds": [
            {"name": s.name, "dof": s.dof, "mass_ratio": s.mass_ratio, "tuning_ratio_w0": s.tuning_ratio,
             "tuning_ratio_w2": c.tuning_ratio, "damping_ratio": s.damping_ratio}
            for s, c in zip(g.tmds_seed, g.tmds_canonical)
        ],
    }


def pi_map_summary(pm) -> dict:
    return {
        "slice_held_fixed": {"pi3": pm.pi3, "K22": pm.K22, "KN": pm.KN, "Dx": pm.Dx, "Dy": pm.Dy},
        "pi1_range": [float(pm.pi1[0]), float(pm.pi1[-1])],
        "pi2_range": [float(pm.pi2[0]), float(pm.pi2[-1])],
        "boundary_max_abs_error_closed_form_vs_numeric": _f(pm.max_boundary_error),
        "boundary_rows_compared": pm.boundary_rows_compared,
        "boundary_rows_with_crossing_count_mismatch": pm.boundary_count_mismatches,
        "boundary_pi2": _list(pm.boundary_pi2),
        "flutter_pi1_closed_form": _list(pm.flutter_pi1_closed_form),
        "onset_pi1_damped_numeric": _list(pm.onset_pi1_damped_numeric),
        "onset_pi1_tmd_numeric": None if pm.onset_pi1_tmd_numeric is None else _list(pm.onset_pi1_tmd_numeric),
        "marks": [_mark(m) for m in pm.marks],
    }


def design_map_summary(dm) -> dict:
    return {
        "tuning_ratio_w0": dm.tuning_ratio,
        "tuning_ratio_w2": dm.tuning_ratio_w2,
        "dof": dm.dof,
        "mass_ratio_range": [float(dm.mass_ratio[0]), float(dm.mass_ratio[-1])],
        "damping_ratio_range": [float(dm.damping_ratio[0]), float(dm.damping_ratio[-1])],
        "host_growth_rate_nondim": dm.host_growth_rate,
        "best": {"mass_ratio": dm.best_mass_ratio, "damping_ratio": dm.best_damping_ratio,
                 "growth_rate_nondim": dm.best_growth_rate},
        "stable_fraction": dm.stable_fraction,
        "marks": [_mark(m) for m in dm.marks],
    }


def collapse_case_summary(c) -> dict:
    """One case of the collapse check (a :class:`~tmd_design.nondim.result.CollapseCase`)."""
    return {
        "label": c.label,
        "base_growth_rate_nondim": c.base_growth_rate,
        "base_growth_rate_w2": c.base_growth_rate_w2,
        "base_onset_pi1": _f(c.base_onset_pi1),
        "base_onset_kappa": _f(c.base_onset_kappa),
        "two_groups": {
            "growth_rate_nondim_range": [_f(v) for v in c.extent("two_groups", GROWTH_RATE_W0)],
            "growth_rate_nondim_spread": _f(c.spread("two_groups", GROWTH_RATE_W0)),
            "growth_rate_w2_spread": _f(c.spread("two_groups", GROWTH_RATE_W2)),
            "onset_pi1_range": [_f(v) for v in c.extent("two_groups", ONSET)],
            "onset_pi1_spread": _f(c.spread("two_groups", ONSET)),
            "verdict_changes": c.verdict_changes(),
        },
        "canonical": {
            "growth_rate_w2_spread": _f(c.spread("canonical", GROWTH_RATE_W2)),
            "growth_rate_nondim_spread": _f(c.spread("canonical", GROWTH_RATE_W0)),
            "onset_kappa_spread": _f(c.spread("canonical", ONSET)),
        },
    }


def collapse_summary(col) -> dict:
    """The collapse check (a :class:`~tmd_design.nondim.result.CollapseCheck`)."""
    return {
        "n_samples": col.n_samples,
        "random_seed": col.random_seed,
        "varied": {"Ks": list(col.coupling_ratio_range), "alpha_deg": list(col.alpha_deg_range),
                   "KN_contact": list(col.contact_ratio_range), "families": list(col.families)},
        "two_groups_determine_stability": col.claim_holds,
        "cases": [collapse_case_summary(c) for c in col.cases],
    }


def summary(r) -> dict:
    return {
        "label": r.label,
        "omega0_rad_per_s": r.omega0_rad_per_s,
        "groups": groups_summary(r.groups),
        "round_trip": {"eigenvalue_rel_error": r.round_trip_eigenvalue_error,
                       "parameter_rel_error": r.round_trip_parameter_error},
        "pi_map": pi_map_summary(r.pi_map),
        "design_map": design_map_summary(r.design_map),
        "collapse": collapse_summary(r.collapse),
    }


# ------------------------------------------------------------------------------------------------
# Figures
# ------------------------------------------------------------------------------------------------

def _norm(z: np.ndarray) -> TwoSlopeNorm:
    lo, hi = float(np.nanmin(z)), float(np.nanmax(z))
    eps = 1e-12
    return TwoSlopeNorm(vmin=min(lo, -eps), vcenter=0.0, vmax=max(hi, eps))


_MARKERS = ("*", "P", "X", "D", "^", "v", "s", "p")


def _marks(ax, marks) -> None:
    # marked points in the legend (one marker each), not as text beside them: nearby points'
    # labels would overlap
    for m, marker in zip(marks, _MARKERS * (1 + len(marks) // len(_MARKERS))):
        ax.plot([m.x], [m.y], marker=marker, ms=11, mec="k", mfc="gold", ls="none", label=m.label)


def draw_pi_map(pm, ax=None):
    """Growth rate sigma/w0 of the damped host over (Pi1, Pi2) (a :class:`PiMap`), the boundaries
    and the marked points; returns the figure."""
    if ax is None:
        _, ax = figure(size=(7.0, 5.0))
    fig = ax.figure
    z = pm.growth_rate_damped
    cs = ax.pcolormesh(pm.pi1, pm.pi2, z, cmap="RdBu_r", norm=_norm(z), shading="auto")
    fig.colorbar(cs, ax=ax, label="growth rate sigma / w0 (damped host) [-]")
    ax.contour(pm.pi1, pm.pi2, z, levels=[0.0], colors="k", linewidths=0.8, linestyles=":")
    ax.plot(pm.flutter_pi1_closed_form, pm.boundary_pi2, "k-", lw=1.5, label="sigma = 0, undamped (closed form)")
    ax.plot(pm.onset_pi1_undamped_numeric, pm.boundary_pi2, "wo", ms=3, mec="k", label="undamped (brentq)")
    ax.plot(pm.onset_pi1_damped_numeric, pm.boundary_pi2, "g--", lw=1.2, label="sigma = 0, damped host")
    if pm.onset_pi1_tmd_numeric is not None:
        ax.plot(pm.onset_pi1_tmd_numeric, pm.boundary_pi2, "m-.", lw=1.2, label="sigma = 0, with TMD(s)")
    _marks(ax, pm.marks)
    ax.set_xlim(pm.pi1[0], pm.pi1[-1])
    ax.set_ylim(pm.pi2[0], pm.pi2[-1])
    ax.set_xlabel("Pi1 = mu KN [-]")
    ax.set_ylabel("Pi2 = w1/w2 [-]")
    ax.set_title(f"Pi1-Pi2 map ({pm.family}; Pi3 = {pm.pi3:.3g}, K22* = {pm.K22:.3g} held)")
    ax.legend(loc="lower right", fontsize=7)
    return fig


def draw_design_map(dm, ax=None):
    """Growth rate sigma/w0 over the TMD design plane (m_R, zeta) (a :class:`DesignMap`), sigma = 0
    and the grid minimum; returns the figure."""
    if ax is None:
        _, ax = figure(size=(7.0, 5.0))
    fig = ax.figure
    z = dm.growth_rate
    cs = ax.pcolormesh(dm.mass_ratio, dm.damping_ratio, z, cmap="RdBu_r", norm=_norm(z), shading="auto")
    fig.colorbar(cs, ax=ax, label="growth rate sigma / w0 [-]")
    if np.nanmin(z) < 0 < np.nanmax(z):
        ax.contour(dm.mass_ratio, dm.damping_ratio, z, levels=[0.0], colors="k", linewidths=1.5)
    ax.plot([dm.best_mass_ratio], [dm.best_damping_ratio], "k+", ms=12, label="grid minimum")
    _marks(ax, dm.marks)
    ax.set_xlabel("mass ratio m_R [-]")
    ax.set_ylabel("TMD damping ratio zeta [-]")
    ax.set_title(f"TMD design map, gamma = {dm.tuning_ratio:.4g} (w_t/w0), black: sigma = 0")
    ax.legend(loc="upper right", fontsize=7)
    return fig


def draw_collapse(col, axes=None):
    """Growth rate sigma/w2 of the sampled brakes (a :class:`CollapseCheck`), the seed's two groups
    held against the complete set held, one axes per case; returns the figure."""
    if axes is None:
        _, axes = figure(1, len(col.cases), size=(5.0 * len(col.cases), 4.0), squeeze=False)
        axes = axes[0]
    for ax, c in zip(axes, col.cases):
        idx = np.arange(len(c.two_groups))
        ax.plot(idx, c.two_groups[:, GROWTH_RATE_W2], "o", ms=3, label="(Pi1, Pi2) held")
        ax.plot(idx, c.canonical[:, GROWTH_RATE_W2], "x", ms=3, label="complete set held")
        ax.axhline(c.base_growth_rate_w2, color="k", lw=0.8, label="problem")
        ax.axhline(0.0, color="r", lw=0.8, ls="--", label="sigma = 0")
        ax.set_xlabel("sample index [-]")
        ax.set_ylabel("growth rate sigma / w2 [-]")
        ax.set_title(c.label)
        ax.legend(fontsize=7)
    return axes[0].figure


# ------------------------------------------------------------------------------------------------
# Markdown
# ------------------------------------------------------------------------------------------------

def _intro(r) -> list[str]:
    return [
        f"Scales (seed): m = host mass, w0 = sqrt(k_y/m) = {r.omega0_rad_per_s:.6g} rad/s, tau = w0 t; "
        f"lambda_SI = w0 lambda*. Round trip SI -> nondimensional -> SI: eigenvalues agree to "
        f"{r.round_trip_eigenvalue_error:.2e} (relative), parameters to {r.round_trip_parameter_error:.2e}.",
        "",
        "Stiffness matrix from the mechanics: K12* = -Ks sin a cos a + mu KN, K21* = -Ks sin a cos a. "
        "The seed's nondimensional matrix prints K12* = +0.5 Ks + mu KN, which is not symmetric at mu = 0 "
        "(a circulatory term without friction) and contradicts its own dimensional matrix: a sign error.",
        "",
    ]


def _groups_section(r) -> list[str]:
    g = r.groups
    lines = [
        f"### Groups of {r.label} ({g.family} normal-force model)", "",
        "| group | definition | value |", "|---|---|---|",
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
    return lines + [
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
    ]


def _maps_section(r, pi_link: str, design_link: str) -> list[str]:
    pm, dm = r.pi_map, r.design_map
    return [
        "### Stability map in the Pi1-Pi2 plane", "",
        f"Slice through the problem: Kx and mu vary, Pi3 = {pm.pi3:.4g}, K22* = {pm.K22:.4g}, KN = {pm.KN:.4g} "
        f"and D held. Closed-form boundary Pi1 = K22* [(Pi2^2-1)^2 + 4 Pi3^2] / (4 Pi3) against brentq roots "
        f"of the spectral abscissa: max |error| = {pm.max_boundary_error:.2e} over {pm.boundary_rows_compared} "
        f"rows with crossings ({pm.boundary_count_mismatches} rows where the number of crossings differs).",
        "", pi_link, "",
        "### TMD design map (m_R, zeta)", "",
        f"Tuning gamma = {dm.tuning_ratio:.6g} (w_t/w0) = {dm.tuning_ratio_w2:.6g} (w_t/w2), TMD on {dm.dof}. "
        f"Host sigma/w0 = {dm.host_growth_rate:.4g}; best on the grid m_R = {dm.best_mass_ratio:.4g}, "
        f"zeta = {dm.best_damping_ratio:.4g}, sigma/w0 = {dm.best_growth_rate:.4g}; "
        f"stable fraction {dm.stable_fraction:.2f}."
        + (" No (m_R, zeta) on the grid stabilises at this tuning." if dm.stable_fraction == 0 else ""),
        "", design_link, "",
    ]


def _fmt(x) -> str:
    return "n/a" if x is None else f"{x:.3g}"


def _collapse_text(col) -> str:
    rows = [
        f"{col.n_samples} brakes sampled (families {', '.join(col.families)}; Ks in {list(col.coupling_ratio_range)} "
        f"log-uniform, alpha in {list(col.alpha_deg_range)} deg, KN in {list(col.contact_ratio_range)}; random seed "
        f"{col.random_seed}). 'Two groups' holds the seed's Pi1, Pi2, D_i, m_R, gamma, zeta at the problem's values; "
        "'complete set' holds Pi2, kappa, D/sqrt(K22*), m_R, gamma/sqrt(K22*), zeta.",
        "",
        "| case | set held | sigma/w0 range | spread sigma/w0 | spread sigma/w2 | onset spread | verdict changes |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in col.cases:
        s = collapse_case_summary(c)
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


def markdown(r, figures) -> str:
    """The section body: scales, groups, the two maps and the collapse check, with their figures."""
    pi_link = figures.add("nondim_pi_map", draw_pi_map(r.pi_map), "Pi1-Pi2 map")
    design_link = figures.add("nondim_design_map", draw_design_map(r.design_map), "design map")
    collapse_link = figures.add("nondim_collapse", draw_collapse(r.collapse), "collapse")
    lines = _intro(r) + _groups_section(r) + _maps_section(r, pi_link, design_link)
    lines += ["### Does (Pi1, Pi2) determine stability?", "", _collapse_text(r.collapse), "", collapse_link, ""]
    return "\n".join(lines)
