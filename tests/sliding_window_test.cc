// The sliding window on a synthetic drive: IMU from a known turning trajectory in a frame whose
// gravity is tilted (what a static start leaves), LiDAR poses with noise. Marginalisation must
// keep what the dropped states knew: a short window then agrees with one holding every state,
// and it recovers the tilt and the biases, which a short window with a fixed anchor cannot.
#include "estimator/window/sliding_window.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <vector>

#include "common/units.h"
#include "estimator/factors/imu_gravity_factor.h"
#include "estimator/geometry/so3.h"
#include "estimator/imu/imu_preintegration.h"
#include "estimator/spline/se3_spline.h"
#include "tests/spline_imu.h"

namespace galio {
namespace {

constexpr double kDuration = 8.0;   // [s]
constexpr double kScanRate = 10.0;  // [Hz]
const Eigen::Vector3d kGyroBias(0.002, -0.001, 0.003);
const Eigen::Vector3d kAccelBias(0.08, -0.06, 0.05);
const double kTilt[2] = {DegToRad(0.4), -DegToRad(0.3)};  // gravity's true tilt in the frame

// A car-like drive: forward at 5 m/s, weaving (yaw swings by +-70 deg) over gentle pitch.
Se3Spline MakeDrive() {
  Se3Spline s(-0.3, 0.05);
  double yaw = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k <= 200; ++k) {
    const double t = -0.3 + 0.05 * k;
    const double yaw_rate = 0.6 * std::cos(0.8 * t);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.02 * std::sin(0.5 * t), Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
    T.translation() = p;
    s.Push(T);
    yaw += yaw_rate * 0.05;
    p += 0.05 * 5.0 * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  }
  return s;
}

struct Drive {
  Se3Spline spline = MakeDrive();
  std::vector<ImuSample> imu;
  ImuNoiseConfig noise;

  Drive() {
    // Noise-free readings: the test is about what the window keeps, not about noise.
    imu = test::SynthesizeImu(spline, 0.0, kDuration + 0.01,
                              GravityFromTilt(kTilt, noise.gravity_mps2), kGyroBias, kAccelBias);
  }
  NavState Truth(double t) const {
    const Se3Spline::Kinematics kin = spline.Evaluate(t);
    NavState x;
    x.t = t;
    x.T_world_imu = kin.T_world_body;
    x.v_world = kin.v_world;
    x.gyro_bias = kGyroBias;
    x.accel_bias = kAccelBias;
    return x;
  }
};

struct Result {
  NavState newest;
  Eigen::Vector2d tilt;
};

// Runs the window over the drive, each state starting from the truth perturbed, each LiDAR
// pose the truth with 1 cm / 0.05 deg of noise (the same draws for every configuration).
// With relevel, after every scan the frame is turned so the estimated gravity points down -z
// again (as the estimator does), the turns accumulating in *T_total; later measurements arrive
// in the turned frame, as registrations against the turned map do.
Result RunWindow(const Drive& drive, const WindowConfig& config,
                 Eigen::Isometry3d* T_total = nullptr, double sigma_p = 0.01) {
  SlidingWindow window(config, drive.noise);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const double sigma_r = DegToRad(0.05);
  Eigen::Matrix<double, 6, 6> info = Eigen::Matrix<double, 6, 6>::Zero();
  info.diagonal() << Eigen::Vector3d::Constant(1 / (sigma_p * sigma_p)),
      Eigen::Vector3d::Constant(1 / (sigma_r * sigma_r));
  NavState first = drive.Truth(0.0);
  first.gyro_bias.setZero();
  first.accel_bias.setZero();
  window.Add(first, std::nullopt, std::nullopt, Eigen::Matrix<double, 6, 6>::Zero());
  const int scans = static_cast<int>(kDuration * kScanRate);
  for (int k = 1; k <= scans; ++k) {
    const double t0 = (k - 1) / kScanRate, t1 = k / kScanRate;
    const NavState previous = window.newest();
    PreintegratedImu pre = PreintegrateBetween(drive.imu, t0, t1, drive.noise, previous.gyro_bias,
                                               previous.accel_bias);
    Eigen::Isometry3d measured = drive.Truth(t1).T_world_imu;
    measured.translation() += sigma_p * Eigen::Vector3d(n(rng), n(rng), n(rng));
    measured.linear() =
        measured.linear() * ExpSO3(sigma_r * Eigen::Vector3d(n(rng), n(rng), n(rng)));
    if (T_total) measured = *T_total * measured;
    NavState initial = previous;  // a rough start: the previous state moved to the measurement
    initial.t = t1;
    initial.T_world_imu = measured;
    window.Add(initial, std::move(pre), measured, info);
    EXPECT_TRUE(window.Optimize());
    if (T_total) {
      const Eigen::Vector2d tilt = window.tilt();
      const Eigen::Matrix3d R = ExpSO3(Eigen::Vector3d(-tilt.x(), -tilt.y(), 0.0));
      const Eigen::Vector3d pivot = window.newest().T_world_imu.translation();
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = R;
      T.translation() = pivot - R * pivot;
      window.Transform(T, -tilt);
      *T_total = T * *T_total;
    }
  }
  return {window.newest(), window.tilt()};
}

double PositionError(const NavState& a, const NavState& b) {
  return (a.T_world_imu.translation() - b.T_world_imu.translation()).norm();
}

class SlidingWindowTest : public ::testing::Test {
 protected:
  Drive drive_;
  NavState truth_ = drive_.Truth(kDuration);
};

TEST_F(SlidingWindowTest, MarginalisedShortWindowMatchesTheFullBatch) {
  WindowConfig short_window;
  short_window.size = 10;
  short_window.lateral_velocity_sigma_mps = 0;  // not a car at the IMU: no axle constraint
  WindowConfig batch = short_window;
  batch.size = 100;  // holds every state: nothing is ever marginalised
  const Result a = RunWindow(drive_, short_window);
  const Result b = RunWindow(drive_, batch);
  // Linearisation points differ, nothing else: millimetres, against the 1 cm pose noise.
  EXPECT_LT(PositionError(a.newest, b.newest), 0.003);
  EXPECT_LT((a.newest.v_world - b.newest.v_world).norm(), 0.003);
  EXPECT_LT((a.newest.accel_bias - b.newest.accel_bias).norm(), 0.002);
  EXPECT_LT((a.newest.gyro_bias - b.newest.gyro_bias).norm(), 2e-5);
  EXPECT_LT((a.tilt - b.tilt).norm(), DegToRad(0.005));
}

TEST_F(SlidingWindowTest, RecoversTiltAndBiasesThatAFixedAnchorCannot) {
  WindowConfig config;
  config.size = 10;
  config.lateral_velocity_sigma_mps = 0;
  const Result marginalised = RunWindow(drive_, config);
  const Eigen::Vector2d true_tilt(kTilt[0], kTilt[1]);
  // Eight seconds of weaving separate tilt from accelerometer bias: 0.7 deg of tilt and
  // 0.1 m/s^2 of bias are found to a small fraction.
  EXPECT_LT((marginalised.tilt - true_tilt).norm(), DegToRad(0.05));
  EXPECT_LT((marginalised.newest.accel_bias - kAccelBias).norm(), 0.01);
  EXPECT_LT((marginalised.newest.gyro_bias - kGyroBias).norm(), 2e-4);

  config.marginalize = false;  // the older scheme: gravity fixed to -z, bias prior re-centred
  const Result anchored = RunWindow(drive_, config);
  EXPECT_GT((anchored.newest.accel_bias - kAccelBias).norm(),
            3.0 * (marginalised.newest.accel_bias - kAccelBias).norm());
}

// Re-levelling is a change of coordinates: turning the window, its marginal prior and the
// measurements after every scan must give the same estimate, turned.
TEST_F(SlidingWindowTest, ReLevellingAfterEveryScanChangesOnlyTheFrame) {
  WindowConfig config;
  config.size = 10;
  config.lateral_velocity_sigma_mps = 0;
  const Result plain = RunWindow(drive_, config);
  Eigen::Isometry3d T_total = Eigen::Isometry3d::Identity();
  const Result turned = RunWindow(drive_, config, &T_total);
  const Eigen::Isometry3d back = T_total.inverse() * turned.newest.T_world_imu;
  EXPECT_LT((back.translation() - plain.newest.T_world_imu.translation()).norm(), 1e-4);
  EXPECT_LT(
      Eigen::AngleAxisd(back.linear().transpose() * plain.newest.T_world_imu.linear()).angle(),
      DegToRad(1e-4));
  EXPECT_LT((turned.newest.accel_bias - plain.newest.accel_bias).norm(), 1e-5);
  EXPECT_LT((turned.newest.gyro_bias - plain.newest.gyro_bias).norm(), 1e-7);
  EXPECT_LT(turned.tilt.norm(), DegToRad(1e-3));  // levelled after the last scan
  // And the turns add up to the tilt the plain run estimated.
  const Eigen::Vector3d g_back = T_total.linear().transpose() * Eigen::Vector3d(0, 0, -1);
  const Eigen::Vector3d g_plain = GravityFromTilt(kTilt, 1.0);
  EXPECT_LT((g_back - GravityFromTilt(plain.tilt.data(), 1.0)).norm(), 1e-5);
  EXPECT_LT((g_back - g_plain).norm(), DegToRad(0.05));
}

TEST_F(SlidingWindowTest, TiltWalksOnlyWhereTheRegistrationsLeaveADirectionOpen) {
  // Registrations good to 1 cm in every direction: the map is held by structure and the tilt
  // walks only across the first state, which has none. At 10 cm it walks across every state.
  WindowConfig constant;
  constant.lateral_velocity_sigma_mps = 0;
  WindowConfig walking = constant;
  walking.tilt_random_walk_deg = 0.05;
  const Result a = RunWindow(drive_, constant);
  const Result b = RunWindow(drive_, walking);
  const Result c = RunWindow(drive_, constant, nullptr, 0.1);
  const Result d = RunWindow(drive_, walking, nullptr, 0.1);
  const double held = (a.tilt - b.tilt).norm(), open = (c.tilt - d.tilt).norm();
  std::printf("tilt moved by the walk: %.2e rad held, %.2e rad open\n", held, open);
  EXPECT_LT(held, 0.1 * open);
}

TEST_F(SlidingWindowTest, AMeasuredVelocitySetsALooselyKnownSpeedAndTurnsWithTheFrame) {
  // A restarted window whose first state's velocity is known to 10 m/s only, and a second state
  // 0.1 s later: one measured horizontal velocity of the second (sigma 0.05 m/s) decides it.
  WindowConfig config;
  config.lateral_velocity_sigma_mps = 0;
  config.max_iterations = 50;  // from 5 m/s away: converged, not the per-scan budget
  SlidingWindow window(config, drive_.noise);
  SlidingWindow::RestartSigmas loose;
  loose.velocity_mps = 10;
  loose.gyro_bias = 1e-3;
  loose.accel_bias = 0.1;
  loose.tilt_deg = 0.5;
  window.Restart(loose);
  NavState state = drive_.Truth(1.0);
  state.v_world = Eigen::Vector3d(1.0, 2.0, 0.3);
  window.Add(state, std::nullopt, std::nullopt, Eigen::Matrix<double, 6, 6>::Zero());
  NavState next = drive_.Truth(1.1);  // a window solves from two states on
  next.v_world = state.v_world;
  window.Add(
      next,
      PreintegrateBetween(drive_.imu, 1.0, 1.1, drive_.noise, state.gyro_bias, state.accel_bias),
      std::nullopt, Eigen::Matrix<double, 6, 6>::Zero());
  const Eigen::Vector2d measured(5.0, -1.0);
  window.ObserveNewestVelocity(measured, 0.05);
  ASSERT_TRUE(window.Optimize());
  // Prior sigma 10 against 0.05: the estimate is the measurement to 2.5e-5 of the difference.
  EXPECT_LT((window.newest().v_world.head<2>() - measured).norm(), 1e-3);
  // A frame change (a re-levelling) turns the measurement with the state: the solve agrees.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = ExpSO3(Eigen::Vector3d(0, 0, 0.5));
  window.Transform(T, Eigen::Vector2d::Zero());
  ASSERT_TRUE(window.Optimize());
  const Eigen::Vector2d turned =
      (T.linear() * Eigen::Vector3d(measured.x(), measured.y(), 0)).head<2>();
  EXPECT_LT((window.newest().v_world.head<2>() - turned).norm(), 1e-3);
  // A measurement without a sigma or with NaNs is ignored, not fused.
  window.ObserveNewestVelocity(Eigen::Vector2d(std::nan(""), 0), 0.05);
  window.ObserveNewestVelocity(Eigen::Vector2d(0, 0), 0);
  ASSERT_TRUE(window.Optimize());
  EXPECT_LT((window.newest().v_world.head<2>() - turned).norm(), 1e-3);
}

}  // namespace
}  // namespace galio
