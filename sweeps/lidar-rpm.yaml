description: >
  The VLP-16's rotation rate: 300 rpm (5 Hz, denser scans, twice the motion within one),
  600 (10 Hz, the default) and 1200 (20 Hz, half the points per revolution), on the whole
  industrial route without GPS: the drift and the time per revolution.
scenes: [industrial]
seeds: 5
duration_s: 0
run: estimate_no_gps
axes:
  sim.lidar.rpm: {values: [300, 600, 1200]}
metrics: [rpe_100m_pct, ape_se3_mean_m, ape_se3_max_m, median_ms, p99_ms, diverged]
