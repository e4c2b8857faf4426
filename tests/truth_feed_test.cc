// TruthFeed: per-revolution splines agree with the spline over the whole record, revolutions
// exist exactly when the full spline covers them, and a consumer waiting beside a producer
// gets the same splines as one that starts after the end.
#include "sim/truth_feed.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

namespace galio {
namespace {

constexpr double kDt = 0.005;     // knot spacing [s]
constexpr double kFirst = 0.1;    // first revolution [s]
constexpr double kPeriod = 0.1;   // revolution [s]
constexpr double kT0 = -2 * kDt;  // first pose, as DriveRoute records it

// A car-like pose record: a turning, pitching, bumping drive.
std::vector<StampedPose> Record(int count) {
  std::vector<StampedPose> poses;
  for (int i = 0; i < count; ++i) {
    const double t = kT0 + static_cast<double>(i) * kDt;
    StampedPose p;
    p.t = t;
    p.T_world_body.linear() =
        (Eigen::AngleAxisd(0.3 * t + 0.02 * std::sin(7 * t), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(0.01 * std::sin(23 * t), Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
    p.T_world_body.translation() = Eigen::Vector3d(5 * t, 0.4 * t * t, 0.003 * std::sin(40 * t));
    poses.push_back(p);
  }
  return poses;
}

Se3Spline FullSpline(const std::vector<StampedPose>& poses) {
  Se3Spline s(poses.front().t, kDt);
  for (const StampedPose& p : poses) s.Push(p.T_world_body);
  return s;
}

TEST(TruthFeed, RevolutionSplinesAgreeWithTheFullSpline) {
  const std::vector<StampedPose> poses = Record(1000);  // ~4.98 s
  TruthFeed feed(kDt, kFirst, kPeriod);
  for (const StampedPose& p : poses) feed.Append(p);
  feed.Close();
  const Se3Spline full = FullSpline(poses);
  const int revolutions = feed.Revolutions();
  EXPECT_EQ(revolutions, static_cast<int>(std::floor((full.max_time() - kFirst) / kPeriod)));
  EXPECT_EQ(revolutions, 48);
  double worst_p = 0, worst_r = 0;
  for (int k = 0; k < revolutions; ++k) {
    ASSERT_TRUE(feed.WaitFor(k));
    const Se3Spline local = feed.RevolutionTruth(k);
    // The whole revolution with a knot of margin (the LiDAR samples its start and end).
    ASSERT_LE(local.min_time(), feed.RevolutionStart(k) - kDt + 1e-12);
    ASSERT_GE(local.max_time(), feed.RevolutionStart(k + 1) + kDt - 1e-12);
    for (int j = 0; j <= 40; ++j) {
      const double t = feed.RevolutionStart(k) + kPeriod * j / 40.0;
      const Eigen::Isometry3d a = local.Pose(t), b = full.Pose(t);
      worst_p = std::max(worst_p, (a.translation() - b.translation()).norm());
      worst_r =
          std::max(worst_r, Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle());
    }
  }
  // Only the rounding of the local time offset differs.
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_r, 1e-9);
  EXPECT_FALSE(feed.WaitFor(revolutions));
  EXPECT_FALSE(feed.WaitFor(revolutions + 5));
}

TEST(TruthFeed, ConsumerBesideTheProducerSeesTheSameSplines) {
  const std::vector<StampedPose> poses = Record(600);
  TruthFeed after(kDt, kFirst, kPeriod);
  for (const StampedPose& p : poses) after.Append(p);
  after.Close();

  TruthFeed live(kDt, kFirst, kPeriod);
  std::thread producer([&] {
    for (size_t i = 0; i < poses.size(); ++i) {
      live.Append(poses[i]);
      if (i % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    live.Close();
  });
  int k = 0;
  for (; live.WaitFor(k); ++k) {
    const Se3Spline a = live.RevolutionTruth(k), b = after.RevolutionTruth(k);
    for (int j = 0; j <= 10; ++j) {
      const double t = live.RevolutionStart(k) + kPeriod * j / 10.0;
      ASSERT_TRUE(a.Pose(t).matrix() == b.Pose(t).matrix()) << "revolution " << k;
    }
  }
  producer.join();
  EXPECT_EQ(k, after.Revolutions());
  EXPECT_GT(k, 20);
}

TEST(TruthFeed, FailedDriveEndsEveryWait) {
  TruthFeed feed(kDt, kFirst, kPeriod);
  for (const StampedPose& p : Record(300)) feed.Append(p);
  EXPECT_TRUE(feed.WaitFor(3));  // covered: no need to wait for the end
  feed.Close(false);
  EXPECT_FALSE(feed.WaitFor(0));
  EXPECT_FALSE(feed.WaitFor(3));
}

}  // namespace
}  // namespace galio
