// The exponential RK4 substeps of several plants in the lanes of one SIMD batch: lane i is
// plant i — its draw's parameters, its state, its coefficients. The stages are the plant's own
// (exponential_rk4_stages, on the batch), the model the generated one on the batch, the sines
// and cosines the C library's lane by lane (lane_euler_trig): every lane's result is its plant's
// scalar substep bit for bit (tests/test_plant_lanes.cpp). Compile for the batch's architecture
// (REMORA_SIMD_FLAGS) and check the processor before running it.
#pragma once

#include <array>
#include <cstddef>
#include <utility>

#include "remora/control/exponential_rk4.h"
#include "remora/control/lane_substep.h"
#include "remora/simd/draw_batch.h"

namespace remora::simd {

namespace detail {
template <class Batch, class Lanes, class Field, std::size_t... I>
Batch gather_lanes(const Lanes& in, Field field, std::size_t k, std::index_sequence<I...>) {
  return Batch{(in[I].*field)[k]...};
}
}  // namespace detail

/// A batch from element k of one field of each lane's input, set lane by lane.
template <class Batch, class Lanes, class Field>
Batch gather(const Lanes& in, Field field, std::size_t k) {
  return detail::gather_lanes<Batch>(in, field, k, std::make_index_sequence<kLanes<Batch>>());
}

template <class Batch, int Rows, class Lanes, class Field>
Eigen::Matrix<Batch, Rows, 1> gather_vector(const Lanes& in, Field field) {
  Eigen::Matrix<Batch, Rows, 1> v;
  for (int k = 0; k < Rows; ++k) v(k) = gather<Batch>(in, field, static_cast<std::size_t>(k));
  return v;
}

template <class Batch, class Lanes, class Field>
Eigen::Matrix<Batch, 3, 3> gather_matrix(const Lanes& in, Field field) {
  Eigen::Matrix<Batch, 3, 3> m;
  for (int k = 0; k < 9; ++k) m(k) = gather<Batch>(in, field, static_cast<std::size_t>(k));
  return m;
}

/// One exponential RK4 substep of kLanes plants: lane i from in[i] with the parameters of
/// lane i of `prepared`, into out[i] (in and out: kLanes each).
/// @tparam Trig the generated EulerTrig<Batch>.
template <class Trig, class Batch, class Prepared, int Thrusters>
void exponential_substep_lanes(const Prepared& prepared, const LaneSubstepInput<Thrusters>* in,
                               LaneSubstepOutput* out) {
  using In = LaneSubstepInput<Thrusters>;
  using Vec = Eigen::Matrix<Batch, 6, 1>;
  ExponentialCoefficients<Batch> c;
  std::array<double, kLanes<Batch>> h{};
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = in[i].h;
  c.h = batch_of<Batch>(h);
  c.lambda = gather_vector<Batch, 6>(in, &In::lambda);
  c.e = gather_vector<Batch, 6>(in, &In::e);
  c.e_half = gather_vector<Batch, 6>(in, &In::e_half);
  c.q_half = gather_vector<Batch, 6>(in, &In::q_half);
  c.f1 = gather_vector<Batch, 6>(in, &In::f1);
  c.f2 = gather_vector<Batch, 6>(in, &In::f2);
  c.f3 = gather_vector<Batch, 6>(in, &In::f3);
  SubstepFrame<Batch> frame;
  frame.A = gather_matrix<Batch>(in, &In::A);
  frame.W = gather_matrix<Batch>(in, &In::W);
  frame.W_inv = gather_matrix<Batch>(in, &In::W_inv);
  const Vec trig0 = gather_vector<Batch, 6>(in, &In::trig);
  const Trig first_trig{trig0(0), trig0(1), trig0(2), trig0(3), trig0(4), trig0(5)};
  const Eigen::Matrix<Batch, 3, 1> v_c = gather_vector<Batch, 3>(in, &In::v_c);
  const Eigen::Matrix<Batch, Thrusters, 1> tau = gather_vector<Batch, Thrusters>(in, &In::tau);
  const SubstepEnd<Batch> end = exponential_rk4_stages(
      c, frame, gather_vector<Batch, 6>(in, &In::q0), gather_vector<Batch, 6>(in, &In::v0),
      gather_vector<Batch, 6>(in, &In::z0), v_c,
      [&](const Vec& q, bool first, const Vec& qdot, Vec* qddot) {
        // The generated functions of the batch's vehicle, found through their parameters.
        if (first)
          forward_dynamics(prepared, q, first_trig, qdot, v_c, tau, qddot);
        else
          forward_dynamics(prepared, q, lane_euler_trig<Trig>(q), qdot, v_c, tau, qddot);
      });
  alignas(64) std::array<double, kLanes<Batch>> q{}, qdot{};
  for (std::size_t k = 0; k < 6; ++k) {  // each batch stored once, then read lane by lane
    end.q(static_cast<Eigen::Index>(k)).store_aligned(q.data());
    end.qdot(static_cast<Eigen::Index>(k)).store_aligned(qdot.data());
    for (std::size_t i = 0; i < kLanes<Batch>; ++i) {
      out[i].q[k] = q[i];
      out[i].qdot[k] = qdot[i];
    }
  }
}

}  // namespace remora::simd
