// Synthetic LiDAR features for registration tests: a VLP-16 revolution in an analytic world of a
// ground plane, walls and axis-aligned boxes, its returns classified the way a LOAM front end
// would, but from the true geometry: ground points on the ground plane, edge points on the
// vertical box edges, surface points on faces away from those edges (a front end rejects
// points near creases as non-planar by their curvature).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "common/units.h"
#include "estimator/mapping/feature_cloud.h"
#include "sensor_models/vlp16_model.h"
#include "tests/test_worlds.h"

namespace galio {
namespace test_features {

struct ClassifyConfig {
  double ground_band_m = 0.08;  // ground: within this of the ground plane [m]
  double edge_band_m = 0.05;    // edge: horizontally this close to a vertical box edge [m]
  double crease_gap_m = 0.3;    // points between the edge band and this are dropped [m]
  int surface_stride = 1;       // keep every n-th surface return
  int ground_stride = 1;        // keep every n-th ground return
  int edge_stride = 1;          // keep every n-th edge return
};

class FeatureScene {
 public:
  FeatureScene& AddGround(double z) {
    ground_z_ = z;
    world_.AddPlane(Eigen::Vector3d::UnitZ(), z, Material::kAsphalt);
    return *this;
  }
  FeatureScene& AddWall(const Eigen::Vector3d& normal, double offset) {
    world_.AddPlane(normal, offset, Material::kConcrete);
    return *this;
  }
  FeatureScene& AddBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    world_.AddBox(lo, hi, Material::kConcrete);
    boxes_.push_back({lo, hi});
    return *this;
  }

  const test_worlds::AnalyticWorld& world() const { return world_; }

  // One static revolution seen from T_world_body (the LiDAR frame is the body frame here);
  // features in the body frame.
  FeatureCloud Scan(const Eigen::Isometry3d& T_world_body, int64_t revolution,
                    const Vlp16Config& lidar, const ClassifyConfig& classify) const {
    const Vlp16Model model(lidar, 42);
    const LidarScan scan = model.Scan(
        revolution, 0.0, [&](double) { return T_world_body; }, world_, 2);
    FeatureCloud out;
    int n_surface = 0, n_ground = 0, n_edge = 0;
    for (const LidarPoint& lp : scan.points) {
      const Eigen::Vector3d p(lp.x, lp.y, lp.z);
      const Eigen::Vector3d w = T_world_body * p;
      if (std::abs(w.z() - ground_z_) < classify.ground_band_m) {
        if (n_ground++ % classify.ground_stride == 0) out.ground.push_back(p);
        continue;
      }
      const double d = DistanceToVerticalEdge(w);
      if (d < classify.edge_band_m) {
        if (n_edge++ % classify.edge_stride == 0) out.edges.push_back(p);
      } else if (d >= classify.crease_gap_m) {
        if (n_surface++ % classify.surface_stride == 0) out.surfaces.push_back(p);
      }
    }
    return out;
  }

 private:
  struct Box {
    Eigen::Vector3d lo, hi;
  };

  double DistanceToVerticalEdge(const Eigen::Vector3d& w) const {
    double best_sq = std::numeric_limits<double>::infinity();
    for (const Box& b : boxes_) {
      if (w.z() < b.lo.z() - 0.1 || w.z() > b.hi.z() + 0.1) continue;
      for (double x : {b.lo.x(), b.hi.x()}) {
        for (double y : {b.lo.y(), b.hi.y()}) {
          best_sq = std::min(best_sq, (w.x() - x) * (w.x() - x) + (w.y() - y) * (w.y() - y));
        }
      }
    }
    return std::sqrt(best_sq);
  }

  test_worlds::AnalyticWorld world_;
  std::vector<Box> boxes_;
  double ground_z_ = -std::numeric_limits<double>::infinity();
};

// A pose from position [m] and yaw, pitch, roll [deg] (z-y-x).
inline Eigen::Isometry3d Pose(const Eigen::Vector3d& p, double yaw_deg, double pitch_deg = 0,
                              double roll_deg = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(DegToRad(yaw_deg), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(DegToRad(pitch_deg), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(DegToRad(roll_deg), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = p;
  return T;
}

// A 140 m street (x from -70 to 70) lined on both sides with buildings of random sizes on
// flat ground; `seed` picks the buildings.
inline FeatureScene BuildingStreet(uint64_t seed) {
  FeatureScene s;
  s.AddGround(0.0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double side : {-1.0, 1.0}) {
    for (double x = -70; x < 70;) {
      const double width = 5 + 8 * u(rng), depth = 5 + 8 * u(rng), setback = 7 + 4 * u(rng);
      const double y0 = side > 0 ? setback : -setback - depth;
      s.AddBox({x, y0, 0}, {x + width, y0 + depth, 6 + 10 * u(rng)});
      x += width + 2 + 5 * u(rng);
    }
  }
  return s;
}

}  // namespace test_features
}  // namespace galio
