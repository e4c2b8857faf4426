// Sensor gaps as states: the preintegration bridges an IMU gap with a covariance that stays
// positive definite and grows with the gap (one long step made it singular: the run died);
// the gap monitor turns gaps into events; events.csv and the report list them.
#include "estimator/recovery/sensor_gaps.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "common/run_event_text.h"
#include "drivers/files/events_csv.h"
#include "estimator/imu/imu_preintegration.h"
#include "estimator/spline/se3_spline.h"
#include "report/report_writer.h"
#include "tests/spline_imu.h"

namespace galio {
namespace {

constexpr double kKnotDt = 0.05;  // [s]

// A car-like path: 8 m/s with a gentle turn and some pitch.
Se3Spline CarSpline() {
  Se3Spline s(0.0, kKnotDt);
  for (int k = 0; k * kKnotDt <= 5.0; ++k) {
    const double t = k * kKnotDt;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() << 8 * t, 3 * std::sin(0.2 * t), 0.1 * std::sin(0.9 * t);
    T.linear() = (Eigen::AngleAxisd(0.1 * std::sin(0.4 * t), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.02 * std::sin(1.1 * t), Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
    s.Push(T);
  }
  return s;
}

// Exact 400 Hz readings over [t0, t1] without those strictly inside (gap_from, gap_to).
std::vector<ImuSample> Readings(const Se3Spline& s, double t0, double t1, double gap_from,
                                double gap_to, const Eigen::Vector3d& g) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  return test::WithGap(test::SynthesizeImu(s, t0, t1, g, zero, zero), gap_from, gap_to);
}

struct Bridged {
  PreintegratedImu pre;
  double position_error_m;  // predicted against the spline at the end
};

// One revolution's interval [1.0, 1.1] with a gap of `gap_s` starting at 1.0.
Bridged Bridge(const ImuNoiseConfig& noise, double gap_s) {
  const Se3Spline s = CarSpline();
  const double t1 = 1.0 + std::max(0.1, gap_s);
  const auto imu = Readings(s, 0.9, t1 + 0.1, 1.0, 1.0 + gap_s, noise.GravityWorld());
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  PreintegratedImu pre = PreintegrateBetween(imu, 1.0, t1, noise, zero, zero);
  const Se3Spline::Kinematics k0 = s.Evaluate(1.0), k1 = s.Evaluate(t1);
  const NavState start{1.0, k0.T_world_body, k0.v_world, zero, zero};
  const NavState end = pre.Predict(start);
  return {pre, (end.T_world_imu.translation() - k1.T_world_body.translation()).norm()};
}

bool PositiveDefinite(const PreintegratedImu& pre) {
  return Eigen::LLT<PreintegratedImu::Matrix9d>(pre.covariance()).info() == Eigen::Success;
}

TEST(ImuGapBridge, OneLongStepWasSingularTheBridgeIsNot) {
  // The revolution's whole 0.1 s is one gap: as one midpoint step its position and velocity
  // noise are one vector scaled (rank 6 of 9), which the factor cannot invert.
  ImuNoiseConfig unbridged;
  unbridged.gap_s = 10;  // no gap is ever bridged
  EXPECT_FALSE(PositiveDefinite(Bridge(unbridged, 0.1).pre));
  EXPECT_TRUE(PositiveDefinite(Bridge(ImuNoiseConfig(), 0.1).pre));
}

TEST(ImuGapBridge, CovarianceGrowsWithTheGapAndCoversTheInterpolationError) {
  const ImuNoiseConfig noise;
  double last_sigma = 0;
  for (double gap : {0.0, 0.1, 0.25, 0.5}) {
    const Bridged b = Bridge(noise, gap);
    ASSERT_TRUE(PositiveDefinite(b.pre)) << gap;
    const double sigma = std::sqrt(b.pre.covariance().block<3, 3>(6, 6).trace());
    EXPECT_GT(sigma, last_sigma) << gap;
    last_sigma = sigma;
    if (gap == 0) continue;
    // The gap's position sigma is about q_a T^1.5 / sqrt(3) per axis (white acceleration
    // over T): 9 mm for 0.1 s, 51 mm for 0.5 s.
    const double expected = noise.gap_accel_noise_density * std::pow(gap, 1.5) / std::sqrt(3.0);
    EXPECT_GT(sigma, expected) << gap;
    EXPECT_LT(sigma, 2.5 * expected) << gap;
    // The interpolated readings on this smooth path predict well inside the sigma.
    EXPECT_LT(b.position_error_m, sigma) << gap;
    std::printf("gap %.2f s: position sigma %.4f m, error %.5f m\n", gap, sigma,
                b.position_error_m);
  }
}

TEST(SensorGapMonitor, ShortGapsAreBridgedLongOnesReportedWhenTheImuIsBack) {
  SensorGapConfig config;
  SensorGapMonitor gaps(config, 0.02, true);
  gaps.Imu(1.0, 1.0025);  // a normal interval: nothing
  gaps.Imu(2.0, 2.1);     // 0.1 s: bridged
  gaps.Imu(5.0, 7.0);     // 2 s: LiDAR-only, reported once the IMU is fused again
  std::vector<RunEvent> events = gaps.Take(false);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, "imu_gap");
  EXPECT_EQ(events[0].action, "bridged");
  EXPECT_NEAR(events[0].duration_s, 0.1, 1e-9);
  EXPECT_NEAR(events[0].t_s, 2.0, 1e-9);
  for (int k = 0; k < 20; ++k) gaps.LidarOnly();
  gaps.ImuFused(7.1, true);
  events = gaps.Take(false);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].action, "lidar_only");
  EXPECT_NEAR(events[0].duration_s, 2.0, 1e-9);
  EXPECT_NE(events[0].detail.find("20 revolutions"), std::string::npos) << events[0].detail;
  EXPECT_NE(events[0].detail.find("restarted at t = 7.100"), std::string::npos);
  // Revolutions: 0.1 s apart is normal, 0.6 s missing is a gap.
  gaps.Revolution(10.0, 10.1, "imu_dead_reckoning");
  gaps.Revolution(10.1, 10.2, "imu_dead_reckoning");
  gaps.Revolution(10.8, 10.9, "imu_dead_reckoning");
  events = gaps.Take(false);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, "lidar_gap");
  EXPECT_NEAR(events[0].duration_s, 0.6, 1e-9);
  EXPECT_EQ(events[0].action, "imu_dead_reckoning");
  // A long gap still open when the run ends is reported as it stands.
  gaps.Imu(20.0, 21.0);
  EXPECT_TRUE(gaps.Take(false).empty());
  EXPECT_EQ(gaps.Take(true).size(), 1u);
  // The IMU stops for good at 21 s; the LiDAR goes on to 25 s (after a gap of its own).
  gaps.Revolution(24.9, 25.0, "constant_velocity_prediction");
  gaps.LidarOnly();
  events = gaps.Take(true);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, "lidar_gap");
  EXPECT_EQ(events[1].kind, "imu_gap");
  EXPECT_EQ(events[1].action, "lidar_only");
  EXPECT_NEAR(events[1].t_s, 21.0, 1e-9);
  EXPECT_NEAR(events[1].duration_s, 4.0, 1e-9);
}

TEST(SensorGapMonitor, AGapInAMovingStartsBootstrapSaysWhatTheBootstrapDid) {
  SensorGapMonitor gaps(SensorGapConfig(), 0.02, true);
  // 0.3 s (1.32 to 1.62), over the revolutions ending at 1.4, 1.5 and 1.7: the second restarts
  // the gravity window; reported once the gap is over, not before.
  gaps.Imu(1.32, 1.62);
  gaps.InBootstrap(1.3, 1.4, false);
  EXPECT_TRUE(gaps.Take(false).empty());
  gaps.InBootstrap(1.4, 1.5, true);
  gaps.InBootstrap(1.5, 1.6, false);
  EXPECT_TRUE(gaps.Take(false).empty());
  gaps.InBootstrap(1.6, 1.7, false);
  std::vector<RunEvent> events = gaps.Take(false);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, "imu_gap");
  EXPECT_EQ(events[0].action, "bootstrap_restarted");
  EXPECT_NEAR(events[0].t_s, 1.32, 1e-9);
  EXPECT_NEAR(events[0].duration_s, 0.3, 1e-9);
  EXPECT_NE(events[0].detail.find("gravity estimate starts again"), std::string::npos);
  // A long one (LiDAR-only after initialisation) outside the gravity window: not reported as
  // a LiDAR-only stretch of the window when the IMU is fused later, but as the bootstrap's.
  gaps.Imu(2.05, 2.65);
  for (double t = 2.1; t < 2.75; t += 0.1) gaps.InBootstrap(t - 0.1, t, false);
  gaps.ImuFused(3.0, false);
  events = gaps.Take(false);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].action, "lidar_only");
  EXPECT_NE(events[0].detail.find("outside its gravity window"), std::string::npos);
  // One that the bootstrap ends inside (after its last but one revolution, so no restart) and
  // that goes on: the fused estimator's LiDAR-only stretch, reported when the IMU is back.
  gaps.Imu(3.05, 3.9);
  gaps.InBootstrap(3.0, 3.1, false);
  gaps.BootstrapEnded(3.1);
  for (int k = 0; k < 8; ++k) gaps.LidarOnly();
  EXPECT_TRUE(gaps.Take(false).empty());
  gaps.ImuFused(4.0, true);
  events = gaps.Take(false);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].action, "lidar_only");
  EXPECT_NE(events[0].detail.find("8 revolutions"), std::string::npos) << events[0].detail;
  // One the run ended inside is reported at the end.
  gaps.Imu(4.0, 4.5);
  gaps.InBootstrap(3.9, 4.1, true);
  EXPECT_TRUE(gaps.Take(false).empty());
  events = gaps.Take(true);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].action, "bootstrap_restarted");
}

TEST(EventsCsv, HeaderOnlyWhenNothingHappenedRowsInTimeOrderDetailQuoted) {
  EXPECT_EQ(EventsCsv({}), "t,kind,duration_s,action,detail\n");
  std::vector<RunEvent> events = {{12.5, 0.1, "imu_gap", "bridged", "between 12.5, 12.6"},
                                  {3.0, 0, "bad_revolution", "skipped", "000030.pcd: \"DATA\""}};
  EXPECT_EQ(EventsCsv(events),
            "t,kind,duration_s,action,detail\n"
            "3.0000,bad_revolution,0.0000,skipped,\"000030.pcd: \"\"DATA\"\"\"\n"
            "12.5000,imu_gap,0.1000,bridged,\"between 12.5, 12.6\"\n");
  EXPECT_EQ(EventCountsText(EventCounts(events)), "1 bad_revolution, 1 imu_gap");
  EXPECT_EQ(EventCountsText({}), "none");
}

TEST(EventsReport, TheReportListsTheEventsAndMetricsCountThem) {
  RunReport report;
  EXPECT_NE(ReportMarkdown(report).find("## Events\n\nNone"), std::string::npos);
  EXPECT_NE(MetricsJson(report).find("\"events\": {}"), std::string::npos);
  report.events = {{2.0, 0.1, "imu_gap", "bridged", "a | b"},
                   {7.0, 2.0, "imu_gap", "lidar_only", "x"},
                   {9.0, 4.0, "gps_outage", "odometry_only", "y"}};
  const std::string md = ReportMarkdown(report);
  EXPECT_NE(md.find("| 2.000 | imu_gap | 0.100 | bridged | a \\| b |"), std::string::npos) << md;
  EXPECT_NE(md.find("1 gps_outage, 2 imu_gap"), std::string::npos) << md;
  EXPECT_NE(MetricsJson(report).find("\"events\": {\"gps_outage\": 1, \"imu_gap\": 2}"),
            std::string::npos);
}

}  // namespace
}  // namespace galio
