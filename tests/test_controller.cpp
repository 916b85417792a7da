// The sliding-mode velocity controller (equations.md §4): the structured pseudo-inverse against the
// general one, the kinematic derivatives behind qddot_d, the adaptation law (47), gain
// validation, fixed gains, the S1a closed loop on the exact model (equations.md §6), an
// over-actuated closed loop, and no heap allocation in Plant::step and update().
#include "remora/control/controller.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "remora/control/damping_feedforward.h"
#include "remora/control/kinematics.h"
#include "micro_auv/model.hpp"
#include "remora/control/plant.h"
#include "tilted_auv/model.hpp"

#include "oracle/pseudo_inverse.h"
#include "random_pose.h"
#include "allocation_counter.h"  // replaces operator new: one per test program

namespace remora {
namespace {

using Micro = micro_auv::Model;
using Tilted = tilted_auv::Model;
using test::random_pose;

/// Structured B^+ J^{-T} against an SVD pseudo-inverse of the full S(q): two algorithms in
/// double on matrices of condition ~1e2; ~1e-15 expected, 1e-10 the brief's bound.
constexpr double kPseudoInverseTolerance = 1e-10;
/// Central differences with step 1e-6 on O(1) smooth functions: truncation ~1e-12, round-off
/// ~1e-16 / 1e-6 = 1e-10.
constexpr double kFiniteDifferenceTolerance = 1e-8;
constexpr double kFiniteDifferenceStep = 1e-6;
constexpr double kPi = 3.14159265358979323846;
constexpr double kStep = 1e-3;  // equations.md §6: 1 kHz

/// The Moore–Penrose pseudo-inverse from a full SVD, V Sigma^+ U^T, for any 6 x m matrix
/// (oracle/pseudo_inverse.h).
template <int Cols>
Eigen::Matrix<double, Cols, 6> svd_pseudo_inverse(const Eigen::Matrix<double, 6, Cols>& S) {
  return oracle::svd_pseudo_inverse(S);
}

// ------------------------------------------------------------------------------------------
// S^+ = B^+ J^{-T}.

template <class Model>
double structured_pseudo_inverse_error(const char* name, bool check_minimum_norm) {
  const typename Model::Params params;
  const SlidingModeController<Model> controller(params, SlidingModeGains::asmc(), Vector6::Zero());
  std::mt19937_64 rng(20190611);
  double worst = 0.0, worst_identity = 0.0, worst_row_space = 0.0;
  for (int k = 0; k < 100; ++k) {
    const Vector6 q = random_pose(rng);
    typename Model::InputMatrix S;
    Model::input_matrix(params, q, &S);
    const auto structured = controller.input_matrix_pseudo_inverse(q);
    const auto general = svd_pseudo_inverse<Model::num_thrusters>(S);
    worst = std::max(worst, (structured - general).cwiseAbs().maxCoeff());
    // S S^+ = I (S has full row rank).
    worst_identity =
        std::max(worst_identity, (S * structured - Matrix6::Identity()).cwiseAbs().maxCoeff());
    if (check_minimum_norm) {
      // Minimum norm: S^+ b lies in the row space of S, i.e. (I - S^+ S) S^+ = 0, so no
      // null-space motion of the thrusters is added.
      const auto P_null =
          Eigen::Matrix<double, Model::num_thrusters, Model::num_thrusters>::Identity() -
          structured * S;
      worst_row_space = std::max(worst_row_space, (P_null * structured).cwiseAbs().maxCoeff());
    }
  }
  std::printf("%s: max |B^+ J^-T - pinv_SVD(S)| = %.3e, max |S S^+ - I| = %.3e", name, worst,
              worst_identity);
  if (check_minimum_norm) std::printf(", max |(I - S^+ S) S^+| = %.3e", worst_row_space);
  std::printf(" over 100 attitudes\n");
  EXPECT_LT(worst_identity, kPseudoInverseTolerance) << name;
  if (check_minimum_norm) {
    EXPECT_LT(worst_row_space, kPseudoInverseTolerance) << name;
  }
  return worst;
}

// ------------------------------------------------------------------------------------------
// Damping feed-forwards (damping_feedforward.h): hand-built velocities, the sign and the growth
// of each form's damping, and what the controller adds to its command.

// The damping each form feeds forward along surge, at body velocity nu = s e_x with a fixed
// reference velocity nu_r = 0.3 e_x and commanded velocity nu_d = 0.3 e_x.
double fed_forward_surge(DampingFeedforward form, const BodyDamping& d, double s) {
  Vector6 nu = Vector6::Zero(), nu_r = Vector6::Zero(), nu_d = Vector6::Zero();
  nu(0) = s;
  nu_r(0) = 0.3;
  nu_d(0) = 0.3;
  return (d.force(nu) + body_damping_correction(form, d, nu, nu - nu_r, nu_d, 0.25))(0);
}

TEST(DampingFeedforward, EachFormHasTheSignAndTheGrowthItsDerivationGives) {
  const BodyDamping d = body_damping(Micro::Params{});
  ASSERT_GT(d.quadratic(0), 0.0);
  const double X_u = d.linear(0), X_uu = d.quadratic(0);
  for (const double s : {0.5, 2.0, 40.0, 1e4}) {
    // nominal: the measured velocity's own damping, (X_u + X_uu |s|) s: quadratic.
    EXPECT_DOUBLE_EQ(fed_forward_surge(DampingFeedforward::nominal, d, s), (X_u + X_uu * s) * s);
    // passive: D(nu) nu_r = (X_u + X_uu |s|) 0.3: linear in s, of the reference's sign.
    EXPECT_NEAR(fed_forward_surge(DampingFeedforward::passive, d, s), (X_u + X_uu * s) * 0.3,
                1e-12 * s * s);
    EXPECT_GT(fed_forward_surge(DampingFeedforward::passive, d, -s), -1e-12)
        << "the sign of nu_r, not of nu";
    // reference: d(nu_r), whatever nu.
    EXPECT_NEAR(fed_forward_surge(DampingFeedforward::reference, d, s), (X_u + X_uu * 0.3) * 0.3,
                1e-9 * s * s);
    // saturated: d(clip(nu, 0.3 + 0.25)), bounded; nu itself while inside the clip.
    const double clipped = std::min(s, 0.55);
    EXPECT_NEAR(fed_forward_surge(DampingFeedforward::saturated, d, s),
                (X_u + X_uu * clipped) * clipped, 1e-9 * s * s);
    EXPECT_NEAR(fed_forward_surge(DampingFeedforward::saturated, d, -s),
                -(X_u + X_uu * clipped) * clipped, 1e-9 * s * s);
  }
  // The growth from s to 2 s at high speed (100 m/s, where X_u is 1e-4 of X_uu |s|): 4x for
  // nominal, 2x for passive, 1x for the others (to the round-off of d(nu) - d(nu), 1e-12 here).
  const auto growth = [&](DampingFeedforward form) {
    return fed_forward_surge(form, d, 200.0) / fed_forward_surge(form, d, 100.0);
  };
  EXPECT_NEAR(growth(DampingFeedforward::nominal), 4.0, 1e-3);
  EXPECT_NEAR(growth(DampingFeedforward::passive), 2.0, 1e-3);
  EXPECT_NEAR(growth(DampingFeedforward::reference), 1.0, 1e-9);
  EXPECT_NEAR(growth(DampingFeedforward::saturated), 1.0, 1e-9);
  // At nu = nu_r (sigma = 0) every form feeds forward the nominal damping.
  for (const DampingFeedforward form :
       {DampingFeedforward::passive, DampingFeedforward::reference, DampingFeedforward::saturated})
    EXPECT_NEAR(fed_forward_surge(form, d, 0.3), (X_u + X_uu * 0.3) * 0.3, 1e-15);
}

// The controller's command under a form differs from the paper's law by B^+ times the form's
// body damping correction, computed here from the plant's frame: J qdot, J sigma and V_d.
TEST(DampingFeedforward, TheControllerAddsTheCorrectionToItsBodyWrench) {
  const Micro::Params params;
  const BodyDamping d = body_damping(params);
  Vector6 q, qdot, V_d;
  q << 0.2, -0.1, 0.3, 0.05, -0.08, 0.4;
  qdot << 0.6, -0.2, 0.1, 0.05, 0.02, -0.3;
  V_d << 0.3, 0.0, 0.0, 0.0, 0.0, 0.1;
  const AttitudeFrame frame = attitude_frame(q);
  for (const DampingFeedforward form : {DampingFeedforward::passive, DampingFeedforward::reference,
                                        DampingFeedforward::saturated}) {
    SlidingModeController<Micro> paper(params, SlidingModeGains::asmc(), Vector6::Zero());
    SlidingModeController<Micro> repaired(params, SlidingModeGains::asmc(), Vector6::Zero());
    repaired.set_damping_feedforward(form, 0.1);
    EXPECT_EQ(repaired.damping_feedforward(), form);
    const auto& a = paper.update(q, qdot, V_d, kStep);
    const auto& b = repaired.update(q, qdot, V_d, kStep);
    const Vector6 correction =
        body_damping_correction(form, d, frame.to_body(qdot), frame.to_body(a.sigma), V_d, 0.1);
    EXPECT_GT(correction.norm(), 1e-3) << to_string(form) << ": a state where the forms differ";
    const auto expected = (a.tau + paper.allocation_pseudo_inverse() * correction).eval();
    EXPECT_LT((b.tau - expected).cwiseAbs().maxCoeff(), 1e-12) << to_string(form);
  }
  SlidingModeController<Micro> c(params, SlidingModeGains::asmc(), Vector6::Zero());
  EXPECT_THROW(c.set_damping_feedforward(DampingFeedforward::saturated, -0.1),
               std::invalid_argument);
}

// controller.current_feedforward: measured. Eq. (43)'s H is evaluated at the velocity relative
// to the water, H(q, qdot - [v_c; 0]), with the current the controller is given; the command
// differs from the paper's law by S^+ (H(q, qdot_r) - H(q, qdot)), H from the generated bias
// vector. Under none the measured current is ignored.
TEST(CurrentFeedforward, MeasuredFeedsForwardTheBiasAtTheRelativeVelocity) {
  const Micro::Params params;
  const Micro::PreparedParams prepared(params);
  Vector6 q, qdot, V_d;
  q << 0.2, -0.1, 0.3, 0.05, -0.08, 0.4;
  qdot << 0.6, -0.2, 0.1, 0.05, 0.02, -0.3;
  V_d << 0.3, 0.0, 0.0, 0.0, 0.0, 0.1;
  const Eigen::Vector3d current(0.5, 0.4, 0.05);
  Vector6 H_still, H_current;
  Micro::bias_vector(prepared, q, qdot, Eigen::Vector3d::Zero(), &H_still);
  Micro::bias_vector(prepared, q, qdot, current, &H_current);
  SlidingModeController<Micro> paper(params, SlidingModeGains::asmc(), Vector6::Zero());
  SlidingModeController<Micro> ignoring(params, SlidingModeGains::asmc(), Vector6::Zero());
  SlidingModeController<Micro> measuring(params, SlidingModeGains::asmc(), Vector6::Zero());
  EXPECT_EQ(measuring.current_feedforward(), CurrentFeedforward::none);
  ignoring.set_measured_current(current);
  measuring.set_current_feedforward(CurrentFeedforward::measured);
  measuring.set_measured_current(current);
  EXPECT_EQ(measuring.current_feedforward(), CurrentFeedforward::measured);
  const auto& a = paper.update(q, qdot, V_d, kStep);
  const auto& b = ignoring.update(q, qdot, V_d, kStep);
  const auto& c = measuring.update(q, qdot, V_d, kStep);
  EXPECT_EQ(a.tau, b.tau) << "none ignores the measurement";
  const Vector6 difference = H_current - H_still;
  EXPECT_GT(difference.norm(), 1e-2) << "a current the bias sees";
  const auto expected = (a.tau + measuring.input_matrix_pseudo_inverse(q) * difference).eval();
  EXPECT_LT((c.tau - expected).cwiseAbs().maxCoeff(), 1e-11);
  // With a damping form, the form replaces the damping at the relative velocity too.
  SlidingModeController<Micro> passive(params, SlidingModeGains::asmc(), Vector6::Zero());
  passive.set_damping_feedforward(DampingFeedforward::passive);
  passive.set_current_feedforward(CurrentFeedforward::measured);
  passive.set_measured_current(current);
  const auto& d = passive.update(q, qdot, V_d, kStep);
  Vector6 qdot_r = qdot;
  qdot_r.head<3>() -= current;
  const AttitudeFrame frame = attitude_frame(q);
  const Vector6 correction = body_damping_correction(
      DampingFeedforward::passive, body_damping(params), frame.to_body(qdot_r),
      frame.to_body(c.sigma), V_d, kDefaultDampingSaturationMargin);
  const auto with_form = (c.tau + passive.allocation_pseudo_inverse() * correction).eval();
  EXPECT_LT((d.tau - with_form).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_THROW(measuring.set_measured_current(Eigen::Vector3d(0.0, std::nan(""), 0.0)),
               std::invalid_argument);
}

TEST(SlidingModeController, StructuredPseudoInverseEqualsGeneralSquare) {
  EXPECT_LT(structured_pseudo_inverse_error<Micro>("micro_auv (6x6)", false),
            kPseudoInverseTolerance);
}

TEST(SlidingModeController, StructuredPseudoInverseEqualsGeneralOverActuated) {
  static_assert(Tilted::num_thrusters == 7, "the over-actuated test vehicle");
  EXPECT_LT(structured_pseudo_inverse_error<Tilted>("tilted_auv (6x7)", true),
            kPseudoInverseTolerance);
  // The minimum-norm solution is not just any right inverse: another right inverse of S differs.
  const Tilted::Params params;
  const SlidingModeController<Tilted> controller(params, SlidingModeGains::asmc(), Vector6::Zero());
  EXPECT_EQ(controller.allocation_pseudo_inverse().rows(), 7);
  Tilted::InputMatrix B;
  Tilted::input_matrix(params, Vector6::Zero(), &B);
  EXPECT_LT((B - controller.allocation()).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::Matrix<double, 6, 6> B6 = B.leftCols<6>();  // drop one thruster
  Eigen::Matrix<double, 7, 6> other = Eigen::Matrix<double, 7, 6>::Zero();
  other.topRows<6>() = B6.inverse();
  EXPECT_LT((B * other - Matrix6::Identity()).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_GT((other - controller.allocation_pseudo_inverse()).cwiseAbs().maxCoeff(), 1e-3);
  // Column i of S^+ is the minimum-norm thrust for the unit wrench e_i: no right inverse beats it.
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(controller.allocation_pseudo_inverse().col(i).norm(), other.col(i).norm()) << i;
  }
}

TEST(SlidingModeController, RankDeficientAllocationIsRefusedNamingTheLostAxes) {
  Micro::Params params;
  params.d1_d_z = params.d2_d_z = params.d3_d_z = 0.0;  // no vertical thrust at all
  try {
    const SlidingModeController<Micro> controller(params, SlidingModeGains::asmc(),
                                                  Vector6::Zero());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    std::printf("%s\n", what.c_str());
    EXPECT_NE(what.find("has rank 3 (< 6)"), std::string::npos) << what;
    EXPECT_NE(what.find("cannot produce heave (1.00), roll (1.00), pitch (1.00)"),
              std::string::npos)
        << what;
    EXPECT_EQ(what.find("surge"), std::string::npos) << what;
  }
  params = Micro::Params{};
  params.s3_d_y = 0.0;  // the lateral thruster gone: sway and yaw share one lost direction
  try {
    const SlidingModeController<Micro> controller(params, SlidingModeGains::asmc(),
                                                  Vector6::Zero());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    std::printf("%s\n", what.c_str());
    EXPECT_NE(what.find("has rank 5"), std::string::npos) << what;
    EXPECT_NE(what.find("sway"), std::string::npos) << what;
  }
}

// qdot_d and qddot_d from update(): the exact maps, and qddot_d = d/dt qdot_d along the measured
// rates with V_d held (central difference of two controllers evaluated at q -+ h qdot).
TEST(SlidingModeController, DesiredVelocityAndItsDerivative) {
  const Micro::Params params;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    const Vector6 q = random_pose(rng);
    Vector6 qdot, V_d;
    for (int i = 0; i < 6; ++i) {
      qdot(i) = value(rng);
      V_d(i) = value(rng);
    }
    SlidingModeController<Micro> controller(params, SlidingModeGains::asmc(), q);
    const ControllerOutput<Micro> out = controller.update(q, qdot, V_d, kStep);
    // Inverse check: the desired body velocity of qdot_d is V_d (J qdot_d = V_d).
    EXPECT_LT((body_velocity(q, out.qdot_d) - V_d).cwiseAbs().maxCoeff(), 1e-13);
    const double h = kFiniteDifferenceStep;
    SlidingModeController<Micro> c_plus(params, SlidingModeGains::asmc(), q);
    SlidingModeController<Micro> c_minus(params, SlidingModeGains::asmc(), q);
    const Vector6 qdot_d_plus = c_plus.update(q + h * qdot, qdot, V_d, kStep).qdot_d;
    const Vector6 qdot_d_minus = c_minus.update(q - h * qdot, qdot, V_d, kStep).qdot_d;
    EXPECT_LT((out.qddot_d - (qdot_d_plus - qdot_d_minus) / (2.0 * h)).cwiseAbs().maxCoeff(),
              kFiniteDifferenceTolerance);
  }
}

// update() against eq. (43) written out with the general pseudo-inverse of the full S(q), at
// random states (after a few steps, so that x_d, e and K are non-trivial).
template <class Model>
void check_update_is_equation_43() {
  const typename Model::Params params;
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  const SlidingModeGains gains = SlidingModeGains::asmc();
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {
    const Vector6 q0 = random_pose(rng);
    SlidingModeController<Model> controller(params, gains, q0);
    Vector6 q = q0, qdot, V_d;
    for (int i = 0; i < 6; ++i) {
      qdot(i) = value(rng);
      V_d(i) = value(rng);
    }
    for (int n = 0; n < 5; ++n) {
      const Vector6 x_d = controller.desired_pose();
      const Vector6 K = controller.K();
      const ControllerOutput<Model>& out = controller.update(q, qdot, V_d, kStep);
      const Vector6 e = q - x_d;
      const Vector6 sigma = (qdot - out.qdot_d) + gains.lambda * e;
      EXPECT_LT((out.e - e).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LT((out.sigma - sigma).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_EQ(out.K, K);
      EXPECT_LT((out.u_a - auxiliary_control(K, gains.K2, sigma)).cwiseAbs().maxCoeff(), 1e-15);
      Matrix6 M;
      Vector6 H;
      typename Model::InputMatrix S;
      Model::dynamics(params, q, qdot, Eigen::Vector3d::Zero(), &M, &H, &S);
      const typename Model::ThrustVector expected =
          svd_pseudo_inverse<Model::num_thrusters>(S) *
          (M * (out.qddot_d - gains.lambda * (qdot - out.qdot_d) + out.u_a) + H);
      worst = std::max(worst, (out.tau - expected).cwiseAbs().maxCoeff() /
                                  std::max(1.0, expected.cwiseAbs().maxCoeff()));
      // x_d advances by dt qdot_d after the step.
      EXPECT_LT((controller.desired_pose() - (x_d + kStep * out.qdot_d)).cwiseAbs().maxCoeff(),
                1e-15);
      q += kStep * qdot;  // any next state will do
    }
  }
  std::printf("%s: max relative |tau - pinv_SVD(S) (M (...) + H)| = %.3e\n",
              std::string(Model::name).c_str(), worst);
  EXPECT_LT(worst, kPseudoInverseTolerance);
}

TEST(SlidingModeController, UpdateIsEquation43) {
  check_update_is_equation_43<Micro>();
  check_update_is_equation_43<Tilted>();
}

// ------------------------------------------------------------------------------------------
// Adaptation (eq. 47).

// sigma is held by construction: V_d = 0 (so qdot_d = 0 and x_d stays at q0), qdot = 0 and a fixed
// offset q = q0 + d give e = d and sigma = lambda d at every step.
TEST(SlidingModeController, AdaptiveGainRisesAndFallsAtKAlpha) {
  const SlidingModeGains gains = SlidingModeGains::asmc();
  const Vector6 q0 = Vector6::Zero();
  SlidingModeController<Micro> controller(Micro::Params{}, gains, q0);
  const Vector6 large = Vector6::Constant(0.5);    // |sigma_i| = 0.5 > mu
  const Vector6 small = Vector6::Constant(0.004);  // |sigma_i| = 0.004 < mu
  constexpr double kRateTolerance = 1e-9;          // (K_n+1 - K_n) / dt: round-off of K ~ 1 / 1e-3

  // First step from the floor: K_i <= K_min, so Kdot = K_min (eq. 47, second branch).
  EXPECT_TRUE(controller.K().isApprox(Vector6::Constant(gains.K_min), 0.0));
  Vector6 previous = controller.K();
  const ControllerOutput<Micro>& first =
      controller.update(q0 + large, Vector6::Zero(), Vector6::Zero(), kStep);
  EXPECT_LT((first.sigma - large).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(first.K, previous);  // u_a used the K before adaptation
  EXPECT_LT(
      ((controller.K() - previous) / kStep - Vector6::Constant(gains.K_min)).cwiseAbs().maxCoeff(),
      kRateTolerance);
  // Then above the floor: exactly +k_alpha per second.
  for (int n = 0; n < 500; ++n) {
    previous = controller.K();
    (void)controller.update(q0 + large, Vector6::Zero(), Vector6::Zero(), kStep);
    ASSERT_LT(((controller.K() - previous) / kStep - Vector6::Constant(gains.k_alpha))
                  .cwiseAbs()
                  .maxCoeff(),
              kRateTolerance)
        << "step " << n;
  }
  const double peak = controller.K()(0);
  EXPECT_NEAR(peak, gains.K_min * (1.0 + kStep) + 500 * kStep * gains.k_alpha, 1e-12);
  // |sigma_i| < mu: exactly -k_alpha per second, down to the floor, never below it.
  int falling_steps = 0;
  for (int n = 0; n < 1000; ++n) {
    previous = controller.K();
    (void)controller.update(q0 + small, Vector6::Zero(), Vector6::Zero(), kStep);
    const Vector6 K = controller.K();
    ASSERT_GE(K.minCoeff(), gains.K_min) << "step " << n;
    if (previous(0) - kStep * gains.k_alpha > gains.K_min) {
      ++falling_steps;
      ASSERT_LT(((K - previous) / kStep + Vector6::Constant(gains.k_alpha)).cwiseAbs().maxCoeff(),
                kRateTolerance)
          << "step " << n;
    } else {
      // At the floor: the clamp, then the floor law, alternate K_min and K_min (1 + dt).
      ASSERT_LE(K.maxCoeff(), gains.K_min * (1.0 + kStep) + 1e-15) << "step " << n;
    }
  }
  EXPECT_EQ(falling_steps,
            static_cast<int>(std::floor((peak - gains.K_min) / (kStep * gains.k_alpha))));
  // |sigma_i| == mu exactly: sign(0) = 0, K holds above the floor.
  const Vector6 K_held =
      adaptation_step(Vector6::Constant(1.0), Vector6::Constant(gains.mu), gains, kStep);
  EXPECT_EQ(K_held, Vector6::Constant(1.0));
}

TEST(SlidingModeController, AdaptationNeverGoesBelowKMin) {
  const SlidingModeGains gains = SlidingModeGains::asmc();
  Vector6 K = Vector6::Constant(gains.K_min + 0.001);
  const Vector6 small_sigma = Vector6::Constant(0.001);
  // Without the clamp one step would give K_min + 0.001 - 0.016 = -0.005.
  K = adaptation_step(K, small_sigma, gains, kStep);
  EXPECT_EQ(K, Vector6::Constant(gains.K_min));
  for (int n = 0; n < 100; ++n) {
    K = adaptation_step(K, small_sigma, gains, kStep);
    ASSERT_GE(K.minCoeff(), gains.K_min);
    ASSERT_LE(K.maxCoeff(), gains.K_min * (1.0 + kStep) + 1e-15);
  }
  // Negative sigma counts by its magnitude.
  K = adaptation_step(Vector6::Constant(1.0), Vector6::Constant(-0.5), gains, kStep);
  EXPECT_NEAR(K(0), 1.0 + kStep * gains.k_alpha, 1e-15);
}

TEST(SlidingModeController, AuxiliaryControlIsEquation46) {
  Vector6 K, K2, sigma;
  K << 2.0, 0.0, 1.0, 3.0, 0.5, 4.0;
  K2 << 1.0, 2.0, 0.0, 1.0, 1.0, 0.0;
  sigma << 0.25, -4.0, 0.0, -0.01, 1.0, 9.0;
  const Vector6 u_a = auxiliary_control(K, K2, sigma);
  Vector6 expected;
  expected << -2.0 * 0.5 - 0.25, 0.0 + 8.0, 0.0, 3.0 * 0.1 + 0.01, -0.5 - 1.0, -4.0 * 3.0;
  EXPECT_LT((u_a - expected).cwiseAbs().maxCoeff(), 1e-15);
}

// ------------------------------------------------------------------------------------------
// Gains.

std::string gains_message(const SlidingModeGains& gains) {
  try {
    const SlidingModeController<Micro> controller(Micro::Params{}, gains, Vector6::Zero());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

TEST(SlidingModeGains, FactoriesFollowTable2AndEquations80To81) {
  const SlidingModeGains a = SlidingModeGains::asmc();
  EXPECT_TRUE(a.adaptive);
  EXPECT_EQ(a.K_min, 0.01);
  EXPECT_EQ(a.K2, Vector6::Ones());
  EXPECT_EQ(a.k_alpha, 16.0);
  EXPECT_EQ(a.lambda, 1.0);
  EXPECT_EQ(a.mu, 0.01);
  const SlidingModeGains s = SlidingModeGains::smc();
  EXPECT_FALSE(s.adaptive);
  EXPECT_EQ(s.K_fixed, Vector6::Constant(25.0));
  EXPECT_EQ(s.K2, Vector6::Ones());
  const SlidingModeGains p = SlidingModeGains::pd();
  EXPECT_FALSE(p.adaptive);
  EXPECT_EQ(p.K_fixed, Vector6::Zero());
  EXPECT_EQ(p.K2, Vector6::Constant(30.0));
  for (const SlidingModeGains& g : {a, s, p}) EXPECT_EQ(gains_message(g), "<no exception>");
}

TEST(SlidingModeGains, InvalidValuesThrowNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  SlidingModeGains g;
  g.k_alpha = nan;
  EXPECT_EQ(gains_message(g), "controller: gains.k_alpha must be finite and > 0, got nan");
  for (const double bad : {0.0, -1.0, nan, inf}) {
    g = SlidingModeGains{};
    g.lambda = bad;
    EXPECT_NE(gains_message(g).find("gains.lambda must be finite and > 0"), std::string::npos);
    g = SlidingModeGains{};
    g.K_min = bad;
    EXPECT_NE(gains_message(g).find("gains.K_min must be finite and > 0"), std::string::npos);
    g = SlidingModeGains{};
    g.k_alpha = bad;
    EXPECT_NE(gains_message(g).find("gains.k_alpha must be finite and > 0"), std::string::npos);
    g = SlidingModeGains{};
    g.mu = bad;
    EXPECT_NE(gains_message(g).find("gains.mu must be finite and > 0"), std::string::npos);
  }
  g = SlidingModeGains{};
  g.K2(2) = -1.0;
  EXPECT_EQ(gains_message(g), "controller: gains.K2(2) must be finite and >= 0, got -1");
  g = SlidingModeGains{};
  g.K2(5) = nan;
  EXPECT_NE(gains_message(g).find("gains.K2(5)"), std::string::npos);
  g = SlidingModeGains::smc();
  g.K_fixed(0) = -25.0;
  EXPECT_EQ(gains_message(g), "controller: gains.K_fixed(0) must be finite and >= 0, got -25");
  g = SlidingModeGains::smc();
  g.K_fixed(4) = inf;
  EXPECT_NE(gains_message(g).find("gains.K_fixed(4) must be finite and >= 0, got inf"),
            std::string::npos);
  // Zero is allowed where equations.md §4 allows it: K2 and K_fixed (CTC-PD has K = 0).
  g = SlidingModeGains::pd();
  g.K2(1) = 0.0;
  EXPECT_EQ(gains_message(g), "<no exception>");
}

TEST(SlidingModeController, UpdateRefusesInvalidInput) {
  SlidingModeController<Micro> controller(Micro::Params{}, SlidingModeGains::asmc(),
                                          Vector6::Zero());
  const Vector6 zero = Vector6::Zero();
  EXPECT_THROW((void)controller.update(zero, zero, zero, 0.0), std::invalid_argument);
  EXPECT_THROW((void)controller.update(zero, zero, zero, -1e-3), std::invalid_argument);
  EXPECT_THROW((void)controller.update(zero, zero, zero, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  Vector6 bad = zero;
  bad(2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)controller.update(bad, zero, zero, kStep), std::invalid_argument);
  EXPECT_THROW((void)controller.update(zero, zero, bad, kStep), std::invalid_argument);
  bad = zero;
  bad(4) = kPi / 2.0;
  EXPECT_THROW((void)controller.update(bad, zero, zero, kStep), std::invalid_argument);
  EXPECT_THROW(SlidingModeController<Micro>(Micro::Params{}, SlidingModeGains::asmc(),
                                            Vector6::Constant(std::nan(""))),
               std::invalid_argument);
}

// ------------------------------------------------------------------------------------------
// Closed loop.

struct Trace {
  std::vector<double> t, K11, sigma_norm;
  Vector6 final_sigma = Vector6::Zero();
  Vector6 final_nu = Vector6::Zero();
  double max_abs_other = 0.0;  // max over the run of |v|, |w|, |p|, |q|, |r|
};

// S1a (equations.md §6): nominal plant, no current, V_d from rest at the origin, `duration` at 1
// kHz. The final sigma and nu are those at t = duration: one more update() at the final state.
template <class Model>
Trace run_closed_loop(const SlidingModeGains& gains, const Vector6& V_d, double duration) {
  const typename Model::Params params;
  Plant<Model> plant(params);
  SlidingModeController<Model> controller(params, gains, plant.state().q);
  Trace trace;
  const long steps = std::lround(duration / kStep);
  for (long k = 0; k < steps; ++k) {
    const PlantState& x = plant.state();
    const ControllerOutput<Model>& out = controller.update(x.q, x.qdot, V_d, kStep);
    trace.t.push_back(plant.time());
    trace.K11.push_back(out.K(0));
    trace.sigma_norm.push_back(out.sigma.norm());
    const Vector6 nu = body_velocity(x.q, x.qdot);
    trace.max_abs_other = std::max(trace.max_abs_other, nu.tail<5>().cwiseAbs().maxCoeff());
    (void)plant.step(out.tau, Eigen::Vector3d::Zero());
  }
  const PlantState& x = plant.state();
  trace.final_sigma = controller.update(x.q, x.qdot, V_d, kStep).sigma;
  trace.final_nu = body_velocity(x.q, x.qdot);
  trace.t.push_back(plant.time());
  trace.K11.push_back(controller.output().K(0));
  trace.sigma_norm.push_back(trace.final_sigma.norm());
  return trace;
}

TEST(SlidingModeController, S1aSurgeStepOnTheExactModel) {
  const SlidingModeGains gains = SlidingModeGains::asmc();
  Vector6 V_d = Vector6::Zero();
  V_d(0) = 1.0;
  const Trace trace = run_closed_loop<Micro>(gains, V_d, 10.0);
  ASSERT_NEAR(trace.t.back(), 10.0, 1e-12);

  // sigma(0) = -qdot_d(0) = [-1 0 0 0 0 0]: the step command is a step in qdot_d.
  EXPECT_NEAR(trace.sigma_norm.front(), 1.0, 1e-15);
  const std::size_t peak = static_cast<std::size_t>(
      std::max_element(trace.K11.begin(), trace.K11.end()) - trace.K11.begin());
  std::size_t first_sliding = 0;  // first sample with |sigma| < mu
  while (first_sliding < trace.sigma_norm.size() && trace.sigma_norm[first_sliding] >= gains.mu)
    ++first_sliding;
  std::size_t back_to_floor = peak;  // first sample after the peak at the floor
  while (back_to_floor < trace.K11.size() &&
         trace.K11[back_to_floor] > gains.K_min * (1.0 + kStep) + 1e-15)
    ++back_to_floor;
  std::printf(
      "S1a (exact model): K_11 peak %.4f at t = %.3f s; |sigma| < mu from t = %.3f s; "
      "K_11 back at the floor at t = %.3f s\n",
      trace.K11[peak], trace.t[peak], trace.t[first_sliding], trace.t[back_to_floor]);
  std::printf(
      "S1a at t = 10 s: |sigma| = %.3e, |u - 1| = %.3e m/s, max over the run of |v|, |w|, "
      "|p|, |q|, |r| = %.3e; K_11(10 s) = %.6f\n",
      trace.final_sigma.norm(), std::abs(trace.final_nu(0) - 1.0), trace.max_abs_other,
      trace.K11.back());

  EXPECT_LT(trace.final_sigma.norm(), 1e-3);
  EXPECT_LT(std::abs(trace.final_nu(0) - 1.0), 1e-3);
  EXPECT_LT(trace.max_abs_other, 1e-6);
  EXPECT_LT(trace.final_nu.tail<5>().cwiseAbs().maxCoeff(), 1e-6);

  // The K_11 shape: from K_min, up to a peak well above the floor, back to the floor. The brief's
  // bounds are a peak in (0, 2) s above 10 K_min; measured (not tuned): 6.95 at 0.435 s, i.e.
  // k_alpha times the reaching time, back at the floor at 0.87 s. The bounds below are that
  // shape with a wide margin (the paper's 4.7 at <= 0.6 s is inside them too).
  EXPECT_EQ(trace.K11.front(), gains.K_min);
  EXPECT_GT(trace.t[peak], 0.2);
  EXPECT_LT(trace.t[peak], 1.0);
  EXPECT_GT(trace.K11[peak], 3.0);
  EXPECT_LT(trace.K11[peak], 12.0);
  // Linear rise at k_alpha: the peak is k_alpha (t_peak - dt) above the floor, to round-off.
  EXPECT_NEAR(trace.K11[peak],
              gains.K_min * (1.0 + kStep) + gains.k_alpha * (trace.t[peak] - kStep), 1e-9);
  EXPECT_LE(trace.K11.back(), gains.K_min * (1.0 + kStep) + 1e-15);
  EXPECT_LT(trace.t[back_to_floor], 2.0);
  // Rises monotonically to the peak, falls monotonically to the floor.
  for (std::size_t k = 1; k <= peak; ++k) ASSERT_GE(trace.K11[k], trace.K11[k - 1]) << k;
  for (std::size_t k = peak + 1; k <= back_to_floor; ++k)
    ASSERT_LE(trace.K11[k], trace.K11[k - 1]) << k;
  // The gain peaks when the sliding mode is reached: |sigma| < mu from about the peak on.
  EXPECT_NEAR(trace.t[peak], trace.t[first_sliding], 2e-3);
  for (std::size_t k = first_sliding; k < trace.sigma_norm.size(); ++k)
    ASSERT_LT(trace.sigma_norm[k], gains.mu) << "left the sliding mode at t = " << trace.t[k];
}

// update() with a plant's frame (what the runner passes) is update() computing its own: the
// same output, bit for bit, over a closed loop.
TEST(SlidingModeController, UpdateWithThePlantsFrameIsTheSame) {
  const micro_auv::Model::Params p{};
  PlantState start;
  start.q << 0.0, 0.0, 0.5, 0.05, -0.04, 0.3;
  Plant<Micro> plant(p, PlantSettings{}, start);
  SlidingModeController<Micro> own(p, SlidingModeGains::asmc(), start.q);
  SlidingModeController<Micro> given(p, SlidingModeGains::asmc(), start.q);
  Vector6 V_d = Vector6::Zero();
  V_d << 0.5, 0.1, 0.0, 0.0, 0.0, 0.2;
  for (int k = 0; k < 2000; ++k) {
    const PlantState& x = plant.state();
    const auto& a = own.update(x.q, x.qdot, V_d, kStep);
    const auto& b = given.update(x.q, x.qdot, V_d, kStep, plant.frame());
    ASSERT_EQ(a.tau, b.tau) << "step " << k;
    ASSERT_EQ(a.sigma, b.sigma) << "step " << k;
    ASSERT_EQ(a.K, b.K) << "step " << k;
    (void)plant.step(a.tau, Eigen::Vector3d(0.1, 0.2, 0.0));
  }
}

TEST(SlidingModeController, FixedGainsNeverChange) {
  Vector6 V_d = Vector6::Zero();
  V_d(0) = 1.0;
  for (const SlidingModeGains& gains : {SlidingModeGains::smc(), SlidingModeGains::pd()}) {
    const Micro::Params params;
    Plant<Micro> plant(params);
    SlidingModeController<Micro> controller(params, gains, Vector6::Zero());
    double final_sigma = 0.0;
    for (int k = 0; k < 3000; ++k) {
      const ControllerOutput<Micro>& out =
          controller.update(plant.state().q, plant.state().qdot, V_d, kStep);
      ASSERT_EQ(out.K, gains.K_fixed) << k;
      ASSERT_EQ(controller.K(), gains.K_fixed) << k;
      final_sigma = out.sigma.norm();
      (void)plant.step(out.tau, Eigen::Vector3d::Zero());
    }
    EXPECT_LT(final_sigma, 0.1);  // both converge too (the same law)
  }
}

// An over-actuated vehicle with restoring moments (r_B != 0): the same law through the 7x6 B^+.
TEST(SlidingModeController, OverActuatedClosedLoopConverges) {
  Vector6 V_d;
  V_d << 0.5, 0.0, 0.1, 0.0, 0.0, 0.2;
  const Trace trace = run_closed_loop<Tilted>(SlidingModeGains::asmc(), V_d, 5.0);
  std::printf("tilted_auv, V_d = [0.5 0 0.1 0 0 0.2], 5 s: |sigma| = %.3e, |nu - V_d| = %.3e\n",
              trace.final_sigma.norm(), (trace.final_nu - V_d).norm());
  EXPECT_LT(trace.final_sigma.norm(), 1e-2);
  EXPECT_LT((trace.final_nu - V_d).norm(), 1e-2);
}

// ------------------------------------------------------------------------------------------
// No heap allocation.

template <class Model>
void expect_no_allocation() {
  const typename Model::Params params;
  PlantSettings settings;
  settings.substeps = 10;  // as the scenarios run it
  Plant<Model> plant(params, settings);
  SlidingModeController<Model> controller(params, SlidingModeGains::asmc(), Vector6::Zero());
  Vector6 V_d;
  V_d << 1.0, 0.0, 0.1, 0.0, 0.0, 0.3;
  const Eigen::Vector3d current(0.3, 0.3, 0.0);
  double sum = 0.0;
  const std::size_t before = g_allocation_count;
  for (int k = 0; k < 200; ++k) {
    const ControllerOutput<Model>& out =
        controller.update(plant.state().q, plant.state().qdot, V_d, kStep);
    sum += plant.step(out.tau, current).q.sum() + out.sigma.sum();
  }
  EXPECT_EQ(g_allocation_count - before, 0u) << Model::name;
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(NoAllocation, PlantStepAndControllerUpdate) {
  expect_no_allocation<Micro>();
  expect_no_allocation<Tilted>();
  // The counter does see allocations (so the checks above are not vacuous).
  const std::size_t before = g_allocation_count;
  ::operator delete(::operator new(16));
  EXPECT_GT(g_allocation_count, before);
}

}  // namespace
}  // namespace remora
