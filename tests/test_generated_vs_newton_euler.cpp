// The Lagrange-generated model against the hand-written Newton–Euler oracle (docs/model.md,
// "How the generated model is verified": check a generated quantity against a different algorithm).
//
// For every generated vehicle (the seed micro_auv; tilted_auv: seven thrusters, non-zero r_B,
// a thruster tilted out of the body planes; bluerov2_heavy: a real vehicle of 13.5 kg, eight
// thrusters), at kSamples seeded random states:
//   generated M, H, S (dynamics) and qddot (forward_dynamics) == oracle's, to kOracleTolerance
//   relative to the matrix norm plus kAbsoluteFloor; inverse_dynamics == the oracle's
//   M qddot + H, and == its S tau at its own forward dynamics;
// the forms that take EulerTrig read the attitude only from it (== the oracle at the trig's
// angles); and the generated entry points agree with each other: mass_matrix / bias_vector /
// input_matrix with dynamics' outputs (kSameCodeTolerance), with null output pointers accepted.
#include <gtest/gtest.h>

#include <limits>

#include "test_support.h"

namespace remora::test {
namespace {

// The brief: 1000 seeded random states per vehicle.
constexpr int kSamples = 1000;

template <typename Vehicle>
class GeneratedVsNewtonEuler : public ::testing::Test {};
TYPED_TEST_SUITE(GeneratedVsNewtonEuler, AllVehicles, VehicleName);

// The converter feeds every other comparison: it must reproduce Table 1 as the oracle types it
// by hand (equations.md §8) from the seed's generated Params defaults.
TEST(ToOracleVehicle, SeedDefaultsEqualTable1TypedByHand) {
  const oracle::Vehicle from_params = MicroAuv::Oracle(MicroAuv::Params{});
  const oracle::Vehicle table1 = oracle::micro_auv_table1();
  // Values typed as products (0.36 * 2.5) in the oracle vs decimals in the file: 1 ulp apart.
  constexpr double kTol = 1e-15;
  EXPECT_NEAR(from_params.m, table1.m, kTol);
  EXPECT_TRUE(CompareMatrices(from_params.inertia, table1.inertia, kTol, 0.0));
  EXPECT_TRUE(CompareMatrices(from_params.added_mass, table1.added_mass, kTol, 0.0));
  EXPECT_TRUE(CompareMatrices(from_params.added_inertia, table1.added_inertia, kTol, 0.0));
  EXPECT_EQ(from_params.rho, table1.rho);
  EXPECT_EQ(from_params.g, table1.g);
  EXPECT_EQ(from_params.volume, table1.volume);
  EXPECT_TRUE(CompareMatrices(from_params.r_B, table1.r_B, 0.0, 0.0));
  EXPECT_TRUE(CompareMatrices(from_params.linear_damping, table1.linear_damping, 0.0, 0.0));
  EXPECT_TRUE(CompareMatrices(from_params.quadratic_damping, table1.quadratic_damping, 0.0, 0.0));
  ASSERT_EQ(from_params.thrusters.size(), table1.thrusters.size());
  for (std::size_t i = 0; i < table1.thrusters.size(); ++i) {
    SCOPED_TRACE(std::string(MicroAuv::kThrusterNames[i]));
    EXPECT_TRUE(
        CompareMatrices(from_params.thrusters[i].position, table1.thrusters[i].position, 0.0, 0.0));
    EXPECT_TRUE(CompareMatrices(from_params.thrusters[i].direction, table1.thrusters[i].direction,
                                kTol, 0.0));
  }
}

TYPED_TEST(GeneratedVsNewtonEuler, MHSAndQddotAgreeAtRandomStates) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename V::Params p{};
  const oracle::Vehicle vehicle = V::Oracle(p);
  RandomStateGenerator rng;

  WorstError worst_M("M error/(|M|+floor)"), worst_H("H error/(|H|+floor)"),
      worst_S("S error/(|S|+floor)"), worst_qddot("qddot error/(|qddot|+floor)");
  for (int k = 0; k < kSamples; ++k) {
    const auto s = rng.template State<V::kNumThrusters>();
    SCOPED_TRACE(::testing::Message()
                 << V::kName << " sample " << k << ", q = " << s.q.transpose()
                 << ", qdot = " << s.qdot.transpose() << ", v_c_w = " << s.v_c_w.transpose());
    Matrix6 M;
    Vector6 H, qddot;
    typename V::InputMatrix S;
    Model::dynamics(p, s.q, s.qdot, s.v_c_w, &M, &H, &S);
    Model::forward_dynamics(p, s.q, s.qdot, s.v_c_w, s.tau, &qddot);

    const oracle::Generalized expected =
        oracle::generalized_dynamics(vehicle, s.q, s.qdot, s.v_c_w);
    const Vector6 expected_qddot =
        oracle::forward_dynamics(vehicle, s.q, s.qdot, s.v_c_w, Eigen::VectorXd(s.tau));

    ComparisonStats st;
    ASSERT_TRUE(CompareMatrices(M, expected.M, kOracleTolerance, kAbsoluteFloor, &st)) << "M";
    worst_M.Update(st.normalized_error, k);
    ASSERT_TRUE(CompareMatrices(H, expected.H, kOracleTolerance, kAbsoluteFloor, &st)) << "H";
    worst_H.Update(st.normalized_error, k);
    ASSERT_TRUE(CompareMatrices(S, expected.S, kOracleTolerance, kAbsoluteFloor, &st)) << "S";
    worst_S.Update(st.normalized_error, k);
    ASSERT_TRUE(CompareMatrices(qddot, expected_qddot, kOracleTolerance, kAbsoluteFloor, &st))
        << "qddot";
    worst_qddot.Update(st.normalized_error, k);
  }
  worst_M.Report(kOracleTolerance);
  worst_H.Report(kOracleTolerance);
  worst_S.Report(kOracleTolerance);
  worst_qddot.Report(kOracleTolerance);
}

// inverse_dynamics (M qddot + H in one function, what the controller's eq. (43) evaluates)
// against the oracle's M qddot + H at random accelerations, and the round trip through the
// oracle's forward dynamics: at the oracle's qddot(tau), tau_gen must be the oracle's S tau.
TYPED_TEST(GeneratedVsNewtonEuler, InverseDynamicsAgreesWithTheOracle) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename Model::PreparedParams p{typename V::Params{}};
  const oracle::Vehicle vehicle = V::Oracle(p.params());
  RandomStateGenerator rng;
  WorstError worst("tau_gen error/(|tau_gen|+floor)"), worst_trip("S tau error/(|S tau|+floor)");
  for (int k = 0; k < kSamples; ++k) {
    const auto s = rng.template State<V::kNumThrusters>();
    Vector6 a;
    for (int i = 0; i < 6; ++i) a(i) = rng.Uniform(-5.0, 5.0);
    SCOPED_TRACE(::testing::Message()
                 << V::kName << " sample " << k << ", q = " << s.q.transpose()
                 << ", qdot = " << s.qdot.transpose() << ", qddot = " << a.transpose());
    const oracle::Generalized o = oracle::generalized_dynamics(vehicle, s.q, s.qdot, s.v_c_w);
    Vector6 tau_gen;
    Model::inverse_dynamics(p, s.q, s.qdot, s.v_c_w, a, &tau_gen);
    ComparisonStats st;
    ASSERT_TRUE(
        CompareMatrices(tau_gen, Vector6(o.M * a + o.H), kOracleTolerance, kAbsoluteFloor, &st))
        << "M qddot + H";
    worst.Update(st.normalized_error, k);

    const Vector6 qddot =
        oracle::forward_dynamics(vehicle, s.q, s.qdot, s.v_c_w, Eigen::VectorXd(s.tau));
    Model::inverse_dynamics(p, s.q, s.qdot, s.v_c_w, qddot, &tau_gen);
    ASSERT_TRUE(CompareMatrices(tau_gen, Vector6(o.S * Eigen::VectorXd(s.tau)), kOracleTolerance,
                                kAbsoluteFloor, &st))
        << "round trip";
    worst_trip.Update(st.normalized_error, k);
  }
  worst.Report(kOracleTolerance);
  worst_trip.Report(kOracleTolerance);
}

// The forms that take the sines and cosines of the angles (EulerTrig, what the plant's first
// stage and the controller pass) read the attitude only through them: given q's positions with
// the trig of other angles, they equal the oracle at those other angles.
TYPED_TEST(GeneratedVsNewtonEuler, TrigFormsReadTheAttitudeOnlyFromTheirTrig) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename Model::PreparedParams p{typename V::Params{}};
  const oracle::Vehicle vehicle = V::Oracle(p.params());
  RandomStateGenerator rng;
  WorstError worst("trig forms' error/(|oracle|+floor)");
  for (int k = 0; k < kSamples / 4; ++k) {
    const auto s = rng.template State<V::kNumThrusters>();
    const auto other = rng.template State<V::kNumThrusters>();
    Vector6 q_other = s.q;
    q_other.template tail<3>() = other.q.template tail<3>();
    const typename Model::EulerTrig trig = Model::euler_trig(q_other);
    SCOPED_TRACE(::testing::Message()
                 << V::kName << " sample " << k << ", q = " << s.q.transpose()
                 << ", angles of trig = " << q_other.template tail<3>().transpose());
    Matrix6 M;
    Vector6 H, qddot, tau_gen, a;
    for (int i = 0; i < 6; ++i) a(i) = rng.Uniform(-5.0, 5.0);
    typename V::InputMatrix S;
    Model::dynamics(p, s.q, trig, s.qdot, s.v_c_w, &M, &H, &S);
    Model::forward_dynamics(p, s.q, trig, s.qdot, s.v_c_w, s.tau, &qddot);
    Model::inverse_dynamics(p, s.q, trig, s.qdot, s.v_c_w, a, &tau_gen);
    const oracle::Generalized o = oracle::generalized_dynamics(vehicle, q_other, s.qdot, s.v_c_w);
    const Vector6 expected_qddot =
        oracle::forward_dynamics(vehicle, q_other, s.qdot, s.v_c_w, Eigen::VectorXd(s.tau));
    ComparisonStats st;
    ASSERT_TRUE(CompareMatrices(M, o.M, kOracleTolerance, kAbsoluteFloor, &st)) << "M";
    worst.Update(st.normalized_error, k);
    ASSERT_TRUE(CompareMatrices(H, o.H, kOracleTolerance, kAbsoluteFloor, &st)) << "H";
    worst.Update(st.normalized_error, k);
    ASSERT_TRUE(CompareMatrices(S, o.S, kOracleTolerance, kAbsoluteFloor, &st)) << "S";
    worst.Update(st.normalized_error, k);
    ASSERT_TRUE(CompareMatrices(qddot, expected_qddot, kOracleTolerance, kAbsoluteFloor, &st))
        << "qddot";
    worst.Update(st.normalized_error, k);
    ASSERT_TRUE(
        CompareMatrices(tau_gen, Vector6(o.M * a + o.H), kOracleTolerance, kAbsoluteFloor, &st))
        << "M qddot + H";
    worst.Update(st.normalized_error, k);
  }
  worst.Report(kOracleTolerance);
}

// mass_matrix, bias_vector and input_matrix are the same expressions as dynamics' M, H, S with a
// separate CSE pass: they must agree to a few ulps (kSameCodeTolerance relative to the norm).
TYPED_TEST(GeneratedVsNewtonEuler, SeparateFunctionsEqualDynamicsOutputs) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename V::Params p{};
  RandomStateGenerator rng;

  int bitwise_M = 0, bitwise_H = 0, bitwise_S = 0;
  WorstError worst("separate vs dynamics error/|.|");
  for (int k = 0; k < kSamples; ++k) {
    const auto s = rng.template State<V::kNumThrusters>();
    SCOPED_TRACE(::testing::Message() << V::kName << " sample " << k);
    Matrix6 M, M_alone;
    Vector6 H, H_alone;
    typename V::InputMatrix S, S_alone;
    Model::dynamics(p, s.q, s.qdot, s.v_c_w, &M, &H, &S);
    Model::mass_matrix(p, s.q, &M_alone);
    Model::bias_vector(p, s.q, s.qdot, s.v_c_w, &H_alone);
    Model::input_matrix(p, s.q, &S_alone);

    ComparisonStats st;
    ASSERT_TRUE(CompareMatrices(M_alone, M, kSameCodeTolerance, 0.0, &st)) << "mass_matrix";
    worst.Update(st.normalized_error, k);
    ASSERT_TRUE(CompareMatrices(H_alone, H, kSameCodeTolerance, 0.0, &st)) << "bias_vector";
    worst.Update(st.normalized_error, k);
    ASSERT_TRUE(CompareMatrices(S_alone, S, kSameCodeTolerance, 0.0, &st)) << "input_matrix";
    worst.Update(st.normalized_error, k);
    bitwise_M += (M_alone.array() == M.array()).all() ? 1 : 0;
    bitwise_H += (H_alone.array() == H.array()).all() ? 1 : 0;
    bitwise_S += (S_alone.array() == S.array()).all() ? 1 : 0;
  }
  worst.Report(kSameCodeTolerance);
  std::cout << "[ measured ] bitwise-equal samples of " << kSamples << ": M " << bitwise_M << ", H "
            << bitwise_H << ", S " << bitwise_S << '\n';
}

// Outputs are written through pointers that may be null (docs/model.md, "The generator"): asking
// for one output gives exactly what the dedicated function gives, and null pointers are skipped.
TYPED_TEST(GeneratedVsNewtonEuler, NullOutputPointersAreAccepted) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename V::Params p{};
  RandomStateGenerator rng;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  for (int k = 0; k < 50; ++k) {
    const auto s = rng.template State<V::kNumThrusters>();
    SCOPED_TRACE(::testing::Message() << V::kName << " sample " << k);
    Matrix6 M_full;
    Vector6 H_full;
    typename V::InputMatrix S_full;
    Model::dynamics(p, s.q, s.qdot, s.v_c_w, &M_full, &H_full, &S_full);

    // Each output alone; prefilled with NaN so that an unwritten entry fails the comparison.
    Matrix6 M = Matrix6::Constant(kNaN);
    Model::dynamics(p, s.q, s.qdot, s.v_c_w, &M, nullptr, nullptr);
    EXPECT_TRUE(CompareMatrices(M, M_full, kSameCodeTolerance, 0.0)) << "M only";
    Vector6 H = Vector6::Constant(kNaN);
    Model::dynamics(p, s.q, s.qdot, s.v_c_w, nullptr, &H, nullptr);
    EXPECT_TRUE(CompareMatrices(H, H_full, kSameCodeTolerance, 0.0)) << "H only";
    typename V::InputMatrix S = V::InputMatrix::Constant(kNaN);
    Model::dynamics(p, s.q, s.qdot, s.v_c_w, nullptr, nullptr, &S);
    EXPECT_TRUE(CompareMatrices(S, S_full, kSameCodeTolerance, 0.0)) << "S only";

    // Two of three.
    M.setConstant(kNaN);
    H.setConstant(kNaN);
    Model::dynamics(p, s.q, s.qdot, s.v_c_w, &M, &H, nullptr);
    EXPECT_TRUE(CompareMatrices(M, M_full, kSameCodeTolerance, 0.0)) << "M and H";
    EXPECT_TRUE(CompareMatrices(H, H_full, kSameCodeTolerance, 0.0)) << "M and H";

    // Nothing requested: every entry point must return without touching memory.
    Model::dynamics(p, s.q, s.qdot, s.v_c_w, nullptr, nullptr, nullptr);
    Model::mass_matrix(p, s.q, nullptr);
    Model::bias_vector(p, s.q, s.qdot, s.v_c_w, nullptr);
    Model::input_matrix(p, s.q, nullptr);
    Model::forward_dynamics(p, s.q, s.qdot, s.v_c_w, s.tau, nullptr);
  }
}

}  // namespace
}  // namespace remora::test
