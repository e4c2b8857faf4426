// PosePriorFactor: residual and analytic Jacobian against central differences through the
// pose manifold; SqrtInformation squares back to the information.
#include <gtest/gtest.h>

#include "estimator/factors/pose_manifold.h"
#include "estimator/factors/pose_prior_factor.h"
#include "estimator/geometry/so3.h"

namespace galio {
namespace {

TEST(PosePriorFactor, JacobianMatchesCentralDifferences) {
  Eigen::Isometry3d T_m = Eigen::Isometry3d::Identity();
  T_m.linear() = ExpSO3(Eigen::Vector3d(0.2, -0.1, 0.7));
  T_m.translation() << 3, -1, 0.5;
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Random();
  const Eigen::Matrix<double, 6, 6> info = A * A.transpose() + Eigen::Matrix<double, 6, 6>::Identity();
  const Eigen::Matrix<double, 6, 6> S = SqrtInformation(info);
  EXPECT_LT((S.transpose() * S - info).norm(), 1e-9 * info.norm());
  PosePriorFactor factor(T_m, S);

  Eigen::Isometry3d T = T_m;
  T.linear() = T_m.rotation() * ExpSO3(Eigen::Vector3d(0.3, 0.2, -0.4));
  T.translation() += Eigen::Vector3d(0.4, -0.2, 0.1);
  double x[7];
  PoseToArray(T, x);
  const double* params[] = {x};
  double r[6];
  double J[6 * 7];
  double* jacobians[] = {J};
  ASSERT_TRUE(factor.Evaluate(params, r, jacobians));
  const Eigen::Matrix<double, 6, 7, Eigen::RowMajor> J_ambient =
      Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>>(J);
  const Eigen::Matrix<double, 6, 6> J_tangent = J_ambient * PosePlusJacobian(x);

  PoseManifold manifold;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    double d[6] = {0, 0, 0, 0, 0, 0};
    double xp[7], xm[7], rp[6], rm[6];
    d[k] = h;
    manifold.Plus(x, d, xp);
    d[k] = -h;
    manifold.Plus(x, d, xm);
    const double* pp[] = {xp};
    const double* pm[] = {xm};
    factor.Evaluate(pp, rp, nullptr);
    factor.Evaluate(pm, rm, nullptr);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(J_tangent(i, k), (rp[i] - rm[i]) / (2 * h), 1e-5 * (1 + std::abs(J_tangent(i, k))))
          << i << "," << k;
    }
  }
}

TEST(PosePriorFactor, ZeroAtTheMeasurement) {
  Eigen::Isometry3d T_m = Eigen::Isometry3d::Identity();
  T_m.translation() << 1, 2, 3;
  PosePriorFactor factor(T_m, Eigen::Matrix<double, 6, 6>::Identity());
  double x[7];
  PoseToArray(T_m, x);
  const double* params[] = {x};
  double r[6];
  ASSERT_TRUE(factor.Evaluate(params, r, nullptr));
  for (double v : r) EXPECT_NEAR(v, 0.0, 1e-12);
}

TEST(SqrtInformation, DegenerateDirectionsGetNoWeight) {
  Eigen::Matrix<double, 6, 6> info = Eigen::Matrix<double, 6, 6>::Identity() * 100.0;
  info(0, 0) = 0.0;  // nothing known along x
  const Eigen::Matrix<double, 6, 6> S = SqrtInformation(info);
  Eigen::Matrix<double, 6, 1> along_x = Eigen::Matrix<double, 6, 1>::Zero();
  along_x[0] = 1.0;
  EXPECT_NEAR((S * along_x).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace galio
