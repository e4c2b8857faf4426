// The measurements of a closed-loop drive into the run pipeline in the order `galio estimate`
// gives a dataset's (apps/estimate_command.cc): the fixes as they come (each waits in the
// pipeline for the first revolution after it), and per revolution the point check, its
// features, the IMU up to and one sample past its last firing, then the revolution.
#pragma once

#include <deque>
#include <optional>
#include <string>

#include "apps/run_pipeline.h"
#include "drivers/dataset/scan_check.h"
#include "estimator/frontend/feature_extraction.h"

namespace galio {

class EstimatorFeed {
 public:
  // `pipeline` must outlive the feed.
  EstimatorFeed(RunPipeline* pipeline, const EstimatorConfig& config);

  void AddImu(const ImuSample& sample) {
    imu_.push_back(sample);
    last_imu_t_ = sample.t;
  }
  void AddFix(const GnssFix& fix) { pipeline_->AddFix(fix); }
  // The IMU a revolution ending at t_end needs has come: a sample at or after t_end.
  bool HasImuPast(double t_end) const { return last_imu_t_ && *last_imu_t_ >= t_end; }
  // One revolution (its IMU must have come, or no more will). nullopt when the point check
  // skipped it (*skipped says why) or the estimator gave no estimate (still initialising).
  std::optional<ScanEstimate> AddScan(LidarScan scan, std::string* skipped);

 private:
  RunPipeline* pipeline_;
  FeatureExtractor extractor_;
  ScanCheckConfig check_;
  std::deque<ImuSample> imu_;  // not yet given to the pipeline
  std::optional<double> last_imu_t_;
  std::optional<double> last_fed_t_;
};

}  // namespace galio
