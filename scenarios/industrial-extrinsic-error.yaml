description: >
  The estimator is given a LiDAR-IMU rotation wrong by 0.1 degree in yaw (what a careful hand
  calibration leaves): the car must still keep to its path. (There is no online calibration of
  the extrinsic: the trajectory turns with the error, 1 degree costs metres.)
scene: industrial
seed: 12
duration_s: 60
faults:
  - {type: extrinsic_error, rotation_deg: 0.1, axis: yaw}
pass:
  completes: true
  no_collision: true
  cross_track_max_m: 0.7
