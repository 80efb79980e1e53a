# NASA NESC atmospheric check-case 02: tumbling brick, no damping
# (NASA/TM-2015-218675; reference outputs in shared/checkcases/nesc/, not copied here).
# Verifies the rotational equations and attitude kinematics: a brick with no
# aerodynamics, released at rest at 30,000 ft with body rates (10, 20, 30) deg/s.
# Converted from US customary units: 1 ft = 0.3048 m, 1 slug = 14.5939029 kg,
# 1 slug ft^2 = 1.35581795 kg m^2.
name: nesc02
description: NESC check-case 02, tumbling brick without damping (SI)

vehicle:
  mass_kg: 2.26796189          # 0.155404754 slug
  ixx_kg_m2: 0.00256821748     # 0.00189422 slug ft^2
  iyy_kg_m2: 0.00842101105     # 0.006211019 slug ft^2
  izz_kg_m2: 0.00975465595     # 0.007194665 slug ft^2
  ixy_kg_m2: 0
  ixz_kg_m2: 0
  iyz_kg_m2: 0
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}

environment:
  # The NESC tools fly a rotating WGS-84 Earth with J2 gravity; aerofit's planet is
  # flat and non-rotating. The brick starts at rest relative to the rotating Earth,
  # so the gravity it feels there is the J2 gravity at 9144 m on the equator (the
  # reference files' localGravity, 32.1065364 ft/s^2 = 9.786072 m/s^2) less the
  # centrifugal omega_E^2 (R_eq + h) = 0.033966 m/s^2 (docs/decisions.md).
  gravity: {g_m_s2: 9.752106}
  atmosphere: {model: us1976}

aero: brick.aero.yaml

initial_state:
  t0_s: 0
  position_m: {x_m: 0, y_m: 0, altitude_m: 9144}   # 30,000 ft
  speed_m_s: 0                                      # at rest relative to the air
  psi_deg: 0
  theta_deg: 0
  phi_deg: 0
  # Body rates relative to inertial space in the NESC tools; the same thing on a
  # non-rotating planet.
  p_deg_s: 10
  q_deg_s: 20
  r_deg_s: 30

output:
  t_end_s: 30
  dt_s: 0.1                    # the reference outputs' 10 Hz
  stop_at_ground: false

settings:
  attitude: quaternion
  formulation: exact
  integrator: dopri5
  relative_tolerance: 1.0e-10
  absolute_tolerance: 1.0e-12
