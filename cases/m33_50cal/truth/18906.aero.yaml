# .50 Ball M33, round 18906, Mach 0.989: McCoy Table 2
# Source: McCoy, BRL-MR-3810, Table 2 (see make_case.py).
format: aerofit-aero-database
version: 1
name: m33-18906-truth
description: ".50 Ball M33, round 18906, Mach 0.989: McCoy Table 2"
source: McCoy BRL-MR-3810 Table 2 (DTIC ADA219106)
reference:
  length_m: 0.01295                   # d
  area_m2: 0.00013171323549716055   # pi d^2 / 4
  rate_nondim: D/V                # McCoy's CMQ and CMPA as printed
  damping_rates: aeroballistic   # McCoy's complex-yaw rates (docs/model.md, "The non-rolling frame")
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}
static_model: axisymmetric
static:
  C_A_T: {constant: 0.316845}                                    # zero-yaw C_A
  C_N_T: {argument: alpha_t, polynomial_rad: [0.0, 1.7715]}   # C_N_alpha = CLA + CD
  C_m0_T: {argument: alpha_t, polynomial_rad: [0.0, 4.2400]}  # CMA (> 0: statically unstable)
dynamic:
  C_lp: {constant: -0.025}
  C_m_q_plus_alpha_dot: {constant: 1.0}   # CMQ, per q d/V
  C_n_r_minus_beta_dot: {constant: 1.0}
  C_n_p_alpha: {constant: -0.41}           # CMPA, per p d/V (McCoy's sign)
  C_Y_p_alpha: {constant: 0.0}
