# Truth of the synthetic sounding-rocket boost (cases/boost_rocket/README.md): a
# 0.15 m rocket of 20 kg at burnout with a 6 kg grain, off an 80-degree rail 0.4 s
# after ignition at 25 m/s, burning to 2.7 s and coasting to 7 s. make_data.sh flies
# it with `aerofit simulate --flight-data` to make ../boost.csv.
name: boost_rocket_truth
description: truth of the synthetic sounding-rocket boost, rail exit to 7 s (made with aerofit simulate --flight-data)
vehicle:
  mass_kg: 20
  ixx_kg_m2: 0.06
  iyy_kg_m2: 6.0
  izz_kg_m2: 6.0
  centre_of_mass_m: {xi_m: -1.0, eta_m: 0, zeta_m: 0}
environment:
  gravity: {preset: earth}
  atmosphere: {model: us1976}
aero: rocket.aero.yaml
motor:
  thrust: {file: ../thrust.csv}       # 1,500 N falling to 1,300 N, out at 2.7 s
  propellant_mass_kg: 6                # burnt as the impulse is delivered
  propellant_centre_m: {xi_m: -1.5}    # 0.5 m behind the burnout centre: the centre moves 0.115 m
  propellant_inertia_kg_m2: {ixx: 0.02, iyy: 0.4}
  nozzle_xi_m: -2.0                    # the jet damping and the misalignment act here
  misalignment_deg: {pitch: 0.1}
  ignition_s: {initial: 0}             # the log's clock starts at ignition
initial_state:
  t0_s: 0.4
  position_m: {x_m: 0, y_m: 0, altitude_m: 3}
  speed_m_s: 25
  alpha_t_deg: 1
  phi_alpha_t_deg: 0
  psi_deg: 30
  theta_deg: 80
  phi_deg: 0
  p_deg_s: 30
  q_deg_s: 1
  r_deg_s: -0.5
output:
  t_end_s: 7.0
  dt_s: 0.01
  stop_at_ground: true
settings:
  integrator: dop853
  relative_tolerance: 1.0e-12
  absolute_tolerance: 1.0e-12
