# The low-k_y-edge calibration of the 260 Hz brake moan, on which the seed's TMD claims hold.
#
# Provenance: found while prototyping this project (issue 10) by fitting the 2-DOF model so that
# the seed's TMD stability map and robustness curve come out; calibrated to the same measured mode
# (growth rate +12.8 1/s at 260 Hz, m = 1 kg). It sits BELOW the frequency crossing of the two
# natural frequencies (k_y a little below k_x, light damping d = 26.79 N s/m, about 0.82 % modal
# damping at 260 Hz), whereas problems/brake_moan_260hz.yaml (the seed's ratios 11:20:10 scaled)
# sits above it. On this edge a TMD tuned to the unstable frequency stabilises the moan.
name: seed_tmd_variant
description: >
  The seed's TMD study on the low-k_y-edge model: its TMD map (mass ratio 1-15 % x damping ratio
  1-30 % at tuning ratio 1), its robustness sweep of the k_y drift factor over [0.7, 1.3] with and
  without the 5 % / 10 % TMD, and the three time-domain drift scenarios.
model:
  family: friction_2dof
  normal_force: springs
  parameters:
    m_kg: 1.0
    kx_N_per_m: 2367975.026
    ky_N_per_m: 2215240.636
    kc_N_per_m: 753252.8556
    alpha_deg: 45.0
    mu: 0.1587894052
    dx_N_s_per_m: 26.79150215
    dy_N_s_per_m: 26.79150215
studies:
  - kind: map
    name: tmd_map_tuning_1
    description: >
      The seed's TMD stability map: spectral abscissa over TMD mass ratio and damping ratio, TMD
      on y tuned to 260 Hz (tuning ratio 1). The seed: unstable below about 2-2.5 % mass, stable
      beyond; recommended 5 % mass with 10-15 % damping.
    tmds: [{name: tmd1, dof: y, mass_ratio: 0.05, tuning_ratio: 1.0, damping_ratio: 0.1, reference_frequency_hz: 260.0}]
    x: {parameter: tmd1_mass_ratio, range: [0.01, 0.15], points: 71}
    y: {parameter: tmd1_damping_ratio, range: [0.01, 0.30], points: 59}
  - kind: sweep
    name: drift_no_tmd
    description: Robustness sweep without TMD (the seed's red curve, peak about 35 1/s).
    tmds: []
    parameter: ky_drift
    range: [0.7, 1.3]
    points: 601
  - kind: sweep
    name: drift_reference_tmd
    description: Robustness sweep with the seed's 5 % / 10 % TMD tuned to 260 Hz (the seed's green curve; residual instability above about 1.1).
    tmds: [{name: tmd1, dof: y, mass_ratio: 0.05, tuning_ratio: 1.0, damping_ratio: 0.1, reference_frequency_hz: 260.0}]
    parameter: ky_drift
    range: [0.7, 1.3]
    points: 601
  - kind: monte_carlo
    name: scatter_reference_tmd
    description: >
      Probability of instability with the seed's 5 % / 10 % TMD under scatter: drift factor uniform
      on [0.7, 1.3], friction normal (mean 0.1588, std 0.01), TMD tuning ratio normal (1, 0.02),
      TMD damping ratio lognormal (0.1, 0.02); against the bare host (no TMD).
    tmds: [{name: tmd1, dof: y, mass_ratio: 0.05, tuning_ratio: 1.0, damping_ratio: 0.1, reference_frequency_hz: 260.0}]
    samples: 20000
    random_seed: 1
    parameters:
      - {parameter: ky_drift, distribution: uniform, low: 0.7, high: 1.3}
      - {parameter: mu, distribution: normal, mean: 0.1587894052, std: 0.01}
      - {parameter: tmd1_tuning_ratio, distribution: normal, mean: 1.0, std: 0.02}
      - {parameter: tmd1_damping_ratio, distribution: lognormal, mean: 0.1, std: 0.02}
    executor: {kind: serial}
# The min-max robust design with the same bounds as problems/brake_moan_260hz.yaml, and the
# comparison with the seed's TMD at equal (5 %) mass.
design:
  objective: [min_max_growth, min_mass]
  margin_per_s: 1.0
  reference_frequency_hz: 260.0
  tmds:
    - {name: tmd1, dof: y, mass_ratio: [0.01, 0.15], tuning_ratio: [0.5, 2.0], damping_ratio: [0.01, 0.30]}
  uncertain:
    - {parameter: ky_drift, range: [0.7, 1.3], samples: 21, sampling: chebyshev}
  tolerances: {tuning_ratio: 0.02, damping_ratio: 0.20}
  baselines: {grid_resolution: 21, differential_evolution: true}
  equal_mass_comparison: 0.05
certificates:
  range: [0.7, 1.3]
time_domain:
  designs:
    - name: reference_tmd
      tmds: [{name: tmd1, dof: y, mass_ratio: 0.05, tuning_ratio: 1.0, damping_ratio: 0.1, reference_frequency_hz: 260.0}]
  runs:
    - {name: constant_sinusoidal, duration_s: 4.0, initial_displacement_m: {y: 0.001},
       variations: [{parameter: ky_N_per_m, preset: constant_sinusoidal}], designs: [no_tmd, reference_tmd, min_max_growth]}
    - {name: progressive, duration_s: 4.0, initial_displacement_m: {y: 0.001},
       variations: [{parameter: ky_N_per_m, preset: progressive}], designs: [no_tmd, reference_tmd, min_max_growth]}
    - {name: progressive_regressive, duration_s: 4.0, initial_displacement_m: {y: 0.001},
       variations: [{parameter: ky_N_per_m, preset: progressive_regressive}], designs: [no_tmd, reference_tmd, min_max_growth]}
# Probability of instability under scatter (issue 11): drift, friction and TMD tolerances.
