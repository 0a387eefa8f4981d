# The chain identify -> calibrate from a recording: the calibration target is the dominant growing
# mode identified from problems/data/brake_moan_260hz.wav (synthetic: 260 Hz at +12.8 1/s with a
# second decaying mode at 410 Hz, a DC offset and 20 dB noise; see make_synthetic_moan.py).
name: brake_moan_from_signal
description: >
  Calibrate the seed's 2-DOF shape (11:20:10 scaled, friction free, 1 % modal damping) to the mode
  identified from a WAV recording, and show the drift sensitivity of the calibrated model.
model:
  family: friction_2dof
  parameters: {m_kg: 1.0, kx_N_per_m: 11.0, ky_N_per_m: 20.0, kc_N_per_m: 10.0, alpha_deg: 45.0, mu: 0.3}
calibration:
  target: {signal: data/brake_moan_260hz.wav}
  free:
    - {parameterisation: stiffness_scale, bounds: [1.0e3, 1.0e7]}
    - {parameter: mu, bounds: [0.0, 1.0]}
  structural_damping: {modal_damping_ratio: 0.01}
studies:
  - kind: sweep
    name: drift_no_tmd
    parameter: ky_drift
    range: [0.7, 1.3]
    points: 301
