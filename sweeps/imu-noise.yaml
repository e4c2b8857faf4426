description: >
  Which IMU grade does each scene need? The LPMS-ME1's white noise and bias random walk, gyro
  and accelerometer together, from 0.25x to 16x (the estimator told the same grade), on the
  whole industrial and harbor routes: the LiDAR-inertial drift without GPS.
scenes: [industrial, harbor]
seeds: 5
duration_s: 0
run: estimate_no_gps
axes:
  sim.imu.gyro_noise_density: {log: [3.0543e-5, 1.95477e-3, 7]}   # 0.25x .. 16x of 1.2217e-4
  sim.imu.gyro_random_walk: {tied_to: sim.imu.gyro_noise_density, factor: 0.163702}
  sim.imu.accel_noise_density: {tied_to: sim.imu.gyro_noise_density, factor: 7.22417}
  sim.imu.accel_random_walk: {tied_to: sim.imu.gyro_noise_density, factor: 3.27405}
  estimator.imu.gyro_noise_density: {tied_to: sim.imu.gyro_noise_density, factor: 1}
  estimator.imu.gyro_random_walk: {tied_to: sim.imu.gyro_noise_density, factor: 0.163702}
  estimator.imu.accel_noise_density: {tied_to: sim.imu.gyro_noise_density, factor: 7.22417}
  estimator.imu.accel_random_walk: {tied_to: sim.imu.gyro_noise_density, factor: 3.27405}
metrics: [rpe_100m_pct, ape_se3_mean_m, ape_se3_max_m, p99_ms, diverged]
