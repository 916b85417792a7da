// Self-consistency of the Newton–Euler oracle (tests/oracle/newton_euler.h).
//
// Before the oracle is used to judge the Lagrange-generated model, it must agree with itself:
// kinematics with their derivatives, restoring forces with the potential, the body route with
// the generalized route, and the whole model with energy balance and with Lagrange's equations
// evaluated by finite differences of the oracle's own energy functions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <stdexcept>

#include "oracle/newton_euler.h"

namespace remora::oracle {
namespace {

// ---------------------------------------------------------------------------------------------
// Tolerances and steps (each with its reason).

// Sample count: the generated-vs-oracle comparison uses 1000 random states; so do we.
constexpr int kSamples = 1000;
// |theta| bound for random states: far enough from the W singularity (1/cos(1.2) ≈ 2.8).
constexpr double kMaxAbsTheta = 1.2;
// Products of a few 3x3 rotations of O(1) entries: a handful of ulps.
constexpr double kRoundoffTolerance = 1e-13;
// Central finite difference with step h: truncation O(h^2) ~ 1e-12, roundoff O(eps/h) ~ 1e-10
// on O(1) quantities; 1e-7 leaves margin for rates of a few rad/s.
constexpr double kFiniteDifferenceStep = 1e-5;
constexpr double kFiniteDifferenceTolerance = 1e-7;
// Energy-rate and Lagrange checks differentiate energies of O(10) J with qddot of O(1e3):
// step 1e-6 in time keeps truncation ~1e-9 relative; tolerance relative to the term scale.
constexpr double kEnergyStep = 1e-6;
constexpr double kEnergyTolerance = 1e-6;
// The two forward-dynamics routes (LDLT on J^T M_b J vs J^{-1} M_b^{-1}) differ by roundoff in
// a 6x6 solve of condition number O(1e4): 1e-10 relative (measured worst: ~2e-15).
constexpr double kForwardDynamicsTolerance = 1e-10;

// ---------------------------------------------------------------------------------------------
// Matrix comparison after Drake's CompareMatrices: reports the worst entry and fails on NaN.
// Passes when max_ij |a_ij - e_ij| <= tolerance * max(1, max_ij |e_ij|), i.e. absolute for
// small quantities and relative to the largest expected entry otherwise.
template <typename DerivedA, typename DerivedB>
::testing::AssertionResult CompareMatrices(const Eigen::MatrixBase<DerivedA>& actual,
                                           const Eigen::MatrixBase<DerivedB>& expected,
                                           double tolerance) {
  if (actual.rows() != expected.rows() || actual.cols() != expected.cols()) {
    return ::testing::AssertionFailure()
           << "size mismatch: " << actual.rows() << "x" << actual.cols() << " vs "
           << expected.rows() << "x" << expected.cols();
  }
  double scale = 1.0;
  for (Eigen::Index i = 0; i < expected.rows(); ++i) {
    for (Eigen::Index j = 0; j < expected.cols(); ++j) {
      if (!std::isfinite(expected(i, j)) || !std::isfinite(actual(i, j))) {
        return ::testing::AssertionFailure()
               << "non-finite entry (" << i << "," << j << "): actual " << actual(i, j)
               << ", expected " << expected(i, j);
      }
      scale = std::max(scale, std::abs(expected(i, j)));
    }
  }
  double worst = -1.0;
  Eigen::Index wi = 0, wj = 0;
  for (Eigen::Index i = 0; i < expected.rows(); ++i) {
    for (Eigen::Index j = 0; j < expected.cols(); ++j) {
      const double err = std::abs(actual(i, j) - expected(i, j));
      if (err > worst) {
        worst = err;
        wi = i;
        wj = j;
      }
    }
  }
  if (worst <= tolerance * scale) return ::testing::AssertionSuccess();
  std::ostringstream os;
  os.precision(17);
  os << "worst entry (" << wi << "," << wj << "): actual " << actual(wi, wj) << ", expected "
     << expected(wi, wj) << ", |diff| " << worst << " > " << tolerance << " * scale " << scale
     << "\nactual:\n"
     << actual << "\nexpected:\n"
     << expected;
  return ::testing::AssertionFailure() << os.str();
}

// ---------------------------------------------------------------------------------------------
// Random states and test vehicles.

class Sampler {
 public:
  explicit Sampler(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  Vector6 q() {
    Vector6 q;
    q << uniform(-5, 5), uniform(-5, 5), uniform(-5, 5), uniform(-kPi, kPi),
        uniform(-kMaxAbsTheta, kMaxAbsTheta), uniform(-kPi, kPi);
    return q;
  }
  Vector6 qdot() {
    Vector6 v;
    for (int k = 0; k < 6; ++k) v(k) = uniform(-2, 2);
    return v;
  }
  Eigen::Vector3d current() { return {uniform(-1, 1), uniform(-1, 1), uniform(-0.3, 0.3)}; }
  Eigen::VectorXd tau(std::size_t n) {
    Eigen::VectorXd t(static_cast<Eigen::Index>(n));
    for (Eigen::Index k = 0; k < t.size(); ++k) t(k) = uniform(-10, 10);
    return t;
  }

  static constexpr double kPi = 3.14159265358979323846;

 private:
  std::mt19937_64 rng_;
};

// A vehicle that exercises every term the seed vehicle leaves at zero: an offset centre of
// buoyancy (restoring moments), linear damping on every axis, unequal inertias.
Vehicle asymmetric_vehicle() {
  Vehicle v = micro_auv_table1();
  v.r_B = Eigen::Vector3d(0.012, -0.008, -0.02);
  v.linear_damping << 0.048, 0.11, 0.044, 0.013, 0.021, 0.017;
  v.inertia = Eigen::Vector3d(0.0061, 0.019, 0.0153);
  v.added_mass = Eigen::Vector3d(0.7, 2.9, 3.1);
  return v;
}

std::vector<Vehicle> test_vehicles() { return {micro_auv_table1(), asymmetric_vehicle()}; }

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(),  //
      a.z(), 0.0, -a.x(),   //
      -a.y(), a.x(), 0.0;
  return s;
}

// ---------------------------------------------------------------------------------------------
// Kinematics

TEST(OracleKinematics, RotationIsProperOrthonormal) {
  Sampler s(1);
  for (int i = 0; i < kSamples; ++i) {
    const Vector6 q = s.q();
    const Eigen::Matrix3d A = rotation_world_to_body(q(3), q(4), q(5));
    ASSERT_TRUE(
        CompareMatrices(A * A.transpose(), Eigen::Matrix3d::Identity(), kRoundoffTolerance));
    ASSERT_NEAR(A.determinant(), 1.0, kRoundoffTolerance);
  }
}

// Sign conventions of equations.md §1 on single-axis rotations (NED: positive pitch is nose up,
// positive roll is starboard down, positive yaw is towards east).
TEST(OracleKinematics, RotationSignsOnSingleAxes) {
  const double a = 0.7;
  const Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e2 = Eigen::Vector3d::UnitY();
  // Yaw a: body x points along world [cos a, sin a, 0].
  EXPECT_TRUE(CompareMatrices(
      rotation_world_to_body(0, 0, a) * Eigen::Vector3d(std::cos(a), std::sin(a), 0), e1,
      kRoundoffTolerance));
  // Pitch a: body x points along world [cos a, 0, -sin a] (up, since z is down).
  EXPECT_TRUE(CompareMatrices(
      rotation_world_to_body(0, a, 0) * Eigen::Vector3d(std::cos(a), 0, -std::sin(a)), e1,
      kRoundoffTolerance));
  // Roll a: body y points along world [0, cos a, sin a] (starboard goes down).
  EXPECT_TRUE(CompareMatrices(
      rotation_world_to_body(a, 0, 0) * Eigen::Vector3d(0, std::cos(a), std::sin(a)), e2,
      kRoundoffTolerance));
}

TEST(OracleKinematics, RateMapInverse) {
  Sampler s(2);
  for (int i = 0; i < kSamples; ++i) {
    const Vector6 q = s.q();
    const Eigen::Matrix3d W = angular_rate_map(q(4), q(5));
    const Eigen::Matrix3d W_inv = angular_rate_map_inverse(q(4), q(5));
    ASSERT_TRUE(CompareMatrices(W * W_inv, Eigen::Matrix3d::Identity(), kRoundoffTolerance));
    ASSERT_TRUE(CompareMatrices(W_inv * W, Eigen::Matrix3d::Identity(), kRoundoffTolerance));
    ASSERT_TRUE(CompareMatrices(jacobian(q) * jacobian_inverse(q), Matrix6::Identity(),
                                kRoundoffTolerance));
  }
  EXPECT_THROW(angular_rate_map_inverse(Sampler::kPi / 2, 0.3), std::domain_error);
  EXPECT_THROW(angular_rate_map_inverse(-Sampler::kPi / 2, -1.0), std::domain_error);
}

// W must be the rate map of A: skew(W etadot) = -Adot A^T, Adot by central differences.
// (Ties the two matrices equations.md §1 states separately.)
TEST(OracleKinematics, RateMapIsConsistentWithRotation) {
  Sampler s(3);
  const double h = kFiniteDifferenceStep;
  for (int i = 0; i < kSamples; ++i) {
    const Vector6 q = s.q();
    const Vector6 qdot = s.qdot();
    const Vector6 qp = q + h * qdot, qm = q - h * qdot;
    const Eigen::Matrix3d A_dot = (rotation_world_to_body(qp(3), qp(4), qp(5)) -
                                   rotation_world_to_body(qm(3), qm(4), qm(5))) /
                                  (2 * h);
    const Eigen::Matrix3d A = rotation_world_to_body(q(3), q(4), q(5));
    const Eigen::Vector3d omega = angular_rate_map(q(4), q(5)) * qdot.tail<3>();
    ASSERT_TRUE(CompareMatrices(skew(omega), -A_dot * A.transpose(), kFiniteDifferenceTolerance));
  }
}

TEST(OracleKinematics, JacobianDerivativeMatchesFiniteDifference) {
  Sampler s(4);
  const double h = kFiniteDifferenceStep;
  for (int i = 0; i < kSamples; ++i) {
    const Vector6 q = s.q();
    const Vector6 qdot = s.qdot();
    const Matrix6 J_dot_fd = (jacobian(q + h * qdot) - jacobian(q - h * qdot)) / (2 * h);
    ASSERT_TRUE(CompareMatrices(jacobian_derivative(q, qdot), J_dot_fd, kFiniteDifferenceTolerance))
        << "sample " << i;
  }
}

// ---------------------------------------------------------------------------------------------
// Body-frame terms

TEST(OracleBody, RestoringIsGradientOfPotential) {
  const double h = kFiniteDifferenceStep;
  for (const Vehicle& vehicle : test_vehicles()) {
    Sampler s(5);
    double max_moment = 0.0;
    for (int i = 0; i < kSamples; ++i) {
      const Vector6 q = s.q();
      Vector6 grad_fd;
      for (int k = 0; k < 6; ++k) {
        const Vector6 dq = h * Vector6::Unit(k);
        grad_fd(k) =
            (potential_energy(vehicle, q + dq) - potential_energy(vehicle, q - dq)) / (2 * h);
      }
      const Vector6 gen = jacobian(q).transpose() * restoring_vector(vehicle, q);
      ASSERT_TRUE(CompareMatrices(gen, grad_fd, kFiniteDifferenceTolerance)) << "sample " << i;
      max_moment = std::max(max_moment, gen.tail<3>().cwiseAbs().maxCoeff());
    }
    // For the vehicle with r_B != 0 the angular part must have been exercised.
    if (vehicle.r_B.norm() > 0) {
      EXPECT_GT(max_moment, 0.1);
    }
  }
}

TEST(OracleBody, CoriolisIsSkewSymmetric) {
  for (const Vehicle& vehicle : test_vehicles()) {
    Sampler s(6);
    for (int i = 0; i < kSamples; ++i) {
      const Matrix6 C = coriolis_matrix(vehicle, s.qdot());
      ASSERT_TRUE(CompareMatrices(C + C.transpose(), Matrix6::Zero(), kRoundoffTolerance));
    }
  }
}

// Hand values for the seed vehicle (equations.md §8): column s3 pushes +y at x = -0.28 m, so its
// yaw moment is -0.28 N m per N; d1 pushes +z at (0.03, 0.1): moments (0.1, -0.03, 0).
TEST(OracleBody, AllocationHandValues) {
  const Eigen::MatrixXd B = allocation_matrix(micro_auv_table1());
  ASSERT_EQ(B.rows(), 6);
  ASSERT_EQ(B.cols(), 6);
  Vector6 s3, d1;
  s3 << 0, 1, 0, 0, 0, -0.28;
  d1 << 0, 0, 1, 0.1, -0.03, 0;
  EXPECT_TRUE(CompareMatrices(B.col(2), s3, kRoundoffTolerance));
  EXPECT_TRUE(CompareMatrices(B.col(3), d1, kRoundoffTolerance));
  // s1: [cos(-40°), sin(-40°), 0] at (0.06, 0.126, 0); yaw moment = b_x d_y - b_y d_x.
  const double a = -40.0 * Sampler::kPi / 180.0;
  EXPECT_NEAR(B(5, 0), 0.06 * std::sin(a) - 0.126 * std::cos(a), kRoundoffTolerance);
}

// Hand values of paper eq. (19) for the seed vehicle: d_k = quadratic_k |nu_k| nu_k + linear_k
// nu_k, odd in nu (dissipative for either sign).
TEST(OracleBody, DampingHandValues) {
  const Vehicle v = micro_auv_table1();
  Vector6 nu_r, expected;
  nu_r << 0.5, -0.2, 0.1, -1.0, 0.3, 2.0;
  expected << 5.85 * 0.25 + 0.048 * 0.5, -11.98 * 0.04, 21.85 * 0.01 + 0.044 * 0.1, -5.85,
      11.98 * 0.09, 21.85 * 4.0;
  EXPECT_TRUE(CompareMatrices(damping_vector(v, nu_r), expected, kRoundoffTolerance));
  EXPECT_TRUE(CompareMatrices(damping_vector(v, -nu_r), -expected, kRoundoffTolerance));
}

// ---------------------------------------------------------------------------------------------
// Generalized model

TEST(OracleGeneralized, MassMatrixSymmetricPositiveDefinite) {
  for (const Vehicle& vehicle : test_vehicles()) {
    Sampler s(7);
    const Matrix6 Mb = body_mass_matrix(vehicle);
    for (int i = 0; i < kSamples; ++i) {
      const Vector6 q = s.q();
      const Matrix6 M = generalized_dynamics(vehicle, q, s.qdot(), s.current()).M;
      const Matrix6 J = jacobian(q);
      ASSERT_TRUE(CompareMatrices(M, J.transpose() * Mb * J, kRoundoffTolerance));
      ASSERT_TRUE(CompareMatrices(M, M.transpose(), kRoundoffTolerance));
      // Cholesky succeeds iff the symmetric M is positive definite.
      const Eigen::LLT<Matrix6> llt(M);
      ASSERT_EQ(llt.info(), Eigen::Success) << "sample " << i;
      ASSERT_GT(llt.matrixL().toDenseMatrix().diagonal().minCoeff(), 0.0) << "sample " << i;
    }
  }
}

// M is the Hessian of T in qdot: dT/dqdot = M qdot_r (central difference is exact for a
// quadratic up to roundoff).
TEST(OracleGeneralized, MassMatrixIsKineticEnergyHessian) {
  const double h = kFiniteDifferenceStep;
  for (const Vehicle& vehicle : test_vehicles()) {
    Sampler s(8);
    for (int i = 0; i < kSamples; ++i) {
      const Vector6 q = s.q(), qdot = s.qdot();
      const Eigen::Vector3d v_c = s.current();
      Vector6 dT_dqdot;
      for (int k = 0; k < 6; ++k) {
        const Vector6 dv = h * Vector6::Unit(k);
        dT_dqdot(k) = (kinetic_energy(vehicle, q, qdot + dv, v_c) -
                       kinetic_energy(vehicle, q, qdot - dv, v_c)) /
                      (2 * h);
      }
      Vector6 qdot_r = qdot;
      qdot_r.head<3>() -= v_c;
      const Matrix6 M = generalized_dynamics(vehicle, q, qdot, v_c).M;
      ASSERT_TRUE(CompareMatrices(M * qdot_r, dT_dqdot, kFiniteDifferenceTolerance))
          << "sample " << i;
    }
  }
}

TEST(OracleGeneralized, ForwardDynamicsRoutesAgree) {
  for (const Vehicle& vehicle : test_vehicles()) {
    Sampler s(9);
    for (int i = 0; i < kSamples; ++i) {
      const Vector6 q = s.q(), qdot = s.qdot();
      const Eigen::Vector3d v_c = s.current();
      const Eigen::VectorXd tau = s.tau(vehicle.thrusters.size());
      ASSERT_TRUE(CompareMatrices(forward_dynamics(vehicle, q, qdot, v_c, tau),
                                  forward_dynamics_body(vehicle, q, qdot, v_c, tau),
                                  kForwardDynamicsTolerance))
          << "sample " << i;
    }
  }
}

TEST(OracleGeneralized, ForwardDynamicsRejectsWrongTauSize) {
  const Vehicle vehicle = micro_auv_table1();
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(5);
  EXPECT_THROW(
      forward_dynamics(vehicle, Vector6::Zero(), Vector6::Zero(), Eigen::Vector3d::Zero(), tau),
      std::invalid_argument);
  EXPECT_THROW(forward_dynamics_body(vehicle, Vector6::Zero(), Vector6::Zero(),
                                     Eigen::Vector3d::Zero(), tau),
               std::invalid_argument);
}

// Level and at rest, no thrust, no current: only net buoyancy acts, on heave alone.
TEST(OracleGeneralized, HeaveAtRestLevel) {
  const Vehicle v = micro_auv_table1();
  const double expected_zddot = (v.m * v.g - v.rho * v.volume * v.g) / (v.m + v.added_mass.z());
  EXPECT_LT(expected_zddot,
            0.0);  // equations.md §8: the seed vehicle is positively buoyant (rises)
  Sampler s(10);
  for (int i = 0; i < 100; ++i) {
    Vector6 q = s.q();
    q(3) = 0.0;
    q(4) = 0.0;  // level; any position and heading
    Vector6 expected = Vector6::Zero();
    expected(2) = expected_zddot;
    const Eigen::VectorXd tau = Eigen::VectorXd::Zero(6);
    ASSERT_TRUE(
        CompareMatrices(forward_dynamics(v, q, Vector6::Zero(), Eigen::Vector3d::Zero(), tau),
                        expected, kRoundoffTolerance));
    ASSERT_TRUE(
        CompareMatrices(forward_dynamics_body(v, q, Vector6::Zero(), Eigen::Vector3d::Zero(), tau),
                        expected, kRoundoffTolerance));
  }
}

// Drifting with the current (qdot = [v_c; 0]): no relative motion, so no Coriolis or damping,
// H is the restoring term alone. The control case (vehicle still, current on) must differ.
TEST(OracleGeneralized, AtRestRelativeToCurrentOnlyRestoring) {
  for (const Vehicle& vehicle : test_vehicles()) {
    Sampler s(11);
    for (int i = 0; i < kSamples; ++i) {
      const Vector6 q = s.q();
      const Eigen::Vector3d v_c = s.current();
      Vector6 qdot = Vector6::Zero();
      qdot.head<3>() = v_c;
      const Vector6 restoring = jacobian(q).transpose() * restoring_vector(vehicle, q);
      ASSERT_TRUE(CompareMatrices(generalized_dynamics(vehicle, q, qdot, v_c).H, restoring,
                                  kRoundoffTolerance));
      if (v_c.norm() > 0.5) {
        const Vector6 H_still = generalized_dynamics(vehicle, q, Vector6::Zero(), v_c).H;
        ASSERT_FALSE(CompareMatrices(H_still, restoring, 1e-3));
      }
    }
  }
}

// Power balance without current: d/dt (T + V) = nu^T (B tau - d(nu)) (C(nu) is skew, so the
// Coriolis terms do no work; g does the work -dV/dt). dE/dt along the motion is evaluated by
// central differences of the energy functions: dT/dq . qdot + dT/dqdot . qddot + dV/dq . qdot.
TEST(OracleGeneralized, PowerBalance) {
  const double h = kEnergyStep;
  const Eigen::Vector3d no_current = Eigen::Vector3d::Zero();
  for (const Vehicle& vehicle : test_vehicles()) {
    Sampler s(12);
    for (int i = 0; i < kSamples; ++i) {
      const Vector6 q = s.q(), qdot = s.qdot();
      const Eigen::VectorXd tau = s.tau(vehicle.thrusters.size());
      const Vector6 qddot = forward_dynamics(vehicle, q, qdot, no_current, tau);

      const double dT_dq = (kinetic_energy(vehicle, q + h * qdot, qdot, no_current) -
                            kinetic_energy(vehicle, q - h * qdot, qdot, no_current)) /
                           (2 * h);
      const double dT_dqdot = (kinetic_energy(vehicle, q, qdot + h * qddot, no_current) -
                               kinetic_energy(vehicle, q, qdot - h * qddot, no_current)) /
                              (2 * h);
      const double dV_dq =
          (potential_energy(vehicle, q + h * qdot) - potential_energy(vehicle, q - h * qdot)) /
          (2 * h);
      const double dE_dt = dT_dq + dT_dqdot + dV_dq;

      const Vector6 nu = jacobian(q) * qdot;
      const double power = nu.dot(allocation_matrix(vehicle) * tau - damping_vector(vehicle, nu));
      const double scale = std::abs(dT_dq) + std::abs(dT_dqdot) + std::abs(dV_dq) + std::abs(power);
      ASSERT_NEAR(dE_dt, power, kEnergyTolerance * std::max(1.0, scale)) << "sample " << i;
    }
  }
}

// Lagrange's equations (paper eq. 24, equations.md §3 eq. 29) from the oracle's own energies:
//   d/dt(dT/dqdot) - dT/dq + dV/dq + J^T d(nu_r) = S tau,  dT/dqdot = M(q) qdot_r,
// so H = Mdot qdot_r - dT/dq + dV/dq + J^T d(nu_r), Mdot = dM/dq . qdot by central differences.
// This is the route the generator takes; agreement here shows that the body-frame model with
// C(nu_r) and Jdot qdot_r is the same physics, current included.
TEST(OracleGeneralized, MatchesLagrangeFromEnergies) {
  const double h = kEnergyStep;
  for (const Vehicle& vehicle : test_vehicles()) {
    Sampler s(13);
    for (int i = 0; i < kSamples; ++i) {
      const Vector6 q = s.q(), qdot = s.qdot();
      const Eigen::Vector3d v_c = s.current();
      Vector6 qdot_r = qdot;
      qdot_r.head<3>() -= v_c;

      const Matrix6 M_dot = (generalized_dynamics(vehicle, q + h * qdot, qdot, v_c).M -
                             generalized_dynamics(vehicle, q - h * qdot, qdot, v_c).M) /
                            (2 * h);
      Vector6 dT_dq, dV_dq;
      for (int k = 0; k < 6; ++k) {
        const Vector6 dq = h * Vector6::Unit(k);
        dT_dq(k) = (kinetic_energy(vehicle, q + dq, qdot, v_c) -
                    kinetic_energy(vehicle, q - dq, qdot, v_c)) /
                   (2 * h);
        dV_dq(k) =
            (potential_energy(vehicle, q + dq) - potential_energy(vehicle, q - dq)) / (2 * h);
      }
      const Matrix6 J = jacobian(q);
      const Vector6 H_lagrange =
          M_dot * qdot_r - dT_dq + dV_dq + J.transpose() * damping_vector(vehicle, J * qdot_r);
      ASSERT_TRUE(CompareMatrices(generalized_dynamics(vehicle, q, qdot, v_c).H, H_lagrange,
                                  kEnergyTolerance))
          << "sample " << i;
    }
  }
}

// Spec §8 sanity: weight 24.5 N < buoyancy 25.3 N.
TEST(OracleVehicle, Table1Values) {
  const Vehicle v = micro_auv_table1();
  EXPECT_NEAR(v.m * v.g, 24.525, 1e-12);
  EXPECT_NEAR(v.rho * v.volume * v.g, 25.3098, 1e-9);
  EXPECT_NEAR(v.added_mass.x(), 0.9, 1e-15);
  EXPECT_NEAR(v.added_inertia.z(), 1.15 * 0.0021, 1e-15);
  ASSERT_EQ(v.thrusters.size(), 6u);
  for (const Thruster& t : v.thrusters) EXPECT_NEAR(t.direction.norm(), 1.0, 1e-15);
}

}  // namespace
}  // namespace remora::oracle
