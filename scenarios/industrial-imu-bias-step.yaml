description: >
  A shock: the gyro's z bias steps by 0.05 deg/s and the accelerometer's x bias by 0.05 m/s^2
  for the rest of the drive; the window must re-estimate them.
scene: industrial
seed: 11
duration_s: 70
faults:
  - {type: imu_bias_step, t0_s: 25, gyro_dps: [0, 0, 0.05], accel_mps2: [0.05, 0, 0]}
pass:
  completes: true
  no_collision: true
  cross_track_max_m: 0.6
