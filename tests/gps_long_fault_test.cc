// GPS that lies for long, on a synthetic drive: a 100 m jump held for 40 s or 120 s and a
// multipath bias ramping to 30 m are rejected throughout (the stretch a "gps_wrong" event),
// while fixes that disagree because the odometry did drift (dead reckoning through a tunnel
// with failed registrations) are still taken and re-converge the graph. A fix that is not a
// number never reaches the gate (NaN compares false: it would pass).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "common/local_enu.h"
#include "estimator/gnss/gps_measurement.h"
#include "estimator/gnss/gps_pose_graph.h"

namespace galio {
namespace {

using Quality = GpsPoseGraph::StepQuality;

// A 300 m x 150 m rectangle with rounded corners driven at 8 m/s, poses at 10 Hz (IMU frame,
// level): the yaw is pinned within the first straight and turns keep it observable.
Eigen::Isometry3d TruthAt(double t) {
  const double a = 300, b = 150, speed = 8.0;
  double s = std::fmod(speed * t, 2 * (a + b));
  Eigen::Vector2d p, d;
  if (s < a) {
    p << s, 0;
    d << 1, 0;
  } else if ((s -= a) < b) {
    p << a, s;
    d << 0, 1;
  } else if ((s -= b) < a) {
    p << a - s, b;
    d << -1, 0;
  } else {
    s -= a;
    p << 0, b - s;
    d << 0, -1;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() << p, 1.5;
  return T;
}

struct DriveSpec {
  double duration_s = 200;
  // [m] the fixes' position error at t beyond their noise (the fault); zero: none.
  std::function<Eigen::Vector3d(double)> fix_fault = [](double) { return Eigen::Vector3d::Zero(); };
  // The odometry: its drift at t (added to the truth) and the estimator's status of the step.
  std::function<Eigen::Vector3d(double)> odometry_drift = [](double) {
    return Eigen::Vector3d::Zero();
  };
  std::function<Quality(double)> quality = [](double) { return Quality::kTracking; };
  std::function<bool(double)> fix_available = [](double) { return true; };
  // Added to the fixes' east sigma at t (a fault of the receiver's report); zero: none.
  std::function<double(double)> fix_sigma_fault = [](double) { return 0.0; };
  bool doppler = true;  // the fixes carry the receiver's velocity
};

struct DriveResult {
  std::vector<FixRecord> fixes;
  std::vector<RunEvent> events;
  std::vector<double> error_m;  // per pose, horizontal, after Finish()
  std::vector<double> t;
  int judged_wrong_fixes = 0;  // fixes after which the graph held the GPS wrong
  int invalid = 0;             // fixes rejected as not finite
  int failed_solves = 0;
};

DriveResult RunDrive(const DriveSpec& spec) {
  const Eigen::Vector3d lever(0, 0, 0.3);
  GpsFusionConfig config;
  config.horizon_s = 10.0;  // seconds per test: the fault, not the smoothing, is the subject
  GpsPoseGraph graph(config, lever);
  graph.SetStartHeight(1.5);
  std::mt19937 rng(23);
  std::normal_distribution<double> noise(0.0, 1.5), v_noise(0.0, 0.05);
  DriveResult r;
  for (int i = 0; i <= static_cast<int>(spec.duration_s * 10); ++i) {
    const double t = 0.1 * i;
    Eigen::Isometry3d T_odom = TruthAt(t);
    T_odom.translation() += spec.odometry_drift(t);
    const Quality q = i == 0 ? Quality::kTracking : spec.quality(t);
    // A degenerate registration (a quay, a featureless road) cannot fix the position along the
    // direction of travel.
    graph.AddOdometry(t, T_odom, q,
                      q == Quality::kDegenerate
                          ? std::vector<Eigen::Vector3d>{Eigen::Vector3d::UnitX()}
                          : std::vector<Eigen::Vector3d>{});
    if (i % 10 != 0 || !spec.fix_available(t)) continue;
    GpsMeasurement m;
    m.t = t;
    m.p_enu = TruthAt(t) * lever + Eigen::Vector3d(noise(rng), noise(rng), 3 * noise(rng)) +
              spec.fix_fault(t);
    m.sigma_m << 1.5 + spec.fix_sigma_fault(t), 1.5, 4.5;
    // Doppler: the truth's velocity (a multipath bias moves the position, not the Doppler).
    const Eigen::Vector3d v =
        (TruthAt(t + 0.05).translation() - TruthAt(t - 0.05).translation()) / 0.1;
    const Eigen::Vector2d v_measured = v.head<2>() + Eigen::Vector2d(v_noise(rng), v_noise(rng));
    if (spec.doppler) {
      m.v_enu = v_measured;
      m.v_sigma_mps = 0.1;
    }
    graph.AddFix(m);
    r.judged_wrong_fixes += graph.gps_judged_wrong() ? 1 : 0;
  }
  EXPECT_TRUE(graph.aligned());
  graph.Finish();
  r.fixes = graph.fixes();
  r.events = graph.Events();
  r.invalid = graph.invalid();
  r.failed_solves = graph.failed_solves();
  for (const StampedPose& p : graph.Poses()) {
    r.t.push_back(p.t);
    r.error_m.push_back(
        (p.T_world_body.translation() - TruthAt(p.t).translation()).head<2>().norm());
  }
  return r;
}

double MeanError(const DriveResult& r, double from_s = 0) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] < from_s) continue;
    sum += r.error_m[i];
    ++n;
  }
  return sum / n;
}

// Every fix in [t0, t1) rejected, and the one gps_wrong event spanning it.
void ExpectJumpRejectedThroughout(const DriveResult& r, double t0, double t1) {
  int in_jump = 0;
  for (const FixRecord& f : r.fixes) {
    if (f.measurement.t < t0 - 1e-9 || f.measurement.t >= t1 - 1e-9) continue;
    ++in_jump;
    EXPECT_EQ(f.verdict, FixVerdict::kRejected) << "fix at t = " << f.measurement.t;
  }
  EXPECT_EQ(in_jump, static_cast<int>(std::lround(t1 - t0)));
  ASSERT_EQ(r.events.size(), 1u);
  const RunEvent& e = r.events[0];
  EXPECT_EQ(e.kind, "gps_wrong");
  EXPECT_EQ(e.action, "rejected");
  EXPECT_NEAR(e.t_s, t0, 1e-6);              // from the first rejected fix
  EXPECT_NEAR(e.duration_s, t1 - t0, 1e-6);  // to the first fix that agrees again
  std::printf("event: t %.1f s, %.1f s, %s: %s\n", e.t_s, e.duration_s, e.action.c_str(),
              e.detail.c_str());
}

void ExpectJumpRejected(double duration_s, bool doppler) {
  const double t0 = 60, t1 = 60 + duration_s;
  DriveSpec clean;
  clean.duration_s = t1 + 20;
  clean.doppler = doppler;
  DriveSpec jump = clean;
  jump.fix_fault = [&](double t) -> Eigen::Vector3d {
    return t >= t0 - 1e-9 && t < t1 - 1e-9 ? Eigen::Vector3d(100, 0, 0) : Eigen::Vector3d::Zero();
  };
  const DriveResult ok = RunDrive(clean), bad = RunDrive(jump);
  ExpectJumpRejectedThroughout(bad, t0, t1);
  EXPECT_GT(bad.judged_wrong_fixes, duration_s - 25);
  EXPECT_TRUE(ok.events.empty());
  const double e_ok = MeanError(ok), e_bad = MeanError(bad);
  std::printf("mean horizontal error: clean %.3f m, %.0f s jump %.3f m\n", e_ok, duration_s, e_bad);
  // The jump's fixes are not used: the odometry carries the drive through the stretch, placed
  // by the fixes around it (fewer of them: a little worse; taken, the jump would be metres).
  EXPECT_LT(e_bad, e_ok + 0.25);
}

class GpsJump : public ::testing::TestWithParam<double> {};

TEST_P(GpsJump, AHundredMetreJumpIsRejectedHoweverLongItLasts) {
  ExpectJumpRejected(GetParam(), true);
}

// A receiver without Doppler velocities: the fixes themselves, one a second, watched the
// whole time since the last accepted one, so the jump happened between two of them while the
// odometry tracked (its doubt a few centimetres): the odometry's consistency alone keeps it
// out. Before, without velocities the odometry was no witness and the 20th rejection started
// a recovery that took the jump in.
TEST_P(GpsJump, WithoutDopplerTheOdometryAloneKeepsTheJumpOut) {
  ExpectJumpRejected(GetParam(), false);
}

INSTANTIATE_TEST_SUITE_P(Durations, GpsJump, ::testing::Values(40.0, 120.0));

void ExpectRampKeptOut(Quality quality) {
  // 0.5 m/s from t = 60 s up to 30 m, held until t = 160 s.
  DriveSpec clean;
  clean.duration_s = 180;
  clean.quality = [quality](double) { return quality; };
  DriveSpec ramp = clean;
  ramp.fix_fault = [](double t) -> Eigen::Vector3d {
    if (t < 60 || t >= 160 - 1e-9) return Eigen::Vector3d::Zero();
    return Eigen::Vector3d(0, std::min(0.5 * (t - 60), 30.0), 0);
  };
  const DriveResult ok = RunDrive(clean), bad = RunDrive(ramp);
  // While small the bias hides in the fixes' 1.5 m noise and passes the gate (with a fix's
  // correlated-error weight, barely pulling); once it is over 4 sigma of a fix it stays out.
  int accepted_far = 0, wrong_far = 0;
  for (const FixRecord& f : bad.fixes) {
    const double t = f.measurement.t;
    if (t < 60 + 2 * 12.0 || t >= 160) continue;  // bias above 12 m
    ++wrong_far;
    accepted_far += f.verdict == FixVerdict::kAccepted ? 1 : 0;
  }
  EXPECT_EQ(accepted_far, 0) << "of " << wrong_far;
  ASSERT_GE(bad.events.size(), 1u);
  EXPECT_EQ(bad.events[0].kind, "gps_wrong");
  const double e_ok = MeanError(ok), e_bad = MeanError(bad);
  std::printf("mean horizontal error: clean %.3f m, ramp %.3f m\n", e_ok, e_bad);
  EXPECT_LT(e_bad, e_ok + 0.5);
}

TEST(GpsLongFault, AGrowingMultipathBiasIsNotAcceptedBecauseItPersists) {
  ExpectRampKeptOut(Quality::kTracking);
}

TEST(GpsLongFault, AGrowingBiasIsKeptOutAlongADegenerateQuayToo) {
  // Every registration degenerate along the travel (the harbor): the odometry alone may drift
  // half a metre a revolution there, but the fixes' velocities hold the graph, so the ramp's
  // persistence still does not make it right.
  ExpectRampKeptOut(Quality::kDegenerate);
}

// A tunnel from t = 60 s to 90 s: no fixes, registrations failed (dead reckoning), and the
// odometry drifts 0.8 m/s sideways, 24 m by its end, then tracks again from there.
DriveSpec Tunnel(Quality quality_inside) {
  DriveSpec d;
  d.duration_s = 160;
  d.fix_available = [](double t) { return t < 60 || t > 90; };
  d.odometry_drift = [](double t) -> Eigen::Vector3d {
    return Eigen::Vector3d(0, 0.8 * std::clamp(t - 60, 0.0, 30.0), 0);
  };
  d.quality = [quality_inside](double t) {
    return t > 60 && t <= 90 ? quality_inside : Quality::kTracking;
  };
  return d;
}

TEST(GpsLongFault, FixesReconvergeTheGraphAfterTheOdometryDriftedInATunnel) {
  const DriveResult r = RunDrive(Tunnel(Quality::kFailed));
  // The odometry's failed steps put it in doubt: the fixes after the tunnel are right.
  EXPECT_TRUE(r.events.empty());
  int accepted_after = 0;
  for (const FixRecord& f : r.fixes)
    accepted_after += f.measurement.t > 90 && f.verdict == FixVerdict::kAccepted ? 1 : 0;
  EXPECT_GT(accepted_after, 45);  // of 70: all but the first rejection run
  const double after = MeanError(r, 90);
  std::printf("mean horizontal error after the tunnel: %.3f m (odometry 24 m off)\n", after);
  EXPECT_LT(after, 1.5);
}

TEST(GpsLongFault, WithoutTheFixesVelocitiesOverTheWindowTheOdometryAloneDoesNotJudge) {
  // The same drive but the estimator claimed to track throughout: nothing puts the odometry in
  // doubt, yet the 30 s tunnel is most of the time since the last accepted fix and no Doppler
  // saw it, so the odometry is the only witness against the fixes: they are believed (a
  // recovery, as an odometry drifting beyond its model needs) and re-converge the graph.
  const DriveResult r = RunDrive(Tunnel(Quality::kTracking));
  EXPECT_TRUE(r.events.empty());
  EXPECT_LT(MeanError(r, 130), 1.5);
}

TEST(GpsLongFault, WithoutDopplerAnOutageStillLeavesTheOdometryAloneNoWitness) {
  // The same tunnel from a receiver without Doppler: no fix watched the 30 s in which the
  // odometry drifted while claiming to track, so the fixes after it are still believed.
  DriveSpec tunnel = Tunnel(Quality::kTracking);
  tunnel.doppler = false;
  const DriveResult r = RunDrive(tunnel);
  EXPECT_TRUE(r.events.empty());
  EXPECT_LT(MeanError(r, 130), 1.5);
}

TEST(GpsLongFault, AFixThatIsNotANumberIsRejectedNotGated) {
  // One fix with a NaN east at 80 s, one with an infinite north at 100 s, one with a NaN
  // sigma at 120 s: chi2 > gate_chi2 is false for a NaN, so the gate alone would take them
  // and the solve would turn every pose into NaN.
  DriveSpec clean;
  clean.duration_s = 150;
  DriveSpec bad = clean;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  bad.fix_fault = [&](double t) -> Eigen::Vector3d {
    if (std::abs(t - 80) < 1e-6) return Eigen::Vector3d(nan, 0, 0);
    if (std::abs(t - 100) < 1e-6) return Eigen::Vector3d(0, inf, 0);
    return Eigen::Vector3d::Zero();
  };
  bad.fix_sigma_fault = [&](double t) { return std::abs(t - 120) < 1e-6 ? nan : 0.0; };
  const DriveResult ok = RunDrive(clean), r = RunDrive(bad);
  EXPECT_EQ(r.invalid, 3);
  EXPECT_EQ(r.fixes.size() + 3, ok.fixes.size());  // never stored
  EXPECT_EQ(r.failed_solves, 0);
  for (double e : r.error_m) ASSERT_TRUE(std::isfinite(e));
  EXPECT_TRUE(r.events.empty());
  // Three fixes of 150 fewer: the same trajectory to a few centimetres.
  EXPECT_LT(MeanError(r), MeanError(ok) + 0.05);
}

TEST(GpsMeasurement, AFixWhosePositionIsNotANumberGivesNoMeasurement) {
  const LocalEnu enu(53.5, 10.0, 40.0);
  GnssFix fix;
  fix.t = 10;
  fix.latitude = 53.5001;
  fix.longitude = 10.0001;
  fix.altitude_msl = 5;
  fix.geoid_separation = 35;
  fix.quality = 1;
  fix.satellites = 9;
  fix.hdop = 0.9;
  ASSERT_TRUE(ToMeasurement(fix, enu, GpsNoiseConfig()));
  EXPECT_EQ(NonFiniteField(fix), nullptr);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // An infinite altitude is a NaN east and north once the ECEF offset is rotated into ENU:
  // before, only latitude and longitude were checked.
  GnssFix high = fix;
  high.altitude_msl = inf;
  EXPECT_FALSE(enu.ToEnu(high.latitude, high.longitude, inf).head<2>().allFinite());
  EXPECT_STREQ(NonFiniteField(high), "altitude_msl");
  EXPECT_FALSE(ToMeasurement(high, enu, GpsNoiseConfig()));
  GnssFix undulation = fix;
  undulation.geoid_separation = nan;
  EXPECT_STREQ(NonFiniteField(undulation), "geoid_separation");
  EXPECT_FALSE(ToMeasurement(undulation, enu, GpsNoiseConfig()));
  GnssFix timeless = fix;
  timeless.t = nan;
  EXPECT_STREQ(NonFiniteField(timeless), "t");
  EXPECT_FALSE(ToMeasurement(timeless, enu, GpsNoiseConfig()));
  GnssFix nowhere = fix;
  nowhere.latitude = nan;
  EXPECT_STREQ(NonFiniteField(nowhere), "latitude");
}

}  // namespace
}  // namespace galio
