description: >
  Two trucks come the other way along the first quay, one after the other.
scene: harbor
seed: 6
duration_s: 60
traffic:
  - name: truck_1
    path: [[300, 4], [0, 4]]
    closed: false
    speed_mps: 9
    start_time_s: 3
    size: [14.0, 2.6, 4.0]
  - name: truck_2
    path: [[400, 4], [0, 4]]
    closed: false
    speed_mps: 9
    start_time_s: 10
    size: [14.0, 2.6, 4.0]
pass:
  completes: true
  no_collision: true
  cross_track_max_m: 0.5
