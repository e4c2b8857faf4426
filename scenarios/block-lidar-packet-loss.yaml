description: >
  One LiDAR packet in ten lost (a busy network): every revolution has gaps in azimuth.
scene: block
seed: 5
laps: 1
faults:
  - {type: lidar_packet_loss, t0_s: 5, duration_s: 60, probability: 0.1}
pass:
  completes: true
  no_collision: true
  cross_track_max_m: 0.5
