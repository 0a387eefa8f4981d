# The seed's time-domain studies of the 2-DOF base model ("Time-Domain Verification of Stability",
# "Nonlinear and Time-Variant Analysis"): stable, critical and unstable friction; the geometric
# nonlinear model at mu = 0.5; k_y(t) oscillating across the stability boundary at mu = 0.5.
name: seed_time_domain
description: >
  Time-domain checks of the seed's eigenvalue predictions on its base model (m = 1 kg, kx = 11,
  ky = 20, k = 10 N/m, undamped). Critical friction 181/500 = 0.362 exactly; the k_y threshold at
  mu = 0.5 is 16 + sqrt(85) = 25.2195 N/m (the seed reads 25.15).
model:
  family: friction_2dof
  parameters: {m_kg: 1.0, kx_N_per_m: 11.0, ky_N_per_m: 20.0, kc_N_per_m: 10.0, alpha_deg: 45.0}
time_domain:
  runs:
    - {name: stable_mu_0p2, duration_s: 40.0, set: {mu: 0.2}, initial_displacement_m: {x: 0.001},
       description: "mu = 0.2 < mu_crit: bounded beating of two modes"}
    - {name: critical_mu_0p362, duration_s: 100.0, set: {mu: 0.362}, initial_displacement_m: {x: 0.001},
       description: "mu = mu_crit = 181/500: a double defective eigenvalue, linear growth"}
    - {name: unstable_mu_0p4, duration_s: 40.0, set: {mu: 0.4}, initial_displacement_m: {x: 0.001},
       description: "mu = 0.4 > mu_crit: exponential growth at sigma = 0.2403 1/s"}
    - {name: geometric_nonlinear_mu_0p5, model: geometric_nonlinear, duration_s: 60.0, set: {mu: 0.5},
       initial_displacement_m: {x: 0.01}, anchor_distance_m: 1.0,
       description: "coupling angle beta follows the mass (anchor 1 m away); the seed gives no anchor distance"}
    - name: ky_oscillating_mu_0p5
      duration_s: 40.0
      set: {mu: 0.5}
      initial_displacement_m: {x: 0.001}
      variations:
        - {parameter: ky_N_per_m, kind: absolute, expression: "25 + 5*sin(2*pi*t)"}
      description: "k_y(t) = 25 + 5 sin(2 pi t) N/m crosses the boundary 25.2195 N/m"
floquet:
  - name: seed_ky_oscillation
    parameter: ky_N_per_m
    kind: absolute
    r0: 25.0
    set: {mu: 0.5}
    point: {amplitude: 5.0, frequency_hz: 1.0}
    amplitudes: {range: [0.0, 8.0], points: 17}
    frequencies_hz: {range: [0.1, 3.0], points: 17}
