// Analytic RayQuery worlds for sensor tests: infinite planes and axis-aligned boxes, each with
// a material, intersected exactly in double precision. Static: the time argument is ignored.
//
//   AnalyticWorld room;
//   room.AddBox({-5, -4, -2}, {5, 4, 3}, Material::kConcrete);  // a sensor inside sees walls
//   room.AddPlane({0, 0, 1}, -1.7, Material::kAsphalt);          // the ground z = -1.7
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sensor_models/ray_query.h"

namespace galio {
namespace test_worlds {

class AnalyticWorld : public RayQuery {
 public:
  // The plane of points x with normal . x = offset; seen from both sides.
  AnalyticWorld& AddPlane(const Eigen::Vector3d& normal, double offset, Material material) {
    const double n = normal.norm();
    planes_.push_back({normal / n, offset / n, material});
    return *this;
  }
  // A box [lo, hi]: hit on its outside from outside, on its inside from inside (a room).
  AnalyticWorld& AddBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Material material) {
    boxes_.push_back({lo, hi, material});
    return *this;
  }

  // The nearest hit along a unit direction within (0, tmax].
  RayHit CastOne(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tmax) const {
    RayHit best;
    double best_t = tmax;
    for (const Plane& p : planes_) {
      const double denom = p.normal.dot(d);
      if (std::abs(denom) < 1e-12) continue;
      const double t = (p.offset - p.normal.dot(o)) / denom;
      if (t > 0 && t <= best_t) {
        best_t = t;
        Set(t, denom < 0 ? p.normal : Eigen::Vector3d(-p.normal), p.material, &best);
      }
    }
    for (const Box& b : boxes_) {
      double t_near = -std::numeric_limits<double>::infinity();
      double t_far = std::numeric_limits<double>::infinity();
      int axis_near = 0, axis_far = 0;
      for (int a = 0; a < 3; ++a) {
        const double inv = 1.0 / d[a];  // +-inf for an axis-parallel ray: IEEE does the rest
        double t0 = (b.lo[a] - o[a]) * inv, t1 = (b.hi[a] - o[a]) * inv;
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > t_near) t_near = t0, axis_near = a;
        if (t1 < t_far) t_far = t1, axis_far = a;
      }
      if (t_far < std::max(t_near, 0.0)) continue;
      // Entering from outside at t_near or leaving from inside at t_far; either way the face
      // normal that faces the origin points against the ray along that axis.
      const bool inside = t_near <= 0;
      const double t = inside ? t_far : t_near;
      const int axis = inside ? axis_far : axis_near;
      if (t > 0 && t <= best_t) {
        best_t = t;
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[axis] = d[axis] > 0 ? -1.0 : 1.0;
        Set(t, n, b.material, &best);
      }
    }
    return best;
  }

  void Cast(const Eigen::Vector3d* origins, const Eigen::Vector3f* directions, int n, double t,
            float tmax, const uint64_t* keys, RayHit* hits) const override {
    for (int i = 0; i < n; ++i) {
      hits[i] = CastOne(origins[i], directions[i].cast<double>().normalized(), tmax);
    }
  }

  bool Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double tmax,
                double t) const override {
    return CastOne(origin, direction.normalized(), tmax).hit;
  }

 private:
  struct Plane {
    Eigen::Vector3d normal;
    double offset;
    Material material;
  };
  struct Box {
    Eigen::Vector3d lo, hi;
    Material material;
  };

  static void Set(double t, const Eigen::Vector3d& normal, Material m, RayHit* hit) {
    hit->hit = true;
    hit->range = static_cast<float>(t);
    hit->normal = normal.cast<float>();
    hit->material = m;
  }

  std::vector<Plane> planes_;
  std::vector<Box> boxes_;
};

// Every ray hits a concrete surface square to it at a fixed range: the cheapest possible world,
// to measure what a sensor model costs by itself.
class ConstantRangeWorld : public RayQuery {
 public:
  explicit ConstantRangeWorld(float range_m) : range_m_(range_m) {}

  void Cast(const Eigen::Vector3d* origins, const Eigen::Vector3f* directions, int n, double t,
            float tmax, const uint64_t* keys, RayHit* hits) const override {
    for (int i = 0; i < n; ++i) {
      hits[i].hit = range_m_ <= tmax;
      hits[i].range = range_m_;
      hits[i].normal = -directions[i];
      hits[i].material = Material::kConcrete;
    }
  }
  bool Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double tmax,
                double t) const override {
    return range_m_ <= tmax;
  }

 private:
  float range_m_;
};

}  // namespace test_worlds
}  // namespace galio
