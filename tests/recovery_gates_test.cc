// The failure gates of recovery/: the registration gate widens while registrations are
// rejected, the GPS fix gate turns a long run of rejections into a recovery only when the
// odometry could have drifted that far (otherwise the fixes are judged wrong), the failure
// detector's verdict, and the re-level schedule decides once per interval.
#include <gtest/gtest.h>

#include <cmath>

#include "common/units.h"
#include "estimator/initialization/relevel_schedule.h"
#include "estimator/recovery/failure_detector.h"
#include "estimator/recovery/gps_fix_gate.h"
#include "estimator/recovery/registration_gate.h"

namespace galio {
namespace {

Eigen::Isometry3d Ahead(double x_m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = x_m;
  return T;
}

RegistrationGateLimits Limits() {
  RegistrationGateLimits limits;
  limits.translation_m = 0.25;
  limits.rotation_deg = 0.5;
  limits.growth_mps = 0.5;
  limits.growth_deg_per_s = 0.5;
  return limits;
}

TEST(RegistrationGate, WidensWithTheTimeSinceTheLastAcceptedRegistration) {
  RegistrationGate gate(Limits());
  const Eigen::Isometry3d predicted = Eigen::Isometry3d::Identity();
  gate.Accepted(10.0);
  // 0.3 m off: outside the 0.25 m gate right after an accepted registration ...
  EXPECT_TRUE(gate.Passes(10.1, 10.0, predicted, Ahead(0.2)));
  EXPECT_FALSE(gate.Passes(10.1, 10.0, predicted, Ahead(0.3)));
  // ... inside it 0.2 s of rejections later (0.25 + 0.5 * 0.2 = 0.35 m).
  EXPECT_TRUE(gate.Passes(10.3, 10.2, predicted, Ahead(0.3)));
  // Rotation: 0.6 deg needs 0.2 s of widening too.
  Eigen::Isometry3d turned = Eigen::Isometry3d::Identity();
  turned.linear() = Eigen::AngleAxisd(DegToRad(0.6), Eigen::Vector3d::UnitZ()).matrix();
  EXPECT_FALSE(gate.Passes(10.1, 10.0, predicted, turned));
  EXPECT_TRUE(gate.Passes(10.4, 10.3, predicted, turned));
}

TEST(FailureDetector, RejectsAJumpAndAcceptsWithoutTheImu) {
  RecoveryConfig recovery;
  FailureDetector detector(Limits(), recovery);
  NavState state, predicted;
  state.t = 0.9;
  predicted.t = 1.0;
  ScanToMapResult reg;
  reg.success = true;
  reg.T_world_imu = Ahead(1.0);  // a metre from the prediction: a wrong match
  const FailureVerdict jump = detector.Judge(1.0, state, predicted, reg);
  EXPECT_FALSE(jump.accepted);
  EXPECT_FALSE(jump.anchor);
  EXPECT_NEAR(jump.offset_body.x(), 1.0, 1e-12);
  reg.T_world_imu = Ahead(0.1);
  EXPECT_TRUE(detector.Judge(1.0, state, predicted, reg).accepted);
  reg.success = false;
  EXPECT_FALSE(detector.Judge(1.0, state, predicted, reg).accepted);
  EXPECT_FALSE(detector.Unchecked(1.0, reg).accepted);
  reg.success = true;
  reg.T_world_imu = Ahead(5.0);  // nothing to judge against without the IMU
  EXPECT_TRUE(detector.Unchecked(1.0, reg).accepted);
}

// A drive the state thinks is at 3 m/s while registrations good to `sigma_m` in every direction
// (or flagged degenerate) say 5 m/s, 0.2 m higher and slightly rolled: the verdict of the last
// revolution, or of the first that re-anchored.
FailureVerdict DriftedDrive(double sigma_m, bool degenerate) {
  FailureDetector detector(Limits(), RecoveryConfig());
  FailureVerdict v;
  for (int k = 1; k <= 15 && !v.anchor; ++k) {
    NavState state, predicted;
    state.t = 0.1 * (k - 1);
    predicted.t = 0.1 * k;
    state.T_world_imu = Ahead(0.3 * (k - 1));  // every registration rejected: the IMU carries it
    predicted.T_world_imu = Ahead(0.3 * k);
    predicted.v_world = Eigen::Vector3d(3, 0, 0);
    ScanToMapResult reg;
    reg.success = true;
    reg.T_world_imu = Ahead(0.5 * k);
    reg.T_world_imu.translation().z() = 0.2;
    reg.T_world_imu.linear() =
        Eigen::AngleAxisd(DegToRad(0.3), Eigen::Vector3d::UnitX()).toRotationMatrix();
    reg.degeneracy.translation_eigenvalues = Eigen::Vector3d::Constant(std::pow(sigma_m, -2));
    reg.degeneracy.degenerate = degenerate;
    v = detector.Judge(predicted.t, state, predicted, reg);
  }
  return v;
}

TEST(FailureDetector, RegistrationsGoodToACentimetreReAnchorTheWholePose) {
  const FailureVerdict v = DriftedDrive(0.01, false);
  ASSERT_TRUE(v.anchor);
  EXPECT_FALSE(v.horizontal_anchor);
  EXPECT_NEAR(v.anchor->T_world_imu.translation().z(), 0.2, 1e-12);
  EXPECT_NEAR(v.anchor->v_world.x(), 5.0, 1e-6);
}

TEST(FailureDetector, QuayRegistrationsReAnchorOnlyTheHorizontalPositionAndVelocity) {
  // 3 cm: too weak to trust their height and tilt, which the drifted state's own ground gave.
  const FailureVerdict v = DriftedDrive(0.03, false);
  ASSERT_TRUE(v.anchor);
  EXPECT_TRUE(v.horizontal_anchor);
  EXPECT_TRUE(v.accepted);
  const Eigen::Vector3d p = v.anchor->T_world_imu.translation();
  EXPECT_NEAR(p.z(), 0.0, 1e-12);  // the prediction's height
  EXPECT_GT(p.x(), 4.5);           // where the registrations are, 0.5 m per revolution
  EXPECT_TRUE(v.anchor->T_world_imu.linear().isIdentity(1e-12));  // the prediction's attitude
  EXPECT_NEAR(v.anchor->v_world.x(), 5.0, 1e-6);
  EXPECT_NEAR(v.anchor->v_world.z(), 0.0, 1e-12);
}

TEST(FailureDetector, SlidingOrLooseRegistrationsNeverReAnchor) {
  EXPECT_FALSE(DriftedDrive(0.03, true).anchor);   // flagged degenerate: they slide
  EXPECT_FALSE(DriftedDrive(0.08, false).anchor);  // beyond the second tier's 5 cm
  RecoveryConfig off;
  off.horizontal_max_translation_sigma_m = 0;  // the tier off
  FailureDetector detector(Limits(), off);     // and the configuration is valid
  SUCCEED();
}

GpsFixGateConfig FixGate() {
  GpsFixGateConfig config;
  config.gate_chi2 = 13.82;
  config.prediction_sigma_m = 0.3;
  config.prediction_sigma_per_m = 0.01;
  config.recovery_rejections = 5;
  config.recovery_fixes = 2;
  return config;
}

TEST(GpsFixGate, Chi2GrowsLooserWithTravelAndIgnoresHeightByDefault) {
  const GpsFixGate gate(FixGate());
  GpsMeasurement fix;
  fix.p_enu = Eigen::Vector3d(3.0, 4.0, 100.0);
  fix.sigma_m = Eigen::Vector3d(1.0, 1.0, 1.0);
  // Prediction sigma 0.3 m: variance 1 + 0.09 per axis; the 100 m height error is not counted.
  EXPECT_NEAR(gate.Chi2(fix, Eigen::Vector3d::Zero(), 0.0), 25.0 / 1.09, 1e-12);
  // After 70 m: sigma 1 m, variance 2.
  EXPECT_NEAR(gate.Chi2(fix, Eigen::Vector3d::Zero(), 70.0), 12.5, 1e-12);
}

TEST(GpsFixGate, ALongRunOfRejectionsStartsARecoveryUntilFixesPassAgain) {
  GpsFixGate gate(FixGate());
  EXPECT_EQ(gate.Decide(1.0, 1.0), GpsFixGate::Decision::kAccepted);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(gate.Decide(100.0, 1.0), GpsFixGate::Decision::kRejected);
  // The fifth rejection in a row: the prediction is what is wrong.
  EXPECT_EQ(gate.Decide(100.0, 1.0), GpsFixGate::Decision::kRecovering);
  // Ungated until two fixes pass the gate.
  EXPECT_EQ(gate.Decide(100.0, 1.0), GpsFixGate::Decision::kRecovering);
  EXPECT_EQ(gate.Decide(1.0, 1.0), GpsFixGate::Decision::kRecovering);
  EXPECT_EQ(gate.Decide(1.0, 1.0), GpsFixGate::Decision::kRecovering);
  EXPECT_EQ(gate.recovered(), 4);
  EXPECT_EQ(gate.Decide(100.0, 1.0), GpsFixGate::Decision::kRejected);
}

TEST(GpsFixGate, ALongRunTheOdometryCannotExplainIsJudgedWrongNotRecovered) {
  GpsFixGate gate(FixGate());
  EXPECT_EQ(gate.Decide(1.0, 1.0), GpsFixGate::Decision::kAccepted);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(gate.Decide(100.0, 100.0), GpsFixGate::Decision::kRejected);
  // The odometry's own uncertainty does not cover the disagreement: however long it lasts.
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(gate.Decide(100.0, 100.0), GpsFixGate::Decision::kJudgedWrong);
  }
  EXPECT_EQ(gate.rejections_in_a_row(), 54);
  EXPECT_EQ(gate.recovered(), 0);
  // The odometry comes into doubt (its sigma grows to cover the offset): a recovery.
  EXPECT_EQ(gate.Decide(100.0, 5.0), GpsFixGate::Decision::kRecovering);
  EXPECT_EQ(gate.rejections_in_a_row(), 0);
  // Agreeing fixes after a wrong stretch are plainly accepted.
  GpsFixGate other(FixGate());
  for (int i = 0; i < 10; ++i) other.Decide(100.0, 100.0);
  EXPECT_EQ(other.Decide(1.0, 1.0), GpsFixGate::Decision::kAccepted);
  EXPECT_EQ(other.rejections_in_a_row(), 0);
}

TEST(GpsFixGate, DoubtChi2UsesTheOdometrySigmaInsteadOfTheTravel) {
  const GpsFixGate gate(FixGate());
  GpsMeasurement fix;
  fix.p_enu = Eigen::Vector3d(30.0, 40.0, 0.0);
  fix.sigma_m = Eigen::Vector3d(1.0, 1.0, 1.0);
  // 50 m off, odometry good to 7 m: variance 50 per axis, chi2 2500 / 50.
  EXPECT_NEAR(gate.DoubtChi2(fix, Eigen::Vector3d::Zero(), 7.0), 50.0, 1e-12);
}

TEST(ReLevelSchedule, DecidesAtTheFirstRevolutionOfEachInterval) {
  ReLevelConfig config;  // every 2 s, from 0.2 deg
  ReLevelSchedule schedule(config);
  const Eigen::Vector2d small(DegToRad(0.1), 0.0), large(DegToRad(0.3), 0.0);
  EXPECT_FALSE(schedule.Due(0.1, small));  // the interval [0, 2) decided: too small
  EXPECT_FALSE(schedule.Due(0.2, large));  // not again within it
  const std::optional<double> due = schedule.Due(2.05, large);
  ASSERT_TRUE(due);
  EXPECT_NEAR(*due, 0.3, 1e-12);
  EXPECT_FALSE(schedule.Due(2.1, large));
  config.enabled = false;
  ReLevelSchedule off(config);
  EXPECT_FALSE(off.Due(0.1, large));
}

}  // namespace
}  // namespace galio
