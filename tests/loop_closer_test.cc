// Loop closure on synthetic VLP-16 scans of a street driven out and back: the revisit is
// registered against the first pass's keyframes and the relative pose between the passes comes
// out to centimetres although the odometry has drifted by decimetres; a guess far from the
// truth, a corridor that leaves a direction loose and non-tracking revolutions give no loop.
#include "estimator/loop/loop_closer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "common/params.h"
#include "common/units.h"
#include "tests/synthetic_features.h"

namespace galio {
namespace {

using test_features::ClassifyConfig;
using test_features::FeatureScene;
using test_features::Pose;

// A 140 m street lined with buildings of random sizes on flat ground.
FeatureScene Street() { return test_features::BuildingStreet(11); }

// Two walls 6 m apart and the road: nothing fixes the position along the corridor.
FeatureScene Corridor() {
  FeatureScene s;
  s.AddGround(0.0).AddWall(Eigen::Vector3d::UnitY(), 3.0).AddWall(Eigen::Vector3d::UnitY(), -3.0);
  return s;
}

struct Revolution {
  double t = 0;
  Eigen::Isometry3d truth;     // T_world_imu
  Eigen::Isometry3d odometry;  // drifted
};

// Out along the street's right lane from x = -50 to 50 and back along the left one, a
// revolution every 2 m at 5 m/s. The odometry turns 0.005 deg and slips 1 cm per revolution
// more than the truth: by the end 0.5 deg and about a metre from where it started.
std::vector<Revolution> OutAndBack() {
  std::vector<Revolution> out;
  double t = 0;
  auto add = [&](const Eigen::Isometry3d& truth) {
    Revolution r;
    r.t = t;
    r.truth = truth;
    if (out.empty()) {
      r.odometry = truth;
    } else {
      const Eigen::Isometry3d step = out.back().truth.inverse() * truth;
      Eigen::Isometry3d drift = Pose({0.01, 0, 0}, 0.005);
      r.odometry = out.back().odometry * drift * step;
    }
    out.push_back(r);
    t += 0.4;
  };
  for (double x = -50; x <= 50; x += 2) add(Pose({x, -1.5, 1.8}, 0));
  for (double x = 50; x >= -50; x -= 2) add(Pose({x, 1.5, 1.8}, 180));
  return out;
}

LoopClosureConfig TestConfig() {
  LoopClosureConfig c;
  c.min_age_s = 5.0;  // this drive is short
  c.min_path_m = 20.0;
  return c;
}

ClassifyConfig Features() {
  ClassifyConfig c;
  c.surface_stride = 4;
  c.ground_stride = 8;
  return c;
}

struct Error {
  double translation_m, rotation_deg;
};
Error ErrorOf(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Isometry3d d = a.inverse() * b;
  return {d.translation().norm(), RadToDeg(Eigen::AngleAxisd(d.rotation()).angle())};
}

TEST(LoopCloser, TiesTheReturnPassToTheFirstOneToCentimetres) {
  const FeatureScene scene = Street();
  const Vlp16Config lidar;
  const std::vector<Revolution> drive = OutAndBack();
  LoopCloser loops(TestConfig());
  std::vector<LoopConstraint> found;
  double worst_odometry_m = 0, worst_loop_m = 0, worst_loop_deg = 0;
  for (size_t i = 0; i < drive.size(); ++i) {
    const FeatureCloud f = scene.Scan(drive[i].truth, static_cast<int64_t>(i), lidar, Features());
    // Without GPS the best pose is the odometry's: the guess carries all its drift.
    const auto best = [&](double t) -> std::optional<Eigen::Isometry3d> {
      for (const Revolution& r : drive) {
        if (std::abs(r.t - t) < 1e-9) return r.odometry;
      }
      return std::nullopt;
    };
    const std::optional<LoopConstraint> c =
        loops.AddRevolution(drive[i].t, drive[i].odometry, f, true, best);
    if (!c) continue;
    found.push_back(*c);
    const Revolution* a = nullptr;
    for (const Revolution& r : drive) {
      if (std::abs(r.t - c->t_a) < 1e-9) a = &r;
    }
    ASSERT_NE(a, nullptr);
    EXPECT_DOUBLE_EQ(c->t_b, drive[i].t);
    ASSERT_LT(c->t_a + 5.0, c->t_b);
    const Eigen::Isometry3d truth_ab = a->truth.inverse() * drive[i].truth;
    const Error e = ErrorOf(c->T_a_b, truth_ab);
    // The keyframes' features are exact here; what is left is the range noise averaged over
    // a few thousand matches and the submap's voxel merging: centimetres, hundredths of a deg.
    EXPECT_LT(e.translation_m, 0.04) << "loop " << c->t_a << " -> " << c->t_b;
    EXPECT_LT(e.rotation_deg, 0.1) << "loop " << c->t_a << " -> " << c->t_b;
    worst_loop_m = std::max(worst_loop_m, e.translation_m);
    worst_loop_deg = std::max(worst_loop_deg, e.rotation_deg);
    const Error odometry = ErrorOf(a->odometry.inverse() * drive[i].odometry, truth_ab);
    worst_odometry_m = std::max(worst_odometry_m, odometry.translation_m);
  }
  std::printf("%zu loops of %d searches; worst %.4f m, %.4f deg; odometry off by up to %.3f m\n",
              found.size(), loops.stats().searches, worst_loop_m, worst_loop_deg, worst_odometry_m);
  // The return pass from x = 50 to -50: a search every 5 m once 20 m and 5 s from the first.
  EXPECT_GE(found.size(), 10u);
  EXPECT_EQ(loops.stats().accepted, static_cast<int>(found.size()));
  // What the loops correct: the odometry's relative pose between the passes is decimetres off.
  EXPECT_GT(worst_odometry_m, 0.3);
}

TEST(LoopCloser, AGuessFarFromTheTruthGivesNoLoop) {
  const FeatureScene scene = Street();
  const Vlp16Config lidar;
  const std::vector<Revolution> drive = OutAndBack();
  LoopCloser loops(TestConfig());
  int searches = 0;
  for (size_t i = 0; i < drive.size(); ++i) {
    const FeatureCloud f = scene.Scan(drive[i].truth, static_cast<int64_t>(i), lidar, Features());
    // The return pass believes it is 6 m further along the street than it is (a GPS jump
    // the graph took).
    const bool back = i > drive.size() / 2;
    const auto best = [&](double t) -> std::optional<Eigen::Isometry3d> {
      for (size_t k = 0; k < drive.size(); ++k) {
        if (std::abs(drive[k].t - t) > 1e-9) continue;
        Eigen::Isometry3d T = drive[k].truth;
        if (k > drive.size() / 2) T.translation().x() -= 6.0;
        return T;
      }
      return std::nullopt;
    };
    EXPECT_FALSE(loops.AddRevolution(drive[i].t, drive[i].truth, f, true, best));
    if (back && loops.last_outcome() != LoopOutcome::kNoSearch &&
        loops.last_outcome() != LoopOutcome::kNoCandidate) {
      ++searches;
      EXPECT_NE(loops.last_outcome(), LoopOutcome::kAccepted);
    }
  }
  std::printf("%d searches from a guess 6 m off, none accepted\n", searches);
  EXPECT_GE(searches, 10);
  EXPECT_EQ(loops.stats().accepted, 0);
}

TEST(LoopCloser, ACorridorLeavesTheDirectionAlongItLooseAndGivesNoLoop) {
  const FeatureScene scene = Corridor();
  const Vlp16Config lidar;
  std::vector<Revolution> drive = OutAndBack();
  LoopCloser loops(TestConfig());
  int weak = 0;
  for (size_t i = 0; i < drive.size(); ++i) {
    // Both passes in the corridor's middle lane.
    drive[i].truth.translation().y() = 0;
    const FeatureCloud f = scene.Scan(drive[i].truth, static_cast<int64_t>(i), lidar, Features());
    const auto best = [&](double t) -> std::optional<Eigen::Isometry3d> {
      for (const Revolution& r : drive) {
        if (std::abs(r.t - t) < 1e-9) return r.truth;
      }
      return std::nullopt;
    };
    EXPECT_FALSE(loops.AddRevolution(drive[i].t, drive[i].truth, f, true, best));
    if (loops.last_outcome() == LoopOutcome::kWeak) ++weak;
  }
  std::printf("%d of %d searches weak\n", weak, loops.stats().searches);
  EXPECT_GE(weak, 10);
}

TEST(LoopCloser, KeepsAndSearchesFromTrackingRevolutionsOnly) {
  const FeatureScene scene = Street();
  const Vlp16Config lidar;
  const std::vector<Revolution> drive = OutAndBack();
  LoopCloser loops(TestConfig());
  for (size_t i = 0; i < drive.size(); ++i) {
    const FeatureCloud f = scene.Scan(drive[i].truth, static_cast<int64_t>(i), lidar, Features());
    const auto best = [&](double) -> std::optional<Eigen::Isometry3d> { return drive[i].truth; };
    EXPECT_FALSE(loops.AddRevolution(drive[i].t, drive[i].truth, f, false, best));
    EXPECT_EQ(loops.last_outcome(), LoopOutcome::kNoSearch);
  }
  EXPECT_EQ(loops.stats().keyframes, 0);
  EXPECT_EQ(loops.stats().searches, 0);
  const auto none = [](double) -> std::optional<Eigen::Isometry3d> { return std::nullopt; };
  EXPECT_THROW(loops.AddRevolution(drive.front().t, drive.front().truth, {}, true, none),
               std::invalid_argument);
}

TEST(LoopCloser, RejectsBadConfigurations) {
  LoopClosureConfig c;
  c.keyframe_spacing_m = 0;
  EXPECT_THROW(LoopCloser{c}, ConfigError);
  c = LoopClosureConfig();
  c.min_match_fraction = 1.5;
  EXPECT_THROW(LoopCloser{c}, ConfigError);
  c = LoopClosureConfig();
  c.registration.correspondence.neighbor_radius_m = 3.0;  // beyond the submap's query radius
  EXPECT_THROW(LoopCloser{c}, ConfigError);
  c = LoopClosureConfig();
  c.coarse_registration.correspondence.neighbor_radius_m = 3.0;
  EXPECT_THROW(LoopCloser{c}, ConfigError);
  EXPECT_NO_THROW(LoopCloser{LoopClosureConfig()});
}

}  // namespace
}  // namespace galio
