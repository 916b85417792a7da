// The stages of the scenario reader one at a time (scenario.h, namespace scenario_file), each on a
// document holding only its own fields: what it reads, and which field and line it blames.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "remora/app/scenario.h"

namespace {

using remora::Scenario;
using remora::ScenarioFileError;
using remora::scenario_file::Reader;

constexpr const char* kFile = "stages.yaml";

// A stage run on the document `text`, into `s`.
template <class Stage>
void read(const std::string& text, Scenario& s, Stage stage) {
  const Reader r(kFile);
  const remora::yaml::Documents documents = r.documents(text);
  stage(r, remora::yaml::Field{documents.first, "", 1}, s);
}

// The error a stage throws on `text`: its field, line and message.
template <class Stage>
ScenarioFileError refusal(const std::string& text, Stage stage, Scenario s = {}) {
  try {
    read(text, s, stage);
  } catch (const ScenarioFileError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return ScenarioFileError(kFile, 0, "", "");
}

const auto time_grid = [](const Reader& r, const remora::yaml::Field& f, Scenario& s) {
  remora::scenario_file::read_time_grid(r, f, s);
};
const auto plant = [](const Reader& r, const remora::yaml::Field& f, Scenario& s) {
  remora::scenario_file::read_plant(r, f, s);
};
const auto seed = [](const Reader& r, const remora::yaml::Field& f, Scenario& s) {
  s.seed = remora::scenario_file::read_seed(r, f);
};
const auto motion = [](const Reader& r, const remora::yaml::Field& f, Scenario& s) {
  remora::scenario_file::read_motion(r, f, s);
};
const auto initial_state = [](const Reader& r, const remora::yaml::Field& f, Scenario& s) {
  remora::scenario_file::read_initial_state(r, f, s);
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(TimeGridStage, ReadsTheGridAndBlamesTheDurationOnlyWhenTooLongEvenAtOneMillisecond) {
  Scenario s;
  read("duration: 2\nstep: 0.01\nmax_steps: 300\n", s, time_grid);
  EXPECT_EQ(s.duration, 2.0);
  EXPECT_EQ(s.step, 0.01);
  EXPECT_EQ(s.max_steps, 300.0);

  // 10^8 steps against 1000: 100 s is more than 1000 steps of 1 ms, so the duration is blamed.
  ScenarioFileError e = refusal("duration: 100\nstep: 1.0e-6\nmax_steps: 1000\n", time_grid);
  EXPECT_EQ(e.field(), "duration");
  EXPECT_EQ(e.line(), 1);
  EXPECT_TRUE(contains(e.what(), "is 1e+08 steps, more than max_steps = 1e+03")) << e.what();
  // 0.5 s fits 1000 steps of 1 ms: the step is blamed.
  e = refusal("duration: 0.5\nstep: 1.0e-6\nmax_steps: 1000\n", time_grid);
  EXPECT_EQ(e.field(), "step");
  EXPECT_EQ(e.line(), 2);

  e = refusal("duration: 1\nstep: 2\n", time_grid);
  EXPECT_EQ(e.field(), "step");
  EXPECT_TRUE(contains(e.what(), "must not exceed the duration")) << e.what();
  e = refusal("max_steps: 2.5\nduration: 1\nstep: 0.1\n", time_grid);
  EXPECT_EQ(e.field(), "max_steps");
  EXPECT_TRUE(contains(e.what(), "must be an integer in [1, 1e15], got 2.5")) << e.what();
}

TEST(PlantStage, ReadsSubstepsAndMarginAndRefusesSubstepsWithTheFixedStepSolver) {
  Scenario s;
  read("plant_substeps: 4\npitch_margin: 0.1\n", s, plant);
  EXPECT_EQ(s.plant_substeps, 4);
  EXPECT_EQ(s.pitch_margin, 0.1);

  // The substeps are blamed, at their own line, though plant_integrator comes second.
  ScenarioFileError e = refusal("plant_substeps: 4\nplant_integrator: fixed_rk4\n", plant);
  EXPECT_EQ(e.field(), "plant_substeps");
  EXPECT_EQ(e.line(), 1);
  EXPECT_TRUE(contains(e.what(), "must be 1 with plant_integrator: fixed_rk4")) << e.what();
  e = refusal("plant_substeps: 1001\n", plant);
  EXPECT_EQ(e.field(), "plant_substeps");
  // pi/2 = 1.5707963...: 1.6 is beyond it.
  e = refusal("pitch_margin: 1.6\n", plant);
  EXPECT_EQ(e.field(), "pitch_margin");
  EXPECT_TRUE(contains(e.what(), "must be < pi/2")) << e.what();
}

TEST(SeedStage, ReadsAnIntegerAndRefusesNegativeFractionalAndTooLargeSeeds) {
  Scenario s;
  read("seed: 9007199254740992\n", s, seed);  // 2^53, exact in a double
  EXPECT_EQ(s.seed, std::uint64_t{1} << 53U);
  for (const char* text : {"seed: -1\n", "seed: 1.5\n", "seed: 1.8446744073709552e19\n"}) {
    const ScenarioFileError e = refusal(text, seed);
    EXPECT_EQ(e.field(), "seed") << text;
    EXPECT_TRUE(contains(e.what(), "must be a non-negative integer")) << e.what();
  }
}

TEST(MotionStage, ReadsACommandOrARouteAndRefusesBothOrNeither) {
  Scenario s;
  read("command:\n  velocity: [1, 0, 0, 0, 0, 0.5]\n", s, motion);
  ASSERT_TRUE(s.command_b.has_value());
  EXPECT_EQ(s.command_b.value()(0), 1.0);
  EXPECT_EQ(s.command_b.value()(5), 0.5);
  EXPECT_FALSE(s.route.has_value());

  Scenario routed;
  read("route:\n  waypoints: [[0, 0, 0, 1], [10, 0, 0, 0.5]]\n", routed, motion);
  ASSERT_TRUE(routed.route.has_value());
  EXPECT_EQ(routed.route.value().waypoints.size(), 2U);
  EXPECT_EQ(routed.route.value().waypoints[1].speed, 0.5);
  EXPECT_FALSE(routed.command_b.has_value());

  for (const char* text : {"seed: 1\n",
                           "command:\n  velocity: [1, 0, 0, 0, 0, 0]\n"
                           "route:\n  waypoints: [[0, 0, 0, 1], [1, 0, 0, 1]]\n"}) {
    const ScenarioFileError e = refusal(text, motion);
    EXPECT_EQ(e.field(), "command") << text;
    EXPECT_EQ(e.line(), 1) << text;
    EXPECT_TRUE(contains(e.what(), "give exactly one of 'command'")) << e.what();
  }
}

TEST(InitialStateStage, KeepsThePitchWithinTheMarginOfTheSingularity) {
  Scenario s;
  s.pitch_margin = 0.1;  // |theta| < pi/2 - 0.1 = 1.4707963...
  read(
      "initial_state:\n  q: [0, 0, 1, 0, 1.47, 0]\n  qdot: [0.5, 0, 0, 0, 0, "
      "0]\n",
      s, initial_state);
  EXPECT_EQ(s.q0(2), 1.0);
  EXPECT_EQ(s.q0(4), 1.47);
  EXPECT_EQ(s.qdot0(0), 0.5);

  Scenario margin;
  margin.pitch_margin = 0.1;
  const ScenarioFileError e =
      refusal("initial_state:\n  q: [0, 0, 0, 0, -1.471, 0]\n", initial_state, margin);
  EXPECT_EQ(e.field(), "initial_state.q");
  EXPECT_EQ(e.line(), 2);
  EXPECT_TRUE(contains(e.what(), "= ±1.470796 rad")) << e.what();

  Scenario none;  // no initial_state: the state stays at rest at the origin
  read("seed: 1\n", none, initial_state);
  EXPECT_EQ(none.q0.norm(), 0.0);
}

}  // namespace
