#include "estimator/registration/neighbor_fit.h"

#include <algorithm>
#include <cmath>

namespace galio {
namespace {

// Covariance (divided by n) about the centroid.
Eigen::Matrix3d Covariance(const Eigen::Vector3d* points, int n, Eigen::Vector3d* centroid) {
  centroid->setZero();
  for (int i = 0; i < n; ++i) *centroid += points[i];
  *centroid /= n;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = points[i] - *centroid;
    C.noalias() += d * d.transpose();
  }
  return C / n;
}

// The two eigenvalues of symmetric C other than `known`, ascending.
void OtherEigenvalues(const Eigen::Matrix3d& C, double known, double* lo, double* hi) {
  const double sigma2 = C(0, 0) * C(1, 1) - C(0, 1) * C(0, 1) + C(0, 0) * C(2, 2) -
                        C(0, 2) * C(0, 2) + C(1, 1) * C(2, 2) - C(1, 2) * C(1, 2);
  const double sum = C.trace() - known;
  const double product = sigma2 - known * sum;
  const double disc = std::sqrt(std::max(sum * sum - 4.0 * product, 0.0));
  *lo = 0.5 * (sum - disc);
  *hi = 0.5 * (sum + disc);
}

// Power iteration from the largest column of M, three products. False if M is zero.
bool DominantDirection(const Eigen::Matrix3d& M, Eigen::Vector3d* v) {
  Eigen::Index col;
  M.colwise().squaredNorm().maxCoeff(&col);
  Eigen::Vector3d x = M.col(col);
  for (int i = 0; i < 2; ++i) {
    const double norm = x.norm();
    if (!(norm > 0)) return false;
    x = M * (x / norm);
  }
  const double norm = x.norm();
  if (!(norm > 0) || !std::isfinite(norm)) return false;
  *v = x / norm;
  return true;
}

}  // namespace

NeighborFit FitPlane(const Eigen::Vector3d* points, int n) {
  NeighborFit fit;
  const Eigen::Matrix3d C = Covariance(points, n, &fit.centroid);
  // Adjugate of symmetric C (its cofactor matrix).
  Eigen::Matrix3d A;
  A(0, 0) = C(1, 1) * C(2, 2) - C(1, 2) * C(1, 2);
  A(1, 1) = C(0, 0) * C(2, 2) - C(0, 2) * C(0, 2);
  A(2, 2) = C(0, 0) * C(1, 1) - C(0, 1) * C(0, 1);
  A(0, 1) = A(1, 0) = C(0, 2) * C(1, 2) - C(0, 1) * C(2, 2);
  A(0, 2) = A(2, 0) = C(0, 1) * C(1, 2) - C(0, 2) * C(1, 1);
  A(1, 2) = A(2, 1) = C(0, 1) * C(0, 2) - C(0, 0) * C(1, 2);
  if (!DominantDirection(A, &fit.direction)) return fit;
  const double lambda0 = std::max(fit.direction.dot(C * fit.direction), 0.0);
  double lo, hi;
  OtherEigenvalues(C, lambda0, &lo, &hi);
  fit.eigenvalues << lambda0, lo, hi;
  fit.valid = true;
  return fit;
}

NeighborFit FitLine(const Eigen::Vector3d* points, int n) {
  NeighborFit fit;
  const Eigen::Matrix3d C = Covariance(points, n, &fit.centroid);
  if (!DominantDirection(C * C, &fit.direction)) return fit;
  const double lambda2 = fit.direction.dot(C * fit.direction);
  double lo, hi;
  OtherEigenvalues(C, lambda2, &lo, &hi);
  fit.eigenvalues << std::max(lo, 0.0), hi, lambda2;
  fit.valid = true;
  return fit;
}

}  // namespace galio
