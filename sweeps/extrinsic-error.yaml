description: >
  How much LiDAR-IMU miscalibration is tolerable? The estimator is given the LiDAR's rotation
  wrong by 0 to 2 degrees about the yaw axis (the one that bends the trajectory) and its lever
  arm wrong by 0 to 0.5 m forward, on the whole industrial route with the GPS: the final
  error, and the LiDAR-inertial drift it leaves.
scenes: [industrial]
seeds: 5
duration_s: 0
run: estimate_gps
axes:
  closed_loop.extrinsic_error.rotation_deg: {values: [0, 0.5, 1, 2]}
  closed_loop.extrinsic_error.lever_m.x: {values: [0, 0.25, 0.5]}
set: {closed_loop.extrinsic_error.axis: yaw}
metrics: [ape_enu_mean_m, ape_enu_max_m, ape_se3_mean_m, ape_se3_max_m, rpe_100m_pct, gps_rejected, diverged]
