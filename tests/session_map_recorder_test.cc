// Which revolutions a run's saved map keeps as keyframes: one every keyframe_spacing_m of
// travel among the accepted revolutions (tracking or degenerate; the caller says which were
// accepted), none of a rejected one, and each at its final pose.
#include "apps/session_map_recorder.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <vector>

namespace galio {
namespace {

Eigen::Isometry3d At(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << x, 0, 0;
  return T;
}

FeatureCloud OneOfEach() {
  FeatureCloud f;
  f.edges = {{1, 0, 0}};
  f.surfaces = {{0, 1, 0}};
  f.ground = {{0, 0, -1}};
  return f;
}

TEST(SessionMapRecorder, KeepsAnAcceptedRevolutionEverySpacingOfTravel) {
  LoopClosureConfig keyframes;
  keyframes.keyframe_spacing_m = 2.0;
  SessionMapRecorder recorder(keyframes, GpsFusionConfig());
  Trajectory final_poses;
  // 0.5 m per revolution over 10 m; revolutions 4 to 11 (2 to 5.5 m) rejected.
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.1 * i;
    recorder.AddRevolution(t, At(0.5 * i), OneOfEach(), i < 4 || i > 11);
    final_poses.push_back({t, At(0.5 * i + 0.01)});
  }
  const SessionMapInput in{
      final_poses, false, 0, 0, 0, {}, nullptr, nullptr, Eigen::Vector3d::Zero(), "", "", ""};
  const SessionMap map = recorder.Build(in, MapCloud());
  // At 0 m, then the first accepted revolution 2 m or more on: 6 m (the rejected stretch
  // skipped), 8 m and 10 m.
  const std::vector<double> expected_x = {0.01, 6.01, 8.01, 10.01};
  ASSERT_EQ(map.keyframes.size(), expected_x.size());
  for (size_t k = 0; k < expected_x.size(); ++k) {
    EXPECT_NEAR(map.keyframes[k].T_map_imu.translation().x(), expected_x[k], 1e-9) << k;
    EXPECT_EQ(map.keyframes[k].features_imu.size(), 3u);
  }
  // Consecutive keyframes are tied by odometry edges.
  int odometry = 0;
  for (const MapEdge& e : map.edges) odometry += e.kind == MapEdge::Kind::kOdometry;
  EXPECT_EQ(odometry, 3);
}

}  // namespace
}  // namespace galio
