// How well the true car kept to its path, measured in the truth (never shown to the
// controller): the cross-track error of the true rear axle (the point the path follower
// steers along the path) from the path the follower drives (the route with its corners rounded,
// sim/path_follower.h), and how far along the path the car got.
#pragma once

#include <Eigen/Geometry>

#include "sim/path_follower.h"

namespace galio {

class TrackMeasures {
 public:
  // `path` must outlive this.
  TrackMeasures(const ReferencePath& path, const VehicleGeometry& geometry);

  // The true body pose at a sample of the drive (call at a fixed rate while the car drives).
  // Returns the cross-track error there [m].
  double Add(const Eigen::Isometry3d& T_world_body);

  int samples() const { return samples_; }
  double mean_m() const { return samples_ > 0 ? sum_m_ / samples_ : 0.0; }
  double max_m() const { return max_m_; }
  double progress_m() const { return s_; }
  double path_length_m() const { return path_.length(); }
  double fraction() const { return path_.length() > 0 ? s_ / path_.length() : 0.0; }

 private:
  const ReferencePath& path_;
  Eigen::Vector3d rear_axle_body_;
  double s_ = 0;
  double sum_m_ = 0, max_m_ = 0;
  int samples_ = 0;
};

}  // namespace galio
