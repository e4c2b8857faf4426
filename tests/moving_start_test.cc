// A moving start's bootstrap on exact data: LiDAR poses of a car that accelerates and turns,
// seen in a frame tilted by the attitude a moving IMU's mean specific force gives, and the
// IMU's exact readings. Finish() must level the frame, hand the IMU a velocity in the levelled
// frame, restart its gravity window after an IMU gap rather than integrate across it, and
// keep a direction the LiDAR could not observe out of gravity.
#include "estimator/initialization/moving_start.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "common/units.h"
#include "estimator/spline/se3_spline.h"
#include "tests/spline_imu.h"

namespace galio {
namespace {

constexpr double kKnotDt = 0.05;  // [s]
constexpr int kRevolutions = 10;  // as the estimator's bootstrap
constexpr double kStart = 1.0;    // [s] the first revolution's end

// Speeds up steadily from 8 m/s (positions quadratic in time, so the LiDAR velocities'
// central differences are exact) through a slalom: the heading swings 0.15 rad and the body
// rolls 0.04 rad at 3 rad/s, the roll rate changing fastest around t = 1.55 s, inside the gap
// the tests cut (where linear interpolation misses it most).
Se3Spline Drive() {
  Se3Spline s(0.0, kKnotDt);
  for (int k = 0; k * kKnotDt <= 6.0; ++k) {
    const double t = k * kKnotDt;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() << 8 * t + 0.5 * t * t, 0, 0;
    T.linear() = (Eigen::AngleAxisd(0.15 * std::cos(3.0 * t), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(0.04 * std::sin(3.0 * t), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    s.Push(T);
  }
  return s;
}

// Exact 400 Hz readings over [t0, t1], none strictly inside (gap_from, gap_to).
std::vector<ImuSample> Readings(const Se3Spline& s, double t0, double t1, double gap_from = 0,
                                double gap_to = 0) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  return test::WithGap(test::SynthesizeImu(s, t0, t1, ImuNoiseConfig().GravityWorld(), zero, zero),
                       gap_from, gap_to);
}

// The bootstrap frame: the truth turned by 2 deg of roll and 3 of pitch (what the mean
// specific force of an accelerating car makes of the attitude).
Eigen::Isometry3d Tilt() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(DegToRad(2.0), Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(DegToRad(3.0), Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  return T;
}

NavState Revolution(const Se3Spline& s, double t) {
  NavState n;
  n.t = t;
  n.T_world_imu = Tilt() * s.Evaluate(t).T_world_body;
  return n;
}

// The angle between the levelled frame's z and the truth's [deg]: what levelling left.
double TiltLeftDeg(const MovingStart::Levelled& l, const Se3Spline& s) {
  const Eigen::Matrix3d R =
      l.state.T_world_imu.rotation() * s.Evaluate(l.state.t).T_world_body.rotation().transpose();
  return RadToDeg(std::acos(std::clamp((R * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0)));
}

TEST(MovingStart, LevelsTheFrameAndHandsOverTheVelocityInIt) {
  const Se3Spline s = Drive();
  MovingStart start;
  start.Start(kRevolutions, Revolution(s, kStart), FeatureCloud());
  int added = 0;
  while (!start.Add(Revolution(s, kStart + 0.1 * ++added), FeatureCloud())) {
  }
  EXPECT_EQ(added, kRevolutions);
  const MovingStart::Levelled l = start.Finish(Readings(s, 0.5, 2.5), ImuNoiseConfig());
  ASSERT_EQ(l.frames.size(), static_cast<size_t>(kRevolutions + 1));
  EXPECT_LT(TiltLeftDeg(l, s), 0.01);
  // The velocity handed over is the central difference at the last but one revolution, in
  // the levelled frame: the frames' levelled positions give it. Turned by the levelling a
  // second time, it would tilt by 3.6 deg: 0.5 m/s at this speed, most of it vertical.
  const size_t n = l.frames.size();
  const NavState& a = l.frames[n - 3].state;
  const NavState& b = l.frames[n - 1].state;
  const Eigen::Vector3d v_levelled =
      (b.T_world_imu.translation() - a.T_world_imu.translation()) / (b.t - a.t);
  EXPECT_LT((l.state.v_world - v_levelled).norm(), 1e-9);
  // Against the truth (the levelled frame keeps the bootstrap's yaw): the speed, and the
  // vertical velocity the tilt would leak into.
  const Eigen::Vector3d v_true = s.Evaluate(kStart + 0.1 * (kRevolutions - 1)).v_world;
  EXPECT_NEAR(l.state.v_world.norm(), v_true.norm(), 0.02);
  EXPECT_NEAR(l.state.v_world.z(), v_true.z(), 0.02);
}

// An IMU gap over (t0_gap, t1_gap); the bootstrap told of it at each revolution it overlaps,
// or not told at all.
MovingStart::Levelled WithGap(double t0_gap, double t1_gap, bool tell, int* revolutions,
                              int* restarts) {
  const Se3Spline s = Drive();
  MovingStart start;
  start.Start(kRevolutions, Revolution(s, kStart), FeatureCloud());
  *revolutions = 0;
  *restarts = 0;
  for (bool done = false; !done;) {
    const double t_prev = kStart + 0.1 * *revolutions;
    const double t = kStart + 0.1 * ++*revolutions;
    const bool gap = tell && t_prev < t1_gap && t > t0_gap;
    done = start.Add(Revolution(s, t), FeatureCloud(), gap);
    *restarts += start.restarted() ? 1 : 0;
  }
  return start.Finish(Readings(s, 0.5, 3.5, t0_gap, t1_gap), ImuNoiseConfig());
}

TEST(MovingStart, AnImuGapInItsGravityWindowRestartsTheWindowAfterIt) {
  const Se3Spline s = Drive();
  int revolutions = 0, restarts = 0;
  // The gap over (1.32, 1.77), 0.45 s, bridged after initialisation (gaps.imu_bridge_max_s
  // 0.5 s): it overlaps the revolutions ending at 1.4 to 1.8.
  const MovingStart::Levelled l = WithGap(1.32, 1.77, true, &revolutions, &restarts);
  EXPECT_EQ(restarts, 5);
  // The window then starts at the revolution ending at 1.7: 10 more from there.
  EXPECT_EQ(revolutions, 7 + kRevolutions);
  EXPECT_EQ(l.frames.size(), static_cast<size_t>(revolutions + 1));  // all stay for the map
  EXPECT_DOUBLE_EQ(l.frames.front().state.t, kStart);
  const double restarted_deg = TiltLeftDeg(l, s);
  // Integrated across the interpolated readings instead, the unseen change of acceleration
  // goes into gravity.
  int bridged_revolutions = 0, no_restarts = 0;
  const MovingStart::Levelled bridged =
      WithGap(1.32, 1.77, false, &bridged_revolutions, &no_restarts);
  const double bridged_deg = TiltLeftDeg(bridged, s);
  std::printf("tilt left: restarted %.3f deg, bridged %.3f deg\n", restarted_deg, bridged_deg);
  EXPECT_EQ(no_restarts, 0);
  EXPECT_EQ(bridged_revolutions, kRevolutions);
  // Exact data: the restarted window levels to numerical precision; the 0.45 s of roll-rate
  // change the interpolation misses (about 0.1 deg) tilt the bridged one.
  EXPECT_LT(restarted_deg, 0.01);
  EXPECT_GT(bridged_deg, 0.05);
}

TEST(MovingStart, AGapOutsideItsGravityWindowRestartsNothing) {
  int revolutions = 0, restarts = 0;
  // Before the revolution ending at 1.1, where the window starts, and after the last but one.
  WithGap(1.02, 1.08, true, &revolutions, &restarts);
  EXPECT_EQ(restarts, 0);
  EXPECT_EQ(revolutions, kRevolutions);
  const double last_but_one = kStart + 0.1 * (kRevolutions - 1);
  WithGap(last_but_one + 0.02, last_but_one + 0.08, true, &revolutions, &restarts);
  EXPECT_EQ(restarts, 0);
  EXPECT_EQ(revolutions, kRevolutions);
}

// A car pulling away at 1.5 m/s^2 from rest at t = 0, straight along x, where the LiDAR sees
// only the ground (the open harbor's quay): its registrations leave the track open, so the
// positions it reports stand still along it.
TEST(MovingStart, AlongATrackTheLidarCannotSeeGravityStaysLevel) {
  Se3Spline s(0.0, kKnotDt);
  for (int k = 0; k * kKnotDt <= 4.0; ++k) {
    const double t = k * kKnotDt;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() << 0.75 * t * t, 0, 0;
    s.Push(T);
  }
  const Eigen::Vector3d track = Tilt().linear() * Eigen::Vector3d::UnitX();
  auto seen = [&](double t) {
    NavState n = Revolution(s, t);
    n.T_world_imu.translation() -= n.T_world_imu.translation().dot(track) * track;
    return n;
  };
  auto bootstrap = [&](bool told) {
    MovingStart start;
    start.Start(kRevolutions, seen(kStart), FeatureCloud());
    int added = 0;
    std::vector<Eigen::Vector3d> open;
    if (told) open = {track};
    while (!start.Add(seen(kStart + 0.1 * ++added), FeatureCloud(), false, open)) {
    }
    return start.Finish(Readings(s, 0.5, 2.5), ImuNoiseConfig());
  };
  // Not told, the forward specific force is taken for a tilt: atan(1.5 / 9.81) = 8.7 deg.
  EXPECT_GT(TiltLeftDeg(bootstrap(false), s), 8.0);
  const MovingStart::Levelled l = bootstrap(true);
  EXPECT_LT(TiltLeftDeg(l, s), 0.01);
  // Along the track the velocity is the window's first (the LiDAR's: 0) plus what the IMU
  // integrated from the revolution ending at 1.1 s to the one at 1.9 s: 1.2 m/s.
  const Eigen::Vector3d x_levelled = l.T_fix.linear() * track;
  EXPECT_NEAR(l.state.v_world.dot(x_levelled), 1.5 * 0.8, 1e-3);
  EXPECT_NEAR(l.state.v_world.z(), 0, 1e-3);
}

}  // namespace
}  // namespace galio
