description: >
  How many reflected (NLOS) signals may the fixes take in? Reflections off facades up to 1 m
  (practically none) to 300 m away reach the antenna; the share of the fixes' satellites that
  arrive only by reflection is measured (gps_nlos_pct), on the whole industrial and harbor
  routes with the GPS.
scenes: [industrial, harbor]
seeds: 5
duration_s: 0
run: estimate_gps
axes:
  sim.gps.nlos_max_distance_m: {values: [1, 30, 100, 300]}
metrics: [ape_enu_mean_m, ape_enu_max_m, ape_se3_mean_m, gps_cep_m, gps_p95_m, gps_nlos_pct, gps_rejected, diverged]
