// Scenario files (equations.md §6): the four shipped ones read; bad input is refused with the file,
// the line and the field named; `remora run` exits non-zero and leaves no half-written file.
#include <gtest/gtest.h>
#include <cmath>
#include <chrono>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

#include "cli/run_command.h"
#include "remora/app/integer_text.h"
#include "remora/app/runner.h"
#include "remora/app/scenario.h"

namespace fs = std::filesystem;
using remora::test::line_at;
using remora::test::quoted;
using remora::test::read_file;
using remora::test::remora_cmd;
using remora::test::replace_first;
using remora::test::run_command;
using remora::test::ScratchDir;
using remora::test::write_file;

namespace {

const fs::path kScenarios = fs::path(REMORA_SOURCE_DIR) / "runtime/app/scenarios";
const fs::path kSeedVehicle = fs::path(REMORA_SOURCE_DIR) / "generator/vehicles/micro_auv.yaml";

// The one reader of integer options and fields (integer_text.h): decimal digits that fit the
// type, a '-' for a signed type only, and the bounds, with the option's name in the message.
TEST(IntegerText, DigitsOnlyWithinTheTypeAndTheBounds) {
  EXPECT_EQ(remora::read_integer<long>("12"), 12L);
  EXPECT_EQ(remora::read_integer<int>("-3"), -3);
  EXPECT_EQ(remora::read_integer<std::uint64_t>("18446744073709551615"),
            std::numeric_limits<std::uint64_t>::max());
  for (const char* bad :
       {"", "+5", " 5", "5 ", "1e3", "5.0", "0x10", "-", "five", "18446744073709551616"})
    EXPECT_FALSE(remora::read_integer<std::uint64_t>(bad).has_value()) << "'" << bad << "'";
  EXPECT_FALSE(remora::read_integer<std::uint64_t>("-1").has_value());
  EXPECT_FALSE(remora::read_integer<int>("2147483648").has_value());
  EXPECT_EQ(remora::parse_integer<long>("7", "--runs", 1, 10), 7L);
  try {
    (void)remora::parse_integer<long>("0", "--runs", 1, 100000000);
    ADD_FAILURE() << "0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--runs: must be an integer in [1, 100000000], got '0'");
  }
  EXPECT_THROW((void)remora::parse_integer<int>("1025", "--jobs", 1, 1024), std::invalid_argument);
}

TEST(ScenarioFile, TheFourPaperScenariosRead) {
  for (const char* name : {"S1a", "S1b", "S2", "S3"}) {
    const remora::Scenario s =
        remora::read_scenario_file((kScenarios / (std::string(name) + ".yaml")).string());
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.step, 1e-3) << "equations.md §6: 1 kHz";
    EXPECT_EQ(s.vehicle, "micro_auv");
  }
  const auto s1a = remora::read_scenario_file((kScenarios / "S1a.yaml").string());
  EXPECT_FALSE(s1a.current.enabled);
  EXPECT_FALSE(s1a.uncertainty.enabled);
  ASSERT_TRUE(s1a.command_b.has_value());
  EXPECT_EQ(s1a.command_b.value()(0), 1.0);
  const auto s2 = remora::read_scenario_file((kScenarios / "S2.yaml").string());
  EXPECT_EQ(s2.current.switch_on_time, 1.0);
  const auto s3 = remora::read_scenario_file((kScenarios / "S3.yaml").string());
  ASSERT_TRUE(s3.route.has_value());
  EXPECT_EQ(s3.route.value().waypoints.size(), 5u);
  EXPECT_EQ(s3.duration, 60.0);
  EXPECT_NE(s3.current.seed, s3.uncertainty.seed) << "independent streams from one seed";
}

struct BadScenario {
  std::string name, from, to, field;
  int line_offset = 0;
};

// controller.damping_feedforward takes each form by its name, damping_saturation_margin the
// saturated form's delta (default kDefaultDampingSaturationMargin); anything else is refused at
// its line.
TEST(ScenarioFile, DampingFeedforwardFormsAndTheSaturationMarginAreRead) {
  const std::string s1b = read_file(kScenarios / "S1b.yaml");
  const std::string at = "\n  kind: asmc\n";
  ASSERT_NE(s1b.find(at), std::string::npos);
  for (const remora::DampingFeedforward form :
       {remora::DampingFeedforward::nominal, remora::DampingFeedforward::guaranteed,
        remora::DampingFeedforward::passive, remora::DampingFeedforward::reference,
        remora::DampingFeedforward::saturated}) {
    const std::string text =
        replace_first(s1b, at, at + "  damping_feedforward: " + remora::to_string(form) + "\n");
    const remora::Scenario s = remora::parse_scenario(text, "S1b.yaml");
    EXPECT_EQ(s.damping_feedforward, form);
    EXPECT_EQ(s.damping_saturation_margin, remora::kDefaultDampingSaturationMargin);
  }
  const remora::Scenario with_margin = remora::parse_scenario(
      replace_first(s1b, at,
                    at + "  damping_feedforward: saturated\n  damping_saturation_margin: 0.4\n"),
      "S1b.yaml");
  EXPECT_EQ(with_margin.damping_saturation_margin, 0.4);
  for (const char* bad :
       {"  damping_feedforward: passivity\n", "  damping_saturation_margin: -0.1\n"}) {
    try {
      (void)remora::parse_scenario(replace_first(s1b, at, at + bad), "S1b.yaml");
      ADD_FAILURE() << bad << " accepted";
    } catch (const remora::ScenarioFileError& e) {
      EXPECT_NE(std::string(e.what()).find("S1b.yaml:13: field 'controller.damping_"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(ScenarioFile, FixedStepSolverCurrentCouplingAndCurrentFeedforwardAreRead) {
  const std::string s1b = read_file(kScenarios / "S1b.yaml");
  const remora::Scenario shipped = remora::parse_scenario(s1b, "S1b.yaml");
  EXPECT_EQ(shipped.plant_integrator, remora::Integrator::exponential);
  EXPECT_EQ(shipped.current.coupling, remora::CurrentCoupling::relative);
  EXPECT_EQ(shipped.current_feedforward, remora::CurrentFeedforward::none);
  const std::string controller = "\n  kind: asmc\n", current = "\n  enabled: true\n  mu_c: 1";
  const std::string step = "step: 0.001\n";
  ASSERT_NE(s1b.find(controller), std::string::npos);
  ASSERT_NE(s1b.find(current), std::string::npos);
  const remora::Scenario changed = remora::parse_scenario(
      replace_first(replace_first(replace_first(s1b, step, step + "plant_integrator: fixed_rk4\n"),
                                  controller, controller + "  current_feedforward: measured\n"),
                    current, "\n  coupling: damping_only" + current),
      "S1b.yaml");
  EXPECT_EQ(changed.plant_integrator, remora::Integrator::fixed_rk4);
  EXPECT_EQ(changed.current.coupling, remora::CurrentCoupling::damping_only);
  EXPECT_EQ(changed.current_feedforward, remora::CurrentFeedforward::measured);
  struct Bad {
    std::string text, message;
  };
  for (const Bad& bad :
       {Bad{replace_first(s1b, step, step + "plant_integrator: ode4\n"),
            "S1b.yaml:9: field 'plant_integrator': must be rk4, exponential or fixed_rk4, got "
            "'ode4'"},
        Bad{replace_first(s1b, step, step + "plant_substeps: 4\nplant_integrator: fixed_rk4\n"),
            "S1b.yaml:9: field 'plant_substeps': must be 1 with plant_integrator: fixed_rk4"},
        Bad{replace_first(s1b, current, "\n  coupling: munk" + current),
            "S1b.yaml:14: field 'current.coupling': must be relative or damping_only, got "
            "'munk'"},
        Bad{replace_first(s1b, controller, controller + "  current_feedforward: dvl\n"),
            "S1b.yaml:13: field 'controller.current_feedforward': must be none or measured, got "
            "'dvl'"}}) {
    try {
      (void)remora::parse_scenario(bad.text, "S1b.yaml");
      ADD_FAILURE() << bad.message << ": accepted";
    } catch (const remora::ScenarioFileError& e) {
      EXPECT_NE(std::string(e.what()).find(bad.message), std::string::npos) << e.what();
    }
  }
}

class ScenarioBadInput : public ::testing::TestWithParam<BadScenario> {};

TEST_P(ScenarioBadInput, RefusedWithFileLineAndField) {
  const BadScenario& c = GetParam();
  const std::string base =
      read_file(kScenarios / (c.name.rfind("route", 0) == 0 ? "S3.yaml" : "S1b.yaml"));
  ASSERT_NE(base.find(c.from), std::string::npos) << "test case no longer matches the shipped file";
  const std::string bad = replace_first(base, c.from, c.to);
  try {
    remora::parse_scenario(bad, "bad.yaml");
    FAIL() << "accepted";
  } catch (const remora::ScenarioFileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml:" +
                        std::to_string(line_at(base, base.find(c.from)) + c.line_offset) + ":"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("field '" + c.field), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ScenarioBadInput,
    ::testing::Values(
        BadScenario{"unknown_key", "duration: 10\n", "duration: 10\nspeed_of_light: 3e8\n",
                    "speed_of_light", 1},
        BadScenario{"unknown_controller", "kind: asmc", "kind: lqr", "controller.kind"},
        BadScenario{"negative_duration", "duration: 10", "duration: -10", "duration"},
        BadScenario{"negative_step", "step: 0.001", "step: -0.001", "step"},
        BadScenario{"nan_gain", "kind: asmc\n", "kind: asmc\n  gains: {asmc: {k_alpha: .nan}}\n",
                    "controller.gains.asmc.k_alpha", 1},
        BadScenario{"route_empty",
                    "  waypoints:       # [x, y, z, V] (eq. 60), NED [m], speed [m/s]\n    - [0, "
                    "0, 0, 0.5]\n    - [8, 0, 1, 0.5]\n    - [8, 8, 1, 0.5]\n    - [0, 8, 2, "
                    "0.5]\n    - [0, 0, 2, 0.5]\n",
                    "  waypoints: []\n", "route.waypoints"},
        BadScenario{"route_one_point",
                    "  waypoints:       # [x, y, z, V] (eq. 60), NED [m], speed [m/s]\n    - [0, "
                    "0, 0, 0.5]\n    - [8, 0, 1, 0.5]\n    - [8, 8, 1, 0.5]\n    - [0, 8, 2, "
                    "0.5]\n    - [0, 0, 2, 0.5]\n",
                    "  waypoints: [[0, 0, 0, 0.5]]\n", "route.waypoints"},
        BadScenario{"wrong_type", "seed: 2019", "seed: many", "seed"},
        BadScenario{"unknown_integrator", "step: 0.001\n", "step: 0.001\nplant_integrator: euler\n",
                    "plant_integrator", 1}),
    [](const ::testing::TestParamInfo<BadScenario>& info) { return info.param.name; });

// plant_integrator: the exponential RK4 by default; rk4 brings classical RK4 back, and the run's
// JSON says which one ran. The two integrate the same equations: S1a agrees to 1e-4 m.
TEST(ScenarioFile, PlantIntegratorIsReadAndReported) {
  const std::string base = read_file(kScenarios / "S1a.yaml");
  const remora::Scenario exponential = remora::parse_scenario(base, "S1a.yaml");
  EXPECT_EQ(exponential.plant_integrator, remora::Integrator::exponential);
  const std::string with_rk4 =
      replace_first(base, "step: 0.001", "plant_integrator: rk4\nstep: 0.001");
  ASSERT_NE(with_rk4, base);
  const remora::Scenario rk4 = remora::parse_scenario(with_rk4, "S1a.yaml");
  EXPECT_EQ(rk4.plant_integrator, remora::Integrator::rk4);
  const remora::RunResult a = remora::run_scenario(exponential, {});
  const remora::RunResult b = remora::run_scenario(rk4, {});
  ASSERT_TRUE(a.completed && b.completed);
  EXPECT_LT((a.final_q - b.final_q).norm(), 1e-4);
  EXPECT_NE(a.final_q, b.final_q) << "the integrators differ in the last digits";
  EXPECT_NE(remora::summary_json(a, exponential).find("\"plant_integrator\": \"exponential\""),
            std::string::npos);
  EXPECT_NE(remora::summary_json(b, rk4).find("\"plant_integrator\": \"rk4\""), std::string::npos);
}

TEST(ScenarioFile, UnknownVehicleIsAnError) {
  auto s = remora::read_scenario_file((kScenarios / "S1a.yaml").string());
  s.vehicle = "nautilus";
  try {
    static_cast<void>(remora::run_scenario(s, {}));
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nautilus"), std::string::npos);
  }
}

std::string remora_cmd(const std::string& args) {
  return std::string("'") + REMORA_EXE + "' " + args;
}

TEST(RunCli, BadScenarioExitsNonZeroAndWritesNothing) {
  ScratchDir dir("run-bad");
  write_file(dir.path() / "bad.yaml",
             replace_first(read_file(kScenarios / "S1a.yaml"), "duration: 10", "duration: -1"));
  const auto r = run_command(remora_cmd("run '" + (dir.path() / "bad.yaml").string() + "' --out '" +
                                        (dir.path() / "out").string() + "'"),
                             dir.path());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("field 'duration'"), std::string::npos) << r.err;
  EXPECT_TRUE(!fs::exists(dir.path() / "out") || fs::is_empty(dir.path() / "out"));
}

TEST(RunCli, DivergenceMidRunStopsWithAMessageAndLeavesReadableOutput) {
  ScratchDir dir("run-diverge");
  // A pitch-rate command of 3 rad/s drives theta into the Euler singularity within a second.
  std::string text = read_file(kScenarios / "S1a.yaml");
  text = replace_first(text, "velocity: [1, 0, 0, 0, 0, 0]", "velocity: [0, 0, 0, 0, 3, 0]");
  write_file(dir.path() / "pitch.yaml", text);
  const auto r = run_command(remora_cmd("run '" + (dir.path() / "pitch.yaml").string() +
                                        "' --out '" + (dir.path() / "out").string() + "'"),
                             dir.path());
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("plant diverged at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Euler singularity"), std::string::npos) << r.err;
  const std::string csv = read_file(dir.path() / "out/S1a_asmc.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n') << "the CSV ends with a complete row";
  EXPECT_FALSE(fs::exists(dir.path() / "out/S1a_asmc.csv.tmp"));
  const std::string json = read_file(dir.path() / "out/S1a_asmc.json");
  EXPECT_NE(json.find("\"completed\": false"), std::string::npos) << json;
}

TEST(RunCli, SameSeedGivesByteIdenticalCsvAndControllersSeeTheSameCurrent) {
  ScratchDir dir("run-repro");
  const std::string scenario = (kScenarios / "S1b.yaml").string();
  auto run = [&](const std::string& controller, const std::string& out) {
    // Seed 1 draws N_rr +15 %: the run completes (at the files' seed it diverges; README).
    return run_command(remora_cmd("run '" + scenario + "' --seed 1 --controller " + controller +
                                  " --out '" + (dir.path() / out).string() + "'"),
                       dir.path());
  };
  ASSERT_EQ(run("asmc", "a").status, 0);
  ASSERT_EQ(run("asmc", "b").status, 0);
  ASSERT_EQ(run("smc", "c").status, 0);
  const std::string a = read_file(dir.path() / "a/S1b_asmc.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == read_file(dir.path() / "b/S1b_asmc.csv"));
  // Column of the current's x component: paired comparisons need the same current.
  auto column = [](const std::string& csv, const std::string& name) {
    std::vector<std::string> out;
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    std::size_t index = 0, pos = 0;
    for (std::string cell; (pos = line.find(',')) != std::string::npos || !line.empty();) {
      cell = line.substr(0, pos);
      if (cell == name) break;
      ++index;
      line = pos == std::string::npos ? "" : line.substr(pos + 1);
    }
    while (std::getline(in, line)) {
      std::istringstream cells(line);
      std::string cell;
      for (std::size_t i = 0; i <= index; ++i) std::getline(cells, cell, ',');
      out.push_back(cell);
    }
    return out;
  };
  const auto vc_asmc = column(a, "vc_x");
  const auto vc_smc = column(read_file(dir.path() / "c/S1b_smc.csv"), "vc_x");
  ASSERT_GT(vc_asmc.size(), 100u);
  EXPECT_EQ(vc_asmc, vc_smc);
  EXPECT_NE(vc_asmc.back(), "0");
}

// ---------------------------------------------------------------------------------------------
// Scenario files: ratios, bounds, singular angles, names, documents — refused at read time

struct RefusedScenario {
  std::string name;
  std::string base;  // file in runtime/app/scenarios
  std::string from, to;
  std::string field;    // expected in the message ("" when the message names no field)
  std::string at_line;  // text of the bad file whose line the message must name
};

void PrintTo(const RefusedScenario& c, std::ostream* os) { *os << c.name; }

class ScenarioRefused : public ::testing::TestWithParam<RefusedScenario> {};

TEST_P(ScenarioRefused, WithFileLineAndExitStatus2AndNothingWritten) {
  const RefusedScenario& c = GetParam();
  ScratchDir dir("scenario-" + c.name);
  const std::string base = read_file(kScenarios / c.base);
  ASSERT_NE(base.find(c.from), std::string::npos) << "the case no longer matches " << c.base;
  const std::string bad = replace_first(base, c.from, c.to);
  write_file(dir.path() / "bad.yaml", bad);
  const auto r = run_command(
      remora_cmd("run " + quoted(dir.path() / "bad.yaml") + " --out " + quoted(dir.path() / "out")),
      dir.path());
  EXPECT_EQ(r.status, 2) << r.err;
  const int line = line_at(bad, c.at_line);
  EXPECT_NE(r.err.find("bad.yaml:" + std::to_string(line) + ":"), std::string::npos)
      << "expected line " << line << ": " << r.err;
  if (!c.field.empty()) {
    EXPECT_NE(r.err.find("field '" + c.field + "'"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir.path() / "out")) << "nothing is written for bad input";
}

const std::string kLongName(300, 'a');

INSTANTIATE_TEST_SUITE_P(
    Cases, ScenarioRefused,
    ::testing::Values(
        RefusedScenario{"step_1e_300", "S1a.yaml", "step: 0.001", "step: 1e-300", "step", "step:"},
        RefusedScenario{"duration_1e300", "S1a.yaml", "duration: 10", "duration: 1e300", "duration",
                        "duration:"},
        RefusedScenario{"duration_1e9", "S1a.yaml", "duration: 10", "duration: 1e9", "duration",
                        "duration:"},
        RefusedScenario{"step_1e_9", "S1a.yaml", "step: 0.001", "step: 1e-9", "step", "step:"},
        RefusedScenario{"sample_period_1e300", "S1b.yaml", "sample_period: 0.01",
                        "sample_period: 1e300", "sample_period", "sample_period:"},
        RefusedScenario{"failure_time_1e300", "S3.yaml", "seed: 2019",
                        "seed: 2019\nthrusters: {failures: [{thruster: s3, time: 1e300}]}",
                        "thrusters.failures[0].time", "thrusters:"},
        RefusedScenario{"max_steps_not_an_integer", "S1a.yaml", "seed: 2019",
                        "seed: 2019\nmax_steps: 1.5", "max_steps", "max_steps:"},
        RefusedScenario{"pitch_margin_half_pi", "S1a.yaml", "seed: 2019",
                        "seed: 2019\npitch_margin: 1.5707963267948966", "pitch_margin",
                        "pitch_margin:"},
        RefusedScenario{"theta_plus_half_pi", "S1a.yaml", "seed: 2019",
                        "seed: 2019\ninitial_state: {q: [0, 0, 0, 0, 1.5707963267948966, 0]}",
                        "initial_state.q", "initial_state:"},
        RefusedScenario{"theta_minus_half_pi", "S1a.yaml", "seed: 2019",
                        "seed: 2019\ninitial_state:\n  q: [0, 0, 0, 0, -1.5707963267948966, 0]",
                        "initial_state.q", "  q: [0, 0, 0, 0, -1.57"},
        RefusedScenario{"seed_1e300", "S1a.yaml", "seed: 2019", "seed: 1e300", "seed", "seed:"},
        RefusedScenario{"unknown_vehicle", "S1a.yaml", "vehicle: micro_auv", "vehicle: nautilus",
                        "vehicle", "vehicle:"},
        RefusedScenario{"name_over_255_characters", "S1a.yaml", "name: S1a", "name: " + kLongName,
                        "name", "name:"},
        RefusedScenario{"empty_value_on_its_own_line", "S1a.yaml", "duration: 10",
                        "duration:", "duration", "duration:"},
        RefusedScenario{"second_yaml_document", "S1a.yaml", "seed: 2019",
                        "seed: 2019\n---\ngarbage: [1, 2]", "", "garbage:"}),
    [](const ::testing::TestParamInfo<RefusedScenario>& info) { return info.param.name; });

TEST(ScenarioFile, MaxStepsRaisesTheBoundOnSteps) {
  const std::string base = read_file(kScenarios / "S1a.yaml");
  const std::string longer = replace_first(base, "duration: 10", "duration: 2e6");
  EXPECT_THROW(remora::parse_scenario(longer, "long.yaml"), remora::ScenarioFileError);
  const remora::Scenario s = remora::parse_scenario(
      replace_first(longer, "seed: 2019", "seed: 2019\nmax_steps: 3e9"), "long.yaml");
  EXPECT_EQ(s.max_steps, 3e9);
}

TEST(ScenarioFile, CurrentDirectionOfHugeEntriesIsNormalisedWithoutOverflow) {
  const std::string base = read_file(kScenarios / "S1b.yaml");
  const remora::Scenario s = remora::parse_scenario(
      replace_first(base, "direction: [1, 1, 0]", "direction: [1e200, 1e200, 0]"), "big.yaml");
  EXPECT_NEAR(s.current.direction_w.x(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(s.current.direction_w.y(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(s.current.direction_w.z(), 0.0);
}

TEST(ScenarioFile, MissingScenarioFileIsAnErrorNamingIt) {
  ScratchDir dir("scenario-missing");
  const auto r = run_command(remora_cmd("run " + quoted(dir.path() / "no_such.yaml") + " --out " +
                                        quoted(dir.path() / "out")),
                             dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no_such.yaml: cannot open the file: No such file or directory"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find(":0"), std::string::npos) << "no line for a file that cannot be opened";
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

TEST(ScenarioFile, FolderGivenAsTheScenarioSaysItIsADirectory) {
  ScratchDir dir("scenario-folder");
  const auto r = run_command(
      remora_cmd("run " + quoted(dir.path()) + " --out " + quoted(dir.path() / "out")), dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
}

TEST(ScenarioFile, DeviceGivenAsTheScenarioIsRefusedWithoutReadingIt) {
  ScratchDir dir("scenario-zero");
  const auto start = std::chrono::steady_clock::now();
  const auto r =
      run_command(remora_cmd("run /dev/zero --out " + quoted(dir.path() / "out")), dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10);
}

TEST(RunCli, SeedBeyondSixtyFourBitsIsRefusedNotClamped) {
  ScratchDir dir("seed-big");
  const auto r =
      run_command(remora_cmd("run " + quoted(kScenarios / "S1a.yaml") +
                             " --seed 99999999999999999999 --out " + quoted(dir.path() / "out")),
                  dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

// ---------------------------------------------------------------------------------------------
// vehicle_file in a scenario: the scenario's folder, the vehicle file's lines

struct VehicleFileCase {
  fs::path scenario;
  std::string vehicle_text;
};

VehicleFileCase vehicle_file_case(const fs::path& root, const std::string& vehicle_text) {
  fs::create_directories(root / "scenarios");
  const fs::path scenario = root / "scenarios/with_file.yaml";
  write_file(scenario, replace_first(read_file(kScenarios / "S1a.yaml"), "vehicle: micro_auv",
                                     "vehicle: micro_auv\nvehicle_file: v.yaml"));
  write_file(root / "scenarios/v.yaml", vehicle_text);
  return {scenario, vehicle_text};
}

TEST(ScenarioVehicleFile, IsResolvedAgainstTheScenarioFolder) {
  ScratchDir dir("vehicle-file-folder");
  const auto c = vehicle_file_case(dir.path(), read_file(kSeedVehicle));
  fs::create_directories(dir.path() / "elsewhere");
  const auto r = run_command("cd " + quoted(dir.path() / "elsewhere") + " && " +
                                 remora_cmd("run ../scenarios/with_file.yaml --quiet --out out"),
                             dir.path());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "elsewhere/out/S1a_asmc.json"));
}

TEST(ScenarioVehicleFile, ErrorsNameTheVehicleFileAndARealLine) {
  ScratchDir dir("vehicle-file-line");
  const std::string seed = read_file(kSeedVehicle);
  const std::string renamed = replace_first(seed, "- name: d3", "- name: d4");
  const auto c = vehicle_file_case(dir.path(), renamed);
  const auto r = run_command(
      remora_cmd("run " + quoted(c.scenario) + " --out " + quoted(dir.path() / "out")), dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("v.yaml:" + std::to_string(line_at(renamed, "- name: d4")) + ":"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("v.yaml:0:"), std::string::npos) << r.err;
}

TEST(ScenarioVehicleFile, ThrustersThatCannotProduceAllSixAxesAreRefusedAtTheirLine) {
  ScratchDir dir("vehicle-file-rank");
  std::string text = read_file(kSeedVehicle);
  // Every thruster pushes along body +x: no sway, heave, roll, pitch or yaw... only 3 axes.
  for (const std::string from :
       {R"({azimuth_deg: -40, dip_deg: 0,)", R"({azimuth_deg: 40, dip_deg: 0,)",
        R"({azimuth_deg: 90, dip_deg: 0,)"})
    text = replace_first(text, from, "{value: [1, 0, 0],");
  for (int i = 0; i < 3; ++i)
    text = replace_first(text, "{value: [0, 0, 1],", "{value: [1, 0, 0],");
  const auto c = vehicle_file_case(dir.path(), text);
  const auto r = run_command(
      remora_cmd("run " + quoted(c.scenario) + " --out " + quoted(dir.path() / "out")), dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("v.yaml:" + std::to_string(line_at(text, "\nthrusters:") + 1) +
                       ": field 'thrusters'"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("six"), std::string::npos) << r.err;
}

}  // namespace
