# The default case: one shot of the synthetic 70-degree capsule (docs/capsule-case.md)
# through a 200 m reduced-pressure ballistic range, launched at Mach 2.9 with a total
# angle of attack of 10 deg. Output at a station every 5 m.
name: capsule
description: synthetic 70-degree sphere-cone capsule, one ballistic-range shot

vehicle:
  mass_kg: 0.092
  ixx_kg_m2: 2.4e-6
  iyy_kg_m2: 1.9e-6
  izz_kg_m2: 1.9e-6
  ixy_kg_m2: 0
  ixz_kg_m2: 0
  iyz_kg_m2: 0
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.00025}   # 1 % of D below the axis

environment:
  gravity: {preset: earth}
  atmosphere: {model: constant, rho_kg_m3: 0.5, speed_of_sound_m_s: 343.0}

aero: capsule.aero.yaml

initial_state:
  t0_s: 0
  position_m: {x_m: 0, y_m: 0, altitude_m: 3.0}   # the line of flight, 3 m above the floor
  speed_m_s: 1000
  alpha_t_deg: 10
  phi_alpha_t_deg: 30
  # Attitude that puts the velocity along X_P (level, down-range) at this alpha_T,
  # phi_aT: theta = alpha = atan2(sin aT cos phi_aT, cos aT), psi = -beta =
  # -asin(sin aT sin phi_aT) (eqs 70-71), phi = 0.
  psi_deg: -4.980925321928871
  theta_deg: 8.682203901046167
  phi_deg: 0
  p_deg_s: 300
  q_deg_s: 0
  r_deg_s: 0

output:
  t_end_s: 0.5
  stations_x_m: [5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70, 75, 80, 85, 90, 95, 100, 105, 110, 115, 120, 125, 130, 135, 140, 145, 150, 155, 160, 165, 170, 175, 180, 185, 190, 195, 200]
  stop_after_last_station: true
  stop_at_ground: true

settings:
  attitude: quaternion
  formulation: exact
  integrator: vern9            # Verner 9(8): the cheapest at this accuracy over ~26 cycles
  relative_tolerance: 1.0e-10
  absolute_tolerance: 1.0e-13
