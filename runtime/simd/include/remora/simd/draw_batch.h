// Several draws of a campaign in the lanes of one SIMD register (xsimd): the generated model's
// functions, templated on Scalar, run on an xsimd::batch<double> whose lane i is draw i — its
// parameters, its state. Every operation the generated arithmetic uses (+, −, ×, ÷, abs, sqrt)
// is the IEEE operation lane by lane, so a lane's result is the scalar result bit for bit when
// the sines and cosines are the scalar ones (lane_euler_trig); xsimd's vectorised sin and cos
// (euler_trig on a batch, through argument-dependent lookup) differ from the C library's in the
// last bits. Compile the code that uses a batch for its architecture (e.g. -mavx2 for
// xsimd::avx2) and check xsimd::available_architectures() before running it.
#pragma once

#include <Eigen/Core>
#include <xsimd/xsimd.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace Eigen {

/// A batch of doubles as an Eigen scalar: real, signed, the cost of a double per lane.
template <class Arch>
struct NumTraits<xsimd::batch<double, Arch>> : GenericNumTraits<xsimd::batch<double, Arch>> {
  using Real = xsimd::batch<double, Arch>;
  using NonInteger = Real;
  using Literal = Real;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
};

}  // namespace Eigen

namespace remora::simd {

/// The number of draws a batch carries.
template <class Batch>
inline constexpr std::size_t kLanes = Batch::size;

namespace detail {
template <class Batch, std::size_t... I>
Batch batch_of_lanes(const std::array<double, kLanes<Batch>>& lanes, std::index_sequence<I...>) {
  return Batch{lanes[I]...};
}
}  // namespace detail

/// A batch from one value per lane, set lane by lane (not loaded from the array as one vector:
/// a vector load of values just stored one by one waits for the stores to drain).
template <class Batch>
Batch batch_of(const std::array<double, kLanes<Batch>>& lanes) {
  return detail::batch_of_lanes<Batch>(lanes, std::make_index_sequence<kLanes<Batch>>());
}

/// Lane i of a batch.
template <class Batch>
double lane(const Batch& b, std::size_t i) {
  alignas(64) std::array<double, kLanes<Batch>> values{};
  b.store_unaligned(values.data());
  return values[i];
}

/// The parameters of kLanes draws as one set of batch parameters: lane i holds draw i's values.
/// `Params` is a generated Params template (for_each visits every parameter in one order).
template <class Batch, template <class> class Params>
Params<Batch> params_of_draws(const std::array<Params<double>, kLanes<Batch>>& draws) {
  std::vector<std::array<double, kLanes<Batch>>> values;
  for (std::size_t i = 0; i < draws.size(); ++i) {
    std::size_t k = 0;
    draws[i].for_each([&](auto, const double& v) {
      if (i == 0) values.emplace_back();
      values[k++][i] = v;
    });
  }
  Params<Batch> batch;
  std::size_t k = 0;
  batch.for_each([&](auto, Batch& v) { v = batch_of<Batch>(values[k++]); });
  return batch;
}

/// A matrix of batches from kLanes matrices of doubles (lane i from matrix i).
template <class Batch, int Rows, int Cols>
Eigen::Matrix<Batch, Rows, Cols> matrix_of_draws(
    const std::array<Eigen::Matrix<double, Rows, Cols>, kLanes<Batch>>& draws) {
  Eigen::Matrix<Batch, Rows, Cols> m;
  for (Eigen::Index r = 0; r < Rows; ++r)
    for (Eigen::Index c = 0; c < Cols; ++c) {
      std::array<double, kLanes<Batch>> lanes{};
      for (std::size_t i = 0; i < lanes.size(); ++i) lanes[i] = draws[i](r, c);
      m(r, c) = batch_of<Batch>(lanes);
    }
  return m;
}

/// Lane i of a matrix of batches.
template <class Batch, int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> lane(const Eigen::Matrix<Batch, Rows, Cols>& m, std::size_t i) {
  Eigen::Matrix<double, Rows, Cols> out;
  for (Eigen::Index r = 0; r < Rows; ++r)
    for (Eigen::Index c = 0; c < Cols; ++c) out(r, c) = lane(m(r, c), i);
  return out;
}

/// The sines and cosines of q's Euler angles (q(3), q(4), q(5)) lane by lane with the C
/// library's std::sin and std::cos: the scalar path's values, bit for bit. `Trig` is a generated
/// EulerTrig<Batch>.
template <class Trig, class Batch>
Trig lane_euler_trig(const Eigen::Matrix<Batch, 6, 1>& q) {
  constexpr std::size_t n = kLanes<Batch>;
  alignas(64) std::array<double, n> phi{}, theta{}, psi{};
  q(3).store_unaligned(phi.data());
  q(4).store_unaligned(theta.data());
  q(5).store_unaligned(psi.data());
  std::array<double, n> s_phi{}, c_phi{}, s_theta{}, c_theta{}, s_psi{}, c_psi{};
  for (std::size_t i = 0; i < n; ++i) {
    s_phi[i] = std::sin(phi[i]);
    c_phi[i] = std::cos(phi[i]);
    s_theta[i] = std::sin(theta[i]);
    c_theta[i] = std::cos(theta[i]);
    s_psi[i] = std::sin(psi[i]);
    c_psi[i] = std::cos(psi[i]);
  }
  return Trig{batch_of<Batch>(s_phi),   batch_of<Batch>(c_phi), batch_of<Batch>(s_theta),
              batch_of<Batch>(c_theta), batch_of<Batch>(s_psi), batch_of<Batch>(c_psi)};
}

}  // namespace remora::simd
