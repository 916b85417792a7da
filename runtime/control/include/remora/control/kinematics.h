// Numeric kinematics of the vehicle (equations.md §1, paper eqs. (2)–(7)): the world-to-body
// rotation A, the Euler-rate map W, their inverses and the time derivatives the controller needs
// for qddot_d (equations.md §4).
//
// q = [x y z phi theta psi]: NED position [m] and 1-2-3 (roll, pitch, yaw) Euler angles [rad].
// Every function is inline, allocates nothing, and is undefined (divides by cos(theta)) at the
// Euler singularity theta = ±pi/2 where stated; non-finite input gives non-finite output.
//
// Runtime code: links Eigen only.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace remora {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// pi/2: |theta| must stay below it, where the Euler-angle rates are singular (equations.md §1).
inline constexpr double kHalfPi = 1.57079632679489661923;

namespace detail {
// The matrices below from the sines and cosines of the angles (c_/s_ of phi f, theta t, psi p),
// so that the functions of the angles and attitude_frame share one formula each.
inline Eigen::Matrix3d rotation_from(double cf, double sf, double ct, double st, double cp,
                                     double sp) noexcept {
  Eigen::Matrix3d A;
  // R3(psi) * [R2(theta) R1(phi)], the bracket being
  // [[ct, st sf, -st cf], [0, cf, sf], [st, -ct sf, ct cf]].
  A << cp * ct, cp * st * sf + sp * cf, -cp * st * cf + sp * sf,  //
      -sp * ct, -sp * st * sf + cp * cf, sp * st * cf + cp * sf,  //
      st, -ct * sf, ct * cf;
  return A;
}
inline Eigen::Matrix3d rate_map_from(double ct, double st, double cp, double sp) noexcept {
  Eigen::Matrix3d W;
  W << ct * cp, sp, 0.0,  //
      -ct * sp, cp, 0.0,  //
      st, 0.0, 1.0;
  return W;
}
inline Eigen::Matrix3d rate_map_inverse_from(double ct, double st, double cp, double sp) noexcept {
  const double sec = 1.0 / ct, tt = st * sec;
  Eigen::Matrix3d W_inv;
  W_inv << cp * sec, -sp * sec, 0.0,  //
      sp, cp, 0.0,                    //
      -tt * cp, tt * sp, 1.0;
  return W_inv;
}
}  // namespace detail

/// A = R3(psi) R2(theta) R1(phi): world (NED) to body direction cosines, so v_b = A v_w
/// (equations.md §1, paper eq. (2)).
/// @param phi roll [rad].
/// @param theta pitch [rad].
/// @param psi yaw [rad].
/// @return A, orthogonal.
[[nodiscard]] inline Eigen::Matrix3d rotation_world_to_body(double phi, double theta,
                                                            double psi) noexcept {
  return detail::rotation_from(std::cos(phi), std::sin(phi), std::cos(theta), std::sin(theta),
                               std::cos(psi), std::sin(psi));
}

/// W(theta, psi): Euler rates [phidot thetadot psidot] to body rates [p q r] (equations.md §1,
/// paper eq. (4)): omega_b = W eta_dot. det W = cos(theta).
/// @param theta pitch [rad].
/// @param psi yaw [rad].
/// @return W (dimensionless).
[[nodiscard]] inline Eigen::Matrix3d angular_rate_map(double theta, double psi) noexcept {
  return detail::rate_map_from(std::cos(theta), std::sin(theta), std::cos(psi), std::sin(psi));
}

/// W^{-1}(theta, psi), analytic: body rates to Euler rates. Singular at theta = ±pi/2.
[[nodiscard]] inline Eigen::Matrix3d angular_rate_map_inverse(double theta, double psi) noexcept {
  return detail::rate_map_inverse_from(std::cos(theta), std::sin(theta), std::cos(psi),
                                       std::sin(psi));
}

/// J(q) = blockdiag(A, W): nu = J qdot, nu = [u v w p q r] the body velocity (equations.md §1).
[[nodiscard]] inline Matrix6 jacobian(const Vector6& q) noexcept {
  Matrix6 J = Matrix6::Zero();
  J.topLeftCorner<3, 3>() = rotation_world_to_body(q(3), q(4), q(5));
  J.bottomRightCorner<3, 3>() = angular_rate_map(q(4), q(5));
  return J;
}

/// J(q)^{-T} = blockdiag(A^{-T}, W^{-T}) = blockdiag(A, W^{-T}) (A is orthogonal). Singular at
/// theta = ±pi/2.
[[nodiscard]] inline Matrix6 jacobian_inverse_transpose(const Vector6& q) noexcept {
  Matrix6 J_inv_T = Matrix6::Zero();
  J_inv_T.topLeftCorner<3, 3>() = rotation_world_to_body(q(3), q(4), q(5));
  J_inv_T.bottomRightCorner<3, 3>() = angular_rate_map_inverse(q(4), q(5)).transpose();
  return J_inv_T;
}

/// nu = J(q) qdot: the body velocity.
/// @param q the pose [m, rad].
/// @param qdot the rates [m/s, rad/s].
/// @return nu = [u v w p q r] [m/s, rad/s].
[[nodiscard]] inline Vector6 body_velocity(const Vector6& q, const Vector6& qdot) noexcept {
  Vector6 nu;
  nu.head<3>() = rotation_world_to_body(q(3), q(4), q(5)) * qdot.head<3>();
  nu.tail<3>() = angular_rate_map(q(4), q(5)) * qdot.tail<3>();
  return nu;
}

/// A, W and W^{-1} at one attitude, from one evaluation of the sines and cosines (the three
/// functions above each evaluate their own): J(q) = blockdiag(A, W) and its inverse
/// blockdiag(A^T, W^{-1}). Singular (W^{-1}) at theta = ±pi/2.
struct AttitudeFrame {
  Eigen::Matrix3d A, W, W_inv;
  double cos_phi, sin_phi, cos_theta, sin_theta, cos_psi, sin_psi;
  /// J x: [A x_lin; W x_ang].
  [[nodiscard]] Vector6 to_body(const Vector6& x) const noexcept {
    Vector6 y;
    y.head<3>() = A * x.head<3>();
    y.tail<3>() = W * x.tail<3>();
    return y;
  }
  /// J^{-1} z: [A^T z_lin; W^{-1} z_ang].
  [[nodiscard]] Vector6 from_body(const Vector6& z) const noexcept {
    Vector6 y;
    y.head<3>() = A.transpose() * z.head<3>();
    y.tail<3>() = W_inv * z.tail<3>();
    return y;
  }
};

/// The frame at one attitude, one sincos per angle.
/// @param q the pose [m, rad] (only its angles are read).
/// @return A, W, W^{-1} and the sines and cosines at q.
[[nodiscard]] inline AttitudeFrame attitude_frame(const Vector6& q) noexcept {
  const double cf = std::cos(q(3)), sf = std::sin(q(3));
  const double ct = std::cos(q(4)), st = std::sin(q(4));
  const double cp = std::cos(q(5)), sp = std::sin(q(5));
  AttitudeFrame f;
  f.cos_phi = cf;
  f.sin_phi = sf;
  f.cos_theta = ct;
  f.sin_theta = st;
  f.cos_psi = cp;
  f.sin_psi = sp;
  f.A = detail::rotation_from(cf, sf, ct, st, cp, sp);
  f.W = detail::rate_map_from(ct, st, cp, sp);
  f.W_inv = detail::rate_map_inverse_from(ct, st, cp, sp);
  return f;
}

/// [w]x, so that [w]x v = w × v.
[[nodiscard]] inline Eigen::Matrix3d skew(const Eigen::Vector3d& w) noexcept {
  Eigen::Matrix3d S;
  S << 0.0, -w(2), w(1),  //
      w(2), 0.0, -w(0),   //
      -w(1), w(0), 0.0;
  return S;
}

/// d/dt A^T along the Euler rates eta_dot = [phidot thetadot psidot] [rad/s], at angles
/// (phi, theta, psi) [rad]: A^T is the body-to-world rotation, so d/dt A^T = A^T [omega_b]x with
/// omega_b = W eta_dot (Poisson's equation). [1/s].
[[nodiscard]] inline Eigen::Matrix3d rotation_body_to_world_derivative(
    double phi, double theta, double psi, const Eigen::Vector3d& euler_rates) noexcept {
  return rotation_world_to_body(phi, theta, psi).transpose() *
         skew(angular_rate_map(theta, psi) * euler_rates);
}

/// d/dt A^T from a frame (no trigonometry): A^T [W eta_dot]x.
[[nodiscard]] inline Eigen::Matrix3d rotation_body_to_world_derivative(
    const AttitudeFrame& f, const Eigen::Vector3d& euler_rates) noexcept {
  return f.A.transpose() * skew(f.W * euler_rates);
}

namespace detail {
inline Eigen::Matrix3d rate_map_inverse_derivative_from(double ct, double st, double cp, double sp,
                                                        double theta_dot, double psi_dot) noexcept {
  const double sec = 1.0 / ct, tt = st * sec;
  const double sec2 = sec * sec;     // d tan(theta) / d theta
  const double st_sec2 = st * sec2;  // d sec(theta) / d theta = sin / cos^2
  Eigen::Matrix3d D;
  // Row by row: d/dtheta (...) thetadot + d/dpsi (...) psidot of
  // [[cp/ct, -sp/ct, 0], [sp, cp, 0], [-tt cp, tt sp, 1]].
  D << cp * st_sec2 * theta_dot - sp * sec * psi_dot,
      -sp * st_sec2 * theta_dot - cp * sec * psi_dot,
      0.0,                               //
      cp * psi_dot, -sp * psi_dot, 0.0,  //
      -cp * sec2 * theta_dot + tt * sp * psi_dot, sp * sec2 * theta_dot + tt * cp * psi_dot, 0.0;
  return D;
}
}  // namespace detail

/// d/dt W^{-1}(theta, psi) = dW^{-1}/dtheta thetadot + dW^{-1}/dpsi psidot, analytic, from the
/// sines and cosines of theta and psi in a frame (W^{-1} does not depend on phi). [1/s].
[[nodiscard]] inline Eigen::Matrix3d angular_rate_map_inverse_derivative(const AttitudeFrame& f,
                                                                         double theta_dot,
                                                                         double psi_dot) noexcept {
  return detail::rate_map_inverse_derivative_from(f.cos_theta, f.sin_theta, f.cos_psi, f.sin_psi,
                                                  theta_dot, psi_dot);
}

/// The same at angles (theta, psi) [rad]. Singular at theta = ±pi/2.
[[nodiscard]] inline Eigen::Matrix3d angular_rate_map_inverse_derivative(double theta, double psi,
                                                                         double theta_dot,
                                                                         double psi_dot) noexcept {
  return detail::rate_map_inverse_derivative_from(std::cos(theta), std::sin(theta), std::cos(psi),
                                                  std::sin(psi), theta_dot, psi_dot);
}

}  // namespace remora
