// The marginal prior: its residual at the linearisation point, and the world-frame change
// (LinearPrior::Transform) that keeps the residual of the moved state. Its Jacobians are
// checked with every factor's in factor_jacobians_test.
#include "estimator/factors/marginal_prior_factor.h"

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <random>
#include <vector>

#include "estimator/factors/pose_manifold.h"
#include "estimator/geometry/so3.h"

namespace galio {
namespace {

using Vector9d = Eigen::Matrix<double, 9, 1>;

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

    // The evaluation point: ~0.1 in every tangent direction from the linearisation point.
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
  // Guards the premise of the Transform test: columns of J in a null space would hide a
  // wrongly turned tangent direction. The smallest eigenvalue is J's smallest singular value
  // squared.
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

}  // namespace
TEST_F(MarginalPriorTest, TiltNoiseAddsItsVarianceToTheTiltAndKeepsTheMinimum) {
  // A random walk of gravity's tilt between two states: the covariance of the tilt grows by q
  // on each axis and nothing else changes; the prior's most likely state stays where it was.
  const double q = 2.5e-5;  // (0.29 deg)^2
  LinearPrior noisy = prior_;
  noisy.AddTiltNoise(q);
  const MatrixPd P_before = prior_.Information().inverse();
  const MatrixPd P_after = noisy.Information().inverse();
  MatrixPd expected = P_before;
  expected.bottomRightCorner<2, 2>() += q * Eigen::Matrix2d::Identity();
  EXPECT_LT((P_after - expected).cwiseAbs().maxCoeff(), 1e-9 * P_before.cwiseAbs().maxCoeff());
  const VectorPd min_before = prior_.J.colPivHouseholderQr().solve(-prior_.r0);
  const VectorPd min_after = noisy.J.colPivHouseholderQr().solve(-noisy.r0);
  EXPECT_LT((min_after - min_before).norm(), 1e-9);
}

TEST_F(MarginalPriorTest, TiltNoiseOnARankDeficientPriorKeepsItsNullSpace) {
  // Marginal priors often say nothing in some directions (a dark road's position along it):
  // those stay free, and the tilt still loosens.
  LinearPrior deficient = prior_;
  deficient.J.col(0).setZero();  // nothing about dp_x
  deficient.AddTiltNoise(1e-4);
  EXPECT_LT(deficient.J.col(0).norm(), 1e-9);
  const MatrixPd L = deficient.Information();
  const double tilt_information_before = prior_.Information().bottomRightCorner<2, 2>().trace();
  const double tilt_information_after = L.bottomRightCorner<2, 2>().trace();
  EXPECT_LT(tilt_information_after, tilt_information_before);
  EXPECT_TRUE(deficient.r0.allFinite());
}

}  // namespace galio
