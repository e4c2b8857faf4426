description: >
  A multipath bias that grows 0.5 m/s for 40 s (to 20 m) along the quay, then vanishes: slow
  enough to look like motion at first.
scene: harbor
seed: 5
duration_s: 100
faults:
  - {type: gps_ramp, t0_s: 30, duration_s: 40, ramp_mps: 0.5, max_m: 20, bearing_deg: 0}
pass:
  completes: true
  no_collision: true
  cross_track_max_m: 1.6
