#include "sim/drive_session.h"

#include <cstdio>
#include <string>

#include "sim/simulation_lidar.h"

namespace galio {

DriveSession::DriveSession(const Scene& scene, const SimConfig& config, uint64_t seed,
                           const RayQuery& world, const LocalEnu& origin, double start_unix,
                           double duration_s)
    : scene_(scene),
      world_(world),
      origin_(origin),
      duration_s_(duration_s),
      vehicle_(scene, config.vehicle),
      recorder_(kTruthKnotSpacing, vehicle_.time(), vehicle_.T_world_body()),
      lidar_(config.lidar, seed),
      truth_(recorder_.t_first(), kTruthKnotSpacing),
      feed_(kTruthKnotSpacing, config.lidar_start_s, lidar_.period_s()),
      imu_(config.imu, seed),
      gnss_(config.gps, origin, start_unix, seed, config.extrinsics.gnss_lever_arm_m),
      T_imu_lidar_(config.extrinsics.T_imu_lidar()),
      near_route_(scene.route) {}

void DriveSession::SetFaults(const DeviceFaults* faults) {
  faults_ = faults;
  if (faults_) {
    gnss_.SetFault([this](GpsEpoch* epoch) { return faults_->ApplyGnss(origin_, epoch); });
  } else {
    gnss_.SetFault({});
  }
}

void DriveSession::EmitImu(bool complete, SensorBatch* batch) {
  const size_t first = batch->imu.size();
  imu_.EmitUntil(truth_, complete, &batch->imu);
  if (!faults_) return;
  size_t kept = first;
  for (size_t i = first; i < batch->imu.size(); ++i) {
    if (faults_->ApplyImu(&batch->imu[i])) batch->imu[kept++] = batch->imu[i];
  }
  batch->imu.resize(kept);
}

bool DriveSession::Step(SensorBatch* batch) {
  if (ended_) {
    // The samples at the very end of the truth, once, when the spline is complete.
    if (!emitted_final_) {
      EmitImu(true, batch);
      gnss_.EmitUntil(truth_, true, world_, &batch->gnss);
      emitted_final_ = true;
    }
    return false;
  }
  const double t_stop = duration_s_ > 0 ? duration_s_ : 1e300;
  if (!vehicle_.Step()) {
    Finish("");
    return Step(batch);
  }
  const double t = vehicle_.time();
  const Eigen::Isometry3d T = vehicle_.T_world_body();
  recorder_.Step(t, T, t_stop, [&](const StampedPose& p) {
    poses_.push_back(p);
    truth_.Push(p.T_world_body);
    feed_.Append(p);
  });
  EmitImu(false, batch);
  gnss_.EmitUntil(truth_, false, world_, &batch->gnss);
  if (duration_s_ > 0 && t >= duration_s_) {
    Finish("");
  } else if (duration_s_ <= 0 && t > vehicle_.time_limit_s()) {
    char why[96];
    std::snprintf(why, sizeof(why), "the car did not finish the route within %.0f s",
                  vehicle_.time_limit_s());
    Finish(why);
  } else if (vehicle_.phase() == VehicleSim::Phase::kDrive &&
             !near_route_.Within(T.translation().head<2>(), 5.0)) {
    char why[96];
    std::snprintf(why, sizeof(why), "the car left the route by more than 5 m at t = %.2f s", t);
    Finish(why);
  }
  return true;
}

void DriveSession::End(const std::string& because) {
  if (!ended_) Finish(because);
}

void DriveSession::Finish(const std::string& because) {
  ended_ = true;
  ended_because_ = because;
  feed_.Close(poses_.size() >= 8);
}

bool DriveSession::Scan(int k, int threads, LidarScan* scan) const {
  ScanRevolution(feed_, k, lidar_, T_imu_lidar_, world_, scan, threads);
  return !faults_ || faults_->ApplyLidar(k, scan);
}

}  // namespace galio
