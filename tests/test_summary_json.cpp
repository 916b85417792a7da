// The run's JSON (summary_json) from a result and a scenario set by hand: each part holds what was
// set, the optional fields appear exactly when their condition holds, and axes are named.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "remora/app/runner.h"

namespace {

using nlohmann::json;
using remora::RunResult;
using remora::Scenario;

json summary(const RunResult& r, const Scenario& s) {
  return json::parse(remora::summary_json(r, s));
}

TEST(SummaryJson, FailureRouteAndSaturationMarginAppearOnlyWhenTheyApply) {
  RunResult r;
  Scenario s;
  json j = summary(r, s);
  EXPECT_FALSE(j.contains("failure"));
  EXPECT_FALSE(j.contains("route"));
  EXPECT_FALSE(j.contains("damping_saturation_margin"));
  EXPECT_TRUE(j["early_warning"].is_null());

  r.completed = false;
  r.failure = "non-finite state at t = 3 s";
  r.route_finished = true;
  r.distance_to_last_waypoint = 0.25;
  r.early_warning = 2.5;
  s.route = remora::Route{};
  s.damping_feedforward = remora::DampingFeedforward::saturated;
  s.damping_saturation_margin = 0.125;
  j = summary(r, s);
  EXPECT_EQ(j["failure"], "non-finite state at t = 3 s");
  EXPECT_EQ(j["route"]["finished"], true);
  EXPECT_EQ(j["route"]["distance_to_last_waypoint"], 0.25);
  EXPECT_EQ(j["damping_feedforward"], "saturated");
  EXPECT_EQ(j["damping_saturation_margin"], 0.125);
  EXPECT_EQ(j["early_warning"], 2.5);
}

TEST(SummaryJson, TheDampingMarginNamesItsWorstAxisAndWritesNonFiniteMarginsAsNull) {
  RunResult r;
  r.margin.margin << 0.5, 0.25, std::numeric_limits<double>::quiet_NaN(), 1.0, 1.0, -0.75;
  r.margin.min = -0.75;
  r.margin.worst_axis = 5;
  const json m = summary(r, Scenario{})["damping_margin"];
  EXPECT_EQ(m["worst_axis"], "yaw");
  EXPECT_EQ(m["min"], -0.75);
  EXPECT_EQ(m["predicts_divergence"], true);
  ASSERT_EQ(m["per_axis"].size(), 6U);
  EXPECT_EQ(m["per_axis"][1], 0.25);
  EXPECT_TRUE(m["per_axis"][2].is_null());
  EXPECT_EQ(m["per_axis"][5], -0.75);

  // No compensated axis: no worst axis, an infinite minimum written as null, no divergence.
  const json none = summary(RunResult{}, Scenario{})["damping_margin"];
  EXPECT_EQ(none["worst_axis"], "");
  EXPECT_TRUE(none["min"].is_null());
  EXPECT_EQ(none["predicts_divergence"], false);
  EXPECT_EQ(summary(RunResult{}, Scenario{})["divergence_prediction"]["worst_axis"], "");
}

TEST(SummaryJson, TheParameterDrawNamesTheReadingAndListsEachDraw) {
  RunResult r;
  remora::ParameterDraw d;
  d.name = "m";
  d.nominal = 10.0;
  d.factor = 1.15;
  d.perturbed = 11.5;
  r.draw.push_back(d);
  Scenario s;
  s.uncertainty.enabled = true;
  s.uncertainty.relative = 0.15;
  s.uncertainty.mode = remora::UncertaintyParams::Mode::uniform_range;
  json p = summary(r, s)["parameter_draw"];
  EXPECT_EQ(p["mode"], "uniform_range");
  EXPECT_EQ(p["draw"], "uniform");
  EXPECT_EQ(p["relative"], 0.15);
  ASSERT_EQ(p["parameters"].size(), 1U);
  EXPECT_EQ(p["parameters"][0]["name"], "m");
  EXPECT_EQ(p["parameters"][0]["perturbed"], 11.5);
  EXPECT_TRUE(p["angles"].empty());

  // The other readings are the sign draw of the former `draw` field.
  for (const auto mode :
       {remora::UncertaintyParams::Mode::per_parameter, remora::UncertaintyParams::Mode::uniform}) {
    s.uncertainty.mode = mode;
    EXPECT_EQ(summary(r, s)["parameter_draw"]["draw"], "sign");
  }
}

TEST(SummaryJson, TheCurrentIsTheScenariosAndTheVersionsAreNamed) {
  Scenario s;
  s.current.enabled = true;
  s.current.mu_c = 0.5;
  s.current.w_mean = 0.125;
  s.current.switch_on_time = 1.0;
  const json j = summary(RunResult{}, s);
  EXPECT_EQ(j["current"]["enabled"], true);
  EXPECT_EQ(j["current"]["mu_c"], 0.5);
  EXPECT_EQ(j["current"]["w_mean"], 0.125);
  EXPECT_EQ(j["current"]["switch_on_time"], 1.0);
  EXPECT_EQ(j["versions"]["eigen"], std::to_string(EIGEN_WORLD_VERSION) + "." +
                                        std::to_string(EIGEN_MAJOR_VERSION) + "." +
                                        std::to_string(EIGEN_MINOR_VERSION));
  EXPECT_TRUE(j["versions"]["compiler"].is_string());
}

}  // namespace
