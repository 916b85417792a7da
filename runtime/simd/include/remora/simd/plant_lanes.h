// The exponential RK4 substeps of several plants in the lanes of one SIMD batch: lane i is
// plant i — its draw's parameters, its state, its damping rates. The coefficients and the
// stages are the plant's own (the φ functions of exponential_rk4.h and exponential_rk4_stages,
// on the batch), the model the generated one on the batch, the sines, cosines and exponentials
// the C library's lane by lane (lane_euler_trig, phi_lanes): every lane's result is its
// plant's scalar substep bit for bit (tests/test_closed_loop_lanes.cpp). Compile for the batch's architecture
// (REMORA_SIMD_FLAGS) and check the processor before running it.
#pragma once

#include <array>
#include <cmath>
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

/// phi_0..phi_3 (exponential_rk4.h) of each lane's x: the Taylor forms where |x| < 1, else the
/// closed forms from the C library's std::exp, lane by lane (plant.h phi_functions).
template <class Batch>
remora::detail::Phi<Batch> phi_lanes(const Batch& x) {
  const auto taylor = xsimd::abs(x) < Batch(1.0);
  const remora::detail::Phi<Batch> t = remora::detail::phi_taylor(x);
  if (xsimd::all(taylor)) return t;
  alignas(64) std::array<double, kLanes<Batch>> xs{}, exp_x{};
  x.store_aligned(xs.data());
  for (std::size_t i = 0; i < xs.size(); ++i)
    exp_x[i] = std::abs(xs[i]) < 1.0 ? 1.0 : std::exp(xs[i]);  // 1.0: a lane not read
  const remora::detail::Phi<Batch> c = remora::detail::phi_closed(batch_of<Batch>(exp_x), x);
  return {xsimd::select(taylor, t.exp, c.exp), xsimd::select(taylor, t.phi1, c.phi1),
          xsimd::select(taylor, t.phi2, c.phi2), xsimd::select(taylor, t.phi3, c.phi3)};
}

/// exponential_coefficients (plant.h) of each lane's damping rates and substep length, with the
/// same operations lane by lane: an axis is integrated exactly where lambda h >= 0.05 in its
/// lane, and keeps rate 0 elsewhere.
template <class Batch>
ExponentialCoefficients<Batch> exponential_coefficients_lanes(
    const Eigen::Matrix<Batch, 6, 1>& rates, const Batch& h) {
  ExponentialCoefficients<Batch> c;
  c.h = h;
  const Batch one(1.0), half_h = Batch(0.5) * h, sixth_h = h / Batch(6.0);
  for (int i = 0; i < 6; ++i) {
    const Batch lambda = rates(i);
    const auto exact = lambda * h >= Batch(0.05);
    if (!xsimd::any(exact)) {
      c.lambda(i) = Batch(0.0);
      c.e(i) = one;
      c.e_half(i) = one;
      c.q_half(i) = half_h;
      c.f1(i) = sixth_h;
      c.f2(i) = sixth_h;
      c.f3(i) = sixth_h;
      continue;
    }
    const remora::detail::Phi<Batch> full = phi_lanes((-lambda) * h);
    const remora::detail::Phi<Batch> half = phi_lanes((Batch(-0.5) * lambda) * h);
    c.lambda(i) = xsimd::select(exact, lambda, Batch(0.0));
    c.e(i) = xsimd::select(exact, full.exp, one);
    c.e_half(i) = xsimd::select(exact, half.exp, one);
    c.q_half(i) = xsimd::select(exact, half_h * half.phi1, half_h);
    c.f1(i) = xsimd::select(
        exact, h * (full.phi1 - Batch(3.0) * full.phi2 + Batch(4.0) * full.phi3), sixth_h);
    c.f2(i) = xsimd::select(exact, h * (full.phi2 - Batch(2.0) * full.phi3), sixth_h);
    c.f3(i) = xsimd::select(exact, h * (Batch(4.0) * full.phi3 - full.phi2), sixth_h);
  }
  return c;
}

/// One exponential RK4 substep of kLanes plants: lane i from in[i] with the parameters of
/// lane i of `prepared`, into out[i] (in and out: kLanes each).
/// @tparam Trig the generated EulerTrig<Batch>.
template <class Trig, class Batch, class Prepared, int Thrusters>
void exponential_substep_lanes(const Prepared& prepared, const LaneSubstepInput<Thrusters>* in,
                               LaneSubstepOutput* out) {
  using In = LaneSubstepInput<Thrusters>;
  using Vec = Eigen::Matrix<Batch, 6, 1>;
  std::array<double, kLanes<Batch>> h{};
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = in[i].h;
  const ExponentialCoefficients<Batch> c =
      exponential_coefficients_lanes(gather_vector<Batch, 6>(in, &In::rates), batch_of<Batch>(h));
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
