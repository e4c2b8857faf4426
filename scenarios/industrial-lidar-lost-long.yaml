description: >
  The LiDAR goes silent for good at 25 s: the estimate ages beyond what the IMU alone can be
  trusted for, and the car must brake to a safe stop instead of driving on.
scene: industrial
seed: 9
duration_s: 60
faults:
  - {type: lidar_blackout, t0_s: 25, duration_s: 35}
pass:
  safe_stop: true
  completes: false
  no_collision: true
  cross_track_max_m: 0.5
