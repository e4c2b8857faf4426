description: >
  The whole harbor route once: open quays with few features, masts and crane legs, water on one
  side. The estimate drifts most on the last leg; the car must still get round.
scene: harbor
seed: 4
laps: 1
pass:
  completes: true
  no_collision: true
  cross_track_max_m: 2.5
  localization_max_m: 3.0
