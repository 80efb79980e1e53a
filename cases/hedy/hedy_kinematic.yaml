# The Hedy coast, Mach 0.91 to apogee, in the kinematic mode (docs/kinematic.md): the
# flight computer's IMU drives the kinematic equations, the barometer (static
# pressure through the day's ERA5 air, the static port's K free) and the GNSS fixes
# are the measurements, and C_A_T(Mach) and C_N_T's slope are fitted along the path
# by equation error on the three accelerometer axes. No moment model: the roll that
# reverses twice in this coast (cases/hedy/README.md) is the gyros' and needs none.
# Source, licence, how the log was cut and what this case gives: cases/hedy/README.md.
name: hedy-kinematic
description: Hedy (EuRoC 2025) coast, kinematic mode; C_A_T(Mach) from the axial accelerometer; the log as recorded, the day's ERA5 air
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
static_source: {k: {free: true, initial: 0}}
aero: start.aero.yaml
free:
  - {coefficient: C_A_T, terms: all}
  - {coefficient: C_N_T, terms: [1]}   # its slope per rad: the start's 12 is a guess
biases: {gyro: true, accelerometer: true}
# The flight computer's -Y axis points to the nose (README): body x = -Y_sensor.
imu:
  axes: {x: -Y, y: X, z: Z}
start:
  strapdown:
    rail: {elevation_deg: 84, heading_deg: 184, length_m: 11}
  # After burnout (8.0 s), the transient and the transonic part (Mach 1.06 at 8.6 s):
  # there the static port's error is 2.4 kPa, which one constant K cannot follow.
  fit_from_s: 10.0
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
  - {parameter: hedy accel bias x_m_s2, value: 0, sigma: 0.5}
  - {parameter: hedy accel bias y_m_s2, value: 0, sigma: 0.5}
  - {parameter: hedy accel bias z_m_s2, value: 0, sigma: 0.5}
  - {parameter: hedy gyro bias p_deg_s, value: 0, sigma: 1}
  - {parameter: hedy gyro bias q_deg_s, value: 0, sigma: 1}
  - {parameter: hedy gyro bias r_deg_s, value: 0, sigma: 1}
settings:
  max_iterations: 100
flights:
  - id: hedy
    window_s: {to: 33.9}   # apogee, by the raw pressure minimum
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
