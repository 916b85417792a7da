// Hand-computable cases of the generated model, with the expected values computed here from the
// Params fields (nothing hard-coded):
//   - at rest and level, the net buoyancy accelerates the vehicle in heave by
//     (m g - rho Vol g) / (m + m_az); the seed is positively buoyant, so it rises (qddot_z < 0);
//   - a pure surge thrust (S^+ [F 0 0 0 0 0], and for the seed s1 = s2 with zero yaw moment)
//     from rest at q = 0 gives surge only: F / (m + m_ax), no sway, heave, roll, pitch or yaw;
//   - the allocation S(0) has rank 6 for every vehicle;
//   - the BlueROV2 Heavy: at rest it sinks by its net weight; its S(0) is 6x8 with
//     rank 6 (over-actuated, a two-dimensional null space, one direction of which is the
//     vertical thrusters' "twist" +t5 -t6 -t7 +t8); the four horizontal thrusters pushing forward
//     give surge and, being 8.5 cm below the CG, a pitch moment, and nothing else; the four
//     vertical ones give heave only.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>

#include "oracle/pseudo_inverse.h"
#include "test_support.h"

namespace remora::test {
namespace {

constexpr double kSurgeForce = 5.0;  // [N]

/// (m g - rho Vol g) / (m + m_az) [m/s^2], z down: > 0 sinks, < 0 rises.
template <typename ParamsT>
double NetBuoyancyHeaveAcceleration(const ParamsT& p) {
  return (p.m * p.g - p.rho * p.volume * p.g) / (p.m + p.m_az);
}

TEST(HandCases, SeedAtRestAndLevelRisesByNetBuoyancy) {
  using Model = MicroAuv::Model;
  const MicroAuv::Params p{};
  const double expected_z = NetBuoyancyHeaveAcceleration(p);
  std::cout << "[ measured ] micro_auv: m g = " << p.m * p.g
            << " N, rho Vol g = " << p.rho * p.volume * p.g
            << " N, expected qddot_z = " << expected_z << " m/s^2" << '\n';
  ASSERT_LT(expected_z, 0.0) << "the seed vehicle is positively buoyant (equations.md §8)";

  RandomStateGenerator rng;
  for (int k = 0; k < 20; ++k) {
    // Level (phi = theta = 0), at rest, at any position and heading; k = 0 is q = 0.
    Vector6 q = Vector6::Zero();
    if (k > 0) {
      q = rng.Configuration();
      q(3) = q(4) = 0.0;
    }
    SCOPED_TRACE(::testing::Message() << "q = " << q.transpose());
    Vector6 qddot;
    Model::forward_dynamics(p, q, Vector6::Zero(), Vector3::Zero(), MicroAuv::ThrustVector::Zero(),
                            &qddot);
    EXPECT_LT(qddot(2), 0.0) << "a positively buoyant vehicle must rise (z is down)";
    Vector6 expected = Vector6::Zero();
    expected(2) = expected_z;
    EXPECT_TRUE(CompareMatrices(qddot, expected, kClosedFormTolerance, 0.0));
  }
}

TEST(HandCases, TiltedAuvAtRestAndLevelHeaveByNetBuoyancy) {
  // Non-zero r_B_x, r_B_y give pitch/roll restoring moments at level, but M is block diagonal
  // at level (CM origin), so heave still sees only the net buoyancy.
  using Model = TiltedAuv::Model;
  const TiltedAuv::Params p{};
  Vector6 qddot;
  Model::forward_dynamics(p, Vector6::Zero(), Vector6::Zero(), Vector3::Zero(),
                          TiltedAuv::ThrustVector::Zero(), &qddot);
  const double expected_z = NetBuoyancyHeaveAcceleration(p);
  EXPECT_TRUE(
      CompareScalars(qddot(2), expected_z, std::abs(expected_z), kClosedFormTolerance, 0.0));
  EXPECT_EQ(std::signbit(qddot(2)), std::signbit(p.m - p.rho * p.volume));
  EXPECT_LT(std::abs(qddot(0)) + std::abs(qddot(1)), kClosedFormTolerance * std::abs(expected_z));
  std::cout << "[ measured ] tilted_auv: qddot at rest, level = " << qddot.transpose()
            << " (expected heave " << expected_z << ")" << '\n';
}

TEST(HandCases, BlueRov2HeavyAtRestAndLevelSinksByNetWeight) {
  // [vB22] Table A1: W = m g = 132.6 N > B = rho Vol g = 131.6 N, and M is block diagonal at
  // level (CM origin, r_B on the z axis), so heave sees only the net weight: it sinks.
  using Model = BlueRov2Heavy::Model;
  const BlueRov2Heavy::Params p{};
  const double expected_z = NetBuoyancyHeaveAcceleration(p);
  ASSERT_GT(expected_z, 0.0) << "the BlueROV2 Heavy of Table A1 is 0.98 N heavy";
  RandomStateGenerator rng;
  for (int k = 0; k < 20; ++k) {
    Vector6 q = Vector6::Zero();
    if (k > 0) {
      q = rng.Configuration();
      q(3) = q(4) = 0.0;
    }
    SCOPED_TRACE(::testing::Message() << "q = " << q.transpose());
    Vector6 qddot;
    Model::forward_dynamics(p, q, Vector6::Zero(), Vector3::Zero(),
                            BlueRov2Heavy::ThrustVector::Zero(), &qddot);
    EXPECT_GT(qddot(2), 0.0) << "a negatively buoyant vehicle must sink (z is down)";
    Vector6 expected = Vector6::Zero();
    expected(2) = expected_z;
    EXPECT_TRUE(CompareMatrices(qddot, expected, kClosedFormTolerance, 0.0));
  }
  std::cout << "[ measured ] bluerov2_heavy: m g - rho Vol g = "
            << p.m * p.g - p.rho * p.volume * p.g << " N, qddot_z at rest = " << expected_z
            << " m/s^2" << '\n';
}

// qddot(tau) - qddot(0) from rest at q = 0 must be [F/(m + m_ax), 0, 0, 0, 0, 0]: the thrust
// adds surge only (the buoyancy part, removed by the difference, is checked above).
template <typename V>
void CheckPureSurge(const typename V::Params& p, const typename V::ThrustVector& tau,
                    double force) {
  using Model = typename V::Model;
  Vector6 qddot, qddot_unforced;
  Model::forward_dynamics(p, Vector6::Zero(), Vector6::Zero(), Vector3::Zero(), tau, &qddot);
  Model::forward_dynamics(p, Vector6::Zero(), Vector6::Zero(), Vector3::Zero(),
                          V::ThrustVector::Zero(), &qddot_unforced);
  const Vector6 thrust_part = qddot - qddot_unforced;
  const double expected_surge = force / (p.m + p.m_ax);
  std::cout << "[ measured ] " << V::kName << ": tau = " << tau.transpose()
            << ", qddot(tau) - qddot(0) = " << thrust_part.transpose() << '\n';
  EXPECT_TRUE(
      CompareScalars(thrust_part(0), expected_surge, expected_surge, kClosedFormTolerance, 0.0));
  // Sway, heave, roll, pitch and yaw: |.| < 1e-12 relative to the surge acceleration.
  for (int i = 1; i < 6; ++i) {
    EXPECT_LT(std::abs(thrust_part(i)), kClosedFormTolerance * expected_surge)
        << "axis " << i << ": " << thrust_part(i);
  }
}

template <typename V>
typename V::ThrustVector SurgeAllocation(const typename V::Params& p, double force) {
  typename V::InputMatrix S;
  V::Model::input_matrix(p, Vector6::Zero(), &S);
  Vector6 wrench = Vector6::Zero();
  wrench(0) = force;
  // Minimum-norm solution = S^+ wrench (S has full row rank, checked below).
  const Eigen::MatrixXd S_dyn = S;
  typename V::ThrustVector tau =
      Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(S_dyn).solve(wrench);
  EXPECT_TRUE(CompareMatrices(Vector6(S * tau), wrench, kClosedFormTolerance, 0.0))
      << "S S^+ w != w";
  return tau;
}

TEST(HandCases, SeedPureSurgeFromPseudoInverse) {
  const MicroAuv::Params p{};
  CheckPureSurge<MicroAuv>(p, SurgeAllocation<MicroAuv>(p, kSurgeForce), kSurgeForce);
}

TEST(HandCases, TiltedAuvPureSurgeFromPseudoInverse) {
  const TiltedAuv::Params p{};
  CheckPureSurge<TiltedAuv>(p, SurgeAllocation<TiltedAuv>(p, kSurgeForce), kSurgeForce);
}

TEST(HandCases, BlueRov2HeavyPureSurgeFromPseudoInverse) {
  // The horizontal thrusters alone would pitch the vehicle (see below): the minimum-norm
  // allocation uses the vertical ones to cancel that moment.
  const BlueRov2Heavy::Params p{};
  CheckPureSurge<BlueRov2Heavy>(p, SurgeAllocation<BlueRov2Heavy>(p, kSurgeForce), kSurgeForce);
}

TEST(HandCases, BlueRov2HeavyHorizontalAndVerticalGroups) {
  // Closed forms from the Params fields. t1..t4 at (±b_x, ±b_y, b_z) with directions at ±45° and
  // ±135°: thrusts (+f, +f, -f, -f) add 4 f cos(45°) of surge; each force acts b_z below the CG,
  // so the pitch moment is b_z times the surge force; sway, heave, roll and yaw cancel.
  // t5..t8 all thrust along -z: f each gives heave -4 f and no moment (symmetric positions).
  const BlueRov2Heavy::Params p{};
  ASSERT_EQ(p.t1_b_z, p.t4_b_z);
  ASSERT_EQ(p.t1_b_x, -p.t3_b_x);
  ASSERT_EQ(p.t1_b_y, -p.t2_b_y);
  BlueRov2Heavy::InputMatrix S;
  BlueRov2Heavy::Model::input_matrix(p, Vector6::Zero(), &S);
  const double f = 3.0;  // [N] each
  BlueRov2Heavy::ThrustVector tau = BlueRov2Heavy::ThrustVector::Zero();
  tau << f, f, -f, -f, 0, 0, 0, 0;
  const double surge = 2.0 * f * (p.t1_d_x + p.t2_d_x);
  Vector6 expected = Vector6::Zero();
  expected(0) = surge;
  expected(4) = p.t1_b_z * surge;  // M = z F_x for a force F_x applied b_z below the CG
  std::cout << "[ measured ] bluerov2_heavy: S(0) (+f,+f,-f,-f,0,0,0,0) = "
            << Vector6(S * tau).transpose() << '\n';
  EXPECT_TRUE(CompareMatrices(Vector6(S * tau), expected, kClosedFormTolerance, 0.0));
  tau << 0, 0, 0, 0, f, f, f, f;
  expected.setZero();
  expected(2) = -4.0 * f;
  EXPECT_TRUE(CompareMatrices(Vector6(S * tau), expected, kClosedFormTolerance, 0.0));
}

TEST(HandCases, SeedEqualS1S2ThrustIsPureSurge) {
  // s1 and s2 are mirror images about the x-z plane (b_y = ±0.126, a = ∓40°): equal thrusts
  // cancel in sway and in yaw, leaving 2 f cos(40°) of surge.
  const MicroAuv::Params p{};
  ASSERT_EQ(p.s1_b_y, -p.s2_b_y);
  ASSERT_EQ(p.s1_d_y, -p.s2_d_y);
  const double f = 2.0;  // [N] each
  MicroAuv::ThrustVector tau = MicroAuv::ThrustVector::Zero();
  tau(0) = f;  // s1
  tau(1) = f;  // s2
  CheckPureSurge<MicroAuv>(p, tau, f * (p.s1_d_x + p.s2_d_x));
}

template <typename V>
void CheckRankSix(const Vector6& q) {
  const typename V::Params p{};
  typename V::InputMatrix S;
  V::Model::input_matrix(p, q, &S);
  const Eigen::VectorXd sv = oracle::singular_values(S);
  std::cout << "[ measured ] " << V::kName << ": singular values of S(" << q.transpose()
            << ") = " << sv.transpose() << ", ratio " << sv(5) / sv(0) << '\n';
  ASSERT_EQ(sv.size(), 6);
  EXPECT_GT(sv(5), kRankThreshold * sv(0)) << "S has rank < 6";
}

TEST(HandCases, SeedAllocationHasRankSix) { CheckRankSix<MicroAuv>(Vector6::Zero()); }
TEST(HandCases, TiltedAuvAllocationHasRankSix) { CheckRankSix<TiltedAuv>(Vector6::Zero()); }

TEST(HandCases, BlueRov2HeavyAllocationHasRankSixAndIsOverActuated) {
  static_assert(BlueRov2Heavy::kNumThrusters == 8, "the BlueROV2 Heavy has eight thrusters");
  static_assert(BlueRov2Heavy::InputMatrix::RowsAtCompileTime == 6 &&
                    BlueRov2Heavy::InputMatrix::ColsAtCompileTime == 8,
                "S is 6x8");
  CheckRankSix<BlueRov2Heavy>(Vector6::Zero());
  // Over-actuated: rank 6 < 8 columns, so S has a null space of dimension 8 - 6 = 2.
  const BlueRov2Heavy::Params p{};
  BlueRov2Heavy::InputMatrix S;
  BlueRov2Heavy::Model::input_matrix(p, Vector6::Zero(), &S);
  const Eigen::MatrixXd S_dyn = S;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(S_dyn);
  lu.setThreshold(kRankThreshold);
  EXPECT_EQ(lu.rank(), 6);
  EXPECT_EQ(lu.dimensionOfKernel(), 2);
  // One null direction by symmetry: the vertical thrusters' twist +t5 -t6 -t7 +t8 (diagonal
  // pairs, equal and opposite) produces no force and no moment.
  BlueRov2Heavy::ThrustVector twist;
  twist << 0, 0, 0, 0, 1, -1, -1, 1;
  EXPECT_LT(Vector6(S * twist).cwiseAbs().maxCoeff(), kClosedFormTolerance * S.norm());
  // And rank 6 holds at other attitudes too (S(q) = J(q)^T S(0), J invertible for |theta| < pi/2).
  RandomStateGenerator rng;
  for (int k = 0; k < 5; ++k) CheckRankSix<BlueRov2Heavy>(rng.Configuration());
}

}  // namespace
}  // namespace remora::test
