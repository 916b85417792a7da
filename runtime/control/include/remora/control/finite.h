// Whether a vector's coefficients are all finite, for the checks every step makes.
//
// Runtime code: links Eigen only.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace remora {

/// Whether every coefficient of x is finite: the same answer as Eigen's allFinite(). x - x is 0
/// where x is finite and NaN where it is ±inf or NaN (IEEE 754; not under -ffast-math), so its
/// sum is NaN exactly when a coefficient is not finite: a few vector instructions and one
/// branch, where allFinite() branches per coefficient.
/// @param x a vector or matrix.
/// @return whether no coefficient is ±inf or NaN.
template <class Derived>
[[nodiscard]] bool all_finite(const Eigen::MatrixBase<Derived>& x) noexcept {
  // x - x on purpose: 0 where x is finite, NaN where it is not.
  return !std::isnan((x - x).sum());  // NOLINT(misc-redundant-expression)
}

}  // namespace remora
