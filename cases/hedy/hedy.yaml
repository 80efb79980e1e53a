# The Hedy coast, burnout to apogee, from the flight computer's log as recorded
# (cases/hedy/README.md: source, licence, how the log was cut).
#
# STATUS: a draft that does NOT converge yet (issue 22, item 6 is open). It reads the
# log as recorded (sensors:, the mounting, the ERA5 air, the strapdown start from the
# rail) and runs, but the rocket's roll rate reverses twice in the coast (+53 deg/s
# at 9 s, -373 at 13 s, +270 at 23 s, on the sensor's Y axis), which a constant C_lp
# and no rolling moment cannot fly: the roll gyro's residual is 415 sigma and the fit
# stops at its iteration limit, "not converged", with every channel warned of.
# The barometer (static pressure, K free) and the GNSS fixes (latitude and longitude
# only, at the pad; stale repeats and fixes of fewer than 4 satellites dropped) are
# read and fitted.
name: hedy
description: Hedy (EuRoC 2025) coast from burnout to apogee; C_A_T(Mach) free; the log as recorded, the day's ERA5 air
vehicle:
  mass_kg: 17.7            # dry 17.2 kg (weighed) + 0.5 kg of pressurant left at burnout
  ixx_kg_m2: 0.0255
  iyy_kg_m2: 16.8
  izz_kg_m2: 16.8
  centre_of_mass_m: {xi_m: 1.813, eta_m: 0, zeta_m: 0}   # from the tail, measured dry
environment:
  gravity: {preset: earth}
  # ERA5 at the site at 16:00 UTC (launch about 17:00 local, UTC+1). The pad's
  # elevation: where ERA5's hydrostatic profile has the logged pad pressure, 99,619 Pa
  # (164 m above sea level; the log gives no elevation).
  atmosphere: {model: reanalysis, file: hedy_euroc_2025_weather_data.nc, latitude_deg: 39.390461,
               longitude_deg: -8.288534, time_utc: "2025-10-12T16:00:00Z", origin_elevation_m: 164}
  wind: {model: reanalysis, file: hedy_euroc_2025_weather_data.nc, latitude_deg: 39.390461,
         longitude_deg: -8.288534, time_utc: "2025-10-12T16:00:00Z", origin_elevation_m: 164}
# The pad: the published site; its elevation as the atmosphere's origin (the fixes
# have no height, so it enters their north and east by a few millimetres only).
site: {latitude_deg: 39.390461, longitude_deg: -8.288534, elevation_m: 164}
gnss: {min_satellites: 4}
static_source: {k: {free: true, initial: 0}}
aero: start.aero.yaml
free:
  - {coefficient: C_A_T, terms: all}
regularisation: {weight: 1.0}
biases: {gyro: true, accelerometer: true}
segments: {count: 6}
# The flight computer's -Y axis points to the nose (README): body x = -Y_sensor.
imu:
  axes: {x: -Y, y: X, z: Z}
start:
  strapdown:
    rail: {elevation_deg: 84, heading_deg: 184, length_m: 11}
  fit_from_s: 8.6          # after burnout (8.0 s) and its transient
sigmas:
  p_deg_s: 0.5
  q_deg_s: 0.5
  r_deg_s: 0.5
  ax_m_s2: 0.3
  ay_m_s2: 0.3
  az_m_s2: 0.3
  p_pa: 20
  gnss_n_m: 10
  gnss_e_m: 10
settings:
  integrator: dop853
  relative_tolerance: 1.0e-9
  absolute_tolerance: 1.0e-12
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
