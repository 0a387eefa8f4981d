"""Renderer of the FE stages: the CEA mode table and its full-model checks, mode shapes, the
attachment correction, placement, and every design checked on the full sparse model."""

from __future__ import annotations

import numpy as np

from ..figures import figure, mark_zero

KINDS = ("cea", "fe_verification")


def _c(z) -> dict | None:
    return None if z is None else {"re": float(np.real(z)), "im": float(np.imag(z))}


def _z(z) -> str:
    return "n/a" if z is None else f"{z.real:.6g} {'+' if z.imag >= 0 else '-'} {abs(z.imag):.6g}i"


def _g(v, fmt=".3g") -> str:
    return "n/a" if v is None else format(v, fmt)


def cea_summary(r) -> dict:
    return {
        "n_dof": r.n_dof, "nnz": r.nnz, "files": r.files,
        "real_modes": {"count": int(r.real_mode_frequencies_hz.size), "cutoff_hz": r.cutoff_hz,
                       "cutoff_reached": r.cutoff_reached,
                       "frequencies_hz": [float(f) for f in r.real_mode_frequencies_hz]},
        "reduced_dofs": len(r.reduced_dofs),
        "modes": [dict(m) for m in r.modes],
        "unstable_modes": [m["mode"] for m in r.unstable],
        "checks": [{**c, "eigenvalue_projected": _c(c["eigenvalue_projected"]), "eigenvalue_full": _c(c["eigenvalue_full"]),
                    "eigenvalue_reduced_model": _c(c.get("eigenvalue_reduced_model"))} for c in r.checks],
        "target": r.target,
        "participation": [dict(p) for p in r.participation],
        "attachment_correction": [{k: (_c(v) if isinstance(v, complex) else v) for k, v in a.items()} for a in r.attachment],
        "placement": [dict(p) for p in r.placement],
        "timings_s": r.timings_s,
    }


def verification_summary(r) -> dict:
    return {
        "tolerance_per_s": r.tolerance_per_s, "messages": list(r.messages), "time_s": r.time_s,
        "designs": [{"design": c.design, "scenario": c.scenario, "tmds": list(c.tmds),
                     "spectral_abscissa_reduced_per_s": c.spectral_abscissa_reduced_per_s,
                     "spectral_abscissa_full_per_s": c.spectral_abscissa_full_per_s,
                     "modes": list(c.modes),
                     "checks": [{**k, "eigenvalue_reduced": _c(k["eigenvalue_reduced"]),
                                 "eigenvalue_full": _c(k["eigenvalue_full"])} for k in c.checks]}
                    for c in r.checks],
    }


def summary(r):
    return cea_summary(r) if r.kind == "cea" else verification_summary(r)


def draw_cea(r, ax=None):
    """Growth rate against frequency of every complex mode of the host (the classic CEA plot)."""
    if ax is None:
        fig, ax = figure(size=(7, 3.8))
    f = np.array([m["frequency_hz"] for m in r.modes])
    g = np.array([m["growth_rate_per_s"] for m in r.modes])
    un = np.array([m["unstable"] for m in r.modes], bool)
    ax.scatter(f[~un], g[~un], s=14, color="tab:blue", label="stable modes")
    ax.scatter(f[un], g[un], s=30, color="tab:red", marker="D", label="unstable modes")
    for m in r.unstable:
        ax.annotate(f"mode {m['mode']}", (m["frequency_hz"], m["growth_rate_per_s"]), textcoords="offset points",
                    xytext=(5, 5), fontsize=8)
    mark_zero(ax)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("growth rate Re λ [1/s]")
    ax.set_title(f"CEA of the {r.n_dof}-DOF model ({r.real_mode_frequencies_hz.size} real modes)")
    ax.legend(fontsize=8, loc="best")
    return ax.figure


def draw_shape(s, ax=None):
    """|x| of a complex mode: on the mesh (node positions, per-node magnitude) or along the DOFs."""
    if ax is None:
        fig, ax = figure(size=(6.4, 4.8) if s.coordinates is not None else (7, 3.2))
    if s.coordinates is not None and s.coordinates.shape[1] >= 2:
        nodes = {}
        for name, xy, a in zip(s.dof_names, s.coordinates, s.right_abs):
            key = name.rsplit(".", 1)[0]
            x, y, acc = nodes.get(key, (xy[0], xy[1], 0.0))
            nodes[key] = (x, y, acc + a**2)
        arr = np.array(list(nodes.values()))
        sc = ax.scatter(arr[:, 0], arr[:, 1], c=np.sqrt(arr[:, 2]), s=3, cmap="viridis")
        ax.figure.colorbar(sc, ax=ax, label="|x| at the node, largest DOF component = 1 [-]")
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    else:
        ax.plot(s.right_abs, lw=0.8, label="right shape |x|")
        ax.plot(s.left_abs, lw=0.8, alpha=0.7, label="left shape |y|")
        ax.set_xlabel("DOF index")
        ax.set_ylabel("amplitude, max = 1 [-]")
        ax.legend(fontsize=8)
    ax.set_title(f"mode {s.mode}: {s.frequency_hz:.1f} Hz, growth rate {s.growth_rate_per_s:+.3g} 1/s")
    return ax.figure


def cea_markdown(r, figures) -> str:
    lines = [
        f"Full model: {r.n_dof} DOFs ({', '.join(f'{k} {v} nonzeros' for k, v in r.nnz.items())}). "
        f"{r.real_mode_frequencies_hz.size} real modes of (K_s, M) up to {r.cutoff_hz:g} Hz "
        f"({r.real_mode_frequencies_hz.min():.1f} to {r.real_mode_frequencies_hz.max():.1f} Hz)"
        + ("" if r.cutoff_reached else " — **the cutoff was not reached: raise reduction.max_modes**")
        + f"; the reduced model the designer works on has {len(r.reduced_dofs)} coordinates (real modes "
        "(those up to `reduction.design_max_frequency_hz` where it is set), static responses K_s^-1 K_f Phi to "
        "the modes' friction forces, the full model's own shapes of the unstable modes, and one static attachment "
        "mode per TMD DOF, each TMD DOF being itself a coordinate). Damping ratio ζ = -Re λ / |λ|; the Abaqus/Nastran CEA convention is -2 Re λ / |Im λ|.", "",
        figures.add("cea_modes", draw_cea(r), "CEA: growth rate against frequency"), "",
        f"**Unstable modes** ({len(r.unstable)} of {len(r.modes)}):", "",
        "| mode | frequency [Hz] | growth rate [1/s] | ζ = -Re/abs(λ) | ζ Abaqus = -2Re/abs(Im) | dominant DOFs |",
        "|---|---|---|---|---|---|",
        *[f"| {m['mode']} | {m['frequency_hz']:.2f} | {m['growth_rate_per_s']:+.4g} | {m['damping_ratio']:.3e} | "
          f"{m['damping_ratio_abaqus']:.3e} | {', '.join(m['dominant_dofs'])} |" for m in r.unstable], "",
        "**Projection checked on the full model** (every unstable mode): relative residual of "
        "(λ² M + λ D + K) x with the projected shape, and the full sparse eigenvalue nearest it "
        "(shift-invert `eigs`); and the same eigenvalue of the reduced model the designer works on (modes, "
        "friction vectors K_s^-1 K_f Phi, the unstable modes' full-model shapes and attachment modes):", "",
        "| mode | projected λ [1/s] | full-model λ [1/s] | relative difference | relative residual | reduced model λ | its relative difference |",
        "|---|---|---|---|---|---|---|",
        *[f"| {c['mode']} | {_z(c['eigenvalue_projected'])} | {_z(c['eigenvalue_full'])} | "
          f"{_g(c['relative_difference'])} | {c['relative_residual']:.3g} | {_z(c.get('eigenvalue_reduced_model'))} | "
          f"{_g(c.get('relative_difference_reduced_model'))} |" for c in r.checks], "",
        f"The complete mode table ({len(r.modes)} modes) is in `summary.json` (`cea.modes`) and `cea_modes.csv`.", "",
    ]
    for s in r.shapes:
        lines += [figures.add(f"cea_shape_mode{s.mode}", draw_shape(s), f"mode {s.mode} shape"), ""]
    t = r.target
    lines += [f"**Target mode** {t['mode']} ({t['frequency_hz']:.2f} Hz, {t['growth_rate_per_s']:+.4g} 1/s). "
              "Participation of a DOF = abs(x_j y_j) (right times left shape, the first-order sensitivity of λ to "
              "a mass or spring there), 1 at the largest; mass ratios on this host are relative to the target "
              "mode's effective mass at the TMD's DOF, x^H M x / abs(x_j)^2:", "",
              "| DOF | participation | abs(x) | effective mass [kg] |", "|---|---|---|---|",
              *[f"| {p['dof']} | {p['participation']:.3f} | {p['amplitude']:.3f} | {p['modal_mass_kg']:.4g} |"
                for p in r.participation], ""]
    if r.attachment:
        lines += ["**Attachment correction** (a reference TMD of 5 % effective mass, tuned to the target, 10 % "
                  "damping): the TMD-equipped eigenvalue of the reduced model with the static attachment mode "
                  "and without it (coupled through the mode shapes only), against the full sparse model:", "",
                  "| DOF | full model λ | with correction | error | without correction | error |",
                  "|---|---|---|---|---|---|",
                  *[f"| {a['dof']} | {_z(a['eigenvalue_full'])} | {_z(a['eigenvalue_corrected'])} | "
                    f"{_g(a['relative_error_corrected'])} | {_z(a['eigenvalue_uncorrected'])} | "
                    f"{_g(a['relative_error_uncorrected'])} |" for a in r.attachment], ""]
    if r.placement:
        lines += ["**Placement**: the candidates of largest participation, each with its own robust min-max "
                  "design (one TMD, the design section's bounds and drift):", "",
                  "| rank | DOF | participation | designed worst case [1/s] | verified |", "|---|---|---|---|---|",
                  *[f"| {p.get('design_rank', '-')} | {p['dof']} | {p['participation']:.3f} | "
                    f"{_g(p.get('worst_case_growth_rate_per_s'), '+.4g')} | {p.get('verified')} |" for p in r.placement], ""]
    lines += ["Times [s]: " + ", ".join(f"{k.removesuffix('_s').replace('_', ' ')} {v:.2f}" for k, v in r.timings_s.items()), ""]
    return "\n".join(lines)


def verification_markdown(r) -> str:
    lines = ["Each design's least stable modes of the reduced model, recomputed on the full sparse model with "
             "the same TMDs (shift-invert `eigs` at the reduced eigenvalue), nominal and at the design's worst "
             "drift:", "",
             "| design | case | stiffness_scale | spectral abscissa reduced [1/s] | full model [1/s] | largest relative λ difference |",
             "|---|---|---|---|---|---|"]
    for c in r.checks:
        diffs = [k["relative_difference"] for k in c.checks if k["relative_difference"] is not None]
        lines.append(f"| {c.design} | {c.scenario['case']} | {c.scenario['stiffness_scale']:.4g} | "
                     f"{c.spectral_abscissa_reduced_per_s:+.4g} | {_g(c.spectral_abscissa_full_per_s, '+.4g')} | "
                     f"{_g(max(diffs) if diffs else None)} |")
    lines += [""]
    for c in r.checks:
        if c.scenario["case"] != "nominal":
            continue
        lines += [f"Mode table of design **{c.design}** (reduced model, 12 least stable):", "",
                  "| frequency [Hz] | growth rate [1/s] | ζ | unstable |", "|---|---|---|---|",
                  *[f"| {m['frequency_hz']:.2f} | {m['growth_rate_per_s']:+.4g} | {m['damping_ratio']:.3e} | "
                    f"{'yes' if m['unstable'] else 'no'} |" for m in c.modes], ""]
    lines += [*(f"- **{m}**" for m in r.messages), f"Time: {r.time_s:.2f} s.", ""]
    return "\n".join(lines)


def markdown(r, figures) -> str:
    return cea_markdown(r, figures) if r.kind == "cea" else verification_markdown(r)
