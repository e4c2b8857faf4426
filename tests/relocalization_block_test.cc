// Global relocalisation on the `block` scene: a map from one session (galio estimate with GPS),
// and a second session of the same world (other sensor noise, another start on the route,
// other traffic) that is found in it from a standing start and while driving, without a pose
// guess; and never found at a wrong place: queries away from a map that covers part of the
// route only are rejected.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/units.h"
#include "drivers/dataset/dataset_reader.h"
#include "drivers/files/tum_io.h"
#include "estimator/estimator.h"
#include "estimator/relocalization/map_tracker.h"
#include "estimator/relocalization/relocalizer.h"
#include "evaluation/alignment.h"
#include "evaluation/trajectory_metrics.h"
#include "maps/map_store.h"
#include "sim/simulation.h"
#include "tests/cli_runner.h"

namespace galio {
namespace {
namespace fs = std::filesystem;

struct Query {
  double t;
  FeatureCloud features_imu;
  Eigen::Matrix3d R_odom_imu;
  Eigen::Isometry3d T_world_imu_true;
  Eigen::Isometry3d T_odom_imu;
};

class RelocalizationBlock : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("galio_reloc_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    // Session A builds the map: once round the block.
    SimulationRequest a;
    a.scene = "block";
    a.seed = 6;
    a.duration_s = 80;
    a.render = false;
    a.threads = 2;
    a.out_dir = (*dir_ / "a").string();
    RunSimulation(a, nullptr);
    const test_cli::Result r =
        test_cli::Galio("estimate " + a.out_dir + " --out " + (*dir_ / "run_a").string());
    ASSERT_EQ(r.status, 0) << r.output;
    map_ = new SessionMap(ReadSessionMap((*dir_ / "run_a" / "map").string()));
    // The map's frame against the world: session A's final trajectory aligned to its truth.
    const Trajectory truth = ReadTum((*dir_ / "a" / "ground_truth.tum").string());
    const Trajectory estimate = ReadTum((*dir_ / "run_a" / "trajectory.tum").string());
    const AssociatedPoses pairs = AssociateByTime(truth, estimate, 0.05);
    std::vector<Eigen::Vector3d> p_world, p_map;
    for (size_t i = 0; i < pairs.t.size(); ++i) {
      p_world.push_back(pairs.T_world_truth[i].translation());
      p_map.push_back(pairs.T_world_estimate[i].translation());
    }
    const Similarity3 S = AlignPositions(p_map, p_world, AlignmentMode::kSe3);
    T_map_world_ = new Eigen::Isometry3d(Eigen::Isometry3d::Identity());
    T_map_world_->linear() = S.R_truth_est;
    T_map_world_->translation() = S.t_truth_est;

    // Session B: the same world, other noise, starting 140 m further round, other traffic.
    SimulationRequest b = a;
    b.seed = 23;
    b.duration_s = 50;
    b.config.session.scene_seed = 6;
    b.config.session.route_start_m = 140;
    b.config.session.shuffle_traffic = true;
    b.config.start_time_utc = "2026-06-02T09:30:00Z";
    b.out_dir = (*dir_ / "b").string();
    RunSimulation(b, nullptr);
    queries_ = new std::vector<Query>(RunOdometry(b.out_dir));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete map_;
    delete T_map_world_;
    delete queries_;
  }

  // Session B's odometry, and every 20th revolution's features and attitude as a query.
  static std::vector<Query> RunOdometry(const std::string& data_dir) {
    const DatasetReader data(data_dir);
    const Trajectory truth = ReadTum(data.Path("ground_truth.tum"));
    Estimator estimator(EstimatorConfig(), data.info().T_imu_lidar);
    std::vector<Query> out;
    size_t next = 0;
    for (size_t i = 0; i < data.scans().size(); ++i) {
      const LidarScan scan = data.LoadScan(i);
      while (next < data.imu().size() && (next == 0 || data.imu()[next - 1].t < scan.t_end)) {
        estimator.AddImu(data.imu()[next++]);
      }
      const std::optional<ScanEstimate> e = estimator.AddScan(scan);
      if (!e || i % 20 != 5) continue;
      const AssociatedPoses at =
          AssociateByTime(truth, {{e->t, Eigen::Isometry3d::Identity()}}, 0.01);
      if (at.t.empty()) continue;
      out.push_back({e->t, estimator.last_map_features(), e->state.T_world_imu.rotation(),
                     at.T_world_truth[0], e->state.T_world_imu});
    }
    return out;
  }

  static fs::path* dir_;
  static SessionMap* map_;
  static Eigen::Isometry3d* T_map_world_;
  static std::vector<Query>* queries_;
};

fs::path* RelocalizationBlock::dir_ = nullptr;
SessionMap* RelocalizationBlock::map_ = nullptr;
Eigen::Isometry3d* RelocalizationBlock::T_map_world_ = nullptr;
std::vector<Query>* RelocalizationBlock::queries_ = nullptr;

// Position [m] and rotation [deg] error of a relocalised pose against the truth in the map.
std::pair<double, double> Error(const Eigen::Isometry3d& found, const Eigen::Isometry3d& expected) {
  const Eigen::Isometry3d d = expected.inverse() * found;
  return {d.translation().norm(), RadToDeg(Eigen::AngleAxisd(d.rotation()).angle())};
}

TEST_F(RelocalizationBlock, FindsTheSecondSessionWithoutAGuessAndNeverWrongly) {
  ASSERT_GT(map_->keyframes.size(), 100u);
  ASSERT_GE(queries_->size(), 20u);
  const Relocalizer relocalizer(map_->keyframes, RelocalizationConfig());
  int found = 0;
  for (const Query& q : *queries_) {
    const RelocalizationResult r = relocalizer.Relocalize(q.features_imu, q.R_odom_imu);
    if (r.outcome != RelocalizationOutcome::kFound) {
      std::printf("t %.1f: %s (%d candidates, %d verified, best descriptor %.2f)\n", q.t,
                  RelocalizationOutcomeName(r.outcome), r.candidates, r.verified,
                  r.descriptor_distance);
      for (const auto& place : r.places) {
        const auto [m, deg] = Error(place.T_map_imu, *T_map_world_ * q.T_world_imu_true);
        std::printf("   place %.2f m %.2f deg cost %.3f matched %.2f\n", m, deg, place.mean_cost,
                    place.match_fraction);
      }
      continue;
    }
    ++found;
    const auto [m, deg] = Error(r.T_map_imu, *T_map_world_ * q.T_world_imu_true);
    // The map's own shape against the truth is good to centimetres (a GPS-aided lap); a wrong
    // place is metres off (a look-alike stretch of street 5 to 20 m along).
    EXPECT_LT(m, 0.3) << "t " << q.t;
    EXPECT_LT(deg, 1.0) << "t " << q.t;
  }
  std::printf("relocalised %d of %zu queries of session B\n", found, queries_->size());
  // The standing start and most places on the way: a few revolutions among parked and passing
  // trucks may be rejected, never taken wrongly.
  EXPECT_GE(found, static_cast<int>(0.9 * queries_->size()));
}

TEST_F(RelocalizationBlock, AGpsPriorNarrowsTheSearchToTheRightPlace) {
  const Relocalizer relocalizer(map_->keyframes, RelocalizationConfig());
  int found = 0;
  for (const Query& q : *queries_) {
    // A fix 4 m off, as a low-cost receiver's can be.
    const Eigen::Vector2d prior =
        (*T_map_world_ * q.T_world_imu_true).translation().head<2>() + Eigen::Vector2d(3, -2.6);
    const RelocalizationResult r = relocalizer.Relocalize(q.features_imu, q.R_odom_imu, prior);
    if (r.outcome != RelocalizationOutcome::kFound) continue;
    ++found;
    EXPECT_LT(Error(r.T_map_imu, *T_map_world_ * q.T_world_imu_true).first, 0.3);
  }
  EXPECT_GE(found, static_cast<int>(0.8 * queries_->size()));
}

TEST_F(RelocalizationBlock, RejectsPlacesTheMapDoesNotCover) {
  // The map of the first 40 % of session A's keyframes only.
  SessionMap part = *map_;
  part.keyframes.resize(map_->keyframes.size() * 2 / 5);
  const Relocalizer relocalizer(part.keyframes, RelocalizationConfig());
  int outside = 0, inside_found = 0, inside = 0;
  for (const Query& q : *queries_) {
    const Eigen::Vector3d p = (*T_map_world_ * q.T_world_imu_true).translation();
    double nearest = 1e9;
    for (const MapKeyframe& k : part.keyframes) {
      nearest = std::min(nearest, (k.T_map_imu.translation() - p).norm());
    }
    const RelocalizationResult r = relocalizer.Relocalize(q.features_imu, q.R_odom_imu);
    if (nearest > 25) {
      ++outside;
      EXPECT_NE(r.outcome, RelocalizationOutcome::kFound)
          << "t " << q.t << ": taken at a place " << nearest << " m from the map";
    } else if (nearest < 3) {
      ++inside;
      if (r.outcome == RelocalizationOutcome::kFound) {
        ++inside_found;
        EXPECT_LT(Error(r.T_map_imu, *T_map_world_ * q.T_world_imu_true).first, 0.3);
      }
    }
  }
  std::printf("outside the partial map: %d queries; inside: %d of %d found\n", outside,
              inside_found, inside);
  EXPECT_GE(outside, 5);
  EXPECT_GE(inside, 3);
}

TEST_F(RelocalizationBlock, MapLocateJudgesEveryAttemptAgainstTheTruth) {
  const std::string csv = (*dir_ / "locate.csv").string();
  const test_cli::Result r = test_cli::Galio(
      "map locate " + (*dir_ / "run_a" / "map").string() + " " + (*dir_ / "b").string() +
      " --every 10 --duration 25 --check-truth --out " + csv);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("locate: 0 taken wrong"), std::string::npos) << r.output;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t,outcome,taken,x,y,z,", 0), 0u);
  int rows = 0, found = 0, taken = 0;
  while (std::getline(in, line)) {
    ++rows;
    if (line.find(",found,") == std::string::npos) continue;
    ++found;
    taken += line.find(",found,1,") != std::string::npos;
    const double error_m = std::stod(line.substr(line.rfind(',', line.rfind(',') - 1) + 1));
    EXPECT_LT(error_m, 0.3) << line;
  }
  EXPECT_GE(rows, 15);
  EXPECT_GE(found, rows * 4 / 5);
  EXPECT_GE(taken, found - 3);  // all but the first two, before three agreed
  // Not a map: an input error naming it.
  const test_cli::Result bad =
      test_cli::Galio("map locate " + (*dir_ / "b").string() + " " + (*dir_ / "b").string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("no map.yaml"), std::string::npos) << bad.output;
}

// `galio estimate --map`: session B found in session A's map, then tracked in it to the
// end, its poses in the map's frame as good as the map (centimetres).
TEST_F(RelocalizationBlock, EstimateInTheMapTracksSessionBInTheMapsFrame) {
  const fs::path run = *dir_ / "run_b";
  const test_cli::Result r = test_cli::Galio("estimate " + (*dir_ / "b").string() + " --map " +
                                             (*dir_ / "run_a" / "map").string() + " --out " +
                                             run.string() + " --overwrite");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("map_found"), std::string::npos) << r.output;
  const Trajectory truth = ReadTum((*dir_ / "b" / "ground_truth.tum").string());
  const Trajectory in_map = ReadTum((run / "trajectory_map.tum").string());
  const Trajectory odometry = ReadTum((run / "trajectory_odometry.tum").string());
  // Every revolution is put in the map, those before the find through the odometry.
  EXPECT_GE(in_map.size(), odometry.size() - 2);
  const AssociatedPoses pairs = AssociateByTime(truth, in_map, 0.01);
  ASSERT_GE(pairs.t.size(), in_map.size() - 2);
  double sum = 0, worst = 0;
  for (size_t i = 0; i < pairs.t.size(); ++i) {
    const double e = Error(pairs.T_world_estimate[i], *T_map_world_ * pairs.T_world_truth[i]).first;
    sum += e;
    worst = std::max(worst, e);
  }
  const double mean = sum / pairs.t.size();
  std::printf("session B in the map: mean %.3f m, max %.3f m over %zu poses\n", mean, worst,
              pairs.t.size());
  // T_map_world_ is fitted on session A's estimate (a few centimetres off the truth); the
  // tracker's registrations against the map add about as much again.
  EXPECT_LT(mean, 0.1);
  EXPECT_LT(worst, 0.3);
  // map_tracking.csv: tracking from the find on, almost every revolution registered.
  std::ifstream csv((run / "map_tracking.csv").string());
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("t,state,attempt,registered,", 0), 0u);
  int tracking = 0, registered = 0;
  while (std::getline(csv, line)) {
    if (line.find(",tracking,") == std::string::npos) continue;
    ++tracking;
    registered += line.find(",tracking,,1,") != std::string::npos;
  }
  EXPECT_GE(tracking, static_cast<int>(odometry.size()) - 40);  // found within 4 s
  EXPECT_GE(registered, tracking * 9 / 10);
  // A bad map is an input error before anything is written.
  const fs::path bad_run = *dir_ / "run_bad";
  const test_cli::Result bad =
      test_cli::Galio("estimate " + (*dir_ / "b").string() + " --map " + (*dir_ / "b").string() +
                      " --out " + bad_run.string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("no map.yaml"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(bad_run));
}

// After the odometry is re-anchored (a recovery) the tracker searches again and finds the
// vehicle anew; a query far from every keyframe is never taken.
TEST_F(RelocalizationBlock, TheTrackerRelocalisesAfterAReset) {
  MapTrackingConfig config;
  config.search_every = 1;
  MapTracker tracker(map_->keyframes, config, RelocalizationConfig());
  int found_at = -1, refound_at = -1;
  for (size_t i = 0; i < queries_->size(); ++i) {
    const Query& q = (*queries_)[i];
    // The queries are 2 s apart, too far for tracking from one to the next: tracking may
    // lose them, which is a search again as a reset is.
    const MapTrackResult r = tracker.Update(q.features_imu, q.T_odom_imu);
    if (r.relocalized) {
      EXPECT_LT(Error(*r.T_map_imu, *T_map_world_ * q.T_world_imu_true).first, 0.3);
      if (found_at < 0) {
        found_at = static_cast<int>(i);
        tracker.Reset();
        EXPECT_EQ(tracker.state(), MapTrackState::kSearching);
      } else if (refound_at < 0) {
        refound_at = static_cast<int>(i);
      }
    }
  }
  EXPECT_GE(found_at, 0);
  EXPECT_GT(refound_at, found_at);
}

// The first `share` of a map's keyframes, with the edges and fixes among them.
SessionMap FirstPart(const SessionMap& map, double share) {
  SessionMap part = map;
  part.keyframes.resize(static_cast<size_t>(map.keyframes.size() * share));
  const int last_id = part.keyframes.back().id;
  const double last_t = part.keyframes.back().t;
  part.edges.clear();
  for (const MapEdge& e : map.edges) {
    if (e.a <= last_id && e.b <= last_id) part.edges.push_back(e);
  }
  part.fixes.clear();
  for (const MapFix& f : map.fixes) {
    if (f.t <= last_t) part.fixes.push_back(f);
  }
  return part;
}

// Parses "... N keyframes added, M of places it had dropped, K inter-session edges ...".
std::array<int, 3> ExtendCounts(const std::string& output) {
  std::array<int, 3> n{-1, -1, -1};
  const size_t at = output.find("extend: ");
  if (at == std::string::npos) return n;
  const size_t colon = output.find("sessions: ", at);
  std::sscanf(output.c_str() + colon,
              "sessions: %d keyframes added, %d of places it had dropped, %d", &n[0], &n[1], &n[2]);
  return n;
}

// --extend: session B added to a map of the first half of the block adds keyframes where the
// map had none, tied to the map's by inter-session edges, and none where it had them; a second
// pass of the same drive adds nothing.
TEST_F(RelocalizationBlock, ExtendingAddsTheNewPlacesOnceAndTiesThemToTheMap) {
  const std::string part = (*dir_ / "part").string();
  const SessionMap first_half = FirstPart(*map_, 0.5);
  WriteSessionMap(part, first_half);
  const std::string b = (*dir_ / "b").string();
  const test_cli::Result r =
      test_cli::Galio("estimate " + b + " --map " + part + " --extend --overwrite --out " +
                      (*dir_ / "run_b_extend").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::array<int, 3> n = ExtendCounts(r.output);
  std::printf("first pass: %d added, %d dropped, %d inter-session edges\n", n[0], n[1], n[2]);
  const SessionMap extended = ReadSessionMap(part);
  ASSERT_EQ(extended.sessions.size(), 2u);
  EXPECT_EQ(extended.keyframes.size(), first_half.keyframes.size() + n[0]);
  EXPECT_GT(n[0], 20);  // the half of the block the map lacked
  EXPECT_GT(n[1], 20);  // the half it had
  EXPECT_GE(n[2], 1);
  int inter = 0;
  for (const MapEdge& e : extended.edges) inter += e.kind == MapEdge::Kind::kInterSession;
  EXPECT_EQ(inter, n[2]);
  // No new keyframe piles onto a place the map had.
  for (size_t i = first_half.keyframes.size(); i < extended.keyframes.size(); ++i) {
    EXPECT_EQ(extended.keyframes[i].session, 2);
    for (const MapKeyframe& k : first_half.keyframes) {
      EXPECT_GE((k.T_map_imu.translation() - extended.keyframes[i].T_map_imu.translation()).norm(),
                1.5);
    }
  }
  // The added keyframes are where the truth says they are, in the map's frame.
  const Trajectory truth = ReadTum((*dir_ / "b" / "ground_truth.tum").string());
  Trajectory added;
  for (size_t i = first_half.keyframes.size(); i < extended.keyframes.size(); ++i) {
    added.push_back({extended.keyframes[i].t, extended.keyframes[i].T_map_imu});
  }
  const AssociatedPoses pairs = AssociateByTime(truth, added, 0.01);
  ASSERT_GT(pairs.t.size(), 20u);
  for (size_t i = 0; i < pairs.t.size(); ++i) {
    EXPECT_LT(Error(pairs.T_world_estimate[i], *T_map_world_ * pairs.T_world_truth[i]).first, 0.3);
  }
  // The same drive again: every place is in the map now.
  const test_cli::Result again =
      test_cli::Galio("estimate " + b + " --map " + part + " --extend --overwrite --out " +
                      (*dir_ / "run_b_extend2").string());
  ASSERT_EQ(again.status, 0) << again.output;
  const std::array<int, 3> m = ExtendCounts(again.output);
  EXPECT_LE(m[0], 3) << again.output;
  EXPECT_EQ(ReadSessionMap(part).sessions.size(), 3u);
}

// galio map merge: a map of session B built on its own, merged into session A's, is found in
// it and adds its sessions and fixes without piling its keyframes onto A's.
TEST_F(RelocalizationBlock, MergingTwoMapsFindsOneInTheOther) {
  const std::string b_map = (*dir_ / "run_b_plain").string();
  const test_cli::Result built =
      test_cli::Galio("estimate " + (*dir_ / "b").string() + " --overwrite --out " + b_map);
  ASSERT_EQ(built.status, 0) << built.output;
  const std::string merged = (*dir_ / "merged").string();
  const test_cli::Result r = test_cli::Galio("map merge " + (*dir_ / "run_a" / "map").string() +
                                             " " + b_map + "/map --out " + merged);
  ASSERT_EQ(r.status, 0) << r.output;
  int found = 0, tried = 0, agreeing = 0;
  ASSERT_EQ(std::sscanf(r.output.c_str() + r.output.find("merge: "),
                        "merge: %d of %d keyframes of %*s found in %*s %d agreeing", &found, &tried,
                        &agreeing),
            3)
      << r.output;
  EXPECT_GE(agreeing, 3);
  const SessionMap m = ReadSessionMap(merged);
  EXPECT_EQ(m.sessions.size(), 2u);
  const SessionMap b = ReadSessionMap(b_map + "/map");
  EXPECT_LT(m.keyframes.size(), map_->keyframes.size() + b.keyframes.size() / 4);
  EXPECT_EQ(m.fixes.size(), map_->fixes.size() + b.fixes.size());
  EXPECT_GE(m.georeference.sigma_enu_m.x(), 0);
  // Not over a folder that is not a map.
  const test_cli::Result bad =
      test_cli::Galio("map merge " + (*dir_ / "run_a" / "map").string() + " " + b_map +
                      "/map --out " + (*dir_ / "b").string() + " --overwrite");
  EXPECT_NE(bad.status, 0) << bad.output;
  EXPECT_TRUE(fs::exists(*dir_ / "b" / "meta.yaml"));
}

// galio drive --map: the car steers on its pose in session A's map, found there while it stands.
TEST_F(RelocalizationBlock, TheClosedLoopSteersOnThePoseInTheMap) {
  const fs::path out = *dir_ / "drive_map";
  const test_cli::Result r = test_cli::Galio(
      "drive --scene block --seed 23 --duration 30 --set sim.session.scene_seed=6 "
      "--set sim.session.shuffle_traffic=true --map " +
      (*dir_ / "run_a" / "map").string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("map_found"), std::string::npos) << r.output;
  // Teach and repeat: this map's heading at the start is right, so the fit gains too little
  // to be taken (taught_route.h) and the car steers on the start found.
  EXPECT_NE(r.output.find("the route not laid onto the map's keyframe path"), std::string::npos)
      << r.output;
  double mean = -1, max = -1;
  const size_t at = r.output.find("localisation the controller got");
  ASSERT_NE(at, std::string::npos) << r.output;
  ASSERT_EQ(std::sscanf(r.output.c_str() + at,
                        "localisation the controller got, against the truth: mean %lf m, max %lf m",
                        &mean, &max),
            2)
      << r.output;
  // In the start frame, against the truth: the map's centimetres (steering on the GPS graph's
  // pose the same drive gets 0.030 m mean, 0.075 m max).
  EXPECT_LT(mean, 0.03);
  EXPECT_LT(max, 0.06);
  EXPECT_TRUE(fs::exists(out / "map_tracking.csv"));
}

}  // namespace
}  // namespace galio
