// Hostile but fair input, as a user gives it on the command line: each test feeds the input a
// probe found mishandled (docs/bad-input.md lists them by class) and checks what Remora does:
// a message "FILE:LINE: field 'a.b': ...", exit status 2 and nothing half-written for bad input;
// output folders that never hold a mix of two runs, even with concurrent or killed processes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <spawn.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <regex>
#include <set>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/run_command.h"
#include "remora/app/scenario.h"
#include "remora/app/time_series.h"

extern char** environ;

namespace fs = std::filesystem;
using nlohmann::json;
using remora::test::read_file;
using remora::test::run_command;
using remora::test::ScratchDir;
using remora::test::write_file;

namespace {

const fs::path kSource = REMORA_SOURCE_DIR;
const fs::path kScenarios = kSource / "runtime/app/scenarios";
const fs::path kSeedVehicle = kSource / "generator/vehicles/micro_auv.yaml";

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }
std::string remora_cmd(const std::string& args) { return quoted(REMORA_EXE) + " " + args; }
std::string gen_cmd(const fs::path& vehicle, const fs::path& out) {
  return quoted(REMORA_GEN) + " " + quoted(vehicle) + " --out " + quoted(out) + " --quiet";
}

std::string replace_first(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  if (pos == std::string::npos) return s;
  return s.replace(pos, from.size(), to);
}

int line_at(const std::string& text, const std::string& what) {
  const auto pos = text.find(what);
  int line = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

std::vector<std::string> temporaries_in(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (remora::is_remora_temporary(e.path().filename().string()) ||
        e.path().filename().string().find(".tmp") != std::string::npos)
      found.push_back(e.path().filename().string());
  return found;
}

// A child process with its output in files; waitable.
pid_t spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  argv.reserve(copy.size() + 1);
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int wait_exit(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Waits (at most 120 s) until `ready` holds; false when it never did.
template <class F>
bool wait_until(F ready) {
  for (int i = 0; i < 12000; ++i) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// S1a run long enough that another process can start while it runs: 1000 s (1.9 s of wall
// time in the normal build), under the sanitizers 250 s, which take longer there (about 5 s).
constexpr int kLongDuration = REMORA_SANITIZER_BUILD ? 250 : 1000;

fs::path long_scenario(const fs::path& dir) {
  fs::path file = dir / "long.yaml";
  write_file(file, replace_first(read_file(kScenarios / "S1a.yaml"), "duration: 10",
                                 "duration: " + std::to_string(kLongDuration)));
  return file;
}

// ---------------------------------------------------------------------------------------------
// remora dynamics

const std::string kGoodLine =
    R"({"q":[0,0,0,0,0,0],"qdot":[0,0,0,0,0,0],"tau":[0,0,0,0,0,0]})";

std::vector<json> json_lines(const std::string& text) {
  std::vector<json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(json::parse(line));
  return out;
}

TEST(DynamicsBadInput, InvalidUtf8LineIsAnErrorLineAndTheNextLineIsAnswered) {
  ScratchDir dir("dyn-utf8");
  write_file(dir.path() / "in.jsonl",
             std::string(R"({"q":[0,0,0,0,0,0],"qdot":[0,0,0,0,0,0],"tau":[0,0,0,0,0,0],"x":")") +
                 "\xff" + "\"}\n" + kGoodLine + "\n");
  const auto r = run_command(remora_cmd("dynamics"), dir.path(), (dir.path() / "in.jsonl").string());
  EXPECT_EQ(r.status, 1) << r.err;
  const auto out = json_lines(r.out);  // every line is valid JSON (UTF-8)
  ASSERT_EQ(out.size(), 2u) << r.out;
  EXPECT_EQ(out[0].at("line"), 1);
  EXPECT_TRUE(out[0].at("error").is_string());
  EXPECT_TRUE(out[1].contains("qddot")) << out[1].dump();
  EXPECT_NE(r.err.find("line 1:"), std::string::npos) << r.err;
}

TEST(DynamicsBadInput, NonFiniteResultIsAnErrorLineNotAnAnswer) {
  ScratchDir dir("dyn-finite");
  write_file(dir.path() / "in.jsonl",
             R"({"q":[0,0,0,0,0,0],"qdot":[1e200,0,0,0,0,0],"tau":[0,0,0,0,0,0]})"
             "\n" + kGoodLine + "\n");
  const auto r = run_command(remora_cmd("dynamics"), dir.path(), (dir.path() / "in.jsonl").string());
  EXPECT_EQ(r.status, 1);
  const auto out = json_lines(r.out);
  ASSERT_EQ(out.size(), 2u) << r.out;
  EXPECT_EQ(out[0].at("line"), 1);
  EXPECT_NE(out[0].at("error").get<std::string>().find("not finite"), std::string::npos);
  EXPECT_FALSE(out[0].contains("H"));
  EXPECT_TRUE(out[1].contains("H"));
  EXPECT_EQ(r.out.find("null"), std::string::npos) << r.out;
}

TEST(DynamicsBadInput, OutputThatCannotBeWrittenExitsNonZeroWithAMessage) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  ScratchDir dir("dyn-full");
  write_file(dir.path() / "in.jsonl", kGoodLine + "\n");
  const int raw = std::system((remora_cmd("dynamics") + " < " + quoted(dir.path() / "in.jsonl") +
                               " > /dev/full 2> " + quoted(dir.path() / "err.txt"))
                                  .c_str());
  EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) != 0);
  EXPECT_NE(read_file(dir.path() / "err.txt").find("cannot write the output"), std::string::npos)
      << read_file(dir.path() / "err.txt");
}

// ---------------------------------------------------------------------------------------------
// Scenario files: ratios, bounds, singular angles, names, documents — refused at read time

struct BadScenario {
  std::string name;
  std::string base;  // file in runtime/app/scenarios
  std::string from, to;
  std::string field;    // expected in the message ("" when the message names no field)
  std::string at_line;  // text of the bad file whose line the message must name
};

void PrintTo(const BadScenario& c, std::ostream* os) { *os << c.name; }

class ScenarioRefused : public ::testing::TestWithParam<BadScenario> {};

TEST_P(ScenarioRefused, WithFileLineAndExitStatus2AndNothingWritten) {
  const BadScenario& c = GetParam();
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
        BadScenario{"step_1e_300", "S1a.yaml", "step: 0.001", "step: 1e-300", "step", "step:"},
        BadScenario{"duration_1e300", "S1a.yaml", "duration: 10", "duration: 1e300", "duration",
                    "duration:"},
        BadScenario{"duration_1e9", "S1a.yaml", "duration: 10", "duration: 1e9", "duration",
                    "duration:"},
        BadScenario{"step_1e_9", "S1a.yaml", "step: 0.001", "step: 1e-9", "step", "step:"},
        BadScenario{"sample_period_1e300", "S1b.yaml", "sample_period: 0.01",
                    "sample_period: 1e300", "sample_period", "sample_period:"},
        BadScenario{"failure_time_1e300", "S3.yaml", "seed: 2019",
                    "seed: 2019\nthrusters: {failures: [{thruster: s3, time: 1e300}]}",
                    "thrusters.failures[0].time", "thrusters:"},
        BadScenario{"max_steps_not_an_integer", "S1a.yaml", "seed: 2019",
                    "seed: 2019\nmax_steps: 1.5", "max_steps", "max_steps:"},
        BadScenario{"pitch_margin_half_pi", "S1a.yaml", "seed: 2019",
                    "seed: 2019\npitch_margin: 1.5707963267948966", "pitch_margin",
                    "pitch_margin:"},
        BadScenario{"theta_plus_half_pi", "S1a.yaml", "seed: 2019",
                    "seed: 2019\ninitial_state: {q: [0, 0, 0, 0, 1.5707963267948966, 0]}",
                    "initial_state.q", "initial_state:"},
        BadScenario{"theta_minus_half_pi", "S1a.yaml", "seed: 2019",
                    "seed: 2019\ninitial_state:\n  q: [0, 0, 0, 0, -1.5707963267948966, 0]",
                    "initial_state.q", "  q: [0, 0, 0, 0, -1.57"},
        BadScenario{"seed_1e300", "S1a.yaml", "seed: 2019", "seed: 1e300", "seed", "seed:"},
        BadScenario{"unknown_vehicle", "S1a.yaml", "vehicle: micro_auv", "vehicle: nautilus",
                    "vehicle", "vehicle:"},
        BadScenario{"name_over_255_characters", "S1a.yaml", "name: S1a", "name: " + kLongName,
                    "name", "name:"},
        BadScenario{"empty_value_on_its_own_line", "S1a.yaml", "duration: 10", "duration:",
                    "duration", "duration:"},
        BadScenario{"second_yaml_document", "S1a.yaml", "seed: 2019",
                    "seed: 2019\n---\ngarbage: [1, 2]", "", "garbage:"}),
    [](const ::testing::TestParamInfo<BadScenario>& info) { return info.param.name; });

TEST(ScenarioFile, MaxStepsRaisesTheBoundOnSteps) {
  const std::string base = read_file(kScenarios / "S1a.yaml");
  const std::string longer = replace_first(base, "duration: 10", "duration: 2e6");
  EXPECT_THROW(remora::parse_scenario(longer, "long.yaml"), remora::ScenarioFileError);
  const remora::Scenario s =
      remora::parse_scenario(replace_first(longer, "seed: 2019", "seed: 2019\nmax_steps: 3e9"),
                             "long.yaml");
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
  const auto r = run_command(remora_cmd("run " + quoted(dir.path()) + " --out " +
                                        quoted(dir.path() / "out")),
                             dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
}

TEST(ScenarioFile, DeviceGivenAsTheScenarioIsRefusedWithoutReadingIt) {
  ScratchDir dir("scenario-zero");
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_command(remora_cmd("run /dev/zero --out " + quoted(dir.path() / "out")),
                             dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10);
}

TEST(RunCli, SeedBeyondSixtyFourBitsIsRefusedNotClamped) {
  ScratchDir dir("seed-big");
  const auto r = run_command(remora_cmd("run " + quoted(kScenarios / "S1a.yaml") +
                                        " --seed 99999999999999999999 --out " +
                                        quoted(dir.path() / "out")),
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
  const auto r = run_command(remora_cmd("run " + quoted(c.scenario) + " --out " +
                                        quoted(dir.path() / "out")),
                             dir.path());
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
  for (int i = 0; i < 3; ++i) text = replace_first(text, "{value: [0, 0, 1],", "{value: [1, 0, 0],");
  const auto c = vehicle_file_case(dir.path(), text);
  const auto r = run_command(remora_cmd("run " + quoted(c.scenario) + " --out " +
                                        quoted(dir.path() / "out")),
                             dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("v.yaml:" + std::to_string(line_at(text, "\nthrusters:") + 1) +
                       ": field 'thrusters'"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("six"), std::string::npos) << r.err;
}

// ---------------------------------------------------------------------------------------------
// Output folders: one transaction per run, one process per folder

TEST(OutputFolder, SecondRunIntoTheSameFolderIsRefusedAndTheFirstRunsFilesMatch) {
  ScratchDir dir("output-race");
  const fs::path scenario = long_scenario(dir.path());
  const fs::path out = dir.path() / "out";
  const pid_t first = spawn({REMORA_EXE, "run", scenario.string(), "--quiet", "--out", out.string()},
                            dir.path() / "first.out", dir.path() / "first.err");
  ASSERT_GT(first, 0);
  // Running: it holds the lock and writes its CSV under a temporary name.
  ASSERT_TRUE(wait_until([&] { return !temporaries_in(out).empty(); }));
  const auto second = run_command(remora_cmd("run " + quoted(scenario) +
                                             " --controller smc --quiet --out " + quoted(out)),
                                  dir.path());
  EXPECT_EQ(second.status, 2);
  EXPECT_NE(second.err.find("is in use by another remora process"), std::string::npos)
      << second.err;
  EXPECT_EQ(wait_exit(first), 0) << read_file(dir.path() / "first.err");
  // The pair is the first run's, whole.
  EXPECT_FALSE(fs::exists(out / "S1a_smc.csv"));
  const json summary = json::parse(read_file(out / "S1a_asmc.json"));
  EXPECT_EQ(summary.at("duration"), kLongDuration);
  const std::string csv = read_file(out / "S1a_asmc.csv");
  std::istringstream rows(csv);
  std::string header, row, last;
  std::getline(rows, header);
  const auto width = std::count(header.begin(), header.end(), ',');
  std::size_t count = 0;
  while (std::getline(rows, row)) {
    ASSERT_EQ(std::count(row.begin(), row.end(), ','), width) << "row " << count;
    last = row;
    ++count;
  }
  EXPECT_EQ(count, static_cast<std::size_t>(kLongDuration) * 100u) << "a row every 10 ms";
  EXPECT_TRUE(temporaries_in(out).empty());
  // And the folder is free again.
  const auto third = run_command(remora_cmd("run " + quoted(kScenarios / "S1a.yaml") +
                                            " --controller smc --quiet --out " + quoted(out)),
                                 dir.path());
  EXPECT_EQ(third.status, 0) << third.err;
}

TEST(OutputFolder, KilledRunLeavesNoFinalFileAndTheNextRunRemovesItsTemporaries) {
  ScratchDir dir("output-kill");
  const fs::path scenario = long_scenario(dir.path());
  const fs::path out = dir.path() / "out";
  const pid_t run = spawn({REMORA_EXE, "run", scenario.string(), "--quiet", "--out", out.string()},
                          dir.path() / "run.out", dir.path() / "run.err");
  ASSERT_GT(run, 0);
  ASSERT_TRUE(wait_until([&] { return !temporaries_in(out).empty(); }));
  ::kill(run, SIGKILL);
  wait_exit(run);
  EXPECT_FALSE(fs::exists(out / "S1a_asmc.csv"));
  EXPECT_FALSE(fs::exists(out / "S1a_asmc.json"));
  EXPECT_FALSE(temporaries_in(out).empty()) << "the killed run's temporary is still there";
  const auto next = run_command(remora_cmd("run " + quoted(kScenarios / "S2.yaml") +
                                           " --quiet --out " + quoted(out)),
                                dir.path());
  EXPECT_NE(next.status, 2) << next.err;
  EXPECT_TRUE(temporaries_in(out).empty()) << temporaries_in(out).front();
}

TEST(OutputFolder, KilledPaperLeavesTemporariesThatTheNextRunRemoves) {
  ScratchDir dir("output-kill-paper");
  const fs::path out = dir.path() / "out", scenarios = dir.path() / "scenarios";
  fs::create_directories(scenarios);
  for (const char* name : {"S1b.yaml", "S2.yaml", "S3.yaml"})
    fs::copy_file(kScenarios / name, scenarios / name);
  fs::copy_file(long_scenario(dir.path()), scenarios / "S1a.yaml");  // S1a runs long
  const pid_t paper = spawn({REMORA_EXE, "paper", "--quiet", "--draws", "2", "--no-figures",
                             "--scenarios", scenarios.string(), "--out", out.string()},
                            dir.path() / "paper.out", dir.path() / "paper.err");
  ASSERT_GT(paper, 0);
  // Killed in the middle of S1a with SMC, the first run's pair in place.
  ASSERT_TRUE(wait_until([&] {
    return fs::exists(out / "S1a_asmc.json") && !temporaries_in(out).empty();
  }));
  ::kill(paper, SIGKILL);
  EXPECT_EQ(wait_exit(paper), -1) << "killed, not finished";
  EXPECT_FALSE(temporaries_in(out).empty());
  for (const auto& e : fs::directory_iterator(out)) {  // every final CSV has its JSON
    if (e.path().extension() == ".csv" && !remora::is_remora_temporary(e.path().filename())) {
      EXPECT_TRUE(fs::exists(fs::path(e.path()).replace_extension(".json"))) << e.path();
    }
  }
  const auto next = run_command(remora_cmd("run " + quoted(kScenarios / "S1a.yaml") +
                                           " --quiet --out " + quoted(out)),
                                dir.path());
  EXPECT_EQ(next.status, 0) << next.err;
  EXPECT_TRUE(temporaries_in(out).empty());
}

TEST(OutputFolder, JsonDestinationThatIsAFolderKeepsNoNewCsvAndNoTemporary) {
  ScratchDir dir("output-json-dir");
  const fs::path out = dir.path() / "out";
  fs::create_directories(out / "S1a_asmc.json");
  const auto r = run_command(remora_cmd("run " + quoted(kScenarios / "S1a.yaml") +
                                        " --quiet --out " + quoted(out)),
                             dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("S1a_asmc.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "S1a_asmc.csv"));
  EXPECT_TRUE(temporaries_in(out).empty());
}

// The .mat is part of the run's transaction: with its destination a folder, neither the CSV nor
// the JSON is committed and no temporary is left, for `run --mat` and `paper --mat` alike.
TEST(OutputFolder, MatDestinationThatIsAFolderCommitsNothingAndLeavesNoTemporary) {
  ScratchDir dir("output-mat-dir");
  const fs::path out = dir.path() / "out";
  fs::create_directories(out / "S1a_asmc.mat");
  const auto r = run_command(remora_cmd("run " + quoted(kScenarios / "S1a.yaml") +
                                        " --mat --quiet --out " + quoted(out)),
                             dir.path());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("S1a_asmc.mat"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "S1a_asmc.csv"));
  EXPECT_FALSE(fs::exists(out / "S1a_asmc.json"));
  EXPECT_TRUE(temporaries_in(out).empty()) << temporaries_in(out).front();
  // The paper: S1a with ASMC is its first run; nothing of it is committed.
  const fs::path paper_out = dir.path() / "paper";
  fs::create_directories(paper_out / "S1a_asmc.mat");
  const auto p = run_command(remora_cmd("paper --mat --no-figures --draws 0 --quiet --out " +
                                        quoted(paper_out)),
                             dir.path());
  EXPECT_EQ(p.status, 2) << p.err;
  EXPECT_FALSE(fs::exists(paper_out / "S1a_asmc.csv"));
  EXPECT_FALSE(fs::exists(paper_out / "S1a_asmc.json"));
  EXPECT_TRUE(temporaries_in(paper_out).empty()) << temporaries_in(paper_out).front();
  // And with the destination free, the three are there.
  fs::remove(out / "S1a_asmc.mat");
  const auto again = run_command(remora_cmd("run " + quoted(kScenarios / "S1a.yaml") +
                                            " --mat --quiet --out " + quoted(out)),
                                 dir.path());
  EXPECT_EQ(again.status, 0) << again.err;
  for (const char* f : {"S1a_asmc.csv", "S1a_asmc.json", "S1a_asmc.mat"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  EXPECT_TRUE(temporaries_in(out).empty());
}

TEST(OutputFolder, UnwritableFolderIsAnErrorWithAMessage) {
  ScratchDir dir("output-unwritable");
  write_file(dir.path() / "file", "not a folder\n");
  const auto r = run_command(remora_cmd("run " + quoted(kScenarios / "S1a.yaml") +
                                        " --quiet --out " + quoted(dir.path() / "file/out")),
                             dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("output folder"), std::string::npos) << r.err;
}

TEST(OutputTransaction, FailedCommitLeavesTheOldSetAndNoTemporary) {
  ScratchDir dir("transaction");
  const std::string d = dir.path().string();
  write_file(dir.path() / "a.csv", "old a\n");
  write_file(dir.path() / "a.json", "old json\n");
  fs::create_directories(dir.path() / "b.png");  // in the way
  {
    remora::OutputTransaction t(d);
    t.write("a.csv", "new a\n");
    t.write("b.png", "new b\n");
    t.write("a.json", "new json\n", true);
    EXPECT_THROW(t.commit(), std::runtime_error);
  }
  EXPECT_EQ(read_file(dir.path() / "a.csv"), "old a\n");
  EXPECT_EQ(read_file(dir.path() / "a.json"), "old json\n");
  EXPECT_TRUE(temporaries_in(dir.path()).empty());
  fs::remove(dir.path() / "b.png");
  {
    remora::OutputTransaction t(d);
    t.write("a.csv", "new a\n");
    t.write("a.json", "new json\n", true);
    t.commit();
  }
  EXPECT_EQ(read_file(dir.path() / "a.csv"), "new a\n");
  EXPECT_EQ(read_file(dir.path() / "a.json"), "new json\n");
  EXPECT_TRUE(temporaries_in(dir.path()).empty());
}

// ---------------------------------------------------------------------------------------------
// A hung gnuplot

TEST(RunPlot, HungGnuplotIsKilledAfterTheTimeoutAndItsFiguresReportedMissing) {
  ScratchDir dir("gnuplot-hung");
  fs::create_directories(dir.path() / "bin");
  write_file(dir.path() / "bin/gnuplot", "#!/bin/sh\nsleep 600\n");
  fs::permissions(dir.path() / "bin/gnuplot", fs::perms::owner_all);
  const fs::path out = dir.path() / "out";
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_command("env REMORA_GNUPLOT_TIMEOUT=1 PATH=" + quoted(dir.path() / "bin") +
                                 ":/usr/bin:/bin " +
                                 remora_cmd("run " + quoted(kScenarios / "S1a.yaml") +
                                            " --plot --quiet --out " + quoted(out)),
                             dir.path());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 60) << "bounded by the timeout";
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("did not finish within 1 s and was killed"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out / "S1a_asmc.csv"));
  EXPECT_TRUE(fs::exists(out / "S1a_asmc.json"));
  EXPECT_FALSE(fs::exists(out / "S1a_asmc_gains.svg"));
  EXPECT_TRUE(temporaries_in(out).empty());
}

// ---------------------------------------------------------------------------------------------
// remora-gen: adversarial vehicle files; whatever is accepted compiles

struct AdversarialVehicle {
  std::string name;
  std::vector<std::pair<std::string, std::string>> edits;  // (from, to) on the seed file
  bool accepted;
  std::string vehicle;  // the `name:` of the accepted file (its output folder)
};

void PrintTo(const AdversarialVehicle& c, std::ostream* os) { *os << c.name; }

class GeneratorAdversarial : public ::testing::TestWithParam<AdversarialVehicle> {};

TEST_P(GeneratorAdversarial, RefusedWithFileLineOrAcceptedAndCompiles) {
  const AdversarialVehicle& c = GetParam();
  ScratchDir dir("adversarial-" + c.name);
  std::string text = read_file(kSeedVehicle);
  for (const auto& [from, to] : c.edits) {
    ASSERT_NE(text.find(from), std::string::npos) << from;
    text = replace_first(text, from, to);
  }
  const fs::path file = dir.path() / "v.yaml";
  write_file(file, text);
  const fs::path out = dir.path() / "out";
  const auto r = run_command(gen_cmd(file, out), dir.path());
  if (!c.accepted) {
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("v.yaml:" + std::to_string(line_at(text, "\nname:") + 1) +
                         ": field 'name'"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(out));
    return;
  }
  ASSERT_EQ(r.status, 0) << r.err;
  const auto compiled = run_command("g++ -std=gnu++17 -fsyntax-only -Wall -Werror -I " +
                                        quoted(out) + " -I /usr/include/eigen3 " +
                                        quoted(out / c.vehicle / "model.cpp"),
                                    dir.path());
  EXPECT_EQ(compiled.status, 0) << compiled.err;
}

const std::string kMassSource = R"(source: "Table 1: m_1")";

INSTANTIATE_TEST_SUITE_P(
    Cases, GeneratorAdversarial,
    ::testing::Values(
        AdversarialVehicle{"source_ending_in_backslash",
                           {{kMassSource, R"(source: "Table 1: m_1\\")"}}, true, "micro_auv"},
        AdversarialVehicle{"source_with_newlines_and_comment_ends",
                           {{kMassSource, R"(source: "a\nb */ /* c\r\nd ??/")"}}, true,
                           "micro_auv"},
        AdversarialVehicle{"source_with_trigraph_at_the_end",
                           {{kMassSource, R"(source: "m_1 ??/")"}}, true, "micro_auv"},
        AdversarialVehicle{"name_Params", {{"name: micro_auv", "name: Params"}}, true, "Params"},
        AdversarialVehicle{"name_Model", {{"name: micro_auv", "name: Model"}}, true, "Model"},
        AdversarialVehicle{"name_Scalar", {{"name: micro_auv", "name: Scalar"}}, true, "Scalar"},
        AdversarialVehicle{"name_sin", {{"name: micro_auv", "name: sin"}}, true, "sin"},
        AdversarialVehicle{"name_128_characters",
                           {{"name: micro_auv", "name: " + std::string(128, 'v')}}, true,
                           std::string(128, 'v')},
        AdversarialVehicle{"name_std", {{"name: micro_auv", "name: std"}}, false, ""},
        AdversarialVehicle{"name_Eigen", {{"name: micro_auv", "name: Eigen"}}, false, ""},
        AdversarialVehicle{"name_remora", {{"name: micro_auv", "name: remora"}}, false, ""},
        AdversarialVehicle{"name_NAN", {{"name: micro_auv", "name: NAN"}}, false, ""},
        AdversarialVehicle{"name_errno", {{"name: micro_auv", "name: errno"}}, false, ""},
        AdversarialVehicle{"name_EIGEN_STRONG_INLINE",
                           {{"name: micro_auv", "name: EIGEN_STRONG_INLINE"}}, false, ""},
        AdversarialVehicle{"name_EDOM", {{"name: micro_auv", "name: EDOM"}}, false, ""},
        AdversarialVehicle{"name_linux", {{"name: micro_auv", "name: linux"}}, false, ""},
        AdversarialVehicle{"name_over_255_characters",
                           {{"name: micro_auv", "name: " + std::string(300, 'v')}}, false, ""}),
    [](const ::testing::TestParamInfo<AdversarialVehicle>& info) { return info.param.name; });

TEST(GeneratorBadFile, DevZeroIsRefusedQuicklyWithExitStatus2) {
  ScratchDir dir("gen-dev-zero");
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_command("timeout 60 " + gen_cmd("/dev/zero", dir.path() / "out"), dir.path());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("/dev/zero:"), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10);
}

TEST(GeneratorBadFile, HugeFileIsRefusedWithExitStatus2) {
  ScratchDir dir("gen-huge");
  write_file(dir.path() / "huge.yaml", read_file(kSeedVehicle) + "# " +
                                           std::string(remora::kMaxInputFileBytes, 'x') + "\n");
  const auto r = run_command(gen_cmd(dir.path() / "huge.yaml", dir.path() / "out"), dir.path());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("limit"), std::string::npos) << r.err;
}

TEST(GeneratorOutput, FullDiskLeavesNoTemporaryAndNoTruncatedFile) {
  ScratchDir dir("gen-full-disk");
  const fs::path small = dir.path() / "small";
  fs::create_directories(small);
  if (::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs (needs root): " << std::strerror(errno);
  const auto r = run_command(gen_cmd(kSeedVehicle, small), dir.path());
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(small))
    if (e.is_regular_file()) left.push_back(e.path().string());
  ::umount(small.c_str());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_TRUE(left.empty()) << left.front();
}

TEST(GeneratorOutput, RenameThatCannotSucceedReplacesNoFile) {
  ScratchDir dir("gen-rename");
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(run_command(gen_cmd(kSeedVehicle, out), dir.path()).status, 0);
  write_file(out / "micro_auv/params.hpp", "old params\n");
  write_file(out / "micro_auv/model.hpp", "old model\n");
  fs::remove(out / "micro_auv/model.cpp");
  fs::create_directories(out / "micro_auv/model.cpp");  // the last rename would fail
  const auto r = run_command(gen_cmd(kSeedVehicle, out), dir.path());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("model.cpp"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(out / "micro_auv/params.hpp"), "old params\n");
  EXPECT_EQ(read_file(out / "micro_auv/model.hpp"), "old model\n");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(out / "micro_auv")) files += e.is_regular_file();
  EXPECT_EQ(files, 2u) << "no temporary is left";
}

// ---------------------------------------------------------------------------------------------
// docs/bad-input.md: every class has a row, every test a row names exists

TEST(BadInputTable, HasEveryClassAndEveryTestItNamesExists) {
  const std::string doc = read_file(kSource / "docs/bad-input.md");
  for (const char* cls : {"missing", "unreadable", "not YAML", "wrong type", "out of range",
                          "unknown key", "non-finite", "overflow", "singular layout",
                          "degenerate route", "singular state", "divergence", "full disk",
                          "unwritable or shared output folder", "killed process"})
    EXPECT_NE(doc.find(std::string("\n| ") + cls + " |"), std::string::npos) << cls;
  std::string sources;
  for (const auto& e : fs::directory_iterator(kSource / "tests"))
    if (e.path().extension() == ".cpp") sources += read_file(e.path());
  const std::regex name("`([A-Z][A-Za-z0-9]*)[./]([A-Za-z0-9_]+)(/([A-Za-z0-9_*]+))?`");
  int named = 0;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), name); it != std::sregex_iterator();
       ++it, ++named) {
    const std::string suite = (*it)[1], test = (*it)[2], instance = (*it)[4];
    const bool defined = sources.find("(" + suite + ", " + test + ")") != std::string::npos;
    EXPECT_TRUE(defined) << suite << "." << test << " is not a test";
    if (!instance.empty() && instance != "*") {
      EXPECT_NE(sources.find('"' + instance + '"'), std::string::npos) << instance;
    }
  }
  EXPECT_GT(named, 40);
}

}  // namespace
