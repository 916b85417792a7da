// One substep of the plant's exponential fourth-order Runge–Kutta (Cox & Matthews 2002,
// "ETDRK4"; docs/closed-loop.md): its per-axis coefficients, from the damping rates at the
// substep's start, and its four stages, templated on the scalar so that one code runs a draw in
// doubles (Plant) or several draws in the lanes of a SIMD batch (remora/simd/plant_lanes.h).
// Every operation of the stages is an IEEE +, −, × or ÷ lane by lane, in one fixed order, so a
// lane's result is the scalar result bit for bit.
//
// Runtime code: Eigen only.
#pragma once

#include <Eigen/Core>

#include <cmath>

namespace remora {

/// The coefficients of one substep of length h per component of z (body velocities) and rate
/// −λ_i, x = −λ_i h: e^x, e^{x/2}, h/2 φ1(x/2), h f1, h f2, h f3 (Plant::exponential_rk4's
/// formulas), and λ itself (0 for a component integrated as classical RK4).
template <class S>
struct ExponentialCoefficients {
  using Vec = Eigen::Matrix<S, 6, 1>;
  S h;
  Vec lambda, e, e_half, q_half, f1, f2, f3;
};

/// J(q0) of a substep's start: the world-to-body rotation A, the Euler-rate map W and W^-1.
template <class S>
struct SubstepFrame {
  Eigen::Matrix<S, 3, 3> A, W, W_inv;
};

namespace detail {

// phi_0..phi_3 of the exponential integrators at x <= 0 (plant.h phi_functions): e^x,
// phi1 = (e^x - 1)/x, phi2 = (e^x - 1 - x)/x^2, phi3 = (e^x - 1 - x - x^2/2)/x^3.
template <class S>
struct Phi {
  S exp, phi1, phi2, phi3;
};

// 1/(j+3)! for j = 0 to 17.
// clang-format off
inline constexpr double kInverseFactorialFrom3[18] = {
    1.0 / 6.0,          1.0 / 24.0,         1.0 / 120.0,        1.0 / 720.0,
    1.0 / 5040.0,       1.0 / 40320.0,      1.0 / 362880.0,     1.0 / 3628800.0,
    1.0 / 39916800.0,   1.0 / 479001600.0,  1.0 / 6227020800.0, 1.0 / 87178291200.0,
    1.0 / 1307674368000.0,     1.0 / 20922789888000.0,   1.0 / 355687428096000.0,
    1.0 / 6402373705728000.0,  1.0 / 121645100408832000.0,
    1.0 / 2432902008176640000.0};
// clang-format on

// For |x| < 1: phi3 as its Taylor series sum_j x^j / (j+3)! (18 terms: below 1e-19 there), the
// others from phi_k = 1/k! + x phi_{k+1}, free of the closed forms' cancellation.
template <class S>
Phi<S> phi_taylor(const S& x) {
  S s = S(kInverseFactorialFrom3[17]);
  for (int j = 16; j >= 0; --j) s = s * x + S(kInverseFactorialFrom3[j]);
  Phi<S> f;
  f.phi3 = s;
  f.phi2 = S(0.5) + x * f.phi3;
  f.phi1 = S(1.0) + x * f.phi2;
  f.exp = S(1.0) + x * f.phi1;
  return f;
}

// The closed forms from e^x (beyond |x| = 1, where their cancellation costs at most a factor 6).
template <class S>
Phi<S> phi_closed(const S& exp_x, const S& x) {
  Phi<S> f;
  f.exp = exp_x;
  f.phi1 = (f.exp - S(1.0)) / x;
  f.phi2 = (f.phi1 - S(1.0)) / x;
  f.phi3 = (f.phi2 - S(0.5)) / x;
  return f;
}

// y = M x (transpose: y = Mᵀ x) over one 3-block, summed in the order in which Eigen evaluates
// Matrix3d * Vector3d for doubles (rows 0 and 1 as one packet, ((m0 x0 + m1 x1) + m2 x2); row
// 2 on its own, m0 x0 + (m1 x1 + m2 x2)) and Matrix3d::transpose() * Vector3d (every row
// ((m0 x0 + m1 x1) + m2 x2)): the plant's results keep the bits they had through Eigen, and a
// batch, which Eigen would sum in another order, gets the same ones.
template <class Matrix3, class In, class Out>
void block_product(const Matrix3& M, const In& x, Out&& y) {
  y(0) = (M(0, 0) * x(0) + M(0, 1) * x(1)) + M(0, 2) * x(2);
  y(1) = (M(1, 0) * x(0) + M(1, 1) * x(1)) + M(1, 2) * x(2);
  y(2) = M(2, 0) * x(0) + (M(2, 1) * x(1) + M(2, 2) * x(2));
}
template <class Matrix3, class In, class Out>
void block_transpose_product(const Matrix3& M, const In& x, Out&& y) {
  for (int i = 0; i < 3; ++i) y(i) = (M(0, i) * x(0) + M(1, i) * x(1)) + M(2, i) * x(2);
}

}  // namespace detail

/// J x = [A x_lin; W x_ang] at a frame with members A, W and W_inv (a SubstepFrame, an
/// AttitudeFrame).
template <class Frame, class S>
Eigen::Matrix<S, 6, 1> substep_to_body(const Frame& f, const Eigen::Matrix<S, 6, 1>& x) {
  Eigen::Matrix<S, 6, 1> y;
  detail::block_product(f.A, x.template head<3>(), y.template head<3>());
  detail::block_product(f.W, x.template tail<3>(), y.template tail<3>());
  return y;
}

/// J^-1 z = [Aᵀ z_lin; W^-1 z_ang] at such a frame.
template <class Frame, class S>
Eigen::Matrix<S, 6, 1> substep_from_body(const Frame& f, const Eigen::Matrix<S, 6, 1>& z) {
  Eigen::Matrix<S, 6, 1> y;
  detail::block_transpose_product(f.A, z.template head<3>(), y.template head<3>());
  detail::block_product(f.W_inv, z.template tail<3>(), y.template tail<3>());
  return y;
}

/// The state a substep reaches.
template <class S>
struct SubstepEnd {
  Eigen::Matrix<S, 6, 1> q, qdot;
};

/// The four stages of one exponential RK4 substep (Plant::exponential_rk4 gives the formulas)
/// from (q0, v0), z0 = J0 (v0 − [v_c; 0]) the relative body velocity at the start, J0 the
/// frame's (a SubstepFrame<S>, or an AttitudeFrame for doubles).
/// @param acceleration called as acceleration(q, first, qdot, &qddot): q̈ at (q, qdot) under the
///   substep's thrust and current; `first` is true for the first stage, at q0, whose sines and
///   cosines the caller holds.
/// @return the state at the substep's end.
template <class S, class Frame, class Acceleration>
SubstepEnd<S> exponential_rk4_stages(const ExponentialCoefficients<S>& c, const Frame& frame,
                                     const Eigen::Matrix<S, 6, 1>& q0,
                                     const Eigen::Matrix<S, 6, 1>& v0,
                                     const Eigen::Matrix<S, 6, 1>& z0,
                                     const Eigen::Matrix<S, 3, 1>& v_c_w,
                                     Acceleration&& acceleration) {
  using Vec = Eigen::Matrix<S, 6, 1>;
  const S h = c.h;
  const S half_h = S(0.5) * h, two = S(2.0);
  const auto to_rates = [&](const Vec& z) {  // J0^-1 z + [v_c_w; 0]
    Vec y = substep_from_body(frame, z);
    y.template head<3>() += v_c_w;
    return y;
  };
  // N_z at a stage: J0 qddot + Lambda z.
  const auto remainder = [&](const Vec& q, bool first, const Vec& qdot, const Vec& z) {
    Vec qddot;
    acceleration(q, first, qdot, &qddot);
    return Vec(substep_to_body(frame, qddot) + c.lambda.cwiseProduct(z));
  };
  const Vec n_u = remainder(q0, true, v0, z0);
  const Vec q_a = q0 + half_h * v0;
  const Vec z_a = c.e_half.cwiseProduct(z0) + c.q_half.cwiseProduct(n_u);
  const Vec v_a = to_rates(z_a);
  const Vec n_a = remainder(q_a, false, v_a, z_a);
  const Vec q_b = q0 + half_h * v_a;
  const Vec z_b = c.e_half.cwiseProduct(z0) + c.q_half.cwiseProduct(n_a);
  const Vec v_b = to_rates(z_b);
  const Vec n_b = remainder(q_b, false, v_b, z_b);
  const Vec q_c = q0 + h * v_b;
  const Vec z_c = c.e_half.cwiseProduct(z_a) + c.q_half.cwiseProduct(two * n_b - n_u);
  const Vec v_c = to_rates(z_c);
  const Vec n_c = remainder(q_c, false, v_c, z_c);
  SubstepEnd<S> end;
  end.q = q0 + (h / S(6.0)) * (v0 + two * v_a + two * v_b + v_c);
  const Vec z1 = c.e.cwiseProduct(z0) + c.f1.cwiseProduct(n_u) +
                 two * c.f2.cwiseProduct(n_a + n_b) + c.f3.cwiseProduct(n_c);
  end.qdot = to_rates(z1);
  return end;
}

}  // namespace remora
