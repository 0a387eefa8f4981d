# A disc-brake-like finite-element model (scikit-fem; generator: data/make_fe_disc_brake.py):
# a clamped annular steel disc and a friction-material pad sector pressed on its rim by contact
# springs with friction coupling, 16,450 DOFs, exported as Matrix Market files. At mu = 0.4 two
# real modes (6526 and 7088 Hz) have merged into one unstable complex pair near 6.8 kHz.
name: fe_disc_brake
description: >
  Complex eigenvalue analysis of a 16,450-DOF disc-and-pad FE model as a CEA run does it (real modes
  up to 3x the squeal frequency, projection, complex modes, each unstable mode checked on the full
  sparse model), TMD placement by the unstable mode's participation and by designed worst case, a
  robust min-max TMD design on the reduced model with a static attachment mode at the TMD's DOF,
  and every design re-checked on the full model.
model:
  family: fe
  files:
    M: data/fe_disc_brake/M.mtx
    D: data/fe_disc_brake/D.mtx
    K_s: data/fe_disc_brake/K_s.mtx
    K_f: data/fe_disc_brake/K_f.mtx
  dof_names: data/fe_disc_brake/dof_names.txt
  coordinates: data/fe_disc_brake/coordinates.csv
  mu: 0.4
  reference_frequency_hz: 6811.6
  # CEA on the real modes up to 3x the squeal frequency; the designer's reduced model keeps those up
  # to 2x (13 of 26) with the full model's unstable shape in its basis, so the nominal unstable
  # eigenvalue stays exact, and every design is re-checked on the full model.
  reduction: {max_frequency_hz: 20500.0, max_modes: 80, design_max_frequency_hz: 13700.0}
  placement: {candidates: auto, top: 6, design_top: 2}
design:
  objective: min_max_growth
  margin_per_s: 0.0
  reference_frequency_hz: 6811.6
  tmds:
    - {name: tmd1, dof: pad_n0.uy, mass_ratio: [0.01, 0.30], tuning_ratio: [0.5, 3.0], damping_ratio: [0.01, 0.30]}
  uncertain:
    - {parameter: stiffness_scale, range: [0.97, 1.03], samples: 11, sampling: chebyshev}
  baselines: {enabled: false}
# The time-domain check on the reduced model (CVODES): a 1 um pad displacement, 50 ms (340 periods
# of the squeal), nominal and at the drift edge. Without a TMD it diverges (1e6 x after about
# ln(1e6) / 1095 1/s = 13 ms of pure growth; 17 ms as run, since the displacement excites the
# unstable mode only in part); the design must decay.
time_domain:
  runs:
    - {name: nominal, duration_s: 0.05, initial_displacement_m: {pad_n0.uy: 1.0e-6}, designs: [no_tmd, min_max_growth]}
    - {name: soft_edge, duration_s: 0.05, set: {stiffness_scale: 0.97}, initial_displacement_m: {pad_n0.uy: 1.0e-6},
       designs: [no_tmd, min_max_growth]}
