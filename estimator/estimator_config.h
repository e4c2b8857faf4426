// Every parameter of the LiDAR-inertial estimator, grouped by module. The app loads them from
// YAML (`galio estimate --config FILE`) and `--set key=value`; `--print-config` lists them.
#pragma once

#include <string>

#include "estimator/deskew/deskewer.h"
#include "estimator/frontend/feature_extraction.h"
#include "estimator/gnss/gps_pose_graph.h"
#include "estimator/imu/imu_noise.h"
#include "estimator/initialization/gravity_alignment.h"
#include "estimator/initialization/relevel.h"
#include "estimator/loop/loop_closer.h"
#include "estimator/mapping/free_space_image.h"
#include "estimator/mapping/map_builder.h"
#include "estimator/mapping/map_extension.h"
#include "estimator/mapping/voxel_map.h"
#include "estimator/recovery/lockout_detector.h"
#include "estimator/recovery/sensor_gaps.h"
#include "estimator/registration/scan_to_map.h"
#include "estimator/relocalization/map_tracker.h"
#include "estimator/relocalization/relocalizer.h"
#include "estimator/window/outage_smoother.h"
#include "estimator/window/sliding_window.h"

namespace galio {

struct EstimatorConfig {
  bool use_imu = true;  // false: LiDAR-only odometry (constant-velocity prediction), for comparison
  int max_ground_features = 800;    // ground points registered per scan (evenly subsampled) [-]
  bool register_less_flat = false;  // register the denser "less flat" surface set [-]
  bool registration_prior = true;   // the IMU prediction regularises the registration
  // Weak on purpose [m], [deg] per axis: the window already has the IMU, must not count it twice.
  double prior_translation_sigma_m = 0.5;
  double prior_rotation_sigma_deg = 1.0;
  bool project_degenerate = false;   // drop the registration's information along degenerate axes
  double gate_translation_m = 0.25;  // registrations farther than this from the IMU prediction
  double gate_rotation_deg = 0.5;    // (or turned more) are rejected as wrong matches
  // Gate widening per second since the last accepted registration [m/s], [deg/s]: no lockout.
  double gate_growth_mps = 0.5;
  double gate_growth_deg_per_s = 0.5;
  // A measured velocity (AddVelocity) joins the revolution ending within this of its time [s];
  // the vehicle's acceleration over the offset is added to its sigma [m/s^2].
  double velocity_max_offset_s = 0.05;
  double velocity_offset_accel_mps2 = 2.0;
  ImuNoiseConfig imu;
  InitializationConfig init;
  ReLevelConfig relevel;
  RecoveryConfig recovery;
  SensorGapConfig gaps;  // IMU and LiDAR gaps (bridged, LiDAR-only) and GPS outages: events
  FeatureExtractionConfig features;
  DeskewConfig deskew;
  FreeSpaceConfig moving;  // returns on moving objects, dropped from registration and map
  ScanToMapConfig registration;
  VoxelMapConfig map;
  WindowConfig window;
  OutageSmootherConfig smoother;        // LiDAR outages re-solved for the final trajectory (no GPS)
  GpsFusionConfig gps;                  // GPS pose graph (galio estimate without --no-gps)
  LoopClosureConfig loop;               // loop closures in the GPS pose graph
  MapBuilderConfig map_output;          // the saved map (map.pcd)
  RelocalizationConfig relocalization;  // finding the vehicle in a saved map (--map)
  MapTrackingConfig map_tracking;       // following it there once found (--map)
  MapExtensionConfig map_extension;     // adding to it (--extend, galio map merge)

  template <class V>
  void VisitParams(V& v) {
    v.Bool("use_imu", &use_imu, "fuse the IMU (false: LiDAR-only odometry)");
    v.Double("velocity_max_offset_s", &velocity_max_offset_s, "s", 0, 1,
             "a measured (GNSS Doppler) velocity joins the revolution ending within this of it");
    v.Double("velocity_offset_accel_mps2", &velocity_offset_accel_mps2, "m/s^2", 0, 100,
             "acceleration over that offset, added to the measured velocity's sigma");
    v.Int("max_ground_features", &max_ground_features, "", 0, 1000000,
          "ground points registered per scan; the road constrains only 3 dof, so a few hundred do");
    v.Bool("registration_prior", &registration_prior,
           "the IMU prediction is a prior of the scan registration");
    v.Double("prior_translation_sigma_m", &prior_translation_sigma_m, "m", 1e-4, 100,
             "sigma of the IMU prediction's position in the registration");
    v.Double("prior_rotation_sigma_deg", &prior_rotation_sigma_deg, "deg", 1e-4, 180,
             "sigma of the IMU prediction's attitude in the registration");
    v.Bool("project_degenerate", &project_degenerate,
           "remove the registration's information along degenerate directions");
    v.Double("gate_translation_m", &gate_translation_m, "m", 0.01, 1000,
             "reject a registration this far from the IMU prediction");
    v.Double("gate_rotation_deg", &gate_rotation_deg, "deg", 0.01, 180,
             "reject a registration turned this far from the IMU prediction");
    v.Double("gate_growth_mps", &gate_growth_mps, "m/s", 0, 100,
             "translation gate growth per second since the last accepted registration");
    v.Double("gate_growth_deg_per_s", &gate_growth_deg_per_s, "deg/s", 0, 100,
             "rotation gate growth per second since the last accepted registration");
    v.Bool("register_less_flat", &register_less_flat,
           "register the denser less-flat surface set instead of the flattest points");
    v.Group("imu", &imu);
    v.Group("init", &init);
    v.Group("relevel", &relevel);
    v.Group("recovery", &recovery);
    v.Group("gaps", &gaps);
    v.Group("features", &features);
    v.Group("deskew", &deskew);
    v.Group("moving", &moving);
    v.Group("registration", &registration);
    v.Group("map", &map);
    v.Group("window", &window);
    v.Group("smoother", &smoother);
    v.Group("gps", &gps);
    v.Group("loop", &loop);
    v.Group("map_output", &map_output);
    v.Group("relocalization", &relocalization);
    v.Group("map_tracking", &map_tracking);
    v.Group("map_extension", &map_extension);
  }
};

}  // namespace galio
