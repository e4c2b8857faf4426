#include "sim/drive_recorder.h"

#include "sim/dataset_meta.h"

namespace galio {

DriveRecorder::DriveRecorder(const std::string& dir, bool overwrite)
    : writer_(dir, overwrite, false) {}

void DriveRecorder::AddImu(const ImuSample& sample) {
  writer_.AddImu(sample);
  ++summary_.imu_samples;
}

void DriveRecorder::AddGnss(const GnssEpochRecord& epoch) {
  writer_.AddNmea(epoch.sentences);
  ++summary_.gnss_epochs;
  if (epoch.valid) {
    fix_errors_.Add(epoch.antenna_fix_enu, epoch.antenna_true_enu);
  } else {
    ++summary_.gnss_invalid;
  }
}

void DriveRecorder::AddScan(int k, const LidarScan& scan) {
  writer_.AddScan(k, scan);
  ++summary_.revolutions;
  summary_.points += static_cast<int64_t>(scan.points.size());
}

void DriveRecorder::Finish(const DriveSession& session, const Scene& scene, const SimConfig& config,
                           uint64_t seed, const Eigen::Isometry3d& T_imu_lidar,
                           const YAML::Node& extra) {
  const Trajectory& poses = session.poses();
  summary_.simulated_s = session.truth().max_time();
  for (size_t i = 1; i < poses.size(); ++i) {
    summary_.route_length_m +=
        (poses[i].T_world_body.translation() - poses[i - 1].T_world_body.translation()).norm();
  }
  summary_.gnss_error = fix_errors_.Summarize();
  writer_.WriteGroundTruth(SampleTruth(session.truth(), config.ground_truth_rate_hz));
  writer_.WriteReferenceIns(ReferenceIns(session.truth(), config.reference, seed));
  YAML::Node meta = DatasetMeta(
      {scene, config, seed, session.lidar().period_s(), T_imu_lidar, false, {}}, summary_);
  for (const auto& entry : extra) meta[entry.first.as<std::string>()] = entry.second;
  writer_.WriteMeta(meta);
  writer_.Commit();
}

}  // namespace galio
