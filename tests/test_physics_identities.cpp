// Physics identities of the generated model (after Pinocchio; docs/model.md, "How the generated
// model is verified"):
//   - M(q) symmetric positive definite;
//   - Mdot - 2C skew-symmetric along qdot: qdot^T Mdot qdot = 2 qdot^T C(q, qdot) qdot, with
//     C(q, qdot) qdot = H(q, qdot) - H(q, 0) when damping is zero and there is no current;
//   - T + V conserved over a 10 s RK4 run with damping and thrust off (non-zero r_B);
//   - power balance d(T+V)/dt = nu^T (B tau - d(nu)) with damping and thrust on, no current;
//   - a vehicle drifting with a uniform current feels only the restoring forces.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "test_support.h"

namespace remora::test {
namespace {

constexpr int kSamples = 1000;

// Mdot by a central difference along qdot with step alpha [s]; after Pinocchio's crba test:
// tolerance sqrt(alpha). Roundoff eps/alpha ~ 1e-8 and truncation alpha^2 ~ 1e-16 are both far
// below sqrt(alpha) = 1e-4, relative to the largest value the quadratic form can take,
// ||Mdot||_F |qdot|^2.
constexpr double kAlpha = 1e-8;
constexpr double kSkewTolerance = 1e-4;  // = sqrt(kAlpha)

// Energy run (brief): 10 s of RK4 at dt = 1 ms.
constexpr double kDt = 1e-3;   // [s]
constexpr int kSteps = 10000;  // 10 s
// |E(t) - E(0)| / max_t T(t) over the run. Measured at dt = 1 ms: 1.1e-11 (micro_auv,
// r_B_z = -0.01), 7.6e-12 (tilted_auv) and 2.1e-12 (bluerov2_heavy); it is RK4 truncation, not
// roundoff: it scales as dt^4 (2.8e-9, 1.7e-10, 1.1e-11, 6.9e-13 for dt = 4, 2, 1, 0.5 ms on
// micro_auv). Bound chosen 1e-9: ~100x the measurement, while a non-conservative error of
// relative size delta in H (power ~ delta |H| |qdot| ~ delta 10 W over 10 s against T ~ 5 J)
// shows as ~20 delta, so any delta above ~5e-11 is caught.
constexpr double kEnergyDriftBound = 1e-9;
// The run must be non-trivial: T must exchange with V by more than this fraction of T(0).
constexpr double kMinEnergyExchange = 1e-2;

// Power balance: gradients of the generated energies by central differences. In qdot, T is
// quadratic so a large step is exact up to roundoff; in q, step 1e-6 gives O(1e-12) truncation
// and eps |T| / 1e-6 ~ 3e-9 roundoff [J/rad].
constexpr double kPowerQdotStep = 0.5;
constexpr double kPowerConfigStep = 1e-6;
// Roundoff ~3e-9 J/rad times rates <= 2 rad/s against power terms of O(1..100) W: 1e-7
// relative to the sum of the magnitudes of the terms.
constexpr double kPowerTolerance = 1e-7;

// Current at rest relative to the water: qdot_r = qdot - v_c is formed by one subtraction, so
// qdot = [v_c; 0] gives qdot_r = 0 exactly and H must be bitwise the qdot = 0 value.
constexpr int kCurrentSamples = 50;

template <typename Vehicle>
class PhysicsIdentities : public ::testing::Test {};
TYPED_TEST_SUITE(PhysicsIdentities, AllVehicles, VehicleName);

TYPED_TEST(PhysicsIdentities, MassMatrixIsSymmetricPositiveDefinite) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename V::Params p{};
  RandomStateGenerator rng;
  double min_eig = std::numeric_limits<double>::infinity(), max_cond = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const Vector6 q = rng.Configuration();
    SCOPED_TRACE(::testing::Message() << V::kName << " sample " << k << ", q = " << q.transpose());
    Matrix6 M;
    Model::mass_matrix(p, q, &M);
    ASSERT_TRUE(CompareMatrices(M, M.transpose(), 0.0, 0.0)) << "M not symmetric";
    const Eigen::LLT<Matrix6> llt(M);
    ASSERT_EQ(llt.info(), Eigen::Success) << "Cholesky failed: M not positive definite";
    const Eigen::SelfAdjointEigenSolver<Matrix6> eig(M, Eigen::EigenvaluesOnly);
    ASSERT_EQ(eig.info(), Eigen::Success);
    const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
    ASSERT_GT(lo, 0.0) << "eigenvalues " << eig.eigenvalues().transpose();
    min_eig = std::min(min_eig, lo);
    max_cond = std::max(max_cond, hi / lo);
  }
  std::cout << "[ measured ] " << V::kName << ": smallest eigenvalue of M " << min_eig
            << ", largest condition number " << max_cond << '\n';
  ::testing::Test::RecordProperty("min_eigenvalue_M", std::to_string(min_eig));
}

TYPED_TEST(PhysicsIdentities, MdotMinusTwoCIsSkewAlongQdot) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename V::Params p = WithoutDamping(typename V::Params{});
  const Vector3 no_current = Vector3::Zero();
  RandomStateGenerator rng;
  WorstError worst("|qdot'Mdot qdot - 2 qdot'C qdot| / (|Mdot| |qdot|^2)");
  for (int k = 0; k < kSamples; ++k) {
    const Vector6 q = rng.Configuration();
    const Vector6 qdot = rng.Rate();
    SCOPED_TRACE(::testing::Message() << V::kName << " sample " << k << ", q = " << q.transpose()
                                      << ", qdot = " << qdot.transpose());
    Matrix6 M_plus, M_minus;
    Model::mass_matrix(p, Vector6(q + kAlpha * qdot), &M_plus);
    Model::mass_matrix(p, Vector6(q - kAlpha * qdot), &M_minus);
    const Matrix6 M_dot = (M_plus - M_minus) / (2.0 * kAlpha);
    Vector6 H, H_rest;
    Model::bias_vector(p, q, qdot, no_current, &H);
    Model::bias_vector(p, q, Vector6::Zero(), no_current, &H_rest);
    const double lhs = qdot.dot(M_dot * qdot);
    const double rhs = 2.0 * qdot.dot(H - H_rest);
    const double scale = M_dot.norm() * qdot.squaredNorm();
    ASSERT_TRUE(CompareScalars(rhs, lhs, scale, kSkewTolerance, kAbsoluteFloor));
    worst.Update(std::abs(lhs - rhs) / scale, k);
  }
  worst.Report(kSkewTolerance);
}

// RK4 on x = (q, qdot), xdot = (qdot, forward_dynamics(q, qdot, v_c = 0, tau = 0)).
template <typename V>
void CheckEnergyConserved(const typename V::Params& p, const char* label) {
  using Model = typename V::Model;
  const Vector3 no_current = Vector3::Zero();
  const typename V::ThrustVector no_thrust = V::ThrustVector::Zero();
  const auto accel = [&](const Vector6& q, const Vector6& qdot) {
    Vector6 qddot;
    Model::forward_dynamics(p, q, qdot, no_current, no_thrust, &qddot);
    return qddot;
  };
  const auto energy = [&](const Vector6& q, const Vector6& qdot) {
    return Model::kinetic_energy(p, q, qdot, no_current) + Model::potential_energy(p, q);
  };

  // A tumbling start: all three body rates and a translation.
  Vector6 q, qdot;
  q << 0.1, -0.2, 0.3, 0.3, -0.2, 0.5;
  qdot << 0.4, -0.3, 0.2, 1.0, -0.6, 1.5;
  const double E0 = energy(q, qdot);
  const double T0 = Model::kinetic_energy(p, q, qdot, no_current);
  double max_T = T0, max_drift = 0.0, max_exchange = 0.0, max_abs_theta = 0.0;
  for (int n = 0; n < kSteps; ++n) {
    const Vector6 k1q = qdot, k1v = accel(q, qdot);
    const Vector6 k2q = qdot + 0.5 * kDt * k1v, k2v = accel(q + 0.5 * kDt * k1q, k2q);
    const Vector6 k3q = qdot + 0.5 * kDt * k2v, k3v = accel(q + 0.5 * kDt * k2q, k3q);
    const Vector6 k4q = qdot + kDt * k3v, k4v = accel(q + kDt * k3q, k4q);
    q += kDt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    qdot += kDt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    const double T = Model::kinetic_energy(p, q, qdot, no_current);
    max_T = std::max(max_T, T);
    max_drift = std::max(max_drift, std::abs(energy(q, qdot) - E0));
    max_exchange = std::max(max_exchange, std::abs(T - T0));
    max_abs_theta = std::max(max_abs_theta, std::abs(q(4)));
  }
  ASSERT_TRUE(q.allFinite() && qdot.allFinite());
  // The run stays in the domain where the Euler angles are valid (W regular).
  EXPECT_LT(max_abs_theta, 1.4) << label;
  EXPECT_GT(max_exchange, kMinEnergyExchange * T0) << label << ": run too trivial";
  const double relative_drift = max_drift / max_T;
  EXPECT_LE(relative_drift, kEnergyDriftBound)
      << label << ": max |E - E0| = " << max_drift << " J, max T = " << max_T << " J";
  std::cout << "[ measured ] " << label << ": 10 s RK4 dt = 1 ms, E0 = " << E0 << " J, T0 = " << T0
            << " J, max T = " << max_T << " J, max |T - T0| = " << max_exchange
            << " J, max |E - E0| = " << max_drift << " J, relative to max T = " << relative_drift
            << " (bound " << kEnergyDriftBound << "), max |theta| = " << max_abs_theta << " rad"
            << '\n';
  ::testing::Test::RecordProperty(std::string(label) + "_relative_energy_drift",
                                  std::to_string(relative_drift));
}

TEST(EnergyConservation, TiltedAuvWithoutDampingOrThrust) {
  const TiltedAuv::Params p = WithoutDamping(TiltedAuv::Params{});
  ASSERT_NE(p.r_B_z, 0.0);  // the restoring moment must be in play
  CheckEnergyConserved<TiltedAuv>(p, "tilted_auv");
}

TEST(EnergyConservation, BlueRov2HeavyWithoutDampingOrThrust) {
  const BlueRov2Heavy::Params p = WithoutDamping(BlueRov2Heavy::Params{});
  ASSERT_NE(p.r_B_z, 0.0);  // Table A1: the CB 1 cm above the CG, a restoring moment
  CheckEnergyConserved<BlueRov2Heavy>(p, "bluerov2_heavy");
}

TEST(EnergyConservation, MicroAuvWithBuoyancyAboveCmWithoutDampingOrThrust) {
  MicroAuv::Params p = WithoutDamping(MicroAuv::Params{});
  p.r_B_z = -0.01;  // [m] CB 1 cm above the CM: a restoring moment in roll and pitch
  CheckEnergyConserved<MicroAuv>(p, "micro_auv_rBz-0.01");
}

TYPED_TEST(PhysicsIdentities, PowerBalanceWithDampingAndThrust) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename V::Params p{};
  const oracle::Vehicle vehicle = V::Oracle(p);
  const Eigen::MatrixXd B = oracle::allocation_matrix(vehicle);
  const Vector3 no_current = Vector3::Zero();
  RandomStateGenerator rng;
  WorstError worst("power balance error / sum |terms|");
  for (int k = 0; k < 200; ++k) {
    const auto s = rng.template State<V::kNumThrusters>();
    SCOPED_TRACE(::testing::Message() << V::kName << " sample " << k);
    Vector6 qddot;
    Model::forward_dynamics(p, s.q, s.qdot, no_current, s.tau, &qddot);
    const auto T = [&](const Vector6& config, const Vector6& rate) {
      return Model::kinetic_energy(p, config, rate, no_current);
    };
    // dE/dt = (dT/dq + dV/dq) . qdot + dT/dqdot . qddot, by the chain rule.
    double dT_dq_qdot = 0.0, dV_dq_qdot = 0.0, dT_dqdot_qddot = 0.0;
    for (int i = 0; i < 6; ++i) {
      const Vector6 ec = Vector6::Unit(i) * kPowerConfigStep;
      const Vector6 er = Vector6::Unit(i) * kPowerQdotStep;
      dT_dq_qdot +=
          (T(s.q + ec, s.qdot) - T(s.q - ec, s.qdot)) / (2.0 * kPowerConfigStep) * s.qdot(i);
      dV_dq_qdot += (Model::potential_energy(p, Vector6(s.q + ec)) -
                     Model::potential_energy(p, Vector6(s.q - ec))) /
                    (2.0 * kPowerConfigStep) * s.qdot(i);
      dT_dqdot_qddot +=
          (T(s.q, s.qdot + er) - T(s.q, s.qdot - er)) / (2.0 * kPowerQdotStep) * qddot(i);
    }
    const double dE_dt = dT_dq_qdot + dV_dq_qdot + dT_dqdot_qddot;

    const Vector6 nu = oracle::jacobian(s.q) * s.qdot;
    const double thrust_power = nu.dot(B * Eigen::VectorXd(s.tau));
    const double damping_power = nu.dot(oracle::damping_vector(vehicle, nu));
    const double scale = std::abs(dT_dq_qdot) + std::abs(dV_dq_qdot) + std::abs(dT_dqdot_qddot) +
                         std::abs(thrust_power) + std::abs(damping_power);
    ASSERT_TRUE(CompareScalars(dE_dt, thrust_power - damping_power, scale, kPowerTolerance));
    worst.Update(std::abs(dE_dt - (thrust_power - damping_power)) / scale, k);
  }
  worst.Report(kPowerTolerance);
}

TYPED_TEST(PhysicsIdentities, DriftingWithUniformCurrentFeelsOnlyRestoringForces) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename V::Params p{};  // damping on: the current acts through it
  const oracle::Vehicle vehicle = V::Oracle(p);
  RandomStateGenerator rng;
  int bitwise = 0;
  for (int k = 0; k < kCurrentSamples; ++k) {
    const Vector6 q = rng.Configuration();  // any heading and attitude
    const Vector3 v_c = rng.Current();
    SCOPED_TRACE(::testing::Message() << V::kName << " sample " << k << ", q = " << q.transpose()
                                      << ", v_c_w = " << v_c.transpose());
    Vector6 qdot = Vector6::Zero();
    qdot.head<3>() = v_c;
    Vector6 H_drift, H_restoring, H_held;
    Model::bias_vector(p, q, qdot, v_c, &H_drift);
    Model::bias_vector(p, q, Vector6::Zero(), Vector3::Zero(), &H_restoring);
    Model::bias_vector(p, q, Vector6::Zero(), v_c, &H_held);
    EXPECT_TRUE(CompareMatrices(H_drift, H_restoring, kSameCodeTolerance, 0.0));
    bitwise += (H_drift.array() == H_restoring.array()).all() ? 1 : 0;
    // The pure restoring part is J^T g(q) (Fossen's g(eta)).
    EXPECT_TRUE(CompareMatrices(
        H_restoring,
        Vector6(oracle::jacobian(q).transpose() * oracle::restoring_vector(vehicle, q)),
        kOracleTolerance));
    // Non-trivial: held still in the same current, the water drags on the vehicle.
    EXPECT_GT((H_held - H_restoring).norm(), 1e-3 * H_restoring.norm() + 1e-3)
        << "the current has no effect on a vehicle held still";
  }
  std::cout << "[ measured ] " << V::kName << ": drifting H bitwise equal to restoring H in "
            << bitwise << " of " << kCurrentSamples << " samples" << '\n';
}

}  // namespace
}  // namespace remora::test
