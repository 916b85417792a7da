// kinematics.h (equations.md §1): the rotation A, the Euler-rate map W and their inverses against
// their definitions as products of elementary rotations, their time derivatives against central
// differences, and the AttitudeFrame (one sincos per angle) against the separate functions.
#include "remora/control/kinematics.h"

#include <cmath>
#include <random>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "random_pose.h"

namespace remora {
namespace {

using test::random_pose;

/// Central differences with step 1e-6 on O(1) smooth functions: truncation ~1e-12, round-off
/// ~1e-16 / 1e-6 = 1e-10.
constexpr double kFiniteDifferenceTolerance = 1e-8;
constexpr double kFiniteDifferenceStep = 1e-6;

TEST(Kinematics, RotationAndRateMapsMatchTheirDefinitions) {
  std::mt19937_64 rng(7);
  for (int k = 0; k < 50; ++k) {
    const Vector6 q = random_pose(rng);
    const double phi = q(3), theta = q(4), psi = q(5);
    const auto R1 = [](double a) {
      Eigen::Matrix3d R;
      R << 1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a);
      return R;
    };
    const auto R2 = [](double a) {
      Eigen::Matrix3d R;
      R << std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a);
      return R;
    };
    const auto R3 = [](double a) {
      Eigen::Matrix3d R;
      R << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1;
      return R;
    };
    const Eigen::Matrix3d A = rotation_world_to_body(phi, theta, psi);
    EXPECT_LT((A - R3(psi) * R2(theta) * R1(phi)).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((A * A.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
    // W: omega_b = R3 R2 [phidot 0 0] + R3 [0 thetadot 0] + [0 0 psidot] (equations.md §1).
    Eigen::Matrix3d W_expected;
    W_expected.col(0) = R3(psi) * R2(theta) * Eigen::Vector3d::UnitX();
    W_expected.col(1) = R3(psi) * Eigen::Vector3d::UnitY();
    W_expected.col(2) = Eigen::Vector3d::UnitZ();
    const Eigen::Matrix3d W = angular_rate_map(theta, psi);
    EXPECT_LT((W - W_expected).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((angular_rate_map_inverse(theta, psi) * W - Eigen::Matrix3d::Identity())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-14);
    const Matrix6 J = jacobian(q);
    EXPECT_LT(
        (jacobian_inverse_transpose(q) * J.transpose() - Matrix6::Identity()).cwiseAbs().maxCoeff(),
        1e-14);
  }
}

TEST(Kinematics, DerivativesMatchCentralDifferences) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> rate(-2.0, 2.0);
  const double h = kFiniteDifferenceStep;
  for (int k = 0; k < 50; ++k) {
    const Vector6 q = random_pose(rng);
    const Eigen::Vector3d eta_dot(rate(rng), rate(rng), rate(rng));
    const Eigen::Vector3d angles = q.tail<3>();
    const Eigen::Vector3d plus = angles + h * eta_dot, minus = angles - h * eta_dot;
    const Eigen::Matrix3d dAT_fd =
        (rotation_world_to_body(plus(0), plus(1), plus(2)).transpose() -
         rotation_world_to_body(minus(0), minus(1), minus(2)).transpose()) /
        (2.0 * h);
    const Eigen::Matrix3d dWinv_fd = (angular_rate_map_inverse(plus(1), plus(2)) -
                                      angular_rate_map_inverse(minus(1), minus(2))) /
                                     (2.0 * h);
    EXPECT_LT((rotation_body_to_world_derivative(angles(0), angles(1), angles(2), eta_dot) - dAT_fd)
                  .cwiseAbs()
                  .maxCoeff(),
              kFiniteDifferenceTolerance);
    EXPECT_LT((angular_rate_map_inverse_derivative(angles(1), angles(2), eta_dot(1), eta_dot(2)) -
               dWinv_fd)
                  .cwiseAbs()
                  .maxCoeff(),
              kFiniteDifferenceTolerance);
    // The frame (one sincos per angle, what the controller and the plant use) against the
    // separate functions, and its derivative of A^T against the finite difference.
    const AttitudeFrame f = attitude_frame(q);
    EXPECT_LT((f.A - rotation_world_to_body(angles(0), angles(1), angles(2))).cwiseAbs().maxCoeff(),
              1e-15);
    EXPECT_LT((f.W - angular_rate_map(angles(1), angles(2))).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((f.W_inv - angular_rate_map_inverse(angles(1), angles(2))).cwiseAbs().maxCoeff(),
              1e-13 * (1.0 + angular_rate_map_inverse(angles(1), angles(2)).cwiseAbs().maxCoeff()));
    EXPECT_LT((f.W * f.W_inv - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((rotation_body_to_world_derivative(f, eta_dot) - dAT_fd).cwiseAbs().maxCoeff(),
              kFiniteDifferenceTolerance);
    Vector6 x;
    x << 0.3, -0.2, 0.1, 0.5, -0.4, 0.25;
    EXPECT_LT((f.from_body(f.to_body(x)) - x).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((f.to_body(x) - body_velocity(q, x)).cwiseAbs().maxCoeff(), 1e-15);
  }
}

}  // namespace
}  // namespace remora
