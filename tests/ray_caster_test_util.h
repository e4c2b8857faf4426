// Helpers shared by the ray caster tests: a flat ground scene and one-ray casts.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "sim/ray_caster.h"
#include "sim/scene.h"

namespace galio {
namespace ray_caster_test {

// A flat 100 m x 100 m ground at z = 0 and nothing else.
inline Scene FlatScene() {
  Scene s;
  s.min_xy = Eigen::Vector2d(-50, -50);
  s.max_xy = Eigen::Vector2d(50, 50);
  return s;
}

inline RayHit CastOne(const RayCaster& caster, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                      double t = 0.0, uint64_t key = 1, float tmax = 200.0f) {
  const Eigen::Vector3f df = d.normalized().cast<float>();
  RayHit hit;
  caster.Cast(&o, &df, 1, t, tmax, &key, &hit);
  return hit;
}

inline void ExpectNormal(const RayHit& hit, const Eigen::Vector3d& expected) {
  EXPECT_NEAR(hit.normal.norm(), 1.0f, 1e-5f);
  EXPECT_GT(hit.normal.cast<double>().dot(expected), 1.0 - 1e-6)
      << "normal " << hit.normal.transpose() << " expected " << expected.transpose();
}

}  // namespace ray_caster_test
}  // namespace galio
