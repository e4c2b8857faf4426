// The marginal prior, the IMU factor with an estimated gravity tilt and the rear-axle lateral
// velocity constraint: every analytic Jacobian block against central differences (pose blocks
// through PoseManifold, in the tangent), and one sanity check of each residual's meaning.
#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "estimator/factors/imu_gravity_factor.h"
#include "estimator/factors/imu_preintegration_factor.h"
#include "estimator/factors/lateral_velocity_factor.h"
#include "estimator/factors/marginal_prior_factor.h"
#include "estimator/factors/pose_manifold.h"
#include "estimator/geometry/so3.h"
#include "estimator/imu/imu_preintegration.h"
#include "estimator/spline/se3_spline.h"
#include "tests/spline_imu.h"

namespace galio {
namespace {

using RowMajorXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vector9d = Eigen::Matrix<double, 9, 1>;

// Central differences: truncation O(h^2) and rounding O(eps / h) both stay near 1e-10 relative.
constexpr double kStep = 1e-6;
constexpr double kRelTol = 1e-5;

// Fixed seeds: a failure reproduces exactly.
template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> RandomMatrix(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<double, Rows, Cols> m;
  for (int i = 0; i < Rows; ++i) {
    for (int j = 0; j < Cols; ++j) m(i, j) = u(rng);
  }
  return m;
}

Eigen::Isometry3d RandomPose(std::mt19937& rng) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = ExpSO3(2.0 * RandomMatrix<3, 1>(rng));  // well away from the identity
  T.translation() = 10.0 * RandomMatrix<3, 1>(rng);
  return T;
}

Eigen::VectorXd EvaluateResidual(const ceres::CostFunction& f, std::vector<double*> params) {
  Eigen::VectorXd r(f.num_residuals());
  EXPECT_TRUE(f.Evaluate(params.data(), r.data(), nullptr));
  return r;
}

// Compares every block's analytic Jacobian with central differences. A block of size 7 is a
// pose: Ceres sees J_ambient * PlusJacobian, so that product is what must equal the difference
// quotient of steps taken through PoseManifold::Plus. Other blocks are plain vectors.
void ExpectJacobiansMatchCentralDifferences(const ceres::CostFunction& f,
                                            std::vector<double*> params) {
  const int m = f.num_residuals();
  const std::vector<int32_t>& sizes = f.parameter_block_sizes();
  ASSERT_EQ(sizes.size(), params.size());
  std::vector<std::vector<double>> storage(params.size());
  std::vector<double*> jacobians(params.size());
  for (size_t b = 0; b < params.size(); ++b) {
    storage[b].assign(static_cast<size_t>(m * sizes[b]), 0.0);
    jacobians[b] = storage[b].data();
  }
  Eigen::VectorXd r(m);
  ASSERT_TRUE(f.Evaluate(params.data(), r.data(), jacobians.data()));

  const PoseManifold manifold;
  for (size_t b = 0; b < params.size(); ++b) {
    const bool is_pose = sizes[b] == kPoseSize;
    const Eigen::MatrixXd J_ambient = Eigen::Map<const RowMajorXd>(jacobians[b], m, sizes[b]);
    const Eigen::MatrixXd J_analytic =
        is_pose ? Eigen::MatrixXd(J_ambient * PosePlusJacobian(params[b])) : J_ambient;
    const int tangent = is_pose ? kPoseTangentSize : sizes[b];
    const std::vector<double> x0(params[b], params[b] + sizes[b]);
    for (int k = 0; k < tangent; ++k) {
      Eigen::VectorXd r_side[2];
      for (int side = 0; side < 2; ++side) {
        Eigen::VectorXd delta = Eigen::VectorXd::Zero(tangent);
        delta[k] = side == 0 ? kStep : -kStep;
        if (is_pose) {
          manifold.Plus(x0.data(), delta.data(), params[b]);
        } else {
          for (int i = 0; i < sizes[b]; ++i) params[b][i] = x0[i] + delta[i];
        }
        r_side[side] = EvaluateResidual(f, params);
      }
      std::copy(x0.begin(), x0.end(), params[b]);
      const Eigen::VectorXd numeric = (r_side[0] - r_side[1]) / (2 * kStep);
      for (int i = 0; i < m; ++i) {
        EXPECT_NEAR(J_analytic(i, k), numeric[i], kRelTol * (1 + std::abs(J_analytic(i, k))))
            << "block " << b << ", residual " << i << ", tangent " << k;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// MarginalPriorFactor

class MarginalPriorTest : public ::testing::Test {
 protected:
  MarginalPriorTest() : rng_(20240611) {
    PoseToArray(RandomPose(rng_), prior_.pose_lin);
    Vector9d sb_lin;
    sb_lin << 5.0 * RandomMatrix<3, 1>(rng_), 0.01 * RandomMatrix<3, 1>(rng_),
        0.1 * RandomMatrix<3, 1>(rng_);
    Eigen::Map<Vector9d>{prior_.speed_bias_lin} = sb_lin;
    prior_.tilt_lin[0] = 0.01;
    prior_.tilt_lin[1] = -0.02;
    // A random matrix shifted by a multiple of the identity keeps its eigenvalues off zero
    // (they spread over a disc of radius ~sqrt(17/3)), so the prior constrains every direction,
    // as a Schur complement over a fully observed state does.
    prior_.J = RandomMatrix<kPriorSize, kPriorSize>(rng_) + 4.0 * MatrixPd::Identity();
    prior_.r0 = RandomMatrix<kPriorSize, 1>(rng_);

    // The evaluation point: ~0.1 in every tangent direction from the linearisation point, so
    // Jr^-1(dtheta) differs visibly from the identity.
    const Eigen::Matrix<double, 6, 1> d = 0.1 * RandomMatrix<6, 1>(rng_);
    PoseManifold().Plus(prior_.pose_lin, d.data(), pose_);
    Eigen::Map<Vector9d>{speed_bias_} = sb_lin + 0.1 * RandomMatrix<9, 1>(rng_);
    tilt_[0] = prior_.tilt_lin[0] + 0.03;
    tilt_[1] = prior_.tilt_lin[1] - 0.04;
  }

  std::vector<double*> Params() { return {pose_, speed_bias_, tilt_}; }

  std::mt19937 rng_;
  LinearPrior prior_;
  double pose_[7], speed_bias_[9], tilt_[2];
};

TEST_F(MarginalPriorTest, PriorIsFullRank) {
  // Guards the premise of the other tests: a rank-deficient J would hide Jacobian columns.
  // The information's smallest eigenvalue is J's smallest singular value squared.
  const Eigen::SelfAdjointEigenSolver<MatrixPd> eig(prior_.Information());
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.01);
}

TEST_F(MarginalPriorTest, ResidualIsR0AtTheLinearisationPoint) {
  const MarginalPriorFactor factor(prior_);
  double pose[7], sb[9], tilt[2];
  std::copy(prior_.pose_lin, prior_.pose_lin + 7, pose);
  std::copy(prior_.speed_bias_lin, prior_.speed_bias_lin + 9, sb);
  std::copy(prior_.tilt_lin, prior_.tilt_lin + 2, tilt);
  const Eigen::VectorXd r = EvaluateResidual(factor, {pose, sb, tilt});
  EXPECT_LT((r - prior_.r0).norm(), 1e-12);
}

TEST_F(MarginalPriorTest, JacobiansMatchCentralDifferences) {
  const MarginalPriorFactor factor(prior_);
  ExpectJacobiansMatchCentralDifferences(factor, Params());
}

TEST_F(MarginalPriorTest, TransformKeepsTheResidualOfTheTransformedState) {
  // Moving the world by T moves the state with it: p -> R_T p + t_T, R -> R_T R, v -> R_T v,
  // tilt -> tilt + change; the biases are body quantities and stay. Against the moved
  // linearisation point the tangent becomes dp -> R_T dp, dv -> R_T dv, the body dtheta and the
  // tilt difference unchanged. The residual is linear in dp and dv, and Transform turns those
  // columns of J by R_T^T, so the residual must agree exactly (to rounding), not only to first
  // order.
  const MarginalPriorFactor factor(prior_);
  const Eigen::VectorXd r_before = EvaluateResidual(factor, Params());

  const Eigen::Isometry3d T = RandomPose(rng_);
  const Eigen::Vector2d tilt_change(0.015, -0.025);
  LinearPrior moved = prior_;
  moved.Transform(T, tilt_change);

  double pose[7], sb[9], tilt[2];
  PoseToArray(T * PoseFromArray(pose_), pose);
  std::copy(speed_bias_, speed_bias_ + 9, sb);
  Eigen::Map<Eigen::Vector3d>{sb} = T.linear() * Eigen::Map<const Eigen::Vector3d>(speed_bias_);
  tilt[0] = tilt_[0] + tilt_change.x();
  tilt[1] = tilt_[1] + tilt_change.y();
  const MarginalPriorFactor moved_factor(moved);
  const Eigen::VectorXd r_after = EvaluateResidual(moved_factor, {pose, sb, tilt});
  EXPECT_LT((r_after - r_before).norm(), 1e-9 * (1 + r_before.norm()))
      << "before " << r_before.transpose() << "\nafter  " << r_after.transpose();

  // A rotation leaves J^T J's spectrum alone: the prior is as informative as before.
  EXPECT_NEAR(moved.Information().trace(), prior_.Information().trace(),
              1e-9 * prior_.Information().trace());
}

// ---------------------------------------------------------------------------------------------
// ImuGravityFactor and GravityFromTilt

// A drive with a long curve, speeding up, pitching and rolling a little: every IMU axis sees a
// non-trivial rate and force.
Se3Spline MakeDrive() {
  Se3Spline s(0.0, 0.05);
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.05 * k;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() << 4 * t + 0.3 * t * t, 5 * std::sin(0.25 * t), 0.1 * std::sin(1.1 * t);
    T.linear() = (Eigen::AngleAxisd(0.25 * t + 0.3 * std::sin(0.5 * t), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.08 * std::sin(0.9 * t), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(0.12 * std::sin(1.5 * t), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    s.Push(T);
  }
  return s;
}

struct ImuBlocks {
  double pose_i[7], sb_i[9], pose_j[7], sb_j[9], tilt[2] = {0, 0};
  std::vector<double*> WithoutTilt() { return {pose_i, sb_i, pose_j, sb_j}; }
  std::vector<double*> WithTilt() { return {pose_i, sb_i, pose_j, sb_j, tilt}; }
};

class ImuGravityTest : public ::testing::Test {
 protected:
  ImuGravityTest() : drive_(MakeDrive()), bg_(0.003, -0.005, 0.002), ba_(0.06, -0.04, 0.1) {}

  // The true state at t as parameter blocks (the trajectory does not depend on gravity).
  void TruthBlocks(double t, double* pose, double* sb) const {
    const Se3Spline::Kinematics kin = drive_.Evaluate(t);
    NavState x;
    x.t = t;
    x.T_world_imu = kin.T_world_body;
    x.v_world = kin.v_world;
    x.gyro_bias = bg_;
    x.accel_bias = ba_;
    NavStateToBlocks(x, pose, sb);
  }

  // Preintegrated under gravity g_world, about biases a little off the truth so that the
  // first-order bias correction enters every Jacobian.
  PreintegratedImu Preintegrate(const Eigen::Vector3d& g_world, double t_i, double t_j) const {
    const std::vector<ImuSample> samples =
        test::SynthesizeImu(drive_, t_i - 0.1, t_j + 0.1, g_world, bg_, ba_);
    return PreintegrateBetween(samples, t_i, t_j, noise_, bg_ + Eigen::Vector3d(1e-3, -2e-3, 0),
                               ba_ + Eigen::Vector3d(0.01, 0, -0.02));
  }

  // A state pair off the truth in every block, so no residual term or Jacobian factor vanishes.
  ImuBlocks PerturbedBlocks(double t_i, double t_j) const {
    ImuBlocks blocks;
    TruthBlocks(t_i, blocks.pose_i, blocks.sb_i);
    TruthBlocks(t_j, blocks.pose_j, blocks.sb_j);
    const PoseManifold manifold;
    const double d_i[6] = {0.2, -0.1, 0.15, 0.04, -0.08, 0.1};
    const double d_j[6] = {-0.1, 0.25, -0.05, -0.06, 0.03, 0.2};
    double tmp[7];
    manifold.Plus(blocks.pose_i, d_i, tmp);
    std::copy(tmp, tmp + 7, blocks.pose_i);
    manifold.Plus(blocks.pose_j, d_j, tmp);
    std::copy(tmp, tmp + 7, blocks.pose_j);
    const double dsb_i[9] = {-0.2, 0.1, 0.3, 0.01, -0.015, 0.02, -0.08, 0.15, 0.05};
    const double dsb_j[9] = {0.1, 0.2, -0.1, -0.01, 0.005, 0.012, 0.05, -0.03, 0.09};
    for (int k = 0; k < 9; ++k) {
      blocks.sb_i[k] += dsb_i[k];
      blocks.sb_j[k] += dsb_j[k];
    }
    return blocks;
  }

  ImuNoiseConfig noise_;
  Se3Spline drive_;
  Eigen::Vector3d bg_, ba_;
  const double tilt_true_[2] = {0.012, -0.008};  // ~0.7 deg: an accel bias of ~0.1 m/s^2
};

TEST_F(ImuGravityTest, GravityFromTiltIsTheRotatedDownVector) {
  // Zero tilt is the config's gravity; any tilt keeps its magnitude, and a tilt about x turns
  // (0, 0, -g) towards +y (Exp([a, 0, 0]) e_z = (0, -sin a, cos a)).
  const double zero[2] = {0, 0};
  EXPECT_LT((GravityFromTilt(zero, 9.81) - Eigen::Vector3d(0, 0, -9.81)).norm(), 1e-15);
  const double tilt[2] = {0.3, -0.2};
  EXPECT_NEAR(GravityFromTilt(tilt, 9.81).norm(), 9.81, 1e-12);
  const double about_x[2] = {0.1, 0};
  const Eigen::Vector3d g = GravityFromTilt(about_x, 9.81);
  EXPECT_NEAR(g.y(), 9.81 * std::sin(0.1), 1e-12);
  EXPECT_NEAR(g.z(), -9.81 * std::cos(0.1), 1e-12);
}

TEST_F(ImuGravityTest, GravityFromTiltJacobianMatchesCentralDifferences) {
  // A small tilt (what the estimator sees) and a large one, where Jr(a) is far from I.
  for (const Eigen::Vector2d& a : {Eigen::Vector2d(0.02, -0.015), Eigen::Vector2d(0.4, -0.3)}) {
    Eigen::Matrix<double, 3, 2> J;
    GravityFromTilt(a.data(), noise_.gravity_mps2, &J);
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d plus = a, minus = a;
      plus[k] += kStep;
      minus[k] -= kStep;
      const Eigen::Vector3d numeric = (GravityFromTilt(plus.data(), noise_.gravity_mps2) -
                                       GravityFromTilt(minus.data(), noise_.gravity_mps2)) /
                                      (2 * kStep);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(J(i, k), numeric[i], kRelTol * (1 + std::abs(J(i, k))))
            << "tilt " << a.transpose() << ", row " << i << ", column " << k;
      }
    }
  }
}

TEST_F(ImuGravityTest, ZeroTiltReproducesThePreintegrationFactor) {
  // With tilt (0, 0) gravity is the config's, so the new factor must be the old one exactly,
  // residual and pose/speed-bias Jacobians alike.
  const PreintegratedImu pre = Preintegrate(noise_.GravityWorld(), 1.0, 1.3);
  const ImuPreintegrationFactor plain(pre);
  const ImuGravityFactor with_gravity(pre);
  ImuBlocks blocks = PerturbedBlocks(1.0, 1.3);

  std::vector<double*> p4 = blocks.WithoutTilt(), p5 = blocks.WithTilt();
  Eigen::Matrix<double, 15, 1> r_plain, r_gravity;
  double Jp[4][15 * 9], Jg[5][15 * 9];
  double* jac_plain[4] = {Jp[0], Jp[1], Jp[2], Jp[3]};
  double* jac_gravity[5] = {Jg[0], Jg[1], Jg[2], Jg[3], Jg[4]};
  ASSERT_TRUE(plain.Evaluate(p4.data(), r_plain.data(), jac_plain));
  ASSERT_TRUE(with_gravity.Evaluate(p5.data(), r_gravity.data(), jac_gravity));
  EXPECT_LT((r_gravity - r_plain).norm(), 1e-12 * (1 + r_plain.norm()));
  const int sizes[4] = {7, 9, 7, 9};
  for (int b = 0; b < 4; ++b) {
    const Eigen::Map<const RowMajorXd> A(jac_plain[b], 15, sizes[b]);
    const Eigen::Map<const RowMajorXd> B(jac_gravity[b], 15, sizes[b]);
    EXPECT_LT((A - B).norm(), 1e-12 * (1 + A.norm())) << "block " << b;
  }
}

TEST_F(ImuGravityTest, ResidualIsSmallOnlyWithTheTrueTilt) {
  // Readings synthesised under a tilted gravity: at the truth the factor is consistent with
  // them when given that tilt, and far from consistent (many sigma) when told gravity is
  // straight down: the tilt block carries the information the estimator needs.
  const PreintegratedImu pre =
      Preintegrate(GravityFromTilt(tilt_true_, noise_.gravity_mps2), 1.0, 1.3);
  const ImuGravityFactor factor(pre);
  ImuBlocks blocks;
  TruthBlocks(1.0, blocks.pose_i, blocks.sb_i);
  TruthBlocks(1.3, blocks.pose_j, blocks.sb_j);
  blocks.tilt[0] = tilt_true_[0];
  blocks.tilt[1] = tilt_true_[1];
  EXPECT_LT(EvaluateResidual(factor, blocks.WithTilt()).norm(), 0.1);
  blocks.tilt[0] = blocks.tilt[1] = 0;
  EXPECT_GT(EvaluateResidual(factor, blocks.WithTilt()).norm(), 10.0);
}

TEST_F(ImuGravityTest, JacobiansMatchCentralDifferencesAtANonzeroTilt) {
  const PreintegratedImu pre = Preintegrate(noise_.GravityWorld(), 1.0, 1.3);
  const ImuGravityFactor factor(pre);
  ImuBlocks blocks = PerturbedBlocks(1.0, 1.3);
  blocks.tilt[0] = 0.02;
  blocks.tilt[1] = -0.015;
  ExpectJacobiansMatchCentralDifferences(factor, blocks.WithTilt());
}

// ---------------------------------------------------------------------------------------------
// LateralVelocityFactor

// The simulator vehicle's rear axle centre seen from the IMU: behind it and below it.
const Eigen::Vector3d kAxleInImu(-1.35, 0.0, -1.02);
constexpr double kSigma = 0.05;  // [m/s]

TEST(LateralVelocityTest, JacobiansMatchCentralDifferences) {
  std::mt19937 rng(77);
  const Eigen::Vector3d gyro = 0.5 * RandomMatrix<3, 1>(rng);
  const LateralVelocityFactor factor(kAxleInImu, gyro, kSigma);
  double pose[7], sb[9];
  PoseToArray(RandomPose(rng), pose);
  Vector9d x;
  x << 8.0 * RandomMatrix<3, 1>(rng), 0.02 * RandomMatrix<3, 1>(rng), 0.2 * RandomMatrix<3, 1>(rng);
  Eigen::Map<Vector9d>{sb} = x;
  ExpectJacobiansMatchCentralDifferences(factor, {pose, sb});
}

// A vehicle yawing at w about its body z with the rear axle centre rolling straight ahead at u.
// The IMU sits at -l from the axle, so its body velocity is u e_x + w e_z x (-l)
//   = (u + w l_y, -w l_x, 0) = (u, 1.35 w, 0):
// ahead of the axle, it swings to the outside of the turn.
struct Turn {
  double u = 8.0;  // [m/s]
  double w = 0.4;  // [rad/s], a left turn
  Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();  // heading plus a little body roll
  Eigen::Vector3d bg{0.002, -0.001, 0.003};     // the reading is the rate plus this bias
  // The IMU's world velocity, with the axle also sliding sideways and moving vertically.
  Eigen::Vector3d ImuVelocityWorld(double lateral_slip, double vertical) const {
    return R * Eigen::Vector3d(u, -w * kAxleInImu.x() + lateral_slip, vertical);
  }
  Eigen::Vector3d Gyro() const { return Eigen::Vector3d(0, 0, w) + bg; }
  void Blocks(const Eigen::Vector3d& v_world, double* pose, double* sb) const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() << 120.0, -40.0, 3.0;
    PoseToArray(T, pose);
    Vector9d x;
    x << v_world, bg, 0.05, -0.02, 0.1;
    Eigen::Map<Vector9d>{sb} = x;
  }
};

TEST(LateralVelocityTest, TurningAboutTheRearAxleGivesZeroResidual) {
  const Turn turn;
  double pose[7], sb[9];
  turn.Blocks(turn.ImuVelocityWorld(0.0, 0.0), pose, sb);
  const LateralVelocityFactor factor(kAxleInImu, turn.Gyro(), kSigma);
  EXPECT_NEAR(EvaluateResidual(factor, {pose, sb})[0], 0.0, 1e-12);

  // The lever arm is what makes it zero: at the IMU itself the same motion slides sideways by
  // 1.35 w, which the constraint would wrongly penalise.
  const LateralVelocityFactor at_imu(Eigen::Vector3d::Zero(), turn.Gyro(), kSigma);
  EXPECT_NEAR(EvaluateResidual(at_imu, {pose, sb})[0], -turn.w * kAxleInImu.x() / kSigma, 1e-9);
}

TEST(LateralVelocityTest, SlidingSidewaysGivesLateralSpeedOverSigma) {
  // The axle sliding at 0.03 m/s to the left whitens to 0.03 / sigma; a vertical speed
  // (suspension travel) is not lateral and leaves the residual alone.
  const Turn turn;
  const LateralVelocityFactor factor(kAxleInImu, turn.Gyro(), kSigma);
  double pose[7], sb[9];
  turn.Blocks(turn.ImuVelocityWorld(0.03, 0.0), pose, sb);
  EXPECT_NEAR(EvaluateResidual(factor, {pose, sb})[0], 0.03 / kSigma, 1e-9);
  turn.Blocks(turn.ImuVelocityWorld(0.03, 0.2), pose, sb);
  EXPECT_NEAR(EvaluateResidual(factor, {pose, sb})[0], 0.03 / kSigma, 1e-9);
}

}  // namespace
}  // namespace galio
