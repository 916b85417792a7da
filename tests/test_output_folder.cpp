// Output folders, as a user's processes share them: one transaction per run, one process per
// folder, even with concurrent or killed processes (docs/bad-input.md, "unwritable or shared
// output folder", "killed process").
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cli/run_command.h"
#include "cli/temporaries.h"
#include "remora/app/time_series.h"

extern char** environ;

namespace fs = std::filesystem;
using nlohmann::json;
using remora::test::line_at;
using remora::test::quoted;
using remora::test::read_file;
using remora::test::remora_cmd;
using remora::test::replace_first;
using remora::test::run_command;
using remora::test::ScratchDir;
using remora::test::temporaries_in;
using remora::test::write_file;

namespace {

const fs::path kScenarios = fs::path(REMORA_SOURCE_DIR) / "runtime/app/scenarios";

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
// Output folders: one transaction per run, one process per folder

TEST(OutputFolder, SecondRunIntoTheSameFolderIsRefusedAndTheFirstRunsFilesMatch) {
  ScratchDir dir("output-race");
  const fs::path scenario = long_scenario(dir.path());
  const fs::path out = dir.path() / "out";
  const pid_t first =
      spawn({REMORA_EXE, "run", scenario.string(), "--quiet", "--out", out.string()},
            dir.path() / "first.out", dir.path() / "first.err");
  ASSERT_GT(first, 0);
  // Running: it holds the lock and writes its CSV under a temporary name.
  ASSERT_TRUE(wait_until([&] { return !temporaries_in(out).empty(); }));
  const auto second = run_command(
      remora_cmd("run " + quoted(scenario) + " --controller smc --quiet --out " + quoted(out)),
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
  const auto next = run_command(
      remora_cmd("run " + quoted(kScenarios / "S2.yaml") + " --quiet --out " + quoted(out)),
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
  ASSERT_TRUE(wait_until(
      [&] { return fs::exists(out / "S1a_asmc.json") && !temporaries_in(out).empty(); }));
  ::kill(paper, SIGKILL);
  EXPECT_EQ(wait_exit(paper), -1) << "killed, not finished";
  EXPECT_FALSE(temporaries_in(out).empty());
  for (const auto& e : fs::directory_iterator(out)) {  // every final CSV has its JSON
    if (e.path().extension() == ".csv" && !remora::is_remora_temporary(e.path().filename())) {
      EXPECT_TRUE(fs::exists(fs::path(e.path()).replace_extension(".json"))) << e.path();
    }
  }
  const auto next = run_command(
      remora_cmd("run " + quoted(kScenarios / "S1a.yaml") + " --quiet --out " + quoted(out)),
      dir.path());
  EXPECT_EQ(next.status, 0) << next.err;
  EXPECT_TRUE(temporaries_in(out).empty());
}

TEST(OutputFolder, JsonDestinationThatIsAFolderKeepsNoNewCsvAndNoTemporary) {
  ScratchDir dir("output-json-dir");
  const fs::path out = dir.path() / "out";
  fs::create_directories(out / "S1a_asmc.json");
  const auto r = run_command(
      remora_cmd("run " + quoted(kScenarios / "S1a.yaml") + " --quiet --out " + quoted(out)),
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
  const auto r = run_command(
      remora_cmd("run " + quoted(kScenarios / "S1a.yaml") + " --mat --quiet --out " + quoted(out)),
      dir.path());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("S1a_asmc.mat"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "S1a_asmc.csv"));
  EXPECT_FALSE(fs::exists(out / "S1a_asmc.json"));
  EXPECT_TRUE(temporaries_in(out).empty()) << temporaries_in(out).front();
  // The paper: S1a with ASMC is its first run; nothing of it is committed.
  const fs::path paper_out = dir.path() / "paper";
  fs::create_directories(paper_out / "S1a_asmc.mat");
  const auto p = run_command(
      remora_cmd("paper --mat --no-figures --draws 0 --quiet --out " + quoted(paper_out)),
      dir.path());
  EXPECT_EQ(p.status, 2) << p.err;
  EXPECT_FALSE(fs::exists(paper_out / "S1a_asmc.csv"));
  EXPECT_FALSE(fs::exists(paper_out / "S1a_asmc.json"));
  EXPECT_TRUE(temporaries_in(paper_out).empty()) << temporaries_in(paper_out).front();
  // And with the destination free, the three are there.
  fs::remove(out / "S1a_asmc.mat");
  const auto again = run_command(
      remora_cmd("run " + quoted(kScenarios / "S1a.yaml") + " --mat --quiet --out " + quoted(out)),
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

}  // namespace
