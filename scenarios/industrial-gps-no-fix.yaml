description: >
  The receiver keeps sending, but without a fix (no satellites): 30 s of sentences marked
  invalid, which galio must not use as positions.
scene: industrial
seed: 7
duration_s: 80
faults:
  - {type: gps_no_fix, t0_s: 30, duration_s: 30}
pass:
  completes: true
  no_collision: true
  cross_track_max_m: 0.5
  detects_faults: true
