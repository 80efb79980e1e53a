# The synthetic sounding-rocket boost (README.md): reconstruct the flight of a 0.15 m
# rocket from its rail exit (0.4 s after ignition, 25 m/s) through the burn (to 2.7 s)
# and 4.3 s of coast, in the 6-DOF mode with the motor in the equations of motion
# (docs/model.md, "The motor"): its mass, centre of mass and inertia over the burn,
# the thrust along its misaligned line, the jet damping. The motor is held (the
# kinematic mode fits a thrust scale and ignition; docs/kinematic.md). Free: C_A_T at
# Mach 0.2, 0.35 and 0.5, started 10-20 % high, and the IMU's biases.
# The data boost.csv were made in this folder from truth/ with make_data.sh.
name: boost_rocket
description: synthetic sounding rocket from the rail exit through the burn to 7 s, 6-DOF with the motor held
mode: six_dof
vehicle:
  mass_kg: 20
  ixx_kg_m2: 0.06
  iyy_kg_m2: 6.0
  izz_kg_m2: 6.0
  centre_of_mass_m: {xi_m: -1.0, eta_m: 0, zeta_m: 0}
environment:
  gravity: {preset: earth}
  atmosphere: {model: us1976}
aero: start.aero.yaml
motor:
  thrust: {file: thrust.csv}
  propellant_mass_kg: 6
  propellant_centre_m: {xi_m: -1.5}
  propellant_inertia_kg_m2: {ixx: 0.02, iyy: 0.4}
  nozzle_xi_m: -2.0
  misalignment_deg: {pitch: 0.1}
  ignition_s: {initial: 0}
free:
  - {coefficient: C_A_T, terms: [1, 2, 3]}   # Mach 0.2, 0.35, 0.5 (flown: 0.07-0.40)
biases: {gyro: true, accelerometer: true}
segments: {count: 4}
sigmas:
  x_m: 3
  y_m: 3
  z_m: 3
  p_deg_s: 0.02
  q_deg_s: 0.02
  r_deg_s: 0.02
  ax_m_s2: 0.05
  ay_m_s2: 0.05
  az_m_s2: 0.05
# The rail-exit state as the launch plan gives it (the truth: 25 m/s, alpha_T 1 deg,
# heading 30 deg, 80 deg up, rolling at 30 deg/s).
initial_state:
  t0_s: 0.4
  position_m: {x_m: 0, y_m: 0, altitude_m: 3}
  speed_m_s: 24
  alpha_deg: 0
  beta_deg: 0
  psi_deg: 30
  theta_deg: 80
  phi_deg: 0
  p_deg_s: 0
  q_deg_s: 0
  r_deg_s: 0
flights:
  - {id: boost, data: boost.csv}
