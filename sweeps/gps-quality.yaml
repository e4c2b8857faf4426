description: >
  How bad may the GPS be? The receiver's correlated error (its zenith pseudorange sigma, which
  sets the fixes' CEP) from half to twice the NEO-M8N model's, and its correlation time
  from 30 s to 50 min, on the whole industrial and harbor routes: the GPS-aided error in ENU
  (what the fixes decide) and SE(3)-aligned (the map's shape). The estimator keeps its
  defaults: a user does not know the receiver's error in advance.
scenes: [industrial, harbor]
seeds: 5
duration_s: 0
run: estimate_gps
axes:
  sim.gps.gm_sigma_m: {values: [1.35, 2.69, 5.38]}
  sim.gps.gm_tau_s: {values: [30, 300, 3000]}
metrics: [ape_enu_mean_m, ape_enu_max_m, ape_se3_mean_m, gps_cep_m, gps_p95_m, gps_nlos_pct, gps_rejected, diverged]
