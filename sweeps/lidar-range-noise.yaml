description: >
  LiDAR range noise from a third to almost seven times the VLP-16's 1.5 cm (sigma), on the
  whole industrial and harbor routes without GPS: the LiDAR-inertial drift.
scenes: [industrial, harbor]
seeds: 5
duration_s: 0
run: estimate_no_gps
axes:
  sim.lidar.range_noise_m: {values: [0.005, 0.03, 0.1]}
metrics: [rpe_100m_pct, ape_se3_mean_m, ape_se3_max_m, p99_ms, diverged]
