// The three classes of LiDAR features the front end extracts and the local map stores.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace galio {

// Edge points lie on sharp creases (matched to lines), surface points on planar patches
// (matched to planes), ground points on the road (matched to planes of the ground map only, so
// a kerb or a wall never lends the ground its normal).
enum class FeatureClass : uint8_t { kEdge = 0, kSurface = 1, kGround = 2 };
constexpr int kFeatureClassCount = 3;
constexpr std::array<FeatureClass, kFeatureClassCount> kAllFeatureClasses = {
    FeatureClass::kEdge, FeatureClass::kSurface, FeatureClass::kGround};

inline const char* FeatureClassName(FeatureClass c) {
  switch (c) {
    case FeatureClass::kEdge:
      return "edge";
    case FeatureClass::kSurface:
      return "surface";
    case FeatureClass::kGround:
      return "ground";
  }
  return "unknown";
}

// Feature points of one scan in one frame (the body frame as the front end hands them over,
// de-skewed; or the world frame once transformed).
struct FeatureCloud {
  std::vector<Eigen::Vector3d> edges;     // [m]
  std::vector<Eigen::Vector3d> surfaces;  // [m]
  std::vector<Eigen::Vector3d> ground;    // [m]
  // Registration only: points on narrow standing objects, matched to vertical lines through
  // the map's edges (the map stores them as edges).
  std::vector<Eigen::Vector3d> poles;  // [m]

  const std::vector<Eigen::Vector3d>& Of(FeatureClass c) const {
    switch (c) {
      case FeatureClass::kEdge:
        return edges;
      case FeatureClass::kSurface:
        return surfaces;
      case FeatureClass::kGround:
        return ground;
    }
    throw std::runtime_error("FeatureCloud::Of: invalid feature class");
  }
  std::vector<Eigen::Vector3d>& Of(FeatureClass c) {
    return const_cast<std::vector<Eigen::Vector3d>&>(static_cast<const FeatureCloud&>(*this).Of(c));
  }
  size_t size() const { return edges.size() + surfaces.size() + ground.size(); }
};

// At most max_points of `in`, evenly spread over it (all of it when it has fewer).
inline std::vector<Eigen::Vector3d> ThinEvenly(const std::vector<Eigen::Vector3d>& in,
                                               int max_points) {
  const size_t n = in.size();
  const size_t keep = std::min(n, static_cast<size_t>(std::max(0, max_points)));
  std::vector<Eigen::Vector3d> out;
  out.reserve(keep);
  for (size_t k = 0; k < keep; ++k) out.push_back(in[k * n / keep]);
  return out;
}

}  // namespace galio
