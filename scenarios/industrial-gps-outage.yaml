description: >
  No GPS for 60 s (a tunnel, a covered yard): galio goes on with LiDAR and IMU and says so.
scene: industrial
seed: 5
duration_s: 100
faults:
  - {type: gps_outage, t0_s: 30, duration_s: 60}
pass:
  completes: true
  no_collision: true
  cross_track_max_m: 0.5
  detects_faults: true
