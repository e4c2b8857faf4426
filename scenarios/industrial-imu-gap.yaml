description: "A serial hiccup: no IMU sample for 0.5 s while driving."
scene: industrial
seed: 10
duration_s: 50
faults:
  - {type: imu_gap, t0_s: 25, duration_s: 0.5}
pass:
  completes: true
  no_collision: true
  cross_track_max_m: 0.5
  detects_faults: true
