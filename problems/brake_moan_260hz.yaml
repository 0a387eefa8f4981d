# Brake moan at 260 Hz: the seed's calibration ("Model Calibration") and TMD design.
#
# Shape: the seed's stiffness ratios kx : ky : kc = 11 : 20 : 10 (m = 1 kg, coupling spring at
# 45 deg, normal force from the y springs), scaled by ONE factor so the ratios are kept; the friction
# coefficient is free. Target: the measured unstable mode, 260 Hz with growth rate +12.8 1/s.
# Structural damping: 1 % modal damping on both DOFs at 260 Hz, d = 2 * 0.01 * m * (2 pi 260)
# = 32.67 N s/m. The seed does not state its own damping; this is our explicit choice, and the
# conclusions depend on it (see the report).
name: brake_moan_260hz
description: >
  Calibrate the seed's 2-DOF friction oscillator to the measured 260 Hz brake moan (+12.8 1/s),
  then design a robust tuned mass damper against stiffness drift.
model:
  family: friction_2dof
  normal_force: springs
  parameters:
    m_kg: 1.0
    kx_N_per_m: 11.0
    ky_N_per_m: 20.0
    kc_N_per_m: 10.0
    alpha_deg: 45.0
    mu: 0.3
# The recording the target comes from (a synthetic stand-in made by problems/data/make_synthetic_moan.py):
# its dominant growing mode is identified and compared with the target below.
identify:
  - {signal: data/brake_moan_260hz.csv, channel: accel_m_per_s2}
calibration:
  target: {frequency_hz: 260.0, growth_rate_per_s: 12.8}
  free:
    - {parameterisation: stiffness_scale, bounds: [1.0e3, 1.0e7]}
    - {parameter: mu, bounds: [0.0, 1.0]}
  structural_damping: {modal_damping_ratio: 0.01}
  multistart: 8
studies:
  - kind: sweep
    name: drift_no_tmd
    description: Growth rate of the calibrated model (no TMD) against the stiffness drift factor r (ky = r ky_nominal), the seed's robustness axis.
    parameter: ky_drift
    range: [0.7, 1.3]
    points: 601
# Robust TMD design on the calibrated model: the TMD (on y) whose worst growth rate over the
# stiffness drift r in [0.7, 1.3] (ky = r ky_calibrated, as in the seed's robustness study) is
# smallest, and the lightest TMD that keeps every drift and tolerance scenario decaying at
# >= 1 1/s. Manufacturing tolerances (tuning +-2 %, damping +-20 %) are scenarios too.
design:
  objective: [min_max_growth, min_mass]
  margin_per_s: 1.0
  reference_frequency_hz: 260.0
  tmds:
    - {name: tmd1, dof: y, mass_ratio: [0.01, 0.15], tuning_ratio: [0.5, 2.0], damping_ratio: [0.01, 0.30]}
  uncertain:
    - {parameter: ky_drift, range: [0.7, 1.3], samples: 21, sampling: chebyshev}
  tolerances: {tuning_ratio: 0.02, damping_ratio: 0.20}
  verification: {dense_points: 2001}
  multistart: 3
  baselines: {grid_resolution: 21, differential_evolution: true}
certificates:
  parameter: ky_drift
  range: [0.7, 1.3]
# Periodic drift r(t) = 1 + a sin(2 pi f t) (the seed's "constant sinusoidal oscillation") is
# decided by Floquet multipliers: a map over amplitude and frequency for the min_max_growth TMD (the
# time-domain section adds the exponent at a = 0.3, f = 1 Hz for every design).
floquet:
  - name: periodic_drift
    design: min_max_growth
    parameter: ky_N_per_m
    kind: factor
    amplitudes: {range: [0.0, 0.3], points: 7}
    frequencies_hz: {range: [0.5, 20.0], points: 9}
