// divergence_prediction.h: the rays of a known mismatch, the frozen loop's verdict, the early
// warning's two indices.
#include "remora/control/divergence_prediction.h"

#include <cmath>

#include <gtest/gtest.h>

#include "micro_auv/model.hpp"
#include "remora/control/damping_margin.h"

namespace remora {
namespace {

using Model = micro_auv::Model;

TEST(DivergencePrediction, TheNominalPlantHasNoRayAndSurvives) {
  const Model::Params nominal;
  const DivergencePrediction p =
      predict_divergence<Model>(nominal, nominal, SlidingModeGains::asmc(), Vector6::Unit(0));
  EXPECT_TRUE(p.rays.empty());
  EXPECT_FALSE(p.frozen.escapes);
  EXPECT_EQ(p.verdict, DivergenceVerdict::survives);
  EXPECT_TRUE(p.allocation_gain.isApprox(Matrix6::Identity(), 1e-12));
}

TEST(DivergencePrediction, MoreDampingThanFedForwardHasNoRay) {
  const Model::Params nominal;
  const DivergencePrediction p = predict_divergence<Model>(
      nominal, with_damping_scaled(nominal, 1.15), SlidingModeGains::pd(), Vector6::Zero());
  EXPECT_TRUE(p.rays.empty());
  EXPECT_EQ(p.verdict, DivergenceVerdict::survives);
}

// Less yaw damping in the plant than eq. (43) cancels: the yaw axis is a ray with
// μ = (N_rr,c − N_rr,p) / (J_zz + J_zz^a) (G = I; no Coriolis term at a pure yaw rate), the
// diagonal case of damping_margin.h.
TEST(DivergencePrediction, AWeakerYawDampingIsTheYawRay) {
  const Model::Params nominal;
  Model::Params plant = nominal;
  plant.N_rr *= 0.85;
  const DivergencePrediction p =
      predict_divergence<Model>(nominal, plant, SlidingModeGains::asmc(), Vector6::Zero());
  const double mu = (nominal.N_rr - plant.N_rr) / (plant.J_zz + plant.J_zz_a);
  ASSERT_EQ(p.rays.size(), 2u);  // +e_6 and −e_6: the damping is odd in r
  for (const EscapeRay& r : p.rays) {
    EXPECT_EQ(r.axis, 5);
    EXPECT_NEAR(std::abs(r.direction(5)), 1.0, 1e-9);
    EXPECT_NEAR(r.growth, mu, 1e-6 * mu);
    EXPECT_NEAR(r.restoring, 2.0, 1e-9);  // λ + K2, P = I
    // r* solves μ r² = c r + K r^{1/2}
    const double rs = r.escape_speed;
    EXPECT_NEAR(mu * rs * rs, r.restoring * rs + r.switching * std::sqrt(rs), 1e-9);
    EXPECT_FALSE(r.attitude());
  }
  EXPECT_TRUE(damping_margin<Model>(nominal, plant).predicts_divergence());
  // Nothing pushes a pure yaw mismatch from rest without a current: the frozen loop stays put.
  EXPECT_FALSE(p.frozen.escapes);
  EXPECT_EQ(p.verdict, DivergenceVerdict::survives);
}

TEST(DivergencePrediction, ACurrentKicksTheYawRay) {
  const Model::Params nominal;
  Model::Params plant = nominal;
  plant.N_rr *= 0.85;
  plant.m_ay *= 1.15;  // a Munk yaw moment (m_ay − m_ax) u_r v_r the controller does not cancel
  FrozenLoopSettings settings;
  settings.current = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  const DivergencePrediction p = predict_divergence<Model>(nominal, plant, SlidingModeGains::asmc(),
                                                           Vector6::Unit(0), settings);
  EXPECT_TRUE(p.frozen.escapes);
  EXPECT_EQ(p.verdict, DivergenceVerdict::diverges);
  EXPECT_EQ(p.worst_axis, 5);
}

TEST(DivergenceWarning, FiresBeyondTheEscapeSpeedOnly) {
  const Model::Params nominal;
  Model::Params plant = nominal;
  plant.N_rr *= 0.85;
  const DivergencePrediction p =
      predict_divergence<Model>(nominal, plant, SlidingModeGains::asmc(), Vector6::Zero());
  ASSERT_FALSE(p.rays.empty());
  const double r_star = p.rays.front().escape_speed;
  DivergenceWarning warning(p, 1.0);
  const Vector6 q = Vector6::Zero();
  // Held below r*: b < 1, and the push that holds it there is below the fold (φ < 1).
  for (int k = 0; k < 100; ++k)
    EXPECT_FALSE(warning.update(k * 1e-5, q, 0.5 * r_star * Vector6::Unit(5)));
  EXPECT_LT(warning.balance(), 1.0);
  EXPECT_LT(warning.push(), 1.0);
  // A yaw rate above r*: b > 1, on the ray that points that way.
  const auto fired = warning.update(1e-3, q, 2.0 * r_star * Vector6::Unit(5));
  ASSERT_TRUE(fired.has_value());
  EXPECT_DOUBLE_EQ(fired.value_or(-1.0), 1e-3);
  EXPECT_GT(warning.balance(), 1.0);
  EXPECT_GT(p.rays[static_cast<std::size_t>(warning.ray())].direction(5), 0.0);
}

TEST(DivergenceWarning, ThePushIndexSeesAConstantPushBeyondTheFold) {
  const Model::Params nominal;
  Model::Params plant = nominal;
  plant.N_rr *= 0.85;
  const DivergencePrediction p =
      predict_divergence<Model>(nominal, plant, SlidingModeGains::pd(), Vector6::Zero());
  ASSERT_FALSE(p.rays.empty());
  const EscapeRay& ray = p.rays.front();
  ASSERT_GT(ray.fold_push, 0.0);
  // x along the ray accelerating at twice the fold push while still far below r*.
  DivergenceWarning warning(p, 1.5, 1e-3);
  const double h = 1e-4, a = 2.0 * ray.fold_push;
  for (int k = 0; k <= 20; ++k) {
    const double t = k * h;
    static_cast<void>(warning.update(t, Vector6::Zero(), (a * t) * ray.direction));
  }
  EXPECT_LT(warning.balance(), 1.0);
  EXPECT_GT(warning.push(), 1.5);
  EXPECT_TRUE(warning.fired());
}

// The memo hands back what escape_rays finds for the same two models, bit for bit, and finds
// another draw's own rays; the prediction from them is the one from the parameters.
TEST(EscapeRayMemo, GivesEachDrawItsOwnRaysAndTheSameRaysAgain) {
  const Model::Params nominal;
  Model::Params yaw = nominal, sway = nominal;
  yaw.N_rr *= 0.85;
  sway.Y_vv *= 0.85;
  EscapeRayMemo<Model> memo;
  const double tolerance = DivergenceThresholds{}.growth_tolerance;
  for (int pass = 0; pass < 2; ++pass) {
    for (const Model::Params* plant : {&yaw, &sway}) {
      const MismatchField<Model> f(nominal, *plant);
      const std::vector<EscapeRay> direct = escape_rays(f, tolerance);
      const std::vector<EscapeRay>& kept = memo.rays(nominal, *plant, f, tolerance);
      ASSERT_EQ(kept.size(), direct.size());
      ASSERT_FALSE(direct.empty());
      for (std::size_t i = 0; i < direct.size(); ++i) {
        EXPECT_EQ(kept[i].direction, direct[i].direction);
        EXPECT_EQ(kept[i].growth, direct[i].growth);
        EXPECT_EQ(kept[i].axis, direct[i].axis);
      }
      const DivergencePrediction from_memo =
          predict_divergence(f, kept, SlidingModeGains::asmc(), Vector6::Unit(0));
      const DivergencePrediction from_params =
          predict_divergence<Model>(nominal, *plant, SlidingModeGains::asmc(), Vector6::Unit(0));
      EXPECT_EQ(from_memo.verdict, from_params.verdict);
      ASSERT_EQ(from_memo.rays.size(), from_params.rays.size());
      for (std::size_t i = 0; i < from_memo.rays.size(); ++i)
        EXPECT_EQ(from_memo.rays[i].escape_speed, from_params.rays[i].escape_speed);
    }
  }
  // The two draws' rays point along their own axes.
  const MismatchField<Model> f_yaw(nominal, yaw), f_sway(nominal, sway);
  EXPECT_EQ(memo.rays(nominal, yaw, f_yaw, tolerance).front().axis, 5);
  EXPECT_EQ(memo.rays(nominal, sway, f_sway, tolerance).front().axis, 1);
}

// update_body(t, J(q) qdot) is update(t, q, qdot).
TEST(DivergenceWarning, TheBodyVelocityFormIsTheStateForm) {
  const Model::Params nominal;
  Model::Params plant = nominal;
  plant.N_rr *= 0.85;
  const DivergencePrediction p =
      predict_divergence<Model>(nominal, plant, SlidingModeGains::asmc(), Vector6::Zero());
  DivergenceWarning from_state(p, 1.0), from_body(p, 1.0);
  Vector6 q, qdot;
  q << 1.0, -2.0, 0.5, 0.3, -0.2, 1.1;
  for (int k = 1; k <= 50; ++k) {
    qdot << 0.1 * k, -0.02 * k, 0.01, 0.05, -0.03, 0.02 * k;
    const double t = 1e-3 * k;
    const auto a = from_state.update(t, q, qdot);
    const auto b = from_body.update_body(t, attitude_frame(q).to_body(qdot));
    EXPECT_EQ(a.has_value(), b.has_value());
    EXPECT_EQ(from_state.balance(), from_body.balance());
    EXPECT_EQ(from_state.push(), from_body.push());
  }
}

}  // namespace
}  // namespace remora
