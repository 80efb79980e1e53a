# The capsule ballistic-range test (the default case of `aerofit fit`): five shots of
# the synthetic capsule (docs/capsule-case.md) made with `aerofit simulate
# truth/shotN.yaml --range-data shotN.csv --noise-seed 10N --sigma-position-m 0.0005
# --sigma-angle-deg 0.1` (stations every 2 m to 200 m); the truth database and the
# truth launch states are in truth/. The fit starts from start.aero.yaml, about 40 %
# off, and frees the static and dynamic coefficients the motion shows.
name: capsule_range
description: five-shot multiple fit of the synthetic capsule

vehicle:
  mass_kg: 0.092
  ixx_kg_m2: 2.4e-6
  iyy_kg_m2: 1.9e-6
  izz_kg_m2: 1.9e-6
  ixy_kg_m2: 0
  ixz_kg_m2: 0
  iyz_kg_m2: 0
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.00025}

environment:
  gravity: {preset: earth}
  atmosphere: {model: constant, rho_kg_m3: 0.5, speed_of_sound_m_s: 343.0}

aero: start.aero.yaml

free:
  - coefficient: C_A_T                  # axial force at alpha_T = 0
    terms: [0]
  - coefficient: C_N_T                  # normal-force slope, per rad
    terms: [1]
  - coefficient: C_m0_T                 # linear and cubic static moment, per rad^k
    terms: [1, 3]
  - coefficient: C_m_q_plus_alpha_dot   # c0 + c2 alpha^2: the limit-cycle damping
    terms: [0, 2]
  - coefficient: C_lp
    terms: [0]
tie_yaw_to_pitch: true                  # axisymmetric: C_n(r - beta_dot)(beta) = C_m(q + alpha_dot)

sigmas:
  position_m: 0.0005
  phi_deg: 0.1
  theta_deg: 0.1
  psi_deg: 0.1
sigmas_nominal: true
loss: {type: huber, scale: 3}

settings:
  integrator: dop853
  relative_tolerance: 1.0e-9
  absolute_tolerance: 1.0e-12

shots:
  - {id: shot1, data: shot1.csv}
  - {id: shot2, data: shot2.csv}
  - {id: shot3, data: shot3.csv}
  - {id: shot4, data: shot4.csv}
  - {id: shot5, data: shot5.csv}
