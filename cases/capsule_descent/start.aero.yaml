# Starting database of the capsule descent reconstruction (docs/capsule-descent-case.md):
# the truth of truth/capsule_descent.aero.yaml with every free value 20-40 % off —
# C_A_T 20-40 % high (rising with Mach), C_m(q + alpha_dot) 20-40 % small in
# magnitude (so the transonic instability is underpredicted), C_m0_T at alpha_t =
# 10 deg 25 % less stable. The curves the case does not free (C_N_T, the other
# C_m0_T nodes, C_lp) are the truth, as from a wind tunnel or CFD.
# Per radian, D = 1 m, S = pi D^2 / 4, rates by D/(2V). Axisymmetric model about O,
# the axis point at the centre-of-mass station.
format: aerofit-aero-database
version: 1
name: capsule-descent-start
description: starting guess for the capsule descent reconstruction (20-40 % off the truth in truth/capsule_descent.aero.yaml)
source: synthetic, docs/capsule-descent-case.md
reference:
  length_m: 1.0
  area_m2: 0.7853981633974483   # pi D^2 / 4
  rate_nondim: D/2V
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.004}
static_model: axisymmetric
static:
  C_A_T: {table: start.C_A_T.csv}      # Mach, 9 nodes 0.6 to 3.5: free
  C_N_T: {table: start.C_N_T.csv}      # (Mach, alpha_t): the truth, not free
  C_m0_T: {table: start.C_m0_T.csv}    # (Mach, alpha_t): the alpha_t = 10 deg nodes free
dynamic:
  C_lp: {constant: -0.01}              # the truth, not free
  C_m_q_plus_alpha_dot: {table: start.C_m_q_plus_alpha_dot.csv}   # Mach, 9 nodes: free
  # C_n_r_minus_beta_dot not given: tie_yaw_to_pitch in the case makes it this curve
