# The seed's nondimensional TMD section made a tool: reference frequency w0 = sqrt(ky/m),
# tau = w0 t, stiffness ratios Kx, Ks, KN, damping D = d/(m w0), TMD mass ratio and tuning.
# The calibrated 260 Hz brake-moan model (same calibration as brake_moan_260hz.yaml) is reduced to
# its Pi groups and marked on the Pi1-Pi2 stability map; the seed's claim that Pi1 = mu KN and
# Pi2 = w1/w2 alone govern the instability is tested by varying the other parameters at fixed
# (Pi1, Pi2), and the missing group is shown to collapse the data.
name: nondimensional_pi_map
description: >
  Nondimensional form, Pi groups and design maps of the calibrated brake-moan model, with the
  collapse test of the seed's two-group claim.
model:
  family: friction_2dof
  normal_force: springs
  parameters: {m_kg: 1.0, kx_N_per_m: 11.0, ky_N_per_m: 20.0, kc_N_per_m: 10.0, alpha_deg: 45.0, mu: 0.3}
calibration:
  target: {frequency_hz: 260.0, growth_rate_per_s: 12.8}
  free:
    - {parameterisation: stiffness_scale, bounds: [1.0e3, 1.0e7]}
    - {parameter: mu, bounds: [0.0, 1.0]}
  structural_damping: {modal_damping_ratio: 0.01}
nondimensional:
  pi1_range: [0.0, 1.0]
  pi2_range: [0.5, 1.5]
  # At tuning ratio 1 (260 Hz) no TMD stabilises this model; 0.85 shows the stable region.
  tuning_ratio: 0.85
  mass_ratio_range: [0.002, 0.1]
  damping_ratio_range: [0.0, 0.1]
  marks:
    - {label: "seed base model (mu = 0.5)", pi1: 0.625, pi2: 0.8}
