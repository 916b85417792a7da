#include "oracle/pseudo_inverse.h"

#include <Eigen/SVD>

namespace remora::oracle {

Eigen::MatrixXd svd_pseudo_inverse(const Eigen::MatrixXd& S) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::MatrixXd Sigma_plus = Eigen::MatrixXd::Zero(S.cols(), S.rows());
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s(i) > 1e-12 * s(0)) Sigma_plus(i, i) = 1.0 / s(i);
  }
  return svd.matrixV() * Sigma_plus * svd.matrixU().transpose();
}

Eigen::VectorXd singular_values(const Eigen::MatrixXd& S) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(S).singularValues();
}

}  // namespace remora::oracle
