// One plant's exponential RK4 substep as plain numbers: what a caller that runs the substeps of
// several plants together (SIMD lanes, remora/simd/plant_lanes.h) hands over and gets back
// (Plant::begin_step, substep_start_of, end_substep).
//
// Runtime code: Eigen only.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>

#include "remora/control/exponential_rk4.h"
#include "remora/control/kinematics.h"

namespace remora {

/// One substep of one plant: its length h and the per-axis damping rates at its start (whose
/// coefficients the lanes compute, as exponential_coefficients does), its frame J(q0) and sines
/// and cosines at q0, its start (q0, v0) and z0 = J(q0)(v0 − [v_c; 0]), the current and the
/// thrust held over it.
template <int Thrusters>
struct LaneSubstepInput {
  double h = 0.0;
  std::array<double, 6> rates{};
  std::array<double, 9> A{}, W{}, W_inv{};  // column-major
  std::array<double, 6> trig{};             // sin φ, cos φ, sin θ, cos θ, sin ψ, cos ψ at q0
  std::array<double, 6> q0{}, v0{}, z0{};
  std::array<double, 3> v_c{};
  std::array<double, Thrusters> tau{};
};

/// The state a substep reaches.
struct LaneSubstepOutput {
  std::array<double, 6> q{}, qdot{};
};

namespace detail {
template <class Matrix, std::size_t N>
void copy_to(const Matrix& m, std::array<double, N>& out) {
  std::copy(m.data(), m.data() + N, out.begin());
}
}  // namespace detail

/// A substep's input from the plant's parts, written into `in`.
/// @param h the substep's length and @param rates the damping rates at its start; @param frame
/// its frame and @param z0 the relative body velocity there (Plant::substep_start_of);
/// @param q0, v0 its state.
template <int Thrusters, class Thrusts>
void lane_substep_input(double h, const Vector6& rates, const AttitudeFrame& frame,
                        const Vector6& z0, const Vector6& q0, const Vector6& v0,
                        const Eigen::Vector3d& v_c_w, const Thrusts& tau,
                        LaneSubstepInput<Thrusters>& in) {
  in.h = h;
  detail::copy_to(rates, in.rates);
  detail::copy_to(frame.A, in.A);
  detail::copy_to(frame.W, in.W);
  detail::copy_to(frame.W_inv, in.W_inv);
  in.trig = {frame.sin_phi,   frame.cos_phi, frame.sin_theta,
             frame.cos_theta, frame.sin_psi, frame.cos_psi};
  detail::copy_to(q0, in.q0);
  detail::copy_to(v0, in.v0);
  detail::copy_to(z0, in.z0);
  detail::copy_to(v_c_w, in.v_c);
  detail::copy_to(tau, in.tau);
}

/// The substep's end as the plant takes it (Plant::end_substep).
inline SubstepEnd<double> substep_end_of(const LaneSubstepOutput& out) {
  SubstepEnd<double> end;
  end.q = Eigen::Map<const Vector6>(out.q.data());
  end.qdot = Eigen::Map<const Vector6>(out.qdot.data());
  return end;
}

}  // namespace remora
