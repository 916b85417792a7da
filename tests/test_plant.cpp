// The plant (equations.md §3, §6): the convergence order of both integrators, the exponential
// integrator's phi functions and its exact treatment of the stiff damping, divergence detection
// (pitch singularity, non-finite state), settings and state validation, time keeping.
#include "remora/control/plant.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "micro_auv/model.hpp"
#include "tilted_auv/model.hpp"

namespace remora {
namespace {

using MicroPlant = Plant<micro_auv::Model>;
using Thrust = micro_auv::Model::ThrustVector;

// The order test needs a smooth right-hand side: the quadratic damping |u| u is only C^1 at
// u = 0 (some relative velocity crosses zero during a drift through a current), which spoils the
// order, and it is stiff for the seed vehicle (yaw: 2 N_rr |r| / (J_zz + J_zz^a) = 9.7e3 |r| 1/s,
// beyond RK4's stability limit 2.785 / h for |r| > 0.29 rad/s at h = 1 ms). So the quadratic
// terms are replaced by linear damping on every axis; everything else (Coriolis, added mass,
// restoring terms, the current) stays.
template <class Model>
typename Model::Params smooth_params() {
  typename Model::Params p;
  p.X_uu = p.Y_vv = p.Z_ww = p.K_pp = p.M_qq = p.N_rr = 0.0;
  p.X_u = 0.5;
  p.Y_v = 0.8;
  p.Z_w = 0.9;
  p.K_p = 0.02;
  p.M_q = 0.03;
  p.N_r = 0.01;
  return p;
}

// A free drift (no thrust) through a constant current, from a state with every velocity
// component non-zero. Returns the state after `duration` with step h.
template <class Model>
PlantState drift(Integrator integrator, double h, double duration) {
  PlantSettings settings;
  settings.step = h;
  settings.integrator = integrator;
  PlantState initial;
  initial.q << 0.5, -0.3, 2.0, 0.2, -0.15, 0.7;
  initial.qdot << 0.8, -0.4, 0.3, 0.6, -0.5, 0.9;
  Plant<Model> plant(smooth_params<Model>(), settings, initial);
  const long steps = std::lround(duration / h);
  const typename Model::ThrustVector tau = Model::ThrustVector::Zero();
  const Eigen::Vector3d current(0.2, -0.1, 0.05);
  for (long i = 0; i < steps; ++i) (void)plant.step(tau, current);
  EXPECT_NEAR(plant.time(), duration, 1e-12);
  return plant.state();
}

double state_error(const PlantState& a, const PlantState& b) {
  return std::max((a.q - b.q).cwiseAbs().maxCoeff(), (a.qdot - b.qdot).cwiseAbs().maxCoeff());
}

template <class Model>
void check_fourth_order(Integrator integrator, const char* name) {
  const double duration = 1.0;
  const double h = 0.01;
  const PlantState coarse = drift<Model>(integrator, h, duration);
  const PlantState half = drift<Model>(integrator, h / 2.0, duration);
  const PlantState reference = drift<Model>(integrator, h / 8.0, duration);
  const double error_h = state_error(coarse, reference);
  const double error_h2 = state_error(half, reference);
  const double ratio = error_h / error_h2;
  // error(h) / error(h/2) -> 2^4 = 16 for a fourth-order method (Euler would give 2, a
  // second-order method 4); the h/8 reference's own error (8^-4 of error(h)) shifts it by < 0.5 %.
  std::printf("%s %s free drift, 1 s: error(h = %g) = %.3e, error(h/2) = %.3e, ratio %.2f\n", name,
              to_string(integrator), h, error_h, error_h2, ratio);
  EXPECT_GT(error_h2, 1e-12) << "errors at the round-off level say nothing about the order";
  EXPECT_GT(ratio, 12.0);
  EXPECT_LT(ratio, 20.0);
}

TEST(Plant, Rk4IsFourthOrder) {
  check_fourth_order<micro_auv::Model>(Integrator::rk4, "micro_auv");
  check_fourth_order<tilted_auv::Model>(Integrator::rk4, "tilted_auv");
}

// The exponential RK4 is fourth order too on a smooth problem: its linear part (here the linear
// damping, lambda = X_u / (m + m_ax), ...) is exact, the rest goes through RK4-like stages.
TEST(Plant, ExponentialRk4IsFourthOrder) {
  check_fourth_order<micro_auv::Model>(Integrator::exponential, "micro_auv");
  check_fourth_order<tilted_auv::Model>(Integrator::exponential, "tilted_auv");
}

// phi_k(x) against their closed forms in long double (x away from 0, where they do not cancel
// much), against their Taylor series summed in long double (x near 0), and the values at x = -1
// from e^-1 alone: phi1 = 1 - 1/e, phi2 = 1/e, phi3 = 1/2 - 1/e.
TEST(Plant, PhiFunctionsMatchTheirDefinitions) {
  const auto closed = [](long double x, int k) {
    long double e = std::exp(x);
    if (k == 0) return e;
    long double num = e - 1.0L, fact = 1.0L, power = 1.0L;
    for (int j = 1; j < k; ++j) {
      power *= x;
      fact *= j;
      num -= power / fact;
    }
    return num / (power * x);
  };
  const auto series = [](long double x, int k) {
    long double sum = 0.0L, term = 1.0L;
    for (int j = 1; j <= k; ++j) term /= j;  // 1/k!
    for (int j = 0; j < 40; ++j) {
      sum += term;
      term *= x / (j + k + 1);
    }
    return sum;
  };
  for (const double x : {-0.0, -1e-12, -1e-5, -0.01, -0.3, -0.7, -0.999999, -1.0, -1.000001, -1.5,
                         -2.785, -4.0, -9.5, -40.0, -700.0, -1e5}) {
    const detail::PhiFunctions f = detail::phi_functions(x);
    const double got[4] = {f.exp, f.phi1, f.phi2, f.phi3};
    for (int k = 0; k < 4; ++k) {
      const long double want = std::abs(x) < 0.5 ? series(x, k) : closed(x, k);
      EXPECT_NEAR(got[k], static_cast<double>(want),
                  2e-15 * std::abs(static_cast<double>(want)) + 1e-300)
          << "phi" << k << "(" << x << ")";
    }
  }
  const double inv_e = std::exp(-1.0);
  const detail::PhiFunctions at_minus_one = detail::phi_functions(-1.0);
  EXPECT_NEAR(at_minus_one.phi1, 1.0 - inv_e, 2e-16);
  EXPECT_NEAR(at_minus_one.phi2, inv_e, 2e-16);
  EXPECT_NEAR(at_minus_one.phi3, 0.5 - inv_e, 2e-16);
  // Continuous across the switch between the series and the closed forms.
  const detail::PhiFunctions below = detail::phi_functions(std::nextafter(-1.0, 0.0));
  EXPECT_NEAR(below.phi3, at_minus_one.phi3, 1e-15);
}

TEST(Plant, TimeIsStepCountTimesStep) {
  MicroPlant plant{micro_auv::Model::Params{}};
  for (int i = 0; i < 1000; ++i) (void)plant.step(Thrust::Zero(), Eigen::Vector3d::Zero());
  EXPECT_EQ(plant.step_count(), 1000);
  EXPECT_EQ(plant.time(), 1000 * 1e-3);
  // At rest, no thrust, no current: only the 0.8 N net buoyancy acts, upward (-z, NED).
  EXPECT_LT(plant.state().qdot(2), 0.0);
  EXPECT_EQ(plant.state().qdot(0), 0.0);
  PlantState start;
  start.q(0) = 3.0;
  plant.reset(start);
  EXPECT_EQ(plant.time(), 0.0);
  EXPECT_EQ(plant.state().q(0), 3.0);
}

// frame() is attitude_frame(state().q) after construction, every step (one substep or several)
// and reset: the runner and the controller take it instead of computing their own.
TEST(Plant, FrameIsTheAttitudeFrameOfTheState) {
  PlantState start;
  start.q << 0.1, -0.2, 0.3, 0.2, -0.3, 1.1;
  start.qdot << 0.5, 0.1, 0.0, 0.3, -0.2, 2.0;  // a fast yaw: several substeps per step
  MicroPlant plant{micro_auv::Model::Params{}, PlantSettings{}, start};
  const auto expect_frame_of_state = [&plant](const char* when) {
    const AttitudeFrame expected = attitude_frame(plant.state().q);
    const AttitudeFrame& f = plant.frame();
    EXPECT_EQ(f.A, expected.A) << when;
    EXPECT_EQ(f.W, expected.W) << when;
    EXPECT_EQ(f.W_inv, expected.W_inv) << when;
    EXPECT_EQ(f.sin_phi, std::sin(plant.state().q(3))) << when;
    EXPECT_EQ(f.cos_psi, std::cos(plant.state().q(5))) << when;
  };
  expect_frame_of_state("after construction");
  Thrust tau = Thrust::Zero();
  tau(0) = 2.0;
  int most_substeps = 0;
  for (int i = 0; i < 50; ++i) {
    (void)plant.step(tau, Eigen::Vector3d(0.2, 0.1, 0.0));
    most_substeps = std::max(most_substeps, plant.last_substeps());
    expect_frame_of_state("after a step");
  }
  EXPECT_GT(most_substeps, 1) << "the test meant to cover steps of several substeps";
  plant.reset(start);
  expect_frame_of_state("after reset");
}

TEST(Plant, ThrowsAtThePitchSingularity) {
  MicroPlant plant{micro_auv::Model::Params{}};
  Thrust tau = Thrust::Zero();
  tau(5) = 100.0;  // aft vertical thruster d3 (x = -0.19 m) pushing down: nose-up pitch moment
  double t_before = 0.0;
  try {
    for (int i = 0; i < 100000; ++i) {
      t_before = plant.time();
      (void)plant.step(tau, Eigen::Vector3d::Zero());
    }
    FAIL() << "no PlantDiverged";
  } catch (const PlantDiverged& e) {
    const std::string what = e.what();
    std::printf("%s\n", what.c_str());
    EXPECT_GT(e.time(), 0.1);
    EXPECT_EQ(e.time(), t_before + 1e-3);
    EXPECT_EQ(e.time(), plant.time());
    EXPECT_GE(std::abs(e.state().q(4)), kHalfPi - 0.05);
    EXPECT_LT(std::abs(e.state().q(4)), kHalfPi);  // caught before the singularity itself
    EXPECT_EQ(what.rfind("plant diverged at t = ", 0), 0u) << what;
    char time_text[32];
    std::snprintf(time_text, sizeof time_text, "t = %.6g s", e.time());
    EXPECT_NE(what.find(time_text), std::string::npos) << what;
    EXPECT_NE(e.cause().find("theta = "), std::string::npos);
    EXPECT_NE(e.cause().find("within 0.05 rad of the Euler singularity"), std::string::npos);
    EXPECT_NE(what.find(e.cause()), std::string::npos);
    EXPECT_NE(what.find("q = ["), std::string::npos);
    EXPECT_NE(what.find("qdot = ["), std::string::npos);
  }
}

TEST(Plant, ThrowsOnANonFiniteState) {
  MicroPlant plant{micro_auv::Model::Params{}};
  for (int i = 0; i < 10; ++i) (void)plant.step(Thrust::Zero(), Eigen::Vector3d::Zero());
  Thrust tau = Thrust::Zero();
  tau(0) = std::numeric_limits<double>::quiet_NaN();
  try {
    (void)plant.step(tau, Eigen::Vector3d::Zero());
    FAIL() << "no PlantDiverged";
  } catch (const PlantDiverged& e) {
    const std::string what = e.what();
    EXPECT_DOUBLE_EQ(e.time(), 0.011);
    EXPECT_NE(what.find("plant diverged at t = 0.011 s: the state is not finite"),
              std::string::npos)
        << what;
    EXPECT_NE(e.cause().find("thrust tau was not finite"), std::string::npos) << e.cause();
    EXPECT_FALSE(e.state().qdot.allFinite());
  }
  // A non-finite current too.
  plant.reset(PlantState{});
  EXPECT_THROW((void)plant.step(Thrust::Zero(),
                                Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0, 0)),
               PlantDiverged);
}

// substeps = n over a step h is n plain steps of h / n (the thrust and current held throughout).
TEST(Plant, SubstepsAreFinerStepsWithTheInputHeld) {
  PlantSettings coarse_settings;
  coarse_settings.substeps = 4;
  PlantSettings fine_settings;
  fine_settings.step = coarse_settings.step / 4.0;
  PlantState initial;
  initial.qdot << 0.5, 0.1, -0.2, 0.3, -0.2, 0.2;
  MicroPlant coarse(micro_auv::Model::Params{}, coarse_settings, initial);
  MicroPlant fine(micro_auv::Model::Params{}, fine_settings, initial);
  const Thrust tau = Thrust::LinSpaced(-1.0, 2.0);
  const Eigen::Vector3d current(0.3, 0.2, 0.0);
  for (int k = 0; k < 100; ++k) {
    (void)coarse.step(tau, current);
    for (int i = 0; i < 4; ++i) (void)fine.step(tau, current);
  }
  EXPECT_EQ(coarse.state().q, fine.state().q);
  EXPECT_EQ(coarse.state().qdot, fine.state().qdot);
  EXPECT_EQ(coarse.step_count(), 100);
  EXPECT_NEAR(coarse.time(), 0.1, 1e-15);
}

// The seed vehicle's yaw is stiff: linearised, the quadratic damping gives the eigenvalue
// -2 N_rr |r| / (J_zz + J_zz^a) = -9679 |r| 1/s, and RK4 is stable only for |lambda h| < 2.785:
// |r| < 0.288 rad/s at h = 1 ms. A free yaw spin at 0.9 rad/s blows up at 1 ms, and decays as
// it physically does (monotonically, r(t) = r0 / (1 + 4840 r0 t)) with 4 substeps (lambda h = 2.2).
TEST(Plant, StiffYawGetsSubstepsFromTheDampingRate) {
  const micro_auv::Model::Params params;
  const double J = params.J_zz + params.J_zz_a;
  const double stiffness = 2.0 * params.N_rr / J;  // [1/rad]: lambda = stiffness |r|
  EXPECT_NEAR(stiffness, 9679.0, 1.0);
  PlantState spin;
  spin.qdot(5) = 0.9;  // psi_dot = r at zero roll and pitch; RK4 at 1 ms is unstable above 0.288
  PlantSettings rk4;
  rk4.integrator = Integrator::rk4;
  MicroPlant plant(params, rk4, spin);
  EXPECT_NEAR(plant.damping_rate(Eigen::Vector3d::Zero()), stiffness * 0.9, 1e-9 * stiffness);
  double previous = spin.qdot(5);
  for (int k = 1; k <= 100; ++k) {
    const double r = plant.step(Thrust::Zero(), Eigen::Vector3d::Zero()).qdot(5);
    if (k == 1) {
      // n = ceil(h lambda / bound) = ceil(1e-3 * 9679 * 0.9 / 1.0) = 9
      EXPECT_EQ(plant.last_substeps(), 9);
    }
    ASSERT_GT(r, 0.0) << k;
    ASSERT_LT(r, previous) << k;
    previous = r;
  }
  EXPECT_LT(plant.last_substeps(), 9) << "fewer substeps as the yaw rate decays";
  const double t = plant.time();
  const double exact = 0.9 / (1.0 + 0.5 * stiffness * 0.9 * t);  // r' = -(N_rr / J) r^2
  EXPECT_NEAR(previous, exact, 1e-3 * exact);

  // Too stiff to integrate within max_substeps: the run stops with the cause.
  PlantSettings capped = rk4;
  capped.max_substeps = 4;
  MicroPlant limited(params, capped, spin);
  try {
    static_cast<void>(limited.step(Thrust::Zero(), Eigen::Vector3d::Zero()));
    FAIL() << "no divergence reported";
  } catch (const PlantDiverged& e) {
    EXPECT_NE(std::string(e.what()).find("yaw rate r = 0.9"), std::string::npos) << e.what();
  }
}

// The same free yaw spin, 0.9 rad/s (lambda h = 8.7 at 1 ms), with the exponential RK4: its
// default bound |lambda h_sub| <= 4 gives 3 substeps where RK4 takes 9, and with one substep per
// step (bound 1000, where RK4 would blow up) it is still stable and monotone. This free decay is
// the exponential RK4's worst case: the rate falls by 80 % within the first step, far from the
// linearisation at its start, and its error against the closed form
// r(t) = r0 / (1 + (N_rr / J) r0 t) is larger than RK4's with 9 substeps (docs/closed-loop.md,
// "Substeps and accuracy": in the closed loops, where the rates change little within a step, it
// is the more accurate one).
TEST(Plant, ExponentialRk4TakesTheStiffYawWithFewerSubsteps) {
  const micro_auv::Model::Params params;
  const double J = params.J_zz + params.J_zz_a;
  PlantState spin;
  spin.qdot(5) = 0.9;
  const auto run = [&](Integrator integrator, double bound, int* first_substeps,
                       std::int64_t* substeps) {
    PlantSettings settings;
    settings.integrator = integrator;
    settings.stiffness_bound = bound;
    MicroPlant plant(params, settings, spin);
    double worst = 0.0, previous = spin.qdot(5);
    for (int k = 1; k <= 200; ++k) {
      const double r = plant.step(Thrust::Zero(), Eigen::Vector3d::Zero()).qdot(5);
      if (k == 1) *first_substeps = plant.last_substeps();
      EXPECT_GT(r, 0.0) << k;
      EXPECT_LT(r, previous) << k;
      previous = r;
      const double exact = 0.9 / (1.0 + params.N_rr / J * 0.9 * plant.time());
      worst = std::max(worst, std::abs(r - exact) / exact);
    }
    *substeps = plant.substep_count();
    return worst;
  };
  int first_rk4 = 0, first_exp = 0, first_one = 0;
  std::int64_t n_rk4 = 0, n_exp = 0, n_one = 0;
  const double e_rk4 = run(Integrator::rk4, 0.0, &first_rk4, &n_rk4);
  const double e_exp = run(Integrator::exponential, 0.0, &first_exp, &n_exp);
  const double e_one = run(Integrator::exponential, 1000.0, &first_one, &n_one);
  std::printf(
      "free yaw spin, 200 steps: relative error rk4 %.3e (%lld substeps), exponential "
      "%.3e (%lld), exponential at one substep %.3e (%lld)\n",
      e_rk4, static_cast<long long>(n_rk4), e_exp, static_cast<long long>(n_exp), e_one,
      static_cast<long long>(n_one));
  EXPECT_EQ(first_rk4, 9);  // ceil(1e-3 * 9679 * 0.9 / 1)
  EXPECT_EQ(first_exp, 3);  // ceil(1e-3 * 9679 * 0.9 / 4)
  EXPECT_EQ(first_one, 1);
  EXPECT_EQ(n_one, 200);
  EXPECT_EQ(n_exp, 202);  // 3 substeps in the first step, 1 after it
  EXPECT_LT(e_rk4, 1e-3);
  EXPECT_LT(e_exp, 1e-2);
  EXPECT_LT(e_one, 1e-1);
}

// substep_count() is the sum of every step's substeps (the runner reports 4 forward_dynamics
// calls per substep); reset() clears it.
TEST(Plant, SubstepCountSumsTheStepsSubsteps) {
  PlantState spin;
  spin.qdot(5) = 0.9;  // stiff yaw: 3 substeps at first (exponential RK4), fewer as it decays
  MicroPlant plant(micro_auv::Model::Params{}, PlantSettings{}, spin);
  std::int64_t sum = 0;
  for (int k = 0; k < 50; ++k) {
    (void)plant.step(Thrust::Zero(), Eigen::Vector3d::Zero());
    sum += plant.last_substeps();
  }
  EXPECT_EQ(plant.substep_count(), sum);
  EXPECT_GT(sum, 50);
  plant.reset(spin);
  EXPECT_EQ(plant.substep_count(), 0);
}

std::string settings_message(const PlantSettings& settings) {
  try {
    MicroPlant plant(micro_auv::Model::Params{}, settings);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

// One classical RK4 step of h on (q, qdot) with qddot from `acceleration`, written out here
// from the Butcher tableau, for the plant's fixed-step and coupling readings to be checked
// against.
template <class Acceleration>
PlantState rk4_step(const PlantState& x, double h, const Acceleration& acceleration) {
  const Vector6 a1 = acceleration(x.q, x.qdot);
  const Vector6 a2 = acceleration(x.q + 0.5 * h * x.qdot, x.qdot + 0.5 * h * a1);
  const Vector6 v2 = x.qdot + 0.5 * h * a1;
  const Vector6 v3 = x.qdot + 0.5 * h * a2;
  const Vector6 a3 = acceleration(x.q + 0.5 * h * v2, v3);
  const Vector6 v4 = x.qdot + h * a3;
  const Vector6 a4 = acceleration(x.q + h * v3, v4);
  PlantState y;
  y.q = x.q + (h / 6.0) * (x.qdot + 2.0 * v2 + 2.0 * v3 + v4);
  y.qdot = x.qdot + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  return y;
}

// fixed_rk4 is what a fixed-step ode4 at the control rate does: on the stiff yaw spin (h lambda
// = 8.7, where rk4 takes 9 substeps and a max_substeps of 4 stops the run as too stiff) it takes
// one RK4 step of h per step, the same as the tableau above, and never stops for stiffness; it
// records the stiffness it stepped over.
TEST(Plant, FixedRk4TakesOneRk4StepPerStepWhateverTheStiffness) {
  const micro_auv::Model::Params params;
  PlantState spin;
  spin.q << 0.1, -0.2, 0.5, 0.05, -0.04, 0.3;
  spin.qdot << 0.4, 0.1, -0.05, 0.02, 0.03, 0.9;
  PlantSettings fixed;
  fixed.integrator = Integrator::fixed_rk4;
  fixed.max_substeps = 1;  // would stop rk4 and exponential at once
  MicroPlant plant(params, fixed, spin);
  const Eigen::Vector3d current(0.3, 0.2, 0.0);
  Thrust tau;
  tau << 1.0, -0.5, 0.8, 0.2, -0.3, 0.4;
  const double lambda = plant.damping_rate(current);
  EXPECT_GT(fixed.step * lambda, 2.785) << "beyond RK4's stability limit";
  const micro_auv::Model::PreparedParams prepared(params);
  const PlantState expected = rk4_step(spin, fixed.step, [&](const Vector6& q, const Vector6& v) {
    Vector6 a;
    micro_auv::Model::forward_dynamics(prepared, q, v, current, tau, &a);
    return a;
  });
  const PlantState& x = plant.step(tau, current);
  EXPECT_EQ(plant.last_substeps(), 1);
  EXPECT_EQ(plant.substep_count(), 1);
  EXPECT_DOUBLE_EQ(plant.peak_stiffness(), fixed.step * lambda);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(x.q(i), expected.q(i), 1e-15 * (1.0 + std::abs(expected.q(i)))) << i;
    EXPECT_NEAR(x.qdot(i), expected.qdot(i), 1e-13 * (1.0 + std::abs(expected.qdot(i)))) << i;
  }
  // The same state under rk4 with that max_substeps is too stiff to integrate.
  PlantSettings capped;
  capped.integrator = Integrator::rk4;
  capped.max_substeps = 1;
  MicroPlant limited(params, capped, spin);
  try {
    static_cast<void>(limited.step(tau, current));
    FAIL() << "rk4 did not stop";
  } catch (const PlantDiverged& e) {
    EXPECT_EQ(e.kind(), PlantDiverged::Kind::too_stiff);
  }
}

// current.coupling: damping_only keeps the current in the damping D(nu_r) nu_r and takes it out
// of the Coriolis and centripetal terms. Checked against H built from the generated bias vector
// alone: with the damping zeroed, H_0(q, qdot, v_c) holds the Coriolis, centripetal and
// restoring terms, and H - H_0 the damping, so the damping_only bias is
// H_0(q, qdot, 0) + (H - H_0)(q, qdot, v_c), and qddot = M^-1 (S tau - that).
TEST(Plant, DampingOnlyCouplingTakesTheCurrentOutOfTheCoriolisTerms) {
  using Model = micro_auv::Model;
  const Model::Params params;
  const Model::Params undamped = with_damping_scaled(params, 0.0);
  const Model::PreparedParams full(params), none(undamped);
  PlantState x;
  x.q << 0.1, -0.2, 0.5, 0.05, -0.04, 0.3;
  x.qdot << 0.4, -0.2, 0.1, 0.02, 0.03, 0.05;
  const Eigen::Vector3d current(0.6, 0.5, 0.1);
  Thrust tau;
  tau << 1.0, -0.5, 0.8, 0.2, -0.3, 0.4;
  const auto damping_only = [&](const Vector6& q, const Vector6& v) {
    Matrix6 M;
    Vector6 H, H0_current, H0_still;
    Model::InputMatrix S;
    Model::dynamics(full, q, v, current, &M, &H, &S);
    Model::bias_vector(none, q, v, current, &H0_current);
    Model::bias_vector(none, q, v, Eigen::Vector3d::Zero(), &H0_still);
    const Vector6 bias = H0_still + (H - H0_current);
    return Vector6(M.ldlt().solve(S * tau - bias));
  };
  for (const Integrator integrator : {Integrator::fixed_rk4, Integrator::rk4}) {
    PlantSettings settings;
    settings.integrator = integrator;
    settings.current_coupling = CurrentCoupling::damping_only;
    MicroPlant plant(params, settings, x);
    const PlantState& y = plant.step(tau, current);
    ASSERT_EQ(plant.last_substeps(), 1) << "a mild state: one substep";
    const PlantState expected = rk4_step(x, settings.step, damping_only);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(y.q(i), expected.q(i), 1e-14) << to_string(integrator) << " " << i;
      EXPECT_NEAR(y.qdot(i), expected.qdot(i), 1e-12) << to_string(integrator) << " " << i;
    }
    // It is a different plant from eq. (29)'s: the Munk moment of the current is gone.
    PlantSettings relative = settings;
    relative.current_coupling = CurrentCoupling::relative;
    MicroPlant eq29(params, relative, x);
    EXPECT_GT((eq29.step(tau, current).qdot - y.qdot).norm(), 1e-5);
  }
  // Without a current the two couplings are the same plant.
  PlantSettings a, b;
  b.current_coupling = CurrentCoupling::damping_only;
  MicroPlant p_a(params, a, x), p_b(params, b, x);
  const Vector6 still_a = p_a.step(tau, Eigen::Vector3d::Zero()).qdot;
  const Vector6 still_b = p_b.step(tau, Eigen::Vector3d::Zero()).qdot;
  EXPECT_LT((still_a - still_b).norm(), 1e-14);
}

TEST(Plant, InvalidSettingsThrowNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  PlantSettings s;
  EXPECT_EQ(settings_message(s), "<no exception>");
  for (const double step : {0.0, -1e-3, nan, inf}) {
    s = PlantSettings{};
    s.step = step;
    EXPECT_NE(settings_message(s).find("plant: settings.step must be finite and > 0, got"),
              std::string::npos)
        << step;
  }
  s = PlantSettings{};
  s.step = nan;
  EXPECT_EQ(settings_message(s), "plant: settings.step must be finite and > 0, got nan");
  for (const int substeps : {0, -3}) {
    s = PlantSettings{};
    s.substeps = substeps;
    EXPECT_NE(settings_message(s).find("settings.substeps must be >= 1"), std::string::npos)
        << substeps;
  }
  // The stiffness bound: 0 is the integrator's default; for RK4 up to just inside its
  // real-axis stability limit, 2.785; the exponential RK4 up to 1000.
  for (const double bound : {-1.0, 2.79, nan, inf}) {
    s = PlantSettings{};
    s.integrator = Integrator::rk4;
    s.stiffness_bound = bound;
    EXPECT_NE(settings_message(s).find(
                  "settings.stiffness_bound must be in [0, 2.78] for the rk4 integrator"),
              std::string::npos)
        << bound;
  }
  for (const double bound : {-1.0, 1000.5, nan}) {
    s = PlantSettings{};
    s.stiffness_bound = bound;
    EXPECT_NE(settings_message(s).find(
                  "settings.stiffness_bound must be in [0, 1000] for the exponential integrator"),
              std::string::npos)
        << bound;
  }
  s = PlantSettings{};
  s.integrator = Integrator::rk4;
  s.stiffness_bound = 2.78;
  EXPECT_EQ(settings_message(s), "<no exception>");
  s.stiffness_bound = 0.0;
  EXPECT_EQ(effective_stiffness_bound(s), 1.0);
  s.integrator = Integrator::exponential;
  EXPECT_EQ(effective_stiffness_bound(s), 4.0);
  s.stiffness_bound = 100.0;
  EXPECT_EQ(settings_message(s), "<no exception>");
  EXPECT_EQ(effective_stiffness_bound(s), 100.0);
  s.integrator = static_cast<Integrator>(7);
  EXPECT_NE(settings_message(s).find("settings.integrator must be rk4, exponential or fixed_rk4"),
            std::string::npos);
  s = PlantSettings{};
  s.integrator = Integrator::fixed_rk4;
  EXPECT_EQ(settings_message(s), "<no exception>");
  s.substeps = 2;
  EXPECT_NE(settings_message(s).find("settings.substeps must be 1 for the fixed_rk4 integrator"),
            std::string::npos);
  s = PlantSettings{};
  s.current_coupling = static_cast<CurrentCoupling>(5);
  EXPECT_NE(settings_message(s).find("settings.current_coupling must be relative or damping_only"),
            std::string::npos);
  for (const double margin : {0.0, -0.1, kHalfPi, 2.0, nan}) {
    s = PlantSettings{};
    s.pitch_margin = margin;
    EXPECT_NE(settings_message(s).find("settings.pitch_margin must be finite and in (0, pi/2)"),
              std::string::npos)
        << margin;
  }
}

TEST(Plant, InvalidInitialStateThrows) {
  PlantState s;
  s.q(4) = 1.53;  // within the default 0.05 rad of pi/2
  EXPECT_THROW(MicroPlant(micro_auv::Model::Params{}, PlantSettings{}, s), std::invalid_argument);
  s.q(4) = 0.0;
  s.qdot(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(MicroPlant(micro_auv::Model::Params{}, PlantSettings{}, s), std::invalid_argument);
}

}  // namespace
}  // namespace remora
