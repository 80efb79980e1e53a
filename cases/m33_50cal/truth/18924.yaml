# Truth of round 18924 of the .50 Ball M33 case (cases/m33_50cal/README.md):
# Mach 2.589, a 200 m arc (its fastest arm's exponent -0.006905 1/m), starting
# total yaw 3.4259 deg (the arc's rms yaw then McCoy's AT, 2.54 deg), zero transverse rates,
# spin from the twist (29.4 calibres a turn): p0 = 2 pi V0 / (29.4 d) = 14539.3 rad/s.
name: m33_18924
description: truth of M33 round 18924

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

aero: 18924.aero.yaml

initial_state:
  t0_s: 0
  position_m: {x_m: 0, y_m: 0, altitude_m: 50}   # clear of the ground over the arc
  speed_m_s: 881.010810
  alpha_t_deg: 3.425867
  phi_alpha_t_deg: 30
  psi_deg: 0
  theta_deg: 0
  phi_deg: 0
  p_rad_s: 14539.317041
  q_deg_s: 0
  r_deg_s: 0

output:
  t_end_s: 0.6810
  stations_x_m: [0.0, 1.25, 2.5, 3.75, 5.0, 6.25, 7.5, 8.75, 10.0, 11.25, 12.5, 13.75, 15.0, 16.25, 17.5, 18.75, 20.0, 21.25, 22.5, 23.75, 25.0, 26.25, 27.5, 28.75, 30.0, 31.25, 32.5, 33.75, 35.0, 36.25, 37.5, 38.75, 40.0, 41.25, 42.5, 43.75, 45.0, 46.25, 47.5, 48.75, 50.0, 51.25, 52.5, 53.75, 55.0, 56.25, 57.5, 58.75, 60.0, 61.25, 62.5, 63.75, 65.0, 66.25, 67.5, 68.75, 70.0, 71.25, 72.5, 73.75, 75.0, 76.25, 77.5, 78.75, 80.0, 81.25, 82.5, 83.75, 85.0, 86.25, 87.5, 88.75, 90.0, 91.25, 92.5, 93.75, 95.0, 96.25, 97.5, 98.75, 100.0, 101.25, 102.5, 103.75, 105.0, 106.25, 107.5, 108.75, 110.0, 111.25, 112.5, 113.75, 115.0, 116.25, 117.5, 118.75, 120.0, 121.25, 122.5, 123.75, 125.0, 126.25, 127.5, 128.75, 130.0, 131.25, 132.5, 133.75, 135.0, 136.25, 137.5, 138.75, 140.0, 141.25, 142.5, 143.75, 145.0, 146.25, 147.5, 148.75, 150.0, 151.25, 152.5, 153.75, 155.0, 156.25, 157.5, 158.75, 160.0, 161.25, 162.5, 163.75, 165.0, 166.25, 167.5, 168.75, 170.0, 171.25, 172.5, 173.75, 175.0, 176.25, 177.5, 178.75, 180.0, 181.25, 182.5, 183.75, 185.0, 186.25, 187.5, 188.75, 190.0, 191.25, 192.5, 193.75, 195.0, 196.25, 197.5, 198.75, 200.0]
  stop_after_last_station: true
  stop_at_ground: true

settings:
  attitude: quaternion
  formulation: exact
  integrator: vern9
  relative_tolerance: 1.0e-11
  absolute_tolerance: 1.0e-13
