// End to end with GPS on the `block` drive: `galio estimate` fuses the simulated NEO-M8N fixes,
// aligns the odometry to ENU without a heading sensor and writes the ENU outputs; its absolute
// horizontal error is below the raw fixes' own error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "drivers/dataset/dataset_reader.h"
#include "drivers/files/tum_io.h"
#include "evaluation/trajectory_metrics.h"
#include "maps/map_store.h"
#include "sim/simulation.h"
#include "tests/cli_runner.h"

namespace galio {
namespace {
namespace fs = std::filesystem;

TEST(GpsBlock, FusedTrajectoryIsInEnuAndBeatsTheRawFixes) {
  const fs::path dir =
      fs::temp_directory_path() / ("galio_gps_block_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  SimulationRequest request;
  request.scene = "block";
  request.seed = 6;
  request.duration_s = 80;  // once round the block: long enough to pin the heading
  request.render = false;
  request.out_dir = (dir / "data").string();
  request.threads = 2;
  RunSimulation(request, nullptr);

  const test_cli::Result r =
      test_cli::Galio("estimate " + (dir / "data").string() + " --out " + (dir / "run").string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"trajectory.tum", "trajectory_wgs84.csv", "origin.yaml", "map.pcd",
                        "gps.csv", "timing.csv"}) {
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
  }
  const DatasetReader data((dir / "data").string());
  const Trajectory truth = ReadTum(data.Path("ground_truth.tum"));
  const Trajectory fused = ReadTum((dir / "run" / "trajectory.tum").string());
  EvaluationConfig ec;
  ec.alignment = AlignmentMode::kNone;  // in ENU as written: no alignment to the truth
  const AssociatedPoses a = AssociateByTime(truth, fused, ec.max_gap_s);
  ASSERT_GT(a.t.size(), 500u);
  double fused_h = 0;
  for (size_t i = 0; i < a.t.size(); ++i) {
    fused_h +=
        (a.T_world_estimate[i].translation() - a.T_world_truth[i].translation()).head<2>().norm();
  }
  fused_h /= a.t.size();
  // The raw fixes against the truth's antenna (IMU pose plus lever arm).
  std::ifstream gps(dir / "run" / "gps.csv");
  std::string line;
  std::getline(gps, line);
  double raw_h = 0;
  int n = 0;
  while (std::getline(gps, line)) {
    std::stringstream ss(line);
    double t, e, nn;
    char comma;
    ss >> t >> comma >> e >> comma >> nn;
    const AssociatedPoses at = AssociateByTime(truth, {{t, Eigen::Isometry3d::Identity()}}, 0.1);
    if (at.t.empty()) continue;
    const Eigen::Vector3d antenna = at.T_world_truth[0] * data.info().gnss_lever_arm_m;
    raw_h += (Eigen::Vector2d(e, nn) - antenna.head<2>()).norm();
    ++n;
  }
  ASSERT_GT(n, 50);
  raw_h /= n;
  std::printf("horizontal error: fused %.2f m, raw fixes %.2f m (%d fixes)\n", fused_h, raw_h, n);
  // The fixes' errors are correlated over minutes (multipath, Gauss-Markov), so one lap cannot
  // average them down by sqrt(n); what the fusion must do is stay below the fixes it is made
  // of and within the receiver's 95 % horizontal error (about 2 x HDOP x UERE = 5 m here).
  EXPECT_LT(fused_h, raw_h);
  EXPECT_LT(fused_h, 5.0);

  // The run's saved map: its keyframes at the final poses, chained by odometry edges that
  // agree with those poses (the fixes bend the drive by centimetres over 2 m at most), its
  // fixes those of gps.csv, and `galio map info` reads it.
  const SessionMap map = ReadSessionMap((dir / "run" / "map").string());
  EXPECT_TRUE(map.georeference.georeferenced);
  ASSERT_EQ(map.sessions.size(), 1u);
  EXPECT_EQ(map.sessions[0].dataset, (dir / "data").string());
  ASSERT_GT(map.keyframes.size(), 60u);  // a keyframe every 2 m of the 300 m lap
  size_t k = 0;
  for (const MapKeyframe& f : map.keyframes) {
    while (k < fused.size() && fused[k].t < f.t - 1e-6) ++k;
    ASSERT_LT(k, fused.size());
    EXPECT_NEAR(fused[k].t, f.t, 1e-6);
    EXPECT_LT((fused[k].T_world_body.translation() - f.T_map_imu.translation()).norm(), 1e-6);
    EXPECT_GT(f.features_imu.surfaces.size() + f.features_imu.ground.size(), 100u);
  }
  int odometry = 0;
  for (const MapEdge& e : map.edges) {
    if (e.kind != MapEdge::Kind::kOdometry) continue;
    ++odometry;
    EXPECT_EQ(e.b, e.a + 1);
    const Eigen::Isometry3d final_a_b =
        map.keyframes[e.a].T_map_imu.inverse() * map.keyframes[e.b].T_map_imu;
    EXPECT_LT((final_a_b.translation() - e.T_a_b.translation()).norm(), 0.05);
  }
  EXPECT_EQ(odometry, static_cast<int>(map.keyframes.size()) - 1);
  EXPECT_EQ(static_cast<int>(map.fixes.size()), n);
  const test_cli::Result info = test_cli::Galio("map info " + (dir / "run" / "map").string());
  ASSERT_EQ(info.status, 0) << info.output;
  EXPECT_NE(info.output.find("keyframes: " + std::to_string(map.keyframes.size())),
            std::string::npos)
      << info.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace galio
