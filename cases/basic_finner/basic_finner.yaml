# The Army-Navy Basic Finner at Mach 2.375 (docs/basic-finner-case.md): a five-shot
# multiple fit of synthetic range data whose truth is the DREV-TM-9703 multiple-fit
# values (truth/basic_finner.aero.yaml). Each shot N was made in this folder with
#   aerofit simulate truth/shotN.yaml -o out/shotN --range-data shotN.csv --shot-id shotN \
#     --noise-seed 20N --sigma-position-m 0.0005 --sigma-angle-deg B
# with B = 0.1 deg for shots 1-3 and 0.2 deg for shots 4-5 (stations every 4 m, 0 to
# 200 m; the sigma columns of the CSVs carry these noise levels; make_data.sh runs all
# five). The fit starts from start.aero.yaml, 30-50 % off the truth, and frees the
# five DREV coefficients.
name: basic_finner
description: five-shot multiple fit of the Army-Navy Basic Finner at Mach 2.375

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

aero: start.aero.yaml

free:
  - coefficient: C_A_T                  # C_X0
    terms: [0]
  - coefficient: C_N_T                  # C_N_alpha, per rad
    terms: [1]
  - coefficient: C_m0_T                 # C_m_alpha about the CM, per rad
    terms: [1]
  - coefficient: C_m_q_plus_alpha_dot   # C_mq + C_m_alpha_dot
    terms: [0]
  - coefficient: C_lp
    terms: [0]
tie_yaw_to_pitch: true                  # axisymmetric: C_n(r - beta_dot) = C_m(q + alpha_dot)

# Defaults only: every row of the data files carries its own sigmas.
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
