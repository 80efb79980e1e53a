# Synthetic aero database of the default capsule (docs/capsule-case.md): a 70-degree
# sphere-cone range model, D = 25 mm. Physically plausible, not measured.
# Axisymmetric model, eqs (78)-(87): coefficients about the model origin O, on the
# axis at the centre-of-mass station; the CM sits 0.25 mm below the axis.
format: aerofit-aero-database
version: 1
name: capsule-70deg-start
description: starting guess for the capsule range fit (about 40 % off the truth in truth/capsule.aero.yaml)
reference:
  length_m: 0.025                 # maximum diameter D
  area_m2: 4.908738521234052e-4   # pi D^2 / 4
  rate_nondim: D/2V
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.00025}
static_model: axisymmetric
static:
  C_A_T: {argument: alpha_t, polynomial_rad: [1.2, 0.0, -0.35]}
  C_N_T: {argument: alpha_t, polynomial_rad: [0.0, 0.14]}
  C_m0_T: {argument: alpha_t, polynomial_rad: [0.0, -0.56, 0.0, 0.30]}
dynamic:
  C_lp: {constant: -0.014}
  # Destabilising near alpha = 0, damping beyond 6.3 deg: a limit cycle.
  C_m_q_plus_alpha_dot: {argument: alpha, polynomial_rad: [0.18, 0.0, -35.0]}
  C_n_r_minus_beta_dot: {argument: beta, polynomial_rad: [0.18, 0.0, -35.0]}
