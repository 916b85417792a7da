// The one instantiation of the allocation's decompositions for 6 to 8 thrusters, and the
// dynamic-size SVD (allocation.h).
#define REMORA_ALLOCATION_INSTANTIATING
#include "remora/control/allocation.h"

#include <Eigen/SVD>

namespace remora {

REMORA_ALLOCATION_INSTANTIATIONS()

Eigen::Matrix<double, 6, 6> allocation_left_singular_vectors(const Eigen::MatrixXd& B) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeFullU);
  return svd.matrixU();
}

}  // namespace remora
