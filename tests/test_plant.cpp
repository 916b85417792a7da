// The plant (spec §3, §6): RK4 convergence order, divergence detection (pitch singularity,
// non-finite state), settings and state validation, time keeping.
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
PlantState drift(double h, double duration) {
  PlantSettings settings;
  settings.step = h;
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
void check_fourth_order(const char* name) {
  const double duration = 1.0;
  const double h = 0.01;
  const PlantState coarse = drift<Model>(h, duration);
  const PlantState half = drift<Model>(h / 2.0, duration);
  const PlantState reference = drift<Model>(h / 8.0, duration);
  const double error_h = state_error(coarse, reference);
  const double error_h2 = state_error(half, reference);
  const double ratio = error_h / error_h2;
  // error(h) / error(h/2) -> 2^4 = 16 for a fourth-order method (Euler would give 2, a
  // second-order method 4); the h/8 reference's own error (8^-4 of error(h)) shifts it by < 0.5 %.
  std::printf("%s RK4 free drift, 1 s: error(h = %g) = %.3e, error(h/2) = %.3e, ratio %.2f\n",
              name, h, error_h, error_h2, ratio);
  EXPECT_GT(error_h2, 1e-12) << "errors at the round-off level say nothing about the order";
  EXPECT_GT(ratio, 12.0);
  EXPECT_LT(ratio, 20.0);
}

TEST(Plant, Rk4IsFourthOrder) {
  check_fourth_order<micro_auv::Model>("micro_auv");
  check_fourth_order<tilted_auv::Model>("tilted_auv");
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
  MicroPlant plant(params, PlantSettings{}, spin);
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
  PlantSettings capped;
  capped.max_substeps = 4;
  MicroPlant limited(params, capped, spin);
  try {
    static_cast<void>(limited.step(Thrust::Zero(), Eigen::Vector3d::Zero()));
    FAIL() << "no divergence reported";
  } catch (const PlantDiverged& e) {
    EXPECT_NE(std::string(e.what()).find("yaw rate r = 0.9"), std::string::npos) << e.what();
  }
}

// substep_count() is the sum of every step's substeps (the runner reports 4 forward_dynamics
// calls per substep); reset() clears it.
TEST(Plant, SubstepCountSumsTheStepsSubsteps) {
  PlantState spin;
  spin.qdot(5) = 0.9;  // stiff yaw: 9 substeps at first, fewer as it decays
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
  // The stiffness bound: up to just inside RK4's real-axis stability limit, 2.785.
  for (const double bound : {0.0, -1.0, 2.79, nan}) {
    s = PlantSettings{};
    s.stiffness_bound = bound;
    EXPECT_NE(settings_message(s).find("settings.stiffness_bound must be in (0, 2.78]"),
              std::string::npos)
        << bound;
  }
  s = PlantSettings{};
  s.stiffness_bound = 2.78;
  EXPECT_EQ(settings_message(s), "<no exception>");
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
