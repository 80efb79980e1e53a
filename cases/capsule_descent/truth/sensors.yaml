# Truth of the instrumentation of the synthetic capsule descent (docs/capsule-descent-case.md):
# what make_data.sh gave `aerofit simulate --flight-data` to make ../descent.csv. A
# reconstruction (capsule_descent.yaml, biases: true) should recover the biases within
# their uncertainty. Body axes (x forward, y right, z down). Not read by aerofit.
imu:
  rate_hz: 100
  gyro_bias_deg_s: {p: 0.005, q: -0.004, r: 0.003}        # 18, -14.4, 10.8 deg/h: tactical grade
  gyro_noise_deg_s: 0.02                                  # 1-sigma per sample: 0.12 deg/sqrt(h)
  accel_bias_m_s2: {ax: 0.01, ay: -0.008, az: 0.006}      # 1.0, -0.8, 0.6 mg
  accel_noise_m_s2: 0.01                                  # 1-sigma per sample
position:
  rate_hz: 1
  noise_m: 5                                              # 1-sigma on x, y, z
atmosphere:
  density_scale: 1.0                                      # the data were flown in the US 1976 model itself
noise_seed: 2024
