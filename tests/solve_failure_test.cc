// Solves that Ceres cannot use: a registration or a loop constraint with a NaN in it makes the
// first evaluation non-finite, so the solver gives up (Summary::IsSolutionUsable false). (A
// NaN fix no longer gets that far: the pose graph rejects it before the gate,
// gps_long_fault_test.) The sliding window, the GPS pose graph and the outage smoother must
// then keep what they had before the solve and say that it failed; the same problems without
// the NaN solve, so each test also shows that the failure comes from the NaN and not from the
// setup.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "common/units.h"
#include "estimator/gnss/gps_pose_graph.h"
#include "estimator/imu/imu_preintegration.h"
#include "estimator/window/outage_smoother.h"
#include "estimator/window/sliding_window.h"
#include "tests/spline_imu.h"

namespace galio {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSpeed = 5.0;  // [m/s] along x
constexpr double kRate = 10.0;  // revolutions [Hz]

// Straight along x at kSpeed, level, from t = -0.5 s to 15 s.
Se3Spline StraightDrive() {
  Se3Spline s(-0.5, 0.05);
  for (int k = 0; k <= 320; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation().x() = kSpeed * (-0.5 + 0.05 * k);
    s.Push(T);
  }
  return s;
}

NavState TruthAt(const Se3Spline& spline, double t) {
  const Se3Spline::Kinematics kin = spline.Evaluate(t);
  NavState s;
  s.t = t;
  s.T_world_imu = kin.T_world_body;
  s.v_world = kin.v_world;
  return s;
}

void ExpectSameState(const NavState& a, const NavState& b) {
  EXPECT_EQ(a.T_world_imu.matrix(), b.T_world_imu.matrix());
  EXPECT_EQ(a.v_world, b.v_world);
  EXPECT_EQ(a.gyro_bias, b.gyro_bias);
  EXPECT_EQ(a.accel_bias, b.accel_bias);
}

class SolveFailureTest : public ::testing::Test {
 protected:
  Se3Spline spline_ = StraightDrive();
  ImuNoiseConfig noise_;
  std::vector<ImuSample> imu_ = test::SynthesizeImu(
      spline_, 0.0, 14.0, noise_.GravityWorld(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  // Registrations at 1 cm and 0.05 deg.
  Eigen::Matrix<double, 6, 6> information_ =
      (Eigen::Matrix<double, 6, 1>() << Eigen::Vector3d::Constant(1e4),
       Eigen::Vector3d::Constant(std::pow(DegToRad(0.05), -2)))
          .finished()
          .asDiagonal();

  PreintegratedImu Imu(double t0, double t1) const {
    return PreintegrateBetween(imu_, t0, t1, noise_, Eigen::Vector3d::Zero(),
                               Eigen::Vector3d::Zero());
  }
};

TEST_F(SolveFailureTest, WindowKeepsItsStatesAndSaysSoWhenTheSolveFails) {
  for (const bool poisoned : {false, true}) {
    SCOPED_TRACE(poisoned ? "NaN registration" : "valid registration");
    SlidingWindow window(WindowConfig(), noise_);
    window.Add(TruthAt(spline_, 1.0), std::nullopt, std::nullopt,
               Eigen::Matrix<double, 6, 6>::Zero());
    // The second state starts 0.2 m off, so a solve that runs moves it.
    NavState guess = TruthAt(spline_, 1.1);
    guess.T_world_imu.translation().x() += 0.2;
    Eigen::Isometry3d registered = TruthAt(spline_, 1.1).T_world_imu;
    if (poisoned) registered.translation().y() = kNaN;
    window.Add(guess, Imu(1.0, 1.1), registered, information_);
    const NavState first = window.at(0), second = window.at(1);
    const Eigen::Vector2d tilt = window.tilt();

    EXPECT_EQ(window.Optimize(), !poisoned);
    if (poisoned) {
      ExpectSameState(window.at(0), first);
      ExpectSameState(window.at(1), second);
      EXPECT_EQ(window.tilt(), tilt);
    } else {
      EXPECT_LT(std::abs(window.newest().T_world_imu.translation().x() - kSpeed * 1.1), 0.05);
    }
  }
}

TEST_F(SolveFailureTest, GpsPoseGraphKeepsItsPosesAndCountsTheFailedSolve) {
  for (const bool poisoned : {false, true}) {
    SCOPED_TRACE(poisoned ? "NaN loop" : "valid fix");
    GpsPoseGraph graph(GpsFusionConfig(), Eigen::Vector3d::Zero());
    // 60 m of odometry at 10 Hz, a fix every second: enough to align.
    for (int k = 0; k <= 120; ++k) {
      const double t = k / kRate;
      graph.AddOdometry(t, TruthAt(spline_, t).T_world_imu);
      if (k % 10 != 0) continue;
      GpsMeasurement m;
      m.t = t;
      m.p_enu = TruthAt(spline_, t).T_world_imu.translation() +
                Eigen::Vector3d(0, 0.3 * (k % 20 == 0 ? 1 : -1), 0);
      m.sigma_m << 0.5, 0.5, 1.5;
      EXPECT_NE(graph.AddFix(m), FixVerdict::kRejected);
    }
    ASSERT_TRUE(graph.aligned());
    ASSERT_EQ(graph.failed_solves(), 0);
    const Trajectory before = graph.Poses();

    if (poisoned) {
      LoopConstraint loop;
      loop.t_a = 1.0;
      loop.t_b = 12.0;
      loop.T_a_b.translation() << kNaN, 0, 0;
      graph.AddLoop(loop);
    } else {
      GpsMeasurement fix;
      fix.t = 12.0;
      fix.p_enu = before.back().T_world_body.translation() + Eigen::Vector3d(1.0, 0, 0);
      fix.sigma_m << 0.5, 0.5, 1.5;
      graph.AddFix(fix);
    }
    EXPECT_EQ(graph.Finish(), !poisoned);
    EXPECT_EQ(graph.failed_solves(), poisoned ? 2 : 0);  // the loop's solve and the final one
    const Trajectory after = graph.Poses();
    ASSERT_EQ(after.size(), before.size());
    if (poisoned) {
      for (size_t i = 0; i < after.size(); ++i) {
        EXPECT_EQ(after[i].T_world_body.matrix(), before[i].T_world_body.matrix()) << i;
      }
    } else {  // the last fix, a metre ahead, moved the last pose
      EXPECT_GT((after.back().T_world_body.translation() - before.back().T_world_body.translation())
                    .norm(),
                1e-3);
    }
  }
}

TEST_F(SolveFailureTest, OutageSmootherKeepsTheWindowsEstimateWhenTheSolveFails) {
  for (const bool poisoned : {false, true}) {
    SCOPED_TRACE(poisoned ? "NaN registration" : "valid registrations");
    OutageSmootherConfig config;
    OutageSmoother smoother(config, 0.0, Eigen::Vector3d::Zero());
    // Fixed registrations, a 3 s outage from 2.1 s to 5 s (none), then fixed again; the
    // window's estimate drifts 1 m ahead in the outage and stays so.
    std::vector<NavState> given;
    for (int k = 1; k <= 80; ++k) {
      const double t = k / kRate;
      FusedRevolution r;
      r.state = TruthAt(spline_, t);
      const bool dark = t > 2.05 && t < 5.05;
      if (t > 2.05) r.state.T_world_imu.translation().x() += std::min(1.0, (t - 2.05) / 3.0);
      if (k > 1) r.imu = Imu(t - 1 / kRate, t);
      if (!dark) {
        r.lidar_pose = r.state.T_world_imu;
        r.lidar_sqrt_info = information_.cwiseSqrt();
        r.weakest_sigma_m = 0.01;
        if (poisoned && k == 52) r.lidar_pose->translation().z() = kNaN;  // in the exit
      }
      given.push_back(r.state);
      smoother.Add(r);
    }
    smoother.Finish();
    EXPECT_EQ(smoother.outages_solved(), poisoned ? 0 : 1);
    EXPECT_EQ(smoother.failed_solves(), poisoned ? 1 : 0);
    ASSERT_EQ(smoother.poses().size(), given.size());
    if (!poisoned) continue;
    for (size_t i = 0; i < given.size(); ++i) {
      EXPECT_EQ(smoother.poses()[i].T_world_body.matrix(), given[i].T_world_imu.matrix()) << i;
    }
  }
}

}  // namespace
}  // namespace galio
