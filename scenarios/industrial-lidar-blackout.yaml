description: >
  No LiDAR packet for 2 s at speed: the localisation runs on the IMU alone until the LiDAR is
  back, then the car carries on.
scene: industrial
seed: 8
duration_s: 60
faults:
  - {type: lidar_blackout, t0_s: 30, duration_s: 2}
pass:
  completes: true
  no_collision: true
  cross_track_max_m: 0.5
  detects_faults: true
