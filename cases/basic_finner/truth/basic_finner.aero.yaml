# Army-Navy Basic Finner at Mach 2.375: the multiple-fit values of DREV-TM-9703 as
# truth (docs/basic-finner-case.md). Per radian, reference length d = 30 mm,
# reference area pi d^2 / 4, rates non-dimensionalised by d/(2V).
# Axisymmetric model, eqs (78)-(87), linear in alpha_T: C_N_T = C_N_alpha alpha_T,
# C_m0_T = C_m_alpha alpha_T. The moment reference (model origin O) is the centre of
# mass, on the axis 5.5 calibres (165 mm) from the nose, so xi = eta = zeta = 0 and
# C_m0_T is the pitching moment about the CM.
format: aerofit-aero-database
version: 1
name: basic-finner-m2.375-truth
description: Army-Navy Basic Finner, Mach 2.375, DREV-TM-9703 multiple-fit values (C_X0, C_N_alpha, C_m_alpha, C_mq + C_m_alpha_dot, C_lp)
source: DREV-TM-9703 (Mach 2.375 multiple fit); see docs/basic-finner-case.md
reference:
  length_m: 0.030                 # body diameter d
  area_m2: 7.068583470577035e-4   # pi d^2 / 4
  rate_nondim: D/2V
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}   # O is the CM, 165 mm from the nose
static_model: axisymmetric
static:
  C_A_T: {constant: 0.484}                                    # C_X0
  C_N_T: {argument: alpha_t, polynomial_rad: [0.0, 10.52]}    # C_N_alpha
  C_m0_T: {argument: alpha_t, polynomial_rad: [0.0, -18.90]}  # C_m_alpha about the CM
dynamic:
  C_lp: {constant: -18.3}
  C_m_q_plus_alpha_dot: {constant: -307.0}
  C_n_r_minus_beta_dot: {constant: -307.0}   # axisymmetric: the same as pitch
