# The seed study's claims, checked one by one (issue 9 item 2, issue 10 item 4).
#
# The model is the seed's base model (table "Base Model Parameters": m = 1 kg, kx = 11, ky = 20,
# k = 10 N/m, coupling spring at 45 deg, undamped; normal force from the y springs), called
# seed_base in the claims. The claims section checks every checkable statement of the seed on the
# host it refers to: seed_base for the mechanism sections, and for the TMD sections both
# brake_moan_260hz (the host of problems/brake_moan_260hz.yaml, calibrated by that problem's own
# calibration section) and seed_tmd_variant (the low-k_y-edge host of
# problems/seed_tmd_variant.yaml). `alternatives: true` recomputes the main conclusions under the
# modelling choices the seed leaves open (structural damping 0.5 / 1 / 2 %, TMD tuning, which
# stiffness the drift acts on, anchor distance of the geometric model).
name: seed_study
description: >
  The seed study's quantitative and qualitative claims beside tmd_design's values under the stated
  models, with a verdict for each and the effect of the seed's unstated modelling choices.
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
# The TMD claims are checked on the hosts of two other shipped problems, loaded as those problems
# define them (file names relative to this file's folder).
claims:
  enabled: true
  alternatives: true
  main_problem: brake_moan_260hz.yaml
  variant_problem: seed_tmd_variant.yaml
