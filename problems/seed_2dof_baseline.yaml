# The seed study's 2-DOF friction oscillator (Hoffmann/Gaul, Schroth), sections "Mode Coupling
# Mechanism" to "Impact of Viscous Damping". Base parameters from the seed's table: m = 1 kg,
# kx = 11, ky = 20, k = 10 N/m, coupling angle 45 deg, undamped; normal force from the y springs.
name: seed_2dof_baseline
description: >
  Reproduces the seed's eigenvalue studies: friction swept 0..0.6 undamped, each stiffness varied
  over [0, 30] N/m at mu = 0.5, and friction sweeps with symmetric (dx = dy = 0.7 N s/m) and
  asymmetric (dx = 0.5, dy = 1 N s/m) damping. Critical values are located exactly and compared
  with the closed forms (discriminant of the biquadratic; Routh-Hurwitz for the damped quartic)
  and with the values the seed quotes.
model:
  family: friction_2dof
  normal_force: springs
  parameters:
    m_kg: 1.0
    kx_N_per_m: 11.0
    ky_N_per_m: 20.0
    kc_N_per_m: 10.0
    alpha_deg: 45.0
    dx_N_s_per_m: 0.0
    dy_N_s_per_m: 0.0
    mu: 0.0
studies:
  - kind: sweep
    name: mu_undamped
    parameter: mu
    range: [0.0, 0.6]
    points: 100
    label: undamped
    quoted_critical_values: [0.3620]
    quoted_source: "seed, Setup of the Eigenvalue Problem"
  - kind: sweep
    name: kx_at_mu_0p5
    parameter: kx_N_per_m
    range: [0.0, 30.0]
    points: 301
    set: {mu: 0.5}
  - kind: sweep
    name: ky_at_mu_0p5
    parameter: ky_N_per_m
    range: [0.0, 30.0]
    points: 301
    set: {mu: 0.5}
    quoted_critical_values: [25.15]
    quoted_source: "seed, Analysis of Stiffness Variation (k_y threshold)"
  - kind: sweep
    name: kc_at_mu_0p5
    parameter: kc_N_per_m
    range: [0.0, 30.0]
    points: 301
    set: {mu: 0.5}
  - kind: sweep
    name: mu_symmetric_damping
    parameter: mu
    range: [0.0, 0.6]
    points: 100
    label: "damped dx = dy = 0.7 N s/m"
    set: {dx_N_s_per_m: 0.7, dy_N_s_per_m: 0.7}
    overlays:
      - {label: undamped, set: {dx_N_s_per_m: 0.0, dy_N_s_per_m: 0.0}}
    quoted_critical_values: [0.4]
    quoted_source: "seed, Impact of Viscous Damping (symmetric, read off a plot)"
  - kind: sweep
    name: mu_asymmetric_damping
    parameter: mu
    range: [0.0, 0.6]
    points: 100
    label: "damped dx = 0.5, dy = 1 N s/m"
    set: {dx_N_s_per_m: 0.5, dy_N_s_per_m: 1.0}
    overlays:
      - {label: undamped, set: {dx_N_s_per_m: 0.0, dy_N_s_per_m: 0.0}}
  - kind: map
    name: mu_vs_ky
    description: Spectral abscissa over friction and k_y (undamped); the σ = 0 contour is the discriminant boundary.
    x: {parameter: mu, range: [0.0, 0.6], points: 121}
    y: {parameter: ky_N_per_m, range: [0.0, 30.0], points: 121}
