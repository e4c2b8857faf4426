// Collects, while a run goes, what its saved map (RUN/map/, maps/map_store.h) keeps of each
// keyframe, and builds that map at the end from the run's final poses. A keyframe is an
// accepted revolution every spacing_m of travel: its de-skewed map features in the IMU frame,
// thinned evenly as the loop closer keeps them, and its odometry pose (for the pose graph's
// odometry edges, which the final poses, pulled by the fixes, are not a measurement of).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "common/stamped_pose.h"
#include "estimator/gnss/gps_pose_graph.h"
#include "estimator/loop/loop_closer.h"
#include "estimator/mapping/session_map.h"

namespace galio {

struct SessionMapInput {
  const Trajectory& final_poses;  // one per revolution (ENU when georeferenced)
  bool georeferenced = false;     // final_poses are in ENU of `origin`
  double latitude_deg = 0, longitude_deg = 0, altitude_m = 0;  // the ENU origin
  std::vector<LoopConstraint> loops;                           // the graph's accepted loop closures
  const std::vector<FixRecord>* fixes = nullptr;               // the graph's verdicts, or:
  const std::vector<GpsMeasurement>* measurements = nullptr;   // all used (a run in a map)
  // Where the antenna sits in the IMU frame: each fix's antenna_map is the final pose at
  // its time (interpolated) times this.
  Eigen::Vector3d gnss_lever_arm_m = Eigen::Vector3d::Zero();
  std::string start_time_utc, dataset, galio_version;
};

class SessionMapRecorder {
 public:
  SessionMapRecorder(const LoopClosureConfig& keyframes, const GpsFusionConfig& odometry_sigmas);

  void AddRevolution(double t, const Eigen::Isometry3d& T_odom_imu, const FeatureCloud& features,
                     bool accepted);
  // The odometry frame changed (x_new = T x_old).
  void TransformOdometry(const Eigen::Isometry3d& T);

  // The session as a map of its own (session 1): keyframes at their final poses, odometry
  // edges between consecutive ones, the loops moved onto the keyframes nearest their ends,
  // the fixes; `dense` is the run's map.pcd cloud. Keyframes whose time has no final pose
  // (none when final_poses holds every revolution) are left out.
  SessionMap Build(const SessionMapInput& in, MapCloud dense) const;

  size_t keyframes() const { return keyframes_.size(); }

 private:
  struct Kept {
    double t;
    Eigen::Isometry3d T_odom_imu;
    FeatureCloud features_imu;
  };
  Eigen::Matrix<double, 6, 1> OdometrySigma(double distance_m, int revolutions) const;

  LoopClosureConfig config_;
  GpsFusionConfig sigmas_;
  std::vector<Kept> keyframes_;
  std::optional<Eigen::Vector3d> last_position_;
  double path_m_ = 0, last_keyframe_path_m_ = -1e18;
};

}  // namespace galio
