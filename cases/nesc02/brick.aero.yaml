# The NESC brick of check-case 02: no aerodynamics. Every coefficient is zero (a
# curve that is not given is zero); the reference geometry is the brick's, as in
# case 03, so that the two cases differ only in their damping.
format: aerofit-aero-database
version: 1
name: nesc-brick-no-aero
description: NESC check-case 02 brick, all aerodynamic coefficients zero
reference:
  length_m: 0.1016             # span b = 1/3 ft
  area_m2: 0.0206449135        # S = 0.22222 ft^2
  roll_length_m: 0.1016        # b
  pitch_length_m: 0.2032       # chord c = 2/3 ft
  yaw_length_m: 0.1016         # b
  rate_nondim: D/2V
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}
static_model: body_axes
