# Starting guess for the Army-Navy Basic Finner range fit (docs/basic-finner-case.md):
# the truth of truth/basic_finner.aero.yaml with every free value 30-50 % off, errors
# of mixed sign (C_X0 +34 %, C_N_alpha -38 %, C_m_alpha -31 % in magnitude,
# C_mq + C_m_alpha_dot -41 % in magnitude, C_lp +37 % in magnitude).
# Per radian, d = 30 mm, S = pi d^2 / 4, rates by d/(2V). Axisymmetric model about
# the centre of mass (O = CM, 5.5 calibres from the nose).
format: aerofit-aero-database
version: 1
name: basic-finner-m2.375-start
description: starting guess for the Basic Finner range fit (30-50 % off the truth in truth/basic_finner.aero.yaml)
reference:
  length_m: 0.030                 # body diameter d
  area_m2: 7.068583470577035e-4   # pi d^2 / 4
  rate_nondim: D/2V
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}   # O is the CM, 165 mm from the nose
static_model: axisymmetric
static:
  C_A_T: {constant: 0.65}                                     # truth 0.484
  C_N_T: {argument: alpha_t, polynomial_rad: [0.0, 6.5]}      # truth 10.52
  C_m0_T: {argument: alpha_t, polynomial_rad: [0.0, -13.0]}   # truth -18.90
dynamic:
  C_lp: {constant: -25.0}                  # truth -18.3
  C_m_q_plus_alpha_dot: {constant: -180.0} # truth -307; C_n(r - beta_dot) tied to it
