#include "closed_loop/estimator_feed.h"

#include <utility>

#include "common/stopwatch.h"

namespace galio {

EstimatorFeed::EstimatorFeed(RunPipeline* pipeline, const EstimatorConfig& config)
    : pipeline_(pipeline), extractor_(config.features) {
  check_.num_rings = config.features.image.num_rings;
}

std::optional<ScanEstimate> EstimatorFeed::AddScan(LidarScan scan, std::string* skipped) {
  skipped->clear();
  const ScanCheck check = CheckScan(check_, &scan);
  if (!check.skip_reason.empty()) {
    *skipped = check.skip_reason;
    return std::nullopt;
  }
  const auto t0 = WallClock::now();
  ScanFeatures features;
  extractor_.Extract(scan, &features);
  const double frontend_ms = MsSince(t0);
  while (!imu_.empty() && (!last_fed_t_ || *last_fed_t_ < scan.t_end)) {
    last_fed_t_ = imu_.front().t;
    pipeline_->AddImu(imu_.front());
    imu_.pop_front();
  }
  return pipeline_->AddScan(scan, features, frontend_ms);
}

}  // namespace galio
