# A small town block for fast tests: a 360 m loop around one block with a few buildings, trees,
# light poles, parked cars, a speed bump and a delivery van driving along the north street.
# Format: scenes/README.md. Coordinates: ENU metres, origin at the route start.
name: block
origin: {latitude_deg: 48.18050, longitude_deg: 11.46010, altitude_m: 567.0}
extent: {min: [-75, -30], max: [75, 120]}

terrain:
  cell_m: 0.5
  grade: [0.008, -0.004]
  waves:
    - {amplitude_m: 0.25, wavelength_m: 70, direction_deg: 40}
  bumps:
    - {a: [25, -7], b: [25, 7], height_m: 0.07, width_m: 2.0}

route:
  closed: true
  speed_kmh: 20
  corner_radius_m: 8
  # Counter-clockwise around the central block; the start lies mid-way along the south street.
  waypoints: [[0, 0], [45, 0], [45, 90], [-45, 90], [-45, 0]]

boxes:
  # Inside the loop.
  - {kind: building, center: [-18, 45], size: [30, 60, 12], material: concrete}
  - {kind: building, center: [20, 60], size: [26, 34, 18], material: glass}
  - {kind: shed, center: [18, 22], size: [14, 10, 4], material: metal}
  # Outside the loop.
  - {kind: building, center: [-40, -17.5], size: [40, 15, 8]}
  - {kind: building, center: [25, -18], size: [35, 14, 10]}
  - {kind: building, center: [63.5, 30], size: [17, 40, 9]}
  - {kind: building, center: [63.5, 72.5], size: [17, 25, 14]}
  - {kind: building, center: [-30, 108.5], size: [40, 17, 11]}
  - {kind: building, center: [30, 109], size: [40, 16, 7]}
  - {kind: warehouse, center: [-63.5, 45], size: [17, 60, 6], material: metal}
  - {kind: container, center: [63, -4], size: [12.19, 2.44, 2.59], material: metal}
  - {kind: container, center: [63, -1], size: [12.19, 2.44, 2.59], material: metal}
  - {kind: fence, center: [0, -8.5], size: [100, 0.08, 1.8], material: metal}

trees:
  - {base: [-62, 95], trunk_radius_m: 0.3, canopy_radii: [3.0, 2.6, 2.5], canopy_center_z_m: 5.0}
  - {base: [62, 95], trunk_radius_m: 0.25, canopy_radii: [2.4, 2.8, 2.2], canopy_center_z_m: 4.5}

movers:
  - name: van
    path: [[-55, 95], [55, 95]]
    closed: false
    speed_mps: 6
    start_offset_m: 30
    size: [6.0, 2.2, 2.6]

rows:
  # Street trees inside the loop; canopies high enough to overhang the road.
  - shape: tree
    from: [-35, 7]
    to: [35, 7]
    spacing_m: 10
    jitter_m: 1.5
    jitter_across_m: 0.5
    skip_probability: 0.1
    trunk_radius_m: [0.12, 0.25]
    canopy_radius_m: [2.0, 3.0]
    canopy_half_height_m: [1.5, 2.0]
    canopy_center_z_m: [6.5, 7.5]
  - shape: tree
    from: [-35, 83]
    to: [35, 83]
    spacing_m: 10
    jitter_m: 1.5
    jitter_across_m: 0.5
    skip_probability: 0.1
    trunk_radius_m: [0.12, 0.25]
    canopy_radius_m: [2.0, 3.0]
    canopy_half_height_m: [1.5, 2.0]
    canopy_center_z_m: [6.5, 7.5]
  # Light poles on the outer kerbs.
  - {shape: cylinder, kind: light_pole, from: [-40, -6], to: [40, -6], spacing_m: 20,
     radius_m: [0.1, 0.14], height_m: [7, 8]}
  - {shape: cylinder, kind: light_pole, from: [52, 10], to: [52, 80], spacing_m: 20,
     radius_m: [0.1, 0.14], height_m: [7, 8]}
  - {shape: cylinder, kind: light_pole, from: [-52, 10], to: [-52, 80], spacing_m: 20,
     radius_m: [0.1, 0.14], height_m: [7, 8]}
  # Cars parked along the inner side of the west street.
  - shape: box
    kind: car
    material: vehicle
    from: [-37, 20]
    to: [-37, 70]
    spacing_m: 6.5
    jitter_m: 0.6
    skip_probability: 0.35
    length_m: [4.2, 4.8]
    width_m: [1.8, 1.9]
    height_m: [1.45, 1.7]
    yaw_jitter_deg: 3
