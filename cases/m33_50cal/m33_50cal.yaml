# .50 calibre Ball M33 (cases/m33_50cal/README.md): the 13 rounds of McCoy's
# BRL-MR-3810 Table 2 that have every cell, made with `aerofit simulate` at the
# table's coefficients (truth/), roll not measured: the spin comes from the
# barrel's twist. Each round is its own group, as the source reduces each on its
# own. Written by make_case.py.
name: m33_50cal
description: .50 Ball M33, 13 rounds of McCoy BRL-MR-3810 Table 2, spin from the twist

vehicle:
  mass_kg: 0.04202
  ixx_kg_m2: 7.85e-07
  iyy_kg_m2: 7.45e-06
  izz_kg_m2: 7.45e-06
  ixy_kg_m2: 0
  ixz_kg_m2: 0
  iyz_kg_m2: 0
  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}   # moments about the CM, 2.68 calibres from the nose

environment:
  gravity: {preset: earth}
  atmosphere: {model: constant, rho_kg_m3: 1.225, speed_of_sound_m_s: 340.29}

aero: start.aero.yaml

spin:
  direction: right
  twist_calibres_per_turn: 29.4   # the M2 barrel: one turn in 15 in; held

free:
  - coefficient: C_A_T                  # zero-yaw C_A
    terms: [0]
  - coefficient: C_N_T                  # C_N_alpha
    terms: [1]
  - coefficient: C_m0_T                 # C_m_alpha (CMA)
    terms: [1]
  - coefficient: C_m_q_plus_alpha_dot   # CMQ, per q d/V
    terms: [0]
  - coefficient: C_n_p_alpha            # CMPA, per p d/V
    terms: [0]
tie_yaw_to_pitch: true

sigmas:
  position_m: 0.0005
  theta_deg: 0.1
  psi_deg: 0.1
sigmas_nominal: true

settings:
  integrator: dop853
  relative_tolerance: 1.0e-9
  absolute_tolerance: 1.0e-12
  start_from_linear_theory: true

shots:
  - {id: R18912, data: R18912.csv, group: R18912}   # M 0.551, AT 3.3 deg
  - {id: R18936, data: R18936.csv, group: R18936}   # M 0.888, AT 2.87 deg
  - {id: R18906, data: R18906.csv, group: R18906}   # M 0.989, AT 3.08 deg
  - {id: R18908, data: R18908.csv, group: R18908}   # M 1.003, AT 2.97 deg
  - {id: R18907, data: R18907.csv, group: R18907}   # M 1.041, AT 1.59 deg
  - {id: R18902, data: R18902.csv, group: R18902}   # M 1.158, AT 2.26 deg
  - {id: R18901, data: R18901.csv, group: R18901}   # M 1.222, AT 1.84 deg
  - {id: R18898, data: R18898.csv, group: R18898}   # M 1.475, AT 2.79 deg
  - {id: R18896, data: R18896.csv, group: R18896}   # M 1.953, AT 3.54 deg
  - {id: R18895, data: R18895.csv, group: R18895}   # M 1.972, AT 1.67 deg
  - {id: R18891, data: R18891.csv, group: R18891}   # M 2.57, AT 1.98 deg
  - {id: R18924, data: R18924.csv, group: R18924}   # M 2.589, AT 2.54 deg
  - {id: R18892, data: R18892.csv, group: R18892}   # M 2.653, AT 1.63 deg
