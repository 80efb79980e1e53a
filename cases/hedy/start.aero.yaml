# Starting database of the Hedy coast reconstruction (cases/hedy/README.md). Axisymmetric
# model about the centre of mass at burnout (1.813 m from the tail, the published dry
# value), reference length the body diameter 0.1328 m, area pi D^2 / 4, rates by D/(2V).
# Only C_A_T(Mach) is free; the others are round estimates of a four-fin rocket of this
# size (Barrowman-like: C_N_alpha about 12 per rad, a static margin of about 2 calibres,
# pitch damping from the fins' lever arm, C_m(q) = -2 C_N_alpha,fins (l_fins / D)^2),
# held: the coast flies near zero incidence, where they barely enter the axial channel.
format: aerofit-aero-database
version: 1
name: hedy-start
description: starting guess for the Hedy coast reconstruction (C_A_T free; the rest held estimates)
source: round estimates, cases/hedy/README.md
reference:
  length_m: 0.1328
  area_m2: 0.013851065197670585   # pi D^2 / 4
  rate_nondim: D/2V
  centre_of_mass_m: {xi_m: 1.813, eta_m: 0, zeta_m: 0}
static_model: axisymmetric
static:
  C_A_T: {table: start.C_A_T.csv}
  C_N_T: {polynomial_rad: [0, 12.0], argument: alpha_t}
  C_m0_T: {polynomial_rad: [0, -24.0], argument: alpha_t}
dynamic:
  C_lp: {constant: -5.0}
  C_m_q_plus_alpha_dot: {constant: -2000.0}
