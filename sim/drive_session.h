// One drive simulated step by step, its sensors' data handed out as simulated time advances:
// the simulator half of a closed loop. Each physics step records the pose (sim/pose_recorder.h),
// grows the ground-truth spline, and emits the IMU samples and GNSS epochs that spline now
// reaches; a LiDAR revolution can be ray-cast once the truth around it is recorded. The data
// are those `galio simulate` writes for the same scene, seed and configuration (bit for bit
// when the car drives on the truth): the same models, the same spline, the same randomness.
//
// Nothing here knows the estimator: the car steers on a PoseSource (sim/path_follower.h).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/local_enu.h"
#include "common/sensor_data.h"
#include "common/stamped_pose.h"
#include "estimator/spline/se3_spline.h"
#include "sensor_models/ray_query.h"
#include "sensor_models/vlp16_model.h"
#include "sim/device_faults.h"
#include "sim/path_follower.h"
#include "sim/pose_recorder.h"
#include "sim/scene.h"
#include "sim/sensor_streams.h"
#include "sim/simulation_config.h"
#include "sim/truth_feed.h"
#include "sim/vehicle_sim.h"

namespace galio {

// What one physics step made computable.
struct SensorBatch {
  std::vector<ImuSample> imu;
  std::vector<GnssEpochRecord> gnss;
  void clear() {
    imu.clear();
    gnss.clear();
  }
};

class DriveSession {
 public:
  // `scene`, `world` (the scene's ray caster) and `origin` (its ENU origin) must outlive the
  // session. duration_s > 0 ends the drive then; otherwise it ends when the car has stopped at
  // the end of the route. Throws ConfigError for a bad configuration.
  DriveSession(const Scene& scene, const SimConfig& config, uint64_t seed, const RayQuery& world,
               const LocalEnu& origin, double start_unix, double duration_s);
  // The devices' faults from now on (sim/device_faults.h); `faults` must outlive the session.
  void SetFaults(const DeviceFaults* faults);

  // The pose the car steers on from now on (the truth when empty).
  void SetPoseSource(PoseSource source) { vehicle_.SetPoseSource(std::move(source)); }

  // One physics step; the IMU samples and GNSS epochs it made computable are appended to
  // *batch. Returns false, without stepping, once the drive is over: the car stood still at
  // the end, duration_s was reached, the car got stuck or left the route by more than 5 m
  // (ended_because() says which of the last two), or End() was called. The first such call
  // still appends the samples at the very end of the truth. MuJoCo diverging throws.
  bool Step(SensorBatch* batch);
  // Ends the drive now (the caller's own criterion, e.g. a safe stop that is complete).
  void End(const std::string& because);

  double time() const { return vehicle_.time(); }  // [s] of the state after the last step
  bool ended() const { return ended_; }
  // Why the drive ended before its end; "" when it completed (or is still going).
  const std::string& ended_because() const { return ended_because_; }

  // Revolution k can be ray-cast: the truth around it is recorded, or the drive has ended with
  // revolution k inside it.
  bool RevolutionReady(int k) const { return feed_.Ready(k); }
  double RevolutionStart(int k) const { return feed_.RevolutionStart(k); }
  // Revolution k (RevolutionReady(k)) into *scan, ray-cast on `threads` threads, as the
  // sensor sends it: false when it sends nothing of it (a blackout).
  bool Scan(int k, int threads, LidarScan* scan) const;

  const Se3Spline& truth() const { return truth_; }
  const VehicleSim& vehicle() const { return vehicle_; }
  const Trajectory& poses() const { return poses_; }  // the record, every knot spacing
  const Vlp16Model& lidar() const { return lidar_; }
  const Eigen::Isometry3d& T_imu_lidar() const { return T_imu_lidar_; }

 private:
  void Finish(const std::string& because);
  void EmitImu(bool complete, SensorBatch* batch);

  const Scene& scene_;
  const RayQuery& world_;
  const LocalEnu& origin_;
  const DeviceFaults* faults_ = nullptr;
  double duration_s_;
  VehicleSim vehicle_;
  PoseRecorder recorder_;
  Vlp16Model lidar_;
  Se3Spline truth_;
  TruthFeed feed_;
  ImuStream imu_;
  GnssStream gnss_;
  Eigen::Isometry3d T_imu_lidar_;
  RouteProximity near_route_;
  Trajectory poses_;
  bool ended_ = false, emitted_final_ = false;
  std::string ended_because_;
};

}  // namespace galio
