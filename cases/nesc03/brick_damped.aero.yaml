# The NESC brick of check-case 03: no static aerodynamics (drag 0), pure body-rate
# damping C_lp = C_mq = C_nr = -1 per radian, made non-dimensional with the span
# for roll and yaw (p b/2V, r b/2V) and the chord for pitch (q c/2V).
# C_mq and C_nr are the pure-rate terms (no alpha_dot or beta_dot part), as the
# case specifies them.
format: aerofit-aero-database
version: 1
name: nesc-brick-damped
description: NESC check-case 03 brick, rate damping only
reference:
  length_m: 0.1016             # span b = 1/3 ft
  area_m2: 0.0206449135        # S = 0.22222 ft^2
  roll_length_m: 0.1016        # b
  pitch_length_m: 0.2032       # chord c = 2/3 ft
  yaw_length_m: 0.1016         # b
  rate_nondim: D/2V
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}
static_model: body_axes        # every static coefficient zero
dynamic:
  C_lp: {constant: -1}         # per unit p b/(2V)
  C_mq: {constant: -1}         # per unit q c/(2V)
  C_nr: {constant: -1}         # per unit r b/(2V)
