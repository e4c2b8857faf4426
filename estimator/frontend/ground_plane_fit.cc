#include "estimator/frontend/ground_plane_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace galio {
namespace {

// xorshift64*: a small, fixed-seed generator so that a fit depends only on its input.
class SampleGenerator {
 public:
  int Next(int n) {
    state_ ^= state_ >> 12;
    state_ ^= state_ << 25;
    state_ ^= state_ >> 27;
    return static_cast<int>(((state_ * 0x2545F4914F6CDD1DULL) >> 33) % static_cast<uint64_t>(n));
  }

 private:
  uint64_t state_ = 0x9E3779B97F4A7C15ULL;
};

int CountInliers(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& n, float d,
                 float threshold) {
  int count = 0;
  for (const Eigen::Vector3f& p : points) count += std::abs(n.dot(p) + d) <= threshold;
  return count;
}

}  // namespace

GroundPlane GroundPlaneFitter::Fit(const std::vector<Eigen::Vector3f>& points,
                                   const PlaneFitOptions& options) {
  GroundPlane best;
  const int n = static_cast<int>(points.size());
  if (n < std::max(3, options.min_inliers)) return best;

  // Hypotheses from three points of an evenly spread subset, scored on that subset.
  const int stride = std::max(1, n / std::max(3, options.sample_size));
  const int subset = (n + stride - 1) / stride;
  const float threshold = static_cast<float>(options.inlier_threshold_m);
  SampleGenerator rng;
  int best_score = -1;
  Eigen::Vector3f best_n = Eigen::Vector3f::UnitZ();
  float best_d = 0;
  for (int it = 0; it < options.iterations; ++it) {
    const Eigen::Vector3f& a = points[rng.Next(subset) * stride];
    const Eigen::Vector3f& b = points[rng.Next(subset) * stride];
    const Eigen::Vector3f& c = points[rng.Next(subset) * stride];
    Eigen::Vector3f normal = (b - a).cross(c - a);
    const float norm = normal.norm();
    if (!(norm > 1e-6f)) continue;  // repeated or collinear sample
    normal /= norm;
    if (normal.z() < 0) normal = -normal;
    if (normal.z() < options.min_normal_z) continue;  // too steep to drive on
    const float d = -normal.dot(a);
    if (std::abs(d - options.expected_offset_m) > options.offset_tolerance_m) continue;
    int score = 0;
    for (int k = 0; k < subset; ++k)
      score += std::abs(normal.dot(points[k * stride]) + d) <= threshold;
    if (score > best_score) {
      best_score = score;
      best_n = normal;
      best_d = d;
    }
  }
  if (best_score < 3) return best;

  best.normal = best_n.cast<double>();
  best.offset = best_d;
  // The first passes on the subset (the hypothesis only needs to get close), the last on all.
  for (int r = 0; r < options.refinements; ++r) {
    const int step = r + 1 < options.refinements ? stride : 1;
    if (!Refine(points, step, threshold, &best)) return GroundPlane();
  }
  best.inliers =
      CountInliers(points, best.normal.cast<float>(), static_cast<float>(best.offset), threshold);
  best.valid = best.inliers >= options.min_inliers && best.normal.z() >= options.min_normal_z;
  return best;
}

bool GroundPlaneFitter::Refine(const std::vector<Eigen::Vector3f>& points, int stride,
                               float threshold, GroundPlane* plane) {
  // Moments about a point near the data (the first inlier) keep double sums well conditioned.
  const Eigen::Vector3f n = plane->normal.cast<float>();
  const float d = static_cast<float>(plane->offset);
  Eigen::Vector3d ref = Eigen::Vector3d::Zero(), sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  int count = 0;
  for (size_t i = 0; i < points.size(); i += stride) {
    if (std::abs(n.dot(points[i]) + d) > threshold) continue;
    const Eigen::Vector3d p = points[i].cast<double>();
    if (count == 0) ref = p;
    const Eigen::Vector3d q = p - ref;
    sum += q;
    outer += q * q.transpose();
    ++count;
  }
  if (count < 3) return false;
  const Eigen::Vector3d mean = sum / count;
  const Eigen::Matrix3d cov = outer / count - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d normal = eig.eigenvectors().col(0);  // smallest eigenvalue first
  if (normal.z() < 0) normal = -normal;
  plane->normal = normal;
  plane->offset = -normal.dot(mean + ref);
  return true;
}

}  // namespace galio
