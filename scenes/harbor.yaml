# A container terminal: a wide open quay (720 m x 400 m, the extent) ending at a vertical quay
# wall with water beyond it, three ship-to-shore cranes on the quay edge, sparse container stacks, high
# light masts, sheds and a fence on the land side, and a long loop in the open where the LiDAR
# sees few features. A terminal tractor drives the loop the other way round, a reach stacker
# shuttles between two stack blocks.
# Format: scenes/README.md. Coordinates: ENU metres, origin at the route start.
name: harbor
origin: {latitude_deg: 51.96060, longitude_deg: 4.03360, altitude_m: 45.0}
# The ground ends at the quay edge, y = 330: beyond it there is only the water surface.
extent: {min: [-80, -70], max: [640, 330]}

terrain:
  cell_m: 1.0
  grade: [0.0, 0.0015]
  waves:
    - {amplitude_m: 0.15, wavelength_m: 250, direction_deg: 20}
  bumps:
    - {a: [250, -9], b: [250, 9], height_m: 0.07, width_m: 2.5}
    - {a: [300, 281], b: [300, 299], height_m: 0.07, width_m: 2.5}

route:
  closed: true
  speed_kmh: 20
  corner_radius_m: 12
  # Counter-clockwise: east along the land side, north, west along the quay, south.
  waypoints: [[0, 0], [560, 0], [560, 290], [-40, 290], [-40, 0]]

# Beyond the quay edge (y = 330), a 50 m strip of water 2 m below the quay.
water:
  - polygon: [[-80, 330], [640, 330], [640, 380], [-80, 380]]
    level_m: -2.0

boxes:
  # Quay wall: its water-side face is the vertical edge, from 3 m below to a 0.3 m kerb above.
  - {kind: quay_wall, center: [280, 329.75], size: [720, 0.5, 3.3], base_m: -3.0}
  # Ship-to-shore cranes at x = 120, 260, 400: four legs, side girders and portal beams at
  # 42 m, a boom over the water at 45 m and a machinery house on it.
  - &leg {kind: crane, center: [112, 300], size: [1.5, 1.5, 42], material: metal}
  - {<<: *leg, center: [128, 300]}
  - {<<: *leg, center: [112, 326]}
  - {<<: *leg, center: [128, 326]}
  - &girder {kind: crane, center: [112, 313], size: [1.5, 27.5, 3], base_m: 42, material: metal}
  - {<<: *girder, center: [128, 313]}
  - &portal {kind: crane, center: [120, 300], size: [17.5, 1.5, 2.5], base_m: 42, material: metal}
  - {<<: *portal, center: [120, 326]}
  - &boom {kind: crane, center: [120, 336], size: [3, 84, 4], base_m: 45, material: metal}
  - &house {kind: crane, center: [120, 306], size: [10, 8, 5], base_m: 45, material: metal}
  - {<<: *leg, center: [252, 300]}
  - {<<: *leg, center: [268, 300]}
  - {<<: *leg, center: [252, 326]}
  - {<<: *leg, center: [268, 326]}
  - {<<: *girder, center: [252, 313]}
  - {<<: *girder, center: [268, 313]}
  - {<<: *portal, center: [260, 300]}
  - {<<: *portal, center: [260, 326]}
  - {<<: *boom, center: [260, 336]}
  - {<<: *house, center: [260, 306]}
  - {<<: *leg, center: [392, 300]}
  - {<<: *leg, center: [408, 300]}
  - {<<: *leg, center: [392, 326]}
  - {<<: *leg, center: [408, 326]}
  - {<<: *girder, center: [392, 313]}
  - {<<: *girder, center: [408, 313]}
  - {<<: *portal, center: [400, 300]}
  - {<<: *portal, center: [400, 326]}
  - {<<: *boom, center: [400, 336]}
  - {<<: *house, center: [400, 306]}
  # Land side: sheds, a gate house and the terminal fence (with a gate at x = 35..45).
  - {kind: warehouse, center: [60, -50], size: [80, 30, 9], material: metal}
  - {kind: warehouse, center: [250, -52], size: [100, 26, 12], material: metal}
  - {kind: warehouse, center: [450, -50], size: [60, 30, 8], material: metal}
  - {kind: building, center: [-60, -40], size: [8, 6, 3.5], material: concrete}
  - {kind: fence, center: [-20, -28], size: [110, 0.08, 2.2], material: metal}
  - {kind: fence, center: [337.5, -28], size: [585, 0.08, 2.2], material: metal}

movers:
  # Clockwise around the loop, 6 m outside the ego route: meets the ego vehicle head-on.
  - name: tractor
    path: [[-46, -6], [-46, 296], [566, 296], [566, -6]]
    closed: true
    speed_mps: 7
    size: [16.0, 2.5, 4.0]
  - name: reach_stacker
    path: [[230, 100], [230, 250]]
    closed: false
    speed_mps: 3.5
    size: [11.0, 4.5, 5.0]

rows:
  # Container stack blocks, 1-4 high, with gaps.
  - &stacks
    shape: box
    kind: container
    material: metal
    from: [60, 100]
    to: [138, 100]
    spacing_m: 13
    lines: 6
    line_offset: [0, 3.0]
    skip_probability: 0.35
    length_m: 12.19
    width_m: 2.44
    height_m: 2.59
    levels: [1, 4]
    yaw_jitter_deg: 1
  - {<<: *stacks, from: [250, 120], to: [328, 120], lines: 5}
  - {<<: *stacks, from: [420, 60], to: [498, 60], lines: 4}
  - {<<: *stacks, from: [120, 200], to: [198, 200], lines: 5}
  - {<<: *stacks, from: [380, 210], to: [458, 210], lines: 4}
  # Trucks and empty chassis waiting near the gate.
  - shape: box
    kind: truck
    material: vehicle
    from: [20, 40]
    to: [100, 40]
    spacing_m: 5
    skip_probability: 0.4
    length_m: [12, 16]
    width_m: 2.5
    height_m: [1.5, 4.0]
    yaw_deg: 90
    yaw_jitter_deg: 2
  # High light masts.
  - &masts {shape: cylinder, kind: light_mast, from: [40, 150], to: [520, 150], spacing_m: 120,
            radius_m: [0.4, 0.5], height_m: [28, 32]}
  - {<<: *masts, from: [-20, -18], to: [580, -18], spacing_m: 150}
  - {<<: *masts, from: [50, 312], to: [470, 312], spacing_m: 140}
  # Mooring bollards along the quay edge.
  - {shape: cylinder, kind: bollard, from: [-70, 328.5], to: [630, 328.5], spacing_m: 25,
     radius_m: 0.25, height_m: 0.8}
