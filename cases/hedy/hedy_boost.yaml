# The whole Hedy flight, from rest on the rail to apogee, in the kinematic mode
# (docs/kinematic.md, "The boost", "The rail"): the IMU drives the path from the log's
# first row (-0.756 s, on the rail), held to the 11 m rail until it leaves; the motor's
# published 1 s thrust table (ignition and thrust scale free, a power-on C_A offset
# free) is in the axial force rows; the barometer (K on five Mach nodes) and the GNSS
# fixes are the measurements. What it gives and where it does not fit:
# cases/hedy/README.md, "From the rail". Source and licence: cases/hedy/README.md.
name: hedy-boost
description: Hedy (EuRoC 2025) from the rail to apogee, kinematic mode with the motor; the log as recorded, the day's ERA5 air
mode: kinematic
# The side and normal rows tie the attitude to the lateral specific force (alpha);
# without them the attitude is free to turn 20 deg off the flight path.
kinematic: {predict_apogee: false, normal_force: true}
vehicle:
  mass_kg: 17.7            # dry 17.2 kg (weighed) + 0.5 kg of pressurant left at burnout
  ixx_kg_m2: 0.0255
  iyy_kg_m2: 16.8
  izz_kg_m2: 16.8
  centre_of_mass_m: {xi_m: 1.813, eta_m: 0, zeta_m: 0}   # from the tail, measured dry
environment:
  gravity: {preset: earth}
  # ERA5 at the site at 16:00 UTC; the pad at 164 m, where ERA5's hydrostatic profile
  # has the logged pad pressure (hedy.yaml says how).
  atmosphere: {model: reanalysis, file: hedy_euroc_2025_weather_data.nc, latitude_deg: 39.390461,
               longitude_deg: -8.288534, time_utc: "2025-10-12T16:00:00Z", origin_elevation_m: 164}
  wind: {model: reanalysis, file: hedy_euroc_2025_weather_data.nc, latitude_deg: 39.390461,
         longitude_deg: -8.288534, time_utc: "2025-10-12T16:00:00Z", origin_elevation_m: 164}
site: {latitude_deg: 39.390461, longitude_deg: -8.288534, elevation_m: 164}
gnss: {min_satellites: 4}
# K on Mach nodes: through the boost the port sees Mach 0 to 1.07 (its transonic part
# is excluded below, so no node above 1.0).
static_source: {k: {free: true, initial: 0}, mach_nodes: [0.3, 0.6, 0.8, 0.9, 1.0]}
aero: start.aero.yaml
free:
  - {coefficient: C_A_T, terms: all}
  - {coefficient: C_N_T, terms: [1]}   # its slope per rad: the start's 12 is a guess
biases: {gyro: true, accelerometer: true}
# The flight computer's -Y axis points to the nose (README): body x = -Y_sensor.
imu:
  axes: {x: -Y, y: X, z: Z}
  # The board's tilt to the rocket's axis: the thrust shows on the lateral axes
  # (Az reads +4 to +6 m/s^2 through the burn).
  misalignment: {free: true}
start:
  strapdown:
    rail: {elevation_deg: 84, heading_deg: 184, length_m: 11}
sigmas:
  p_deg_s: 0.5
  q_deg_s: 0.5
  r_deg_s: 0.5
  ax_m_s2: 0.3             # the accelerometer's: here the 1-sigma of the force rows
  ay_m_s2: 0.3
  az_m_s2: 0.3
  p_pa: 20
  gnss_n_m: 10
  gnss_e_m: 10
# What a flight computer's MEMS IMU may be off by after the pad's calibration: stated,
# so that a bias the data cannot see is held by its prior and said so.
priors:
  # The pad is at the published site (the GNSS's origin).
  - {parameter: hedy initial x_m, value: 0, sigma: 5}
  - {parameter: hedy initial y_m, value: 0, sigma: 5}
  - {parameter: hedy accel bias x_m_s2, value: 0, sigma: 0.5}
  - {parameter: hedy accel bias y_m_s2, value: 0, sigma: 0.5}
  - {parameter: hedy accel bias z_m_s2, value: 0, sigma: 0.5}
  - {parameter: hedy gyro bias p_deg_s, value: 0, sigma: 1}
  - {parameter: hedy gyro bias q_deg_s, value: 0, sigma: 1}
  - {parameter: hedy gyro bias r_deg_s, value: 0, sigma: 1}
# Ethanol and LOX, pressure-fed: 0.45 + 0.56 kg/s for about 8 s (published), a constant
# flow. The table is 1 s steps; its shape error is stated as 3 % of its thrust.
motor:
  thrust: {file: hedy_thrust_euroc_launch.csv, time_column: date, thrust_column: thrust}
  propellant_mass_kg: 8.1
  burn: constant_flow
  thrust_sigma_fraction: 0.03
  ignition_s: {free: true, initial: -0.72}
  thrust_scale: {free: true, initial: 1.0}
  power_on_c_a: {free: true, initial: 0.0}
settings:
  max_iterations: 100
flights:
  - id: hedy
    window_s: {to: 33.9}   # apogee, by the raw pressure minimum
    # Left out, each with its reason: the port through the transonic shock (0.9 kPa of
    # opposite signs accelerating and decelerating through Mach 0.95-1.0: no K(Mach)
    # holds it), and the axial rows where a 1 s table cannot follow the thrust.
    exclude:
      - {channel: p_pa, from_s: 6.2, to_s: 10.0, why: "transonic: the static port reads the shock"}
      - {channel: ay_m_s2, from_s: -1.0, to_s: 0.5, why: "ignition: the 1 s thrust table cannot follow the rise"}
      - {channel: ay_m_s2, from_s: 7.6, to_s: 8.6, why: "burnout: the 1 s thrust table cannot follow the cut-off"}
    sensors:
      - file: imu.csv
        time: {column: ts, unit: s}
        columns:
          Ax: {channel: ax, unit: m/s^2}
          Ay: {channel: ay, unit: m/s^2}
          Az: {channel: az, unit: m/s^2}
          Gx: {channel: p, unit: deg/s}
          Gy: {channel: q, unit: deg/s}
          Gz: {channel: r, unit: deg/s}
      - file: baro.csv
        time: {column: ts, unit: s}
        columns:
          P: {channel: pressure, unit: Pa}
      - file: gnssInfo.csv
        time: {column: ts, unit: s}
        columns:
          latitude: {channel: latitude, unit: deg}
          longitude: {channel: longitude, unit: deg}
          satellites: {channel: satellites}
