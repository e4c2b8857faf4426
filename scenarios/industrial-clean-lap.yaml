description: >
  The whole industrial route once, nothing wrong: the car steers on galio's GPS-aided estimate
  from its standing start back to where it started.
scene: industrial
seed: 3
laps: 1
pass:
  completes: true
  no_collision: true
  cross_track_mean_m: 0.15
  cross_track_max_m: 0.6
  localization_max_m: 0.8
