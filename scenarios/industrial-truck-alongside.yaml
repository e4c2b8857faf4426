description: >
  A truck drives in the next lane beside the car for 150 m of the first straight, filling a
  third of the LiDAR's view with something that moves.
scene: industrial
seed: 13
duration_s: 45
speed_profile:
  # Slower past the truck's start, then back to the cruise speed.
  - {from_m: 0, to_m: 60, speed_kmh: 15}
traffic:
  - name: truck_alongside
    along_route: {from_m: 5, to_m: 175, offset_m: 3.8}
    closed: false
    speed_mps: 5.5
    start_time_s: 4
    size: [12.0, 2.5, 3.8]
pass:
  completes: true
  no_collision: true
  cross_track_max_m: 0.5
  clearance_min_m: 0.5
