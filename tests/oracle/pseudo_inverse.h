// The reference pseudo-inverse of the allocation tests: Moore–Penrose by a full singular value
// decomposition (Eigen's JacobiSVD), an algorithm other than the controller's complete orthogonal
// decomposition (remora/control/allocation.h). Dynamic-size and compiled once here, for any
// 6 × n input matrix. Eigen only.
#pragma once

#include <Eigen/Core>

namespace remora::oracle {

/// V Σ⁺ Uᵀ from the full SVD of S, singular values below 1e-12 of the largest taken as zero.
Eigen::MatrixXd svd_pseudo_inverse(const Eigen::MatrixXd& S);

/// The singular values of S, largest first.
Eigen::VectorXd singular_values(const Eigen::MatrixXd& S);

}  // namespace remora::oracle
