description: >
  LiDAR returns missing at random (rain, dark or specular surfaces) from 0.1 % to 50 % of the
  points, on the whole industrial and harbor routes without GPS: the LiDAR-inertial drift.
scenes: [industrial, harbor]
seeds: 5
duration_s: 0
run: estimate_no_gps
axes:
  sim.lidar.dropout_probability: {values: [0.001, 0.2, 0.5]}
metrics: [rpe_100m_pct, ape_se3_mean_m, ape_se3_max_m, p99_ms, diverged]
