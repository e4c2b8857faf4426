// Robust fit of the road plane to candidate ground points: RANSAC on an evenly spread subset
// picks the plane with the most support among those a vehicle can stand on (bounded tilt,
// height near the expected one), then least squares on its inliers refines it. A kerb or a
// pavement a few centimetres higher is a separate, smaller consensus and loses.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "estimator/frontend/scan_features.h"

namespace galio {

struct PlaneFitOptions {
  double inlier_threshold_m = 0.02;  // |signed distance| counted as support [m]
  int iterations = 60;               // RANSAC hypotheses
  int sample_size = 1000;            // candidates scored per hypothesis
  int refinements = 2;               // least-squares passes, each re-selecting inliers (all
                                     // but the last on the scored subset)
  int min_inliers = 50;              // fewer: no valid plane
  double min_normal_z = 0.98;        // cos of the largest tilt against the LiDAR z axis
  double expected_offset_m = 1.8;    // expected height of the LiDAR origin [m]
  double offset_tolerance_m = 0.5;   // allowed deviation from it [m]
};

class GroundPlaneFitter {
 public:
  // The plane normal . p + offset = 0 (normal.z > 0) best supported by `points`. Invalid when
  // no hypothesis within the bounds gathers min_inliers. Deterministic: the same points give
  // the same plane. Does not allocate.
  GroundPlane Fit(const std::vector<Eigen::Vector3f>& points, const PlaneFitOptions& options);

 private:
  // Least-squares plane through every stride-th point within the band of *plane; false if
  // too few.
  static bool Refine(const std::vector<Eigen::Vector3f>& points, int stride, float threshold,
                     GroundPlane* plane);
};

}  // namespace galio
