# The default case: one shot of the synthetic 70-degree capsule (docs/capsule-case.md)
# through a 200 m reduced-pressure ballistic range, launched at Mach 2.9 with a total
# angle of attack of 10 deg. Output at a station every 5 m.
name: capsule_shot4
description: truth of range shot 4 of the capsule range test (made with aerofit simulate --range-data)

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
  alpha_t_deg: 12
  phi_alpha_t_deg: 200
  # Attitude that puts the velocity along X_P (level, down-range) at this alpha_T,
  # phi_aT: theta = alpha = atan2(sin aT cos phi_aT, cos aT), psi = -beta =
  # -asin(sin aT sin phi_aT) (eqs 70-71), phi = 0.
  psi_deg: 4.07774363920877
  theta_deg: -11.2954883891576
  phi_deg: 0
  p_deg_s: -286.479
  q_deg_s: 0
  r_deg_s: 0

output:
  t_end_s: 0.5
  stations_x_m: [0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30, 32, 34, 36, 38, 40, 42, 44, 46, 48, 50, 52, 54, 56, 58, 60, 62, 64, 66, 68, 70, 72, 74, 76, 78, 80, 82, 84, 86, 88, 90, 92, 94, 96, 98, 100, 102, 104, 106, 108, 110, 112, 114, 116, 118, 120, 122, 124, 126, 128, 130, 132, 134, 136, 138, 140, 142, 144, 146, 148, 150, 152, 154, 156, 158, 160, 162, 164, 166, 168, 170, 172, 174, 176, 178, 180, 182, 184, 186, 188, 190, 192, 194, 196, 198, 200]
  stop_after_last_station: true
  stop_at_ground: true

settings:
  attitude: quaternion
  formulation: exact
  integrator: dop853           # 8th order: the cheapest at this accuracy over ~26 cycles
  relative_tolerance: 1.0e-12
  absolute_tolerance: 1.0e-14
