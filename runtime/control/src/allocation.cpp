// The one instantiation of the allocation's decompositions for 6 to 8 thrusters, and the
// dynamic-size SVD (allocation.h).
#include "remora/control/allocation.h"

#include <Eigen/SVD>

namespace remora {

template AllocationInverse<6> allocation_inverse<6>(const Eigen::Matrix<double, 6, 6>&, double);
template AllocationInverse<6> allocation_inverse<6>(const Eigen::Matrix<double, 6, 6>&);
template AllocationInverse<7> allocation_inverse<7>(const Eigen::Matrix<double, 6, 7>&, double);
template AllocationInverse<7> allocation_inverse<7>(const Eigen::Matrix<double, 6, 7>&);
template AllocationInverse<8> allocation_inverse<8>(const Eigen::Matrix<double, 6, 8>&, double);
template AllocationInverse<8> allocation_inverse<8>(const Eigen::Matrix<double, 6, 8>&);

Eigen::Matrix<double, 6, 6> allocation_left_singular_vectors(const Eigen::MatrixXd& B) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeFullU);
  return svd.matrixU();
}

}  // namespace remora
