#include "estimator/window/marginalization.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "estimator/factors/pose_manifold.h"

namespace galio {
namespace {

// Eigenvalues below this (absolute, and relative to the largest) count as zero: the
// directions nothing observes (position and yaw before the GPS) must stay without information
// rather than become huge numbers from round-off.
constexpr double kAbsoluteEigenFloor = 1e-10;
constexpr double kRelativeEigenFloor = 1e-14;

template <class Values>
double EigenFloor(const Values& eigenvalues) {
  return std::max(kAbsoluteEigenFloor, kRelativeEigenFloor * eigenvalues.maxCoeff());
}

template <int N>
Eigen::Matrix<double, N, N> PseudoInverse(const Eigen::Matrix<double, N, N>& A) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(0.5 * (A + A.transpose()));
  const double floor = EigenFloor(eig.eigenvalues());
  Eigen::Matrix<double, N, 1> inv = Eigen::Matrix<double, N, 1>::Zero();
  for (int i = 0; i < N; ++i) {
    if (eig.eigenvalues()[i] > floor) inv[i] = 1.0 / eig.eigenvalues()[i];
  }
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

// Where a block's tangent starts in [dropped state | kept state | tilt].
int Offset(Marginalizer::Slot s) {
  switch (s) {
    case Marginalizer::Slot::kDropPose:
      return 0;
    case Marginalizer::Slot::kDropSpeedBias:
      return 6;
    case Marginalizer::Slot::kKeepPose:
      return kStateTangentSize;
    case Marginalizer::Slot::kKeepSpeedBias:
      return kStateTangentSize + 6;
    case Marginalizer::Slot::kTilt:
      return 2 * kStateTangentSize;
  }
  return 0;
}

bool IsPose(Marginalizer::Slot s) {
  return s == Marginalizer::Slot::kDropPose || s == Marginalizer::Slot::kKeepPose;
}

}  // namespace

bool Marginalizer::Add(const ceres::CostFunction& f, const ceres::LossFunction* loss,
                       const std::vector<Block>& blocks) {
  const int m = f.num_residuals();
  const std::vector<int32_t>& sizes = f.parameter_block_sizes();
  std::vector<const double*> params;
  std::vector<std::vector<double>> storage;
  std::vector<double*> jacobians;
  for (size_t i = 0; i < blocks.size(); ++i) {
    params.push_back(blocks[i].values);
    storage.emplace_back(static_cast<size_t>(m) * sizes[i]);
  }
  for (auto& s : storage) jacobians.push_back(s.data());
  Eigen::VectorXd r(m);
  if (!f.Evaluate(params.data(), r.data(), jacobians.data())) return false;

  // Tangent Jacobian of the whole factor on the joint tangent.
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, kN);
  for (size_t i = 0; i < blocks.size(); ++i) {
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
        J_ambient(storage[i].data(), m, sizes[i]);
    const int offset = Offset(blocks[i].slot);
    if (IsPose(blocks[i].slot)) {
      J.middleCols<6>(offset) = J_ambient * PosePlusJacobian(blocks[i].values);
    } else {
      J.middleCols(offset, sizes[i]) = J_ambient;
    }
  }
  if (loss) {
    // The robust loss at this residual as a weight (the first-order part of Ceres' corrector).
    double rho[3];
    loss->Evaluate(r.squaredNorm(), rho);
    const double w = std::sqrt(std::max(rho[1], 0.0));
    r *= w;
    J *= w;
  }
  H_.noalias() += J.transpose() * J;
  b_.noalias() += J.transpose() * r;
  return true;
}

LinearPrior Marginalizer::Marginalize(const double* pose_keep, const double* speed_bias_keep,
                                      const double* tilt) const {
  constexpr int m = kStateTangentSize, k = kPriorSize;
  const Eigen::Matrix<double, m, m> H_mm = H_.topLeftCorner<m, m>();
  const Eigen::Matrix<double, m, k> H_mk = H_.topRightCorner<m, k>();
  const MatrixPd H_kk = H_.bottomRightCorner<k, k>();
  const Eigen::Matrix<double, m, m> H_mm_inv = PseudoInverse<m>(H_mm);
  const MatrixPd H_prior = H_kk - H_mk.transpose() * H_mm_inv * H_mk;
  const VectorPd b_prior = b_.tail<k>() - H_mk.transpose() * H_mm_inv * b_.head<m>();

  // J^T J = H_prior and J^T r0 = b_prior, from the eigen-decomposition of H_prior.
  const Eigen::SelfAdjointEigenSolver<MatrixPd> eig(0.5 * (H_prior + H_prior.transpose()));
  const double floor = EigenFloor(eig.eigenvalues());
  VectorPd sqrt_values = VectorPd::Zero(), inv_sqrt_values = VectorPd::Zero();
  for (int i = 0; i < k; ++i) {
    const double s = eig.eigenvalues()[i];
    if (s > floor) {
      sqrt_values[i] = std::sqrt(s);
      inv_sqrt_values[i] = 1.0 / std::sqrt(s);
    }
  }
  LinearPrior prior;
  std::copy(pose_keep, pose_keep + 7, prior.pose_lin);
  std::copy(speed_bias_keep, speed_bias_keep + 9, prior.speed_bias_lin);
  std::copy(tilt, tilt + 2, prior.tilt_lin);
  prior.J = sqrt_values.asDiagonal() * eig.eigenvectors().transpose();
  prior.r0 = inv_sqrt_values.asDiagonal() * eig.eigenvectors().transpose() * b_prior;
  return prior;
}

}  // namespace galio
