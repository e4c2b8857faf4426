// Every Ceres cost function in estimator/factors/: its analytic Jacobians against central
// differences (tests/jacobian_check.h) at random states of a vehicle on a survey drive, and a
// check that no factor there is left out of the list.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <ostream>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "estimator/factors/gps_displacement_factor.h"
#include "estimator/factors/gps_position_factor.h"
#include "estimator/factors/horizontal_velocity_factor.h"
#include "estimator/factors/imu_gravity_factor.h"
#include "estimator/factors/imu_preintegration_factor.h"
#include "estimator/factors/lateral_velocity_factor.h"
#include "estimator/factors/lidar_point_to_line.h"
#include "estimator/factors/lidar_point_to_plane.h"
#include "estimator/factors/marginal_prior_factor.h"
#include "estimator/factors/pose_manifold.h"
#include "estimator/factors/pose_prior_factor.h"
#include "estimator/factors/relative_pose_factor.h"
#include "estimator/factors/speed_bias_prior_factor.h"
#include "estimator/geometry/so3.h"
#include "estimator/imu/imu_preintegration.h"
#include "estimator/spline/se3_spline.h"
#include "tests/jacobian_check.h"
#include "tests/spline_imu.h"

namespace galio {
namespace {

using Vector9d = Eigen::Matrix<double, 9, 1>;

// Draws of the quantities the factors see on a drive, with their realistic ranges.
class RandomStates {
 public:
  explicit RandomStates(uint64_t seed) : rng_(seed) {}

  double Uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }

  // Each coordinate uniform in [-half_width, half_width].
  template <int N>
  Eigen::Matrix<double, N, 1> Vector(double half_width) {
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = Uniform(-half_width, half_width);
    return v;
  }

  Eigen::Vector3d UnitVector() { return Vector<3>(1.0).normalized(); }

  // Anywhere on a 400 m x 400 m site with 20 m of relief, any heading, and the roll and pitch
  // of a ramp or a camber (up to 0.15 rad, 9 deg).
  Eigen::Isometry3d VehiclePose() {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() << Uniform(-200, 200), Uniform(-200, 200), Uniform(-10, 10);
    T.linear() = (Eigen::AngleAxisd(Uniform(-M_PI, M_PI), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(Uniform(-0.15, 0.15), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(Uniform(-0.15, 0.15), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    return T;
  }

  // The motion over about a second: 1-15 m ahead, a little sideways and up, a turn of up to
  // 0.3 rad and a small change of roll and pitch.
  Eigen::Isometry3d Motion() {
    Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
    M.translation() << Uniform(1, 15), Uniform(-0.3, 0.3), Uniform(-0.2, 0.2);
    M.linear() =
        ExpSO3(Eigen::Vector3d(Uniform(-0.02, 0.02), Uniform(-0.02, 0.02), Uniform(-0.3, 0.3)));
    return M;
  }

  // An estimate off T by up to position_m (world) and angle_rad (body) on each axis.
  Eigen::Isometry3d Perturb(const Eigen::Isometry3d& T, double position_m, double angle_rad) {
    Eigen::Isometry3d out = T;
    out.translation() += Vector<3>(position_m);
    out.linear() = T.rotation() * ExpSO3(Vector<3>(angle_rad));
    return out;
  }

  // S with S^T S the information of a Gaussian with standard deviations in [sigma_lo,
  // sigma_hi] along random orthogonal axes: correlated, as a real covariance is.
  template <int N>
  Eigen::Matrix<double, N, N> SqrtInformation(double sigma_lo, double sigma_hi) {
    const Eigen::Matrix<double, N, N> Q =
        Eigen::HouseholderQR<Eigen::Matrix<double, N, N>>(
            Eigen::Matrix<double, N, N>::NullaryExpr([this] { return Uniform(-1, 1); }))
            .householderQ();
    Eigen::Matrix<double, N, 1> inv_sigma;
    for (int i = 0; i < N; ++i) inv_sigma[i] = 1.0 / Uniform(sigma_lo, sigma_hi);
    return inv_sigma.asDiagonal() * Q.transpose();
  }

  // Velocity (world, mostly along the heading at up to 20 m/s), gyro bias of a few mdeg/s
  // and accelerometer bias of up to 0.2 m/s^2: a speed-bias block.
  Vector9d SpeedBias(const Eigen::Matrix3d& R_world_imu) {
    Vector9d x;
    x << R_world_imu * Eigen::Vector3d(Uniform(0, 20), Uniform(-0.5, 0.5), Uniform(-0.3, 0.3)),
        Vector<3>(0.005), Vector<3>(0.2);
    return x;
  }

  // The estimator's typical error in a speed-bias block.
  Vector9d SpeedBiasError() {
    Vector9d d;
    d << Vector<3>(0.2), Vector<3>(0.002), Vector<3>(0.05);
    return d;
  }

 private:
  std::mt19937_64 rng_;
};

// A factor with the parameter blocks to evaluate it at and each block's manifold.
struct FactorAtState {
  std::unique_ptr<ceres::CostFunction> factor;
  std::vector<std::vector<double>> blocks;
  std::vector<const ceres::Manifold*> manifolds;

  std::vector<double*> BlockPointers() {
    std::vector<double*> out;
    for (std::vector<double>& b : blocks) out.push_back(b.data());
    return out;
  }
};

const ceres::Manifold* Pose() {
  static const PoseManifold manifold;
  return &manifold;
}
constexpr const ceres::Manifold* kEuclidean = nullptr;

std::vector<double> PoseBlock(const Eigen::Isometry3d& T) {
  std::vector<double> x(kPoseSize);
  PoseToArray(T, x.data());
  return x;
}

template <int N>
std::vector<double> VectorBlock(const Eigen::Matrix<double, N, 1>& v) {
  return std::vector<double>(v.data(), v.data() + N);
}

// A point of a LiDAR scan in the body frame: 2-60 m away, within the VLP-16's +-15 deg.
Eigen::Vector3d ScanPoint(RandomStates* s) {
  const double azimuth = s->Uniform(-M_PI, M_PI), elevation = s->Uniform(-0.26, 0.26);
  return s->Uniform(2, 60) * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                             std::cos(elevation) * std::sin(azimuth),
                                             std::sin(elevation));
}

// Four seconds of a drive with knots at 50 ms: speeding up or slowing down, weaving with a
// yaw rate of up to 0.4 rad/s, rolling and pitching a little. The position follows the
// heading (integrated in 1 ms steps), as a car's does.
Se3Spline RandomDrive(RandomStates* s) {
  const double knot_dt = 0.05, v0 = s->Uniform(2, 12), accel = s->Uniform(-0.5, 0.5);
  const double yaw_amplitude = s->Uniform(0, 0.8), yaw_freq = s->Uniform(0.3, 1.0);
  const double tilt_amplitude = s->Uniform(0, 0.04), tilt_freq = s->Uniform(0.5, 2.0);
  const Eigen::Isometry3d T0 = s->VehiclePose();
  Se3Spline spline(0.0, knot_dt);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double t = 0;
  for (int k = 0; k <= 100; ++k) {
    for (; t < k * knot_dt - 1e-12; t += 1e-3) {
      const double yaw = yaw_amplitude * std::sin(yaw_freq * t);
      p += 1e-3 * (v0 + accel * t) * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.01);
    }
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = p;
    T.linear() =
        (Eigen::AngleAxisd(yaw_amplitude * std::sin(yaw_freq * t), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(tilt_amplitude * std::sin(tilt_freq * t), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(tilt_amplitude * std::cos(1.3 * tilt_freq * t),
                           Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    spline.Push(T0 * T);
  }
  return spline;
}

// Two states of a drive preintegrated over 0.1-1 s (a revolution to a keyframe gap), about
// biases a little off the truth, and the two states as an estimate off the truth: every
// residual term and the first-order bias correction are non-zero.
struct ImuInterval {
  PreintegratedImu preintegrated;
  std::vector<double> pose_i, sb_i, pose_j, sb_j;
};

ImuInterval RandomImuInterval(RandomStates* s, const Eigen::Vector3d& g_world) {
  const Se3Spline drive = RandomDrive(s);
  const double t_i = s->Uniform(1.0, 2.5), t_j = t_i + s->Uniform(0.1, 1.0);
  const Eigen::Vector3d bg = s->Vector<3>(0.005), ba = s->Vector<3>(0.2);
  const std::vector<ImuSample> samples =
      test::SynthesizeImu(drive, t_i - 0.05, t_j + 0.05, g_world, bg, ba);
  ImuNoiseConfig noise;
  ImuInterval out{PreintegrateBetween(samples, t_i, t_j, noise, bg + s->Vector<3>(0.002),
                                      ba + s->Vector<3>(0.05)),
                  {},
                  {},
                  {},
                  {}};
  std::vector<double>* poses[2] = {&out.pose_i, &out.pose_j};
  std::vector<double>* speed_biases[2] = {&out.sb_i, &out.sb_j};
  const double times[2] = {t_i, t_j};
  for (int k = 0; k < 2; ++k) {
    const Se3Spline::Kinematics kin = drive.Evaluate(times[k]);
    *poses[k] = PoseBlock(s->Perturb(kin.T_world_body, 0.2, 0.02));
    Vector9d sb;
    sb << kin.v_world, bg, ba;
    *speed_biases[k] = VectorBlock<9>(sb + s->SpeedBiasError());
  }
  return out;
}

struct FactorCase {
  std::string name;  // the cost function's class name
  std::function<FactorAtState(RandomStates*)> make;
};

// Names the case in gtest's messages, in place of the struct's bytes.
void PrintTo(const FactorCase& c, std::ostream* os) { *os << c.name; }

std::vector<FactorCase> FactorCases() {
  return {
      {"GpsPositionFactor",
       [](RandomStates* s) {
         const Eigen::Isometry3d T = s->VehiclePose();
         const Eigen::Vector3d lever(s->Uniform(-0.5, 0.5), s->Uniform(-0.5, 0.5),
                                     s->Uniform(0.8, 2.0));
         // A low-cost receiver's fix: metres off, sigmas of 0.5-5 m.
         const Eigen::Vector3d z = T * lever + s->Vector<3>(3.0);
         return FactorAtState{
             std::make_unique<GpsPositionFactor>(z, lever, s->SqrtInformation<3>(0.5, 5)),
             {PoseBlock(T)},
             {Pose()}};
       }},
      {"GpsDisplacementFactor",
       [](RandomStates* s) {
         const Eigen::Isometry3d T_a = s->VehiclePose(), T_b = T_a * s->Motion();
         const Eigen::Vector3d lever_a(s->Uniform(-0.5, 0.5), s->Uniform(-0.5, 0.5),
                                       s->Uniform(0.8, 2.0));
         const Eigen::Vector3d lever_b = lever_a + s->Vector<3>(0.05);
         // Doppler: the displacement to about a decimetre.
         const Eigen::Vector2d d = (T_b * lever_b - T_a * lever_a).head<2>() + s->Vector<2>(0.2);
         return FactorAtState{
             std::make_unique<GpsDisplacementFactor>(d, lever_a, lever_b,
                                                     s->SqrtInformation<2>(0.05, 0.3)),
             {PoseBlock(s->Perturb(T_a, 0.3, 0.01)), PoseBlock(s->Perturb(T_b, 0.3, 0.01))},
             {Pose(), Pose()}};
       }},
      {"ImuGravityFactor",
       [](RandomStates* s) {
         const Eigen::Vector2d tilt = s->Vector<2>(0.02);  // ~1 deg: an accel bias of 0.2 m/s^2
         ImuInterval imu =
             RandomImuInterval(s, GravityFromTilt(tilt.data(), ImuNoiseConfig().gravity_mps2));
         return FactorAtState{std::make_unique<ImuGravityFactor>(imu.preintegrated),
                              {imu.pose_i, imu.sb_i, imu.pose_j, imu.sb_j,
                               VectorBlock<2>(tilt + s->Vector<2>(0.005))},
                              {Pose(), kEuclidean, Pose(), kEuclidean, kEuclidean}};
       }},
      {"ImuPreintegrationFactor",
       [](RandomStates* s) {
         ImuInterval imu = RandomImuInterval(s, ImuNoiseConfig().GravityWorld());
         return FactorAtState{std::make_unique<ImuPreintegrationFactor>(imu.preintegrated),
                              {imu.pose_i, imu.sb_i, imu.pose_j, imu.sb_j},
                              {Pose(), kEuclidean, Pose(), kEuclidean}};
       }},
      {"HorizontalVelocityFactor",
       [](RandomStates* s) {
         const Eigen::Isometry3d T = s->VehiclePose();
         const Vector9d sb = s->SpeedBias(T.rotation());
         const Eigen::Vector2d measured = sb.head<2>() + s->Vector<2>(0.3);
         return FactorAtState{
             std::make_unique<HorizontalVelocityFactor>(measured, s->Uniform(0.03, 0.3)),
             {VectorBlock<9>(sb)},
             {kEuclidean}};
       }},
      {"LateralVelocityFactor",
       [](RandomStates* s) {
         // The rear axle behind and below the IMU, the gyro reading of a weaving drive.
         const Eigen::Vector3d axle(s->Uniform(-2, -0.5), s->Uniform(-0.1, 0.1),
                                    s->Uniform(-1.2, -0.3));
         const Eigen::Vector3d gyro(s->Uniform(-0.05, 0.05), s->Uniform(-0.05, 0.05),
                                    s->Uniform(-0.5, 0.5));
         const Eigen::Isometry3d T = s->VehiclePose();
         return FactorAtState{
             std::make_unique<LateralVelocityFactor>(axle, gyro, s->Uniform(0.01, 0.1)),
             {PoseBlock(T), VectorBlock<9>(s->SpeedBias(T.rotation()))},
             {Pose(), kEuclidean}};
       }},
      {"LidarPointToLineFactor",
       [](RandomStates* s) {
         const Eigen::Isometry3d T = s->VehiclePose();
         // An edge of the map within 0.3 m of the point, its anchor anywhere along it; a
         // third of them upright (poles, building corners: the commonest edges), the rest of
         // any direction.
         const Eigen::Vector3d p_body = ScanPoint(s);
         const Eigen::Vector3d u =
             s->Uniform(0, 1) < 1.0 / 3 ? Eigen::Vector3d::UnitZ() : s->UnitVector();
         const Eigen::Vector3d a = T * p_body + s->Vector<3>(0.3) + s->Uniform(-2, 2) * u;
         return FactorAtState{std::make_unique<LidarPointToLineFactor>(
                                  p_body, a, s->Uniform(0.5, 2) * u, s->Uniform(10, 50)),
                              {PoseBlock(T)},
                              {Pose()}};
       }},
      {"LidarPointToPlaneFactor",
       [](RandomStates* s) {
         const Eigen::Isometry3d T = s->VehiclePose();
         const Eigen::Vector3d p_body = ScanPoint(s), n = s->UnitVector();
         // A plane of the map within 0.3 m of the point; the normal handed over unnormalised.
         const double offset = -n.dot(T * p_body) + s->Uniform(-0.3, 0.3);
         const double scale = s->Uniform(0.5, 2);
         return FactorAtState{std::make_unique<LidarPointToPlaneFactor>(
                                  p_body, scale * n, scale * offset, s->Uniform(10, 50)),
                              {PoseBlock(T)},
                              {Pose()}};
       }},
      {"MarginalPriorFactor",
       [](RandomStates* s) {
         LinearPrior prior;
         const Eigen::Isometry3d T_lin = s->VehiclePose();
         PoseToArray(T_lin, prior.pose_lin);
         const Vector9d sb_lin = s->SpeedBias(T_lin.rotation());
         Eigen::Map<Vector9d>{prior.speed_bias_lin} = sb_lin;
         const Eigen::Vector2d tilt_lin = s->Vector<2>(0.02);
         Eigen::Map<Eigen::Vector2d>{prior.tilt_lin} = tilt_lin;
         // What a Schur complement leaves: a dense, full-rank square root with sigmas from
         // 1e-3 (a bias) to 0.5 (a position), and a gradient.
         prior.J = s->SqrtInformation<kPriorSize>(1e-3, 0.5);
         prior.r0 = s->Vector<kPriorSize>(2.0);
         // The state has moved since: Jr^-1(dtheta) is not the identity.
         return FactorAtState{
             std::make_unique<MarginalPriorFactor>(prior),
             {PoseBlock(s->Perturb(T_lin, 0.3, 0.05)), VectorBlock<9>(sb_lin + s->SpeedBiasError()),
              VectorBlock<2>(tilt_lin + s->Vector<2>(0.005))},
             {Pose(), kEuclidean, kEuclidean}};
       }},
      {"PosePriorFactor",
       [](RandomStates* s) {
         // A registration result a few cm and a fraction of a degree off the state.
         const Eigen::Isometry3d T_measured = s->VehiclePose();
         Eigen::Matrix<double, 6, 6> info_sqrt = s->SqrtInformation<6>(0.005, 0.2);
         return FactorAtState{std::make_unique<PosePriorFactor>(T_measured, info_sqrt),
                              {PoseBlock(s->Perturb(T_measured, 0.1, 0.02))},
                              {Pose()}};
       }},
      {"RelativePoseFactor",
       [](RandomStates* s) {
         // The odometry's motion between two graph nodes, the nodes as the graph moved them.
         const Eigen::Isometry3d T_i = s->VehiclePose(), T_i_j = s->Motion();
         return FactorAtState{
             std::make_unique<RelativePoseFactor>(T_i_j, s->SqrtInformation<6>(0.005, 0.2)),
             {PoseBlock(s->Perturb(T_i, 0.5, 0.02)), PoseBlock(s->Perturb(T_i * T_i_j, 0.5, 0.02))},
             {Pose(), Pose()}};
       }},
      {"SpeedBiasPriorFactor",
       [](RandomStates* s) {
         const Vector9d mean = s->SpeedBias(s->VehiclePose().rotation());
         Vector9d sigma;
         sigma << Eigen::Vector3d::Constant(s->Uniform(0.05, 1)),
             Eigen::Vector3d::Constant(s->Uniform(1e-4, 1e-2)),
             Eigen::Vector3d::Constant(s->Uniform(1e-3, 0.1));
         return FactorAtState{std::make_unique<SpeedBiasPriorFactor>(mean, sigma),
                              {VectorBlock<9>(mean + s->SpeedBiasError())},
                              {kEuclidean}};
       }},
  };
}

class FactorJacobianTest : public ::testing::TestWithParam<FactorCase> {};

TEST_P(FactorJacobianTest, AnalyticJacobiansMatchCentralDifferences) {
  constexpr int kStates = 20;
  double worst = 0;
  for (int k = 0; k < kStates; ++k) {
    RandomStates states(1000 + k);  // fixed seeds: a failure reproduces exactly
    FactorAtState f = GetParam().make(&states);
    SCOPED_TRACE("state " + std::to_string(k));
    double worst_here = 0;
    test::ExpectJacobiansMatch(*f.factor, f.BlockPointers(), f.manifolds, &worst_here);
    worst = std::max(worst, worst_here);
  }
  // For the record (and the tolerance's comment): the largest error over the finite
  // difference's own error bound.
  std::printf("%s: worst relative error %.2e = %.1f x the finite-difference bound %.1e\n",
              GetParam().name.c_str(), worst, worst / test::kFiniteDifferenceError,
              test::kFiniteDifferenceError);
}

INSTANTIATE_TEST_SUITE_P(EveryFactor, FactorJacobianTest, ::testing::ValuesIn(FactorCases()),
                         [](const ::testing::TestParamInfo<FactorCase>& info) {
                           return info.param.name;
                         });

TEST(FactorJacobianCoverage, EveryCostFunctionInTheFactorsFolderIsChecked) {
  // A cost function added to estimator/factors/ without a case above fails here.
  std::set<std::string> checked;
  for (const FactorCase& c : FactorCases()) checked.insert(c.name);
  const std::regex cost_function(
      R"(class\s+(\w+)\s*(final\s*)?:\s*public\s+ceres::\w*CostFunction)");
  int found = 0;
  const std::filesystem::path folder =
      std::filesystem::path(GALIO_SOURCE_DIR) / "estimator" / "factors";
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".h") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string source = text.str();
    for (std::sregex_iterator it(source.begin(), source.end(), cost_function), end; it != end;
         ++it) {
      ++found;
      EXPECT_EQ(checked.count((*it)[1]), 1u)
          << (*it)[1] << " in " << entry.path().filename() << " has no Jacobian check";
    }
  }
  EXPECT_EQ(found, static_cast<int>(checked.size())) << "a case names no factor of the folder";
}

}  // namespace
}  // namespace galio
