// A relocalisation is taken only once it has held: `confirmations` found attempts in a row,
// with nothing else (unverified, ambiguous) between them, that agree through the odometry on
// where the odometry frame sits in the map (T_map_odom within agree_m and agree_deg).
//
// Why: one revolution can match a look-alike better than the right place, when the right
// place's keyframes saw a truck that has left since (sessions see other traffic) and a stretch
// of the same street, seen the other way round, happens to fit: on the industrial route a
// moving start was found 41 m off, turned 180 degrees, in four attempts within 0.8 s, each
// followed by an unverified or ambiguous one before the right place won for good
// (ci/bench-relocalize.sh). A wrong place rarely keeps winning while the vehicle moves on and
// the scene around it changes; the right one does.
//
//   RelocalizationConfirmer confirmer(config.relocalization);
//   if (auto T_map_odom = confirmer.Add(result, T_odom_imu)) ...  // taken
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "estimator/relocalization/relocalizer.h"

namespace galio {

// Two estimates of where the odometry frame sits in the map agree: within agree_m and
// agree_deg of each other.
bool FramesAgree(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                 const RelocalizationConfig& config);

class RelocalizationConfirmer {
 public:
  explicit RelocalizationConfirmer(const RelocalizationConfig& config) : config_(config) {}

  // One attempt's result and the odometry pose of its revolution. Returns T_map_odom once
  // confirmed (from then on, for every later found attempt that agrees).
  std::optional<Eigen::Isometry3d> Add(const RelocalizationResult& r,
                                       const Eigen::Isometry3d& T_odom_imu);
  bool confirmed() const { return confirmed_; }
  // The odometry frame changed (re-levelled: x_new = T_new_old x_old).
  void TransformOdometry(const Eigen::Isometry3d& T_new_old) {
    for (Eigen::Isometry3d& T : run_) T = T * T_new_old.inverse();
  }

 private:
  RelocalizationConfig config_;
  std::vector<Eigen::Isometry3d> run_;  // T_map_odom of the found attempts in a row
  bool confirmed_ = false;
};

}  // namespace galio
