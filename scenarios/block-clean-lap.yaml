description: The block scene's route once, nothing wrong.
scene: block
seed: 3
laps: 1
pass:
  completes: true
  no_collision: true
  cross_track_mean_m: 0.1
  cross_track_max_m: 0.3
