# Truth of range shot 5 of the Army-Navy Basic Finner case (docs/basic-finner-case.md):
# Mach 2.375 in a constant sea-level range, total angle of attack 3 deg at
# phi_aT = -120 deg, spinning at 1200 deg/s. A station every 4 m, 0 to 200 m.
# The range data shot5.csv was made from it with (in cases/basic_finner/):
#   aerofit simulate truth/shot5.yaml -o out/shot5 --range-data shot5.csv --shot-id shot5 \
#     --noise-seed 205 --sigma-position-m 0.0005 --sigma-angle-deg 0.2
name: basic_finner_shot5
description: truth of range shot 5 of the Basic Finner range test (made with aerofit simulate --range-data)

vehicle:
  mass_kg: 1.5894
  ixx_kg_m2: 1.92e-4
  iyy_kg_m2: 9.785e-3
  izz_kg_m2: 9.785e-3
  ixy_kg_m2: 0
  ixz_kg_m2: 0
  iyz_kg_m2: 0
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}   # the moment reference is the CM, 5.5 calibres from the nose

environment:
  gravity: {preset: earth}
  atmosphere: {model: constant, rho_kg_m3: 1.225, speed_of_sound_m_s: 340.29}

aero: basic_finner.aero.yaml

initial_state:
  t0_s: 0
  position_m: {x_m: 0, y_m: 0, altitude_m: 1.5}   # the line of flight, 1.5 m above the floor
  speed_m_s: 808.18875   # Mach 2.375 x 340.29 m/s
  alpha_t_deg: 3
  phi_alpha_t_deg: -120
  # Attitude that puts the velocity along X_P (level, down-range) at this alpha_T,
  # phi_aT: theta = alpha = atan2(sin aT cos phi_aT, cos aT), psi = -beta =
  # -asin(sin aT sin phi_aT) (eqs 70-71), phi = 0.
  psi_deg: 2.597779195043735
  theta_deg: -1.5010287887835094
  phi_deg: 0
  p_deg_s: 1200
  q_deg_s: -150
  r_deg_s: -250

output:
  t_end_s: 0.5
  stations_x_m: [0, 4, 8, 12, 16, 20, 24, 28, 32, 36, 40, 44, 48, 52, 56, 60, 64, 68, 72, 76, 80, 84, 88, 92, 96, 100, 104, 108, 112, 116, 120, 124, 128, 132, 136, 140, 144, 148, 152, 156, 160, 164, 168, 172, 176, 180, 184, 188, 192, 196, 200]
  stop_after_last_station: true
  stop_at_ground: true

settings:
  attitude: quaternion
  formulation: exact
  integrator: dop853
  relative_tolerance: 1.0e-12
  absolute_tolerance: 1.0e-14
