// The thruster allocation's decompositions: the pseudo-inverse B⁺ of the 6×n body input matrix
// B = S(0) (docs/closed-loop.md, the controller's allocation τ = B⁺ w) with its numerical rank,
// and the left singular vectors of B that name the wrench axes a rank-deficient B cannot produce.
//
// Eigen's decompositions of a fixed-size 6×n matrix are heavy templates. They are instantiated
// once, in allocation.cpp, for the usual thruster counts (6 to 8, below); every other
// translation unit that builds a controller or a damping margin calls those copies instead of
// instantiating the decompositions again. Other counts instantiate from the definitions below,
// with the same fixed-size code (so the results are the same bits either way).
//
// Runtime code: Eigen only.
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>

namespace remora {

/// Rank threshold of the allocation's decomposition: pivots (about the singular values) below
/// this fraction of the largest count as lost rank. The controller's, and the vehicle check's.
inline constexpr double kAllocationRankThreshold = 1e-10;

/// B⁺ (n×6) and the numerical rank of B (6×n), from Eigen's complete orthogonal decomposition.
template <int N>
struct AllocationInverse {
  Eigen::Index rank = 0;
  Eigen::Matrix<double, N, 6> pseudo_inverse;
};

/// The complete orthogonal decomposition of B with small pivots counted as lost rank.
/// @param B the allocation matrix (6×N: body wrench per unit thrust).
/// @param rank_threshold pivots below this fraction of the largest count as lost rank (Eigen's
///   setThreshold).
/// @return the numerical rank of B and its pseudo-inverse B⁺ (N×6).
template <int N>
AllocationInverse<N> allocation_inverse(const Eigen::Matrix<double, 6, N>& B,
                                        double rank_threshold) {
  Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix<double, 6, N>> cod(B);
  cod.setThreshold(rank_threshold);
  return AllocationInverse<N>{cod.rank(), cod.pseudoInverse()};
}

/// The same at Eigen's default threshold (B.completeOrthogonalDecomposition()).
template <int N>
AllocationInverse<N> allocation_inverse(const Eigen::Matrix<double, 6, N>& B) {
  const Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix<double, 6, N>> cod(B);
  return AllocationInverse<N>{cod.rank(), cod.pseudoInverse()};
}

/// U (6×6) of the singular value decomposition B = U Σ Vᵀ (Eigen's JacobiSVD, full U): its
/// columns rank.. span the null space of Bᵀ, the wrench directions B cannot produce. For error
/// messages and reconfiguration only: dynamic-size (one copy for every thruster count), it
/// allocates.
/// @param B the allocation matrix, 6 rows.
/// @return U, 6×6.
Eigen::Matrix<double, 6, 6> allocation_left_singular_vectors(const Eigen::MatrixXd& B);

// The counts instantiated in allocation.cpp (6 to 8 thrusters: the built-in and test vehicles'),
// declared here so that no other translation unit instantiates them.
extern template AllocationInverse<6> allocation_inverse<6>(const Eigen::Matrix<double, 6, 6>&,
                                                           double);
extern template AllocationInverse<6> allocation_inverse<6>(const Eigen::Matrix<double, 6, 6>&);
extern template AllocationInverse<7> allocation_inverse<7>(const Eigen::Matrix<double, 6, 7>&,
                                                           double);
extern template AllocationInverse<7> allocation_inverse<7>(const Eigen::Matrix<double, 6, 7>&);
extern template AllocationInverse<8> allocation_inverse<8>(const Eigen::Matrix<double, 6, 8>&,
                                                           double);
extern template AllocationInverse<8> allocation_inverse<8>(const Eigen::Matrix<double, 6, 8>&);

}  // namespace remora
