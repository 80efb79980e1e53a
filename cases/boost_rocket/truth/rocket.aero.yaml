format: aerofit-aero-database
version: 1
name: sounding-rocket
description: truth of the synthetic sounding-rocket boost (cases/boost_rocket)
source: synthetic, cases/boost_rocket/README.md
reference:
  length_m: 0.15
  area_m2: 0.017671458676442587
  rate_nondim: D/2V
  centre_of_mass_m: {xi_m: -1.0, eta_m: 0, zeta_m: 0}
static_model: axisymmetric
static:
  C_A_T: {table: rocket.C_A_T.csv}
  C_N_T: {polynomial_rad: [0, 10], argument: alpha_t}
  C_m0_T: {polynomial_rad: [0, -86.66666666666667], argument: alpha_t}
dynamic:
  C_lp: {constant: -2.0}
  C_m_q_plus_alpha_dot: {constant: -150}
  C_n_r_minus_beta_dot: {constant: -150}
