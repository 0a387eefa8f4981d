# Calibration is not unique (issue 10): the seed's shape 11:20:10 with friction FIXED at 0.5 and
# two free parameters, one stiffness scale and the k_y/k_x shape factor (ky_ratio multiplies ky).
# Both edges of the mode-coupling window reproduce the measured 260 Hz / +12.8 1/s mode: one
# branch below the crossing of the two natural frequencies, one above it. The robust design runs
# on each branch and the report warns where the recommendations disagree.
name: brake_moan_branches
description: >
  Two calibration branches of the 260 Hz brake moan (friction fixed at 0.5, stiffness scale and
  k_y/k_x shape free), the robust TMD designed on each, and the comparison.
model:
  family: friction_2dof
  normal_force: springs
  parameters: {m_kg: 1.0, kx_N_per_m: 11.0, ky_N_per_m: 20.0, kc_N_per_m: 10.0, alpha_deg: 45.0, mu: 0.5}
calibration:
  target: {frequency_hz: 260.0, growth_rate_per_s: 12.8}
  free:
    - {parameterisation: stiffness_scale, bounds: [1.0e4, 1.0e6]}
    - {parameterisation: ky_ratio, bounds: [0.2, 2.0]}
  structural_damping: {modal_damping_ratio: 0.01}
  multistart: 12
  select: above_crossing
  design_branches: all
design:
  objective: min_max_growth
  reference_frequency_hz: 260.0
  tmds:
    - {name: tmd1, dof: y, mass_ratio: [0.01, 0.15], tuning_ratio: [0.5, 2.0], damping_ratio: [0.01, 0.30]}
  uncertain:
    - {parameter: ky_drift, range: [0.7, 1.3], samples: 21, sampling: chebyshev}
  baselines: {grid_resolution: 11, differential_evolution: false}
certificates:
  range: [0.7, 1.3]
  lmi: {enabled: false}
