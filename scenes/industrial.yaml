# An industrial estate: warehouses and office blocks 7-25 m high on a grid of wide (20 m) and
# narrow (10 m) streets, street trees, light poles, fences, parked and docked trucks, container
# yards, silos, and a truck circling the outer ring against the ego vehicle's direction.
#
# Streets (centre line, facade to facade):
#   A  y = 2.5     20 m, east-west   (ego lane y = 0, the truck's lane y = 5)
#   C  y = -112.5  20 m, east-west   (ego lane y = -110, truck y = -115)
#   D  x = -102.5  20 m, north-south (ego lane x = -100, truck x = -105)
#   F  x = 182.5   20 m, north-south (ego lane x = 180, truck x = 185)
#   E  x = 40      10 m, one-way, between 20-24 m buildings (the GPS canyon)
#   G  x = -35     10 m, not on the route, a van goes up and down
# Route (clockwise, right turns only): lap 1 around the outer ring A-F-C-D, lap 2 down the
# canyon E and back along C-D-A, so C (west of E), D and A (west of E) are driven twice.
# Format: scenes/README.md. Coordinates: ENU metres, origin at the route start.
name: industrial
origin: {latitude_deg: 51.38860, longitude_deg: 6.72600, altitude_m: 77.0}
extent: {min: [-165, -175], max: [245, 65]}

terrain:
  cell_m: 0.5
  grade: [0.004, 0.005]
  waves:
    - {amplitude_m: 0.8, wavelength_m: 260, direction_deg: 35}
    - {amplitude_m: 0.3, wavelength_m: 90, direction_deg: 120}
  bumps:
    - {a: [20, -7.5], b: [20, 12.5], height_m: 0.08, width_m: 2.5}      # A, driven 3 times
    - {a: [120, -7.5], b: [120, 12.5], height_m: 0.07, width_m: 2.5}    # A
    - {a: [172.5, -55], b: [192.5, -55], height_m: 0.07, width_m: 2.5}  # F
    - {a: [100, -122.5], b: [100, -102.5], height_m: 0.07, width_m: 2.5}  # C
    - {a: [-112.5, -55], b: [-92.5, -55], height_m: 0.08, width_m: 2.5}   # D, driven twice
    - {a: [35, -55], b: [45, -55], height_m: 0.07, width_m: 2.0}          # E

route:
  closed: true
  speed_kmh: 20
  corner_radius_m: 8
  waypoints: [[0, 0], [180, 0], [180, -110], [-100, -110], [-100, 0],
              [40, 0], [40, -110], [-100, -110], [-100, 0]]

boxes:
  # Block between D and G.
  - {kind: building, center: [-64, -21], size: [48, 18, 14], material: concrete}
  - {kind: warehouse, center: [-64, -67], size: [48, 62, 11], material: metal}
  # Block between G and E: offices along G, a truck park, a warehouse, the canyon's west wall.
  - {kind: building, center: [-23, -55], size: [14, 86, 16], material: concrete}
  - {kind: warehouse, center: [-0.5, -74], size: [25, 48, 9], material: metal}
  - {kind: building, center: [25, -32], size: [20, 40, 24], material: glass}
  - {kind: building, center: [25, -76], size: [20, 44, 21], material: concrete}
  - {kind: fence, center: [-0.5, -10], size: [25, 0.08, 1.8], material: metal}
  # Block between E and F: the canyon's east wall, a fenced container yard, a warehouse.
  - {kind: building, center: [55, -33.5], size: [20, 43, 22], material: concrete}
  - {kind: building, center: [55, -77.5], size: [20, 41, 20.5], material: concrete}
  - {kind: fence, center: [90, -10], size: [44, 0.08, 2.2], material: metal}
  - {kind: fence, center: [68, -54], size: [0.08, 88, 2.2], material: metal}
  - {kind: fence, center: [90, -100], size: [44, 0.08, 2.2], material: metal}
  - {kind: warehouse, center: [141.5, -55], size: [53, 80, 12.5], material: metal}
  # North of A.
  - {kind: building, center: [-130, 33], size: [40, 34, 16], material: concrete}
  - {kind: warehouse, center: [-65, 39], size: [70, 38, 8], material: metal}
  - {kind: building, center: [2.5, 28], size: [45, 24, 18], material: glass}
  - {kind: warehouse, center: [77.5, 39], size: [85, 38, 10], material: metal}
  - {kind: building, center: [147.5, 30.5], size: [35, 29, 25], material: concrete}
  - {kind: warehouse, center: [205, 36.5], size: [60, 37, 9], material: metal}
  - {kind: fence, center: [-65, 15], size: [70, 0.08, 2.0], material: metal}
  - {kind: fence, center: [77.5, 15], size: [85, 0.08, 2.0], material: metal}
  # South of C.
  - {kind: building, center: [-120, -146.5], size: [60, 37, 10], material: concrete}
  - {kind: warehouse, center: [-55, -143], size: [50, 34, 7], material: metal}
  - {kind: building, center: [110, -154], size: [80, 28, 14], material: concrete}
  - {kind: building, center: [197.5, -146.5], size: [75, 37, 20], material: concrete}
  # West of D and east of F.
  - {kind: building, center: [-138, -53.5], size: [40, 83, 13], material: concrete}
  - {kind: building, center: [217.5, -76], size: [41, 48, 15], material: concrete}

cylinders:
  - {kind: silo, base: [-18, -138], radius_m: 5, height_m: 18, material: metal}
  - {kind: silo, base: [-18, -154], radius_m: 5, height_m: 18, material: metal}
  - {kind: light_mast, base: [90, -90], radius_m: 0.3, height_m: 20, material: metal}

trees:
  - {base: [-145, 57], trunk_radius_m: 0.3, canopy_radii: [3.0, 2.7, 2.5], canopy_center_z_m: 5.5}
  - {base: [-120, 57], trunk_radius_m: 0.25, canopy_radii: [2.6, 2.9, 2.3], canopy_center_z_m: 5.0}
  - {base: [140, 55], trunk_radius_m: 0.3, canopy_radii: [3.2, 3.0, 2.6], canopy_center_z_m: 5.8}
  - {base: [160, 55], trunk_radius_m: 0.2, canopy_radii: [2.2, 2.4, 2.0], canopy_center_z_m: 4.5}

movers:
  # Counter-clockwise around the outer ring, in the lanes opposite to the ego vehicle's.
  - name: truck
    path: [[-105, 5], [-105, -115], [185, -115], [185, 5]]
    closed: true
    speed_mps: 8
    start_offset_m: 100
    size: [12.0, 2.5, 3.8]
  - name: van
    path: [[-35, -15], [-35, -95]]
    closed: false
    speed_mps: 5
    size: [5.5, 2.1, 2.4]

rows:
  # Street trees on the outer kerbs; their canopies start above 4.5 m and overhang the road.
  - &street_trees
    shape: tree
    from: [-145, 10.5]
    to: [235, 10.5]
    spacing_m: 15
    jitter_m: 1.5
    jitter_across_m: 0.4
    skip_probability: 0.15
    trunk_radius_m: [0.15, 0.3]
    canopy_radius_m: [2.0, 3.2]
    canopy_half_height_m: [1.6, 2.2]
    canopy_center_z_m: [6.8, 7.8]
  - {<<: *street_trees, from: [-150, -121], to: [235, -121]}
  - {<<: *street_trees, from: [-110.5, -95], to: [-110.5, -12]}
  - {<<: *street_trees, from: [174, -95], to: [174, -15]}
  # A small park east of F with lower trees.
  - shape: tree
    from: [202, -18]
    to: [234, -18]
    spacing_m: 8
    lines: 4
    line_offset: [0, -8]
    jitter_m: 2
    jitter_across_m: 2
    skip_probability: 0.3
    trunk_radius_m: [0.15, 0.35]
    canopy_radius_m: [2.0, 3.5]
    canopy_half_height_m: [1.8, 3.0]
    canopy_center_z_m: [4.0, 6.0]
  # Light poles on the inner kerbs (the ego vehicle's side, 6 m from its lane).
  - &poles
    shape: cylinder
    kind: light_pole
    from: [-90, -6]
    to: [170, -6]
    spacing_m: 30
    radius_m: [0.1, 0.14]
    height_m: [8, 9]
  - {<<: *poles, from: [-85, -104], to: [-45, -104], spacing_m: 20}
  - {<<: *poles, from: [-25, -104], to: [25, -104], spacing_m: 25}
  - {<<: *poles, from: [55, -104], to: [165, -104], spacing_m: 27.5}
  - {<<: *poles, from: [-94, -90], to: [-94, -15], spacing_m: 25}
  - {<<: *poles, from: [191, -100], to: [191, -10], spacing_m: 30}
  # Trucks in the park off A, parked side by side.
  - &parked_trucks
    shape: box
    kind: truck
    material: vehicle
    from: [-10, -20]
    to: [8, -20]
    spacing_m: 4.5
    lines: 2
    line_offset: [0, -17]
    skip_probability: 0.2
    length_m: [7, 12]
    width_m: [2.45, 2.55]
    height_m: [3.2, 4.0]
    yaw_deg: 90
    yaw_jitter_deg: 2
  # Trucks at the loading docks south of C.
  - {<<: *parked_trucks, from: [78, -132], to: [142, -132], spacing_m: 5, lines: 1,
     skip_probability: 0.3, length_m: [8, 12]}
  # Container stacks, 1-3 high in the yard between E and F, 1-4 high south of C.
  - shape: box
    kind: container
    material: metal
    from: [76, -20]
    to: [106, -20]
    spacing_m: 3.0
    lines: 4
    line_offset: [0, -18]
    skip_probability: 0.25
    length_m: 12.19
    width_m: 2.44
    height_m: 2.59
    levels: [1, 3]
    yaw_deg: 90
    yaw_jitter_deg: 1
  - shape: box
    kind: container
    material: metal
    from: [6, -134]
    to: [54, -134]
    spacing_m: 13
    lines: 9
    line_offset: [0, -3.2]
    skip_probability: 0.2
    length_m: 12.19
    width_m: 2.44
    height_m: 2.59
    levels: [1, 4]
