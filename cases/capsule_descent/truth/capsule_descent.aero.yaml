# Truth of the synthetic capsule descent (docs/capsule-descent-case.md): a 70-degree
# sphere-cone entry capsule of diameter D = 1 m. The coefficients are synthetic but
# plausible, shaped after published curves of 70-degree capsules (Viking,
# Pathfinder, MSL): axial force with its drag rise through Mach 1, a small normal
# force, a statically stable pitching moment, and the pitch damping that turns
# destabilising at low supersonic and transonic Mach, as blunt capsules' does.
# Per radian, S = pi D^2 / 4, rates non-dimensionalised by D/(2V). Axisymmetric
# model about O, the point on the axis at the centre-of-mass station; the centre of
# mass is 4 mm (0.4 % of D) off the axis, which trims the capsule at about 2-3 deg.
format: aerofit-aero-database
version: 1
name: capsule-descent-truth
description: truth of the synthetic capsule descent (cases/capsule_descent)
source: synthetic, docs/capsule-descent-case.md
reference:
  length_m: 1.0
  area_m2: 0.7853981633974483   # pi D^2 / 4
  rate_nondim: D/2V
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.004}
static_model: axisymmetric
static:
  C_A_T: {table: capsule_descent.C_A_T.csv}      # Mach, 9 nodes 0.6 to 3.5
  C_N_T: {table: capsule_descent.C_N_T.csv}      # (Mach, alpha_t), 5 x 5 nodes
  C_m0_T: {table: capsule_descent.C_m0_T.csv}    # (Mach, alpha_t), 5 x 5 nodes
  # C_l0_T not given: zero
dynamic:
  C_lp: {constant: -0.01}
  C_m_q_plus_alpha_dot: {table: capsule_descent.C_m_q_plus_alpha_dot.csv}   # Mach, 9 nodes
  C_n_r_minus_beta_dot: {table: capsule_descent.C_m_q_plus_alpha_dot.csv}   # the same: axisymmetric
