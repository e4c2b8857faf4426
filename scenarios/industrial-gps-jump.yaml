description: >
  The receiver reports positions 80 m off for 10 s (a reflection locked onto, a spoofer): galio
  must reject them and keep the car on its path.
scene: industrial
seed: 6
duration_s: 70
faults:
  - {type: gps_jump, t0_s: 35, duration_s: 10, jump_m: 80, bearing_deg: 45}
pass:
  completes: true
  no_collision: true
  cross_track_max_m: 0.5
  detects_faults: true
