// Plane and line fits to a handful of neighbours (the k = 5 of LOAM's data association), as the
// centroid and the covariance's eigen-structure, without a general eigensolver.
//
// A general 3x3 eigensolver spends most of its time in trigonometry. A fit only needs one
// eigenvector, which power iteration finds in a few matrix products when its eigenvalue is well
// separated, and exactly then is the fit accepted:
//  - plane normal: the adjugate adj(C) = sum_i (prod_{j != i} lambda_j) v_i v_i^T has v_0 (the
//    smallest eigenvalue's vector) as its dominant direction, with the others suppressed by
//    lambda_0 / lambda_1 per application; three applications leave (lambda_0/lambda_1)^3;
//  - line direction: C^2, applied three times, leaves (lambda_1/lambda_2)^6.
// The chosen eigenvalue is the Rayleigh quotient, the other two the roots of the quadratic left
// from the characteristic polynomial (trace and sum of principal 2x2 minors).
#pragma once

#include <Eigen/Core>

namespace galio {

struct NeighborFit {
  bool valid = false;           // false for coincident points (no direction defined)
  Eigen::Vector3d centroid;     // [m]
  Eigen::Vector3d eigenvalues;  // of the covariance, ascending [m^2]
  Eigen::Vector3d direction;    // unit: plane normal or line direction
};

// The direction is the eigenvector of the smallest eigenvalue; accurate once
// eigenvalues[1] >> eigenvalues[0].
NeighborFit FitPlane(const Eigen::Vector3d* points, int n);
// The direction is the eigenvector of the largest eigenvalue; accurate once
// eigenvalues[2] >> eigenvalues[1].
NeighborFit FitLine(const Eigen::Vector3d* points, int n);

}  // namespace galio
