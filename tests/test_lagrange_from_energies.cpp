// Second oracle: Lagrange's equations evaluated numerically from the generated energies alone.
//
// With the damping fields zeroed in Params and no current, the model is conservative apart from
// the thrusters, and Lagrange's equations (equations.md §2, paper eq. 25) read
//   M_ij = d2T / (dqdot_i dqdot_j),
//   H_i  = sum_j d2T / (dqdot_i dq_j) qdot_j - dT/dq_i + dV/dq_i.
// This test computes the right-hand sides by central finite differences of the generated
// kinetic_energy and potential_energy — nothing else of the generated code — and compares them
// with the generated mass_matrix and bias_vector. It checks that M and H were derived from the
// same T and V the model exposes, independently of the Newton–Euler oracle.
#include <gtest/gtest.h>

#include "test_support.h"

namespace remora::test {
namespace {

// ~100 random states per vehicle (brief).
constexpr int kSamples = 100;

// Step in qdot [m/s, rad/s]. T is quadratic in qdot, so a central difference in qdot has no
// truncation error at all (the third derivative vanishes); only roundoff, eps |T| / h, remains,
// which a large step keeps small: |T| <= ~30 J here, so ~1e-14 for h = 0.5.
constexpr double kQdotStep = 0.5;
// Step along q [m, rad] for the q-derivatives (dT/dq, dV/dq and the mixed d/dq of dT/dqdot).
// A central difference has O(k^2) truncation (k^2/6 |d3/dq3|, with d3 ~ |T| ~ 30 on the angle
// scale of 1 rad: ~1e-9 for k = 1e-5) and eps |T| / k roundoff (~3e-10): k = 1e-5 balances them.
constexpr double kConfigStep = 1e-5;
// M from the qdot second difference: exact up to roundoff eps |T| / h^2 ~ 1e-14 against
// ||M|| ~ 10: 1e-11 relative leaves three orders of margin.
constexpr double kMassMatrixTolerance = 1e-11;
// H from the mixed and q differences: the ~1e-9 truncation plus roundoff above, against
// ||H|| ~ 10: 1e-7 relative is a 100x margin.
constexpr double kBiasTolerance = 1e-7;

template <typename Vehicle>
class LagrangeFromEnergies : public ::testing::Test {};
TYPED_TEST_SUITE(LagrangeFromEnergies, AllVehicles, VehicleName);

TYPED_TEST(LagrangeFromEnergies, MassMatrixIsTheHessianOfTInQdot) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename V::Params p = WithoutDamping(typename V::Params{});
  const Vector3 no_current = Vector3::Zero();
  RandomStateGenerator rng;
  const double h = kQdotStep;

  WorstError worst("M vs d2T/dqdot2, error/|M|");
  for (int k = 0; k < kSamples; ++k) {
    const Vector6 q = rng.Configuration();
    const Vector6 qdot = rng.Rate();
    SCOPED_TRACE(::testing::Message() << V::kName << " sample " << k << ", q = " << q.transpose());
    const auto T = [&](const Vector6& rate) {
      return Model::kinetic_energy(p, q, rate, no_current);
    };

    Matrix6 M_fd;
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) {
        const Vector6 ei = Vector6::Unit(i) * h, ej = Vector6::Unit(j) * h;
        M_fd(i, j) =
            (T(qdot + ei + ej) - T(qdot + ei - ej) - T(qdot - ei + ej) + T(qdot - ei - ej)) /
            (4.0 * h * h);
      }
    }
    Matrix6 M;
    Model::mass_matrix(p, q, &M);
    ComparisonStats st;
    ASSERT_TRUE(CompareMatrices(M, M_fd, kMassMatrixTolerance, kAbsoluteFloor, &st));
    worst.Update(st.normalized_error, k);
  }
  worst.Report(kMassMatrixTolerance);
}

TYPED_TEST(LagrangeFromEnergies, BiasVectorFollowsFromTAndV) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename V::Params p = WithoutDamping(typename V::Params{});
  const Vector3 no_current = Vector3::Zero();
  RandomStateGenerator rng;
  const double h = kQdotStep, c = kConfigStep;

  WorstError worst("H vs Lagrange(T, V), error/|H|");
  for (int k = 0; k < kSamples; ++k) {
    const Vector6 q = rng.Configuration();
    const Vector6 qdot = rng.Rate();
    SCOPED_TRACE(::testing::Message() << V::kName << " sample " << k << ", q = " << q.transpose()
                                      << ", qdot = " << qdot.transpose());
    const auto T = [&](const Vector6& config, const Vector6& rate) {
      return Model::kinetic_energy(p, config, rate, no_current);
    };
    const auto Vpot = [&](const Vector6& config) { return Model::potential_energy(p, config); };
    // Generalized momentum p_i = dT/dqdot_i: exact difference (T quadratic in qdot).
    const auto momentum = [&](const Vector6& config, int i) {
      const Vector6 e = Vector6::Unit(i) * h;
      return (T(config, qdot + e) - T(config, qdot - e)) / (2.0 * h);
    };

    Vector6 H_fd;
    for (int i = 0; i < 6; ++i) {
      // sum_j d(p_i)/dq_j qdot_j = directional derivative of p_i along qdot in q.
      const double dp_dq_qdot = (momentum(q + c * qdot, i) - momentum(q - c * qdot, i)) / (2.0 * c);
      const Vector6 e = Vector6::Unit(i) * c;
      const double dT_dq = (T(q + e, qdot) - T(q - e, qdot)) / (2.0 * c);
      const double dV_dq = (Vpot(q + e) - Vpot(q - e)) / (2.0 * c);
      H_fd(i) = dp_dq_qdot - dT_dq + dV_dq;
    }
    Vector6 H;
    Model::bias_vector(p, q, qdot, no_current, &H);
    ComparisonStats st;
    ASSERT_TRUE(CompareMatrices(H, H_fd, kBiasTolerance, kAbsoluteFloor, &st));
    worst.Update(st.normalized_error, k);
  }
  worst.Report(kBiasTolerance);
}

}  // namespace
}  // namespace remora::test
