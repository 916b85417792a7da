// `remora campaign` and `remora campaign-merge`, through the command line: the same rows whatever
// --jobs, shards merged equal the unsharded campaign, a campaign killed with SIGKILL leaves whole
// rows and --resume completes it to the same bytes, divergent runs are rows with their cause,
// mismatched folders are refused; the summary statistics are checked against an independent
// Python computation (tests/campaign_check.py, run by ctest). And the damping margin of hand-built
// draws (damping_margin.h) has the sign its derivation gives.
#include <sys/wait.h>
#include <unistd.h>

#include <sys/mount.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/run_command.h"
#include "micro_auv/model.hpp"
#include "remora/control/damping_margin.h"

namespace fs = std::filesystem;
using remora::test::read_file;
using remora::test::run_command;
using remora::test::ScratchDir;

namespace {

const std::string kScenarios = std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios/";

// `remora campaign` on a shipped scenario, in the per_parameter reading unless `args` names
// one: its draws differ in their parameters and many diverge early, so the campaigns here are
// varied (rows with causes) and cheap; the files' own reading is uniform, s = +1.
std::string campaign(const std::string& scenario, const std::string& args, const fs::path& out) {
  const std::string reading =
      args.find("--uncertainty") == std::string::npos ? " --uncertainty per_parameter" : "";
  return std::string("'") + REMORA_EXE + "' campaign '" + kScenarios + scenario + ".yaml' " + args +
         reading + " --quiet --out '" + out.string() + "'";
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Fields of a CSV line, quotes respected.
std::size_t field_count(const std::string& line) {
  std::size_t n = 1;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) ++n;
  }
  return n;
}

TEST(Campaign, SameRowsWithOneOrTwoJobs) {
  ScratchDir dir("campaign-jobs");
  const auto one =
      run_command(campaign("S1b", "--runs 8 --jobs 1", dir.path() / "one"), dir.path());
  ASSERT_EQ(one.status, 0) << one.err;
  const auto two =
      run_command(campaign("S1b", "--runs 8 --jobs 2", dir.path() / "two"), dir.path());
  ASSERT_EQ(two.status, 0) << two.err;
  const std::string a = read_file(dir.path() / "one/runs.csv");
  EXPECT_EQ(lines_of(a).size(), 1u + 8u * 3u) << "a header and one row per run and controller";
  EXPECT_EQ(a, read_file(dir.path() / "two/runs.csv"));
  EXPECT_EQ(read_file(dir.path() / "one/summary.json"), read_file(dir.path() / "two/summary.json"));
  // Paired: every controller of run i met the same draw and current.
  const auto rows = lines_of(a);
  for (std::size_t r = 1; r + 2 < rows.size(); r += 3) {
    const auto seeds = [](const std::string& line) {
      std::vector<std::string> f;
      std::istringstream in(line);
      for (std::string x; std::getline(in, x, ',') && f.size() < 7;) f.push_back(x);
      return std::vector<std::string>(f.begin() + 4, f.begin() + 7);
    };
    EXPECT_EQ(seeds(rows[r]), seeds(rows[r + 1]));
    EXPECT_EQ(seeds(rows[r]), seeds(rows[r + 2]));
  }
}

TEST(Campaign, ShardsMergedEqualTheUnshardedCampaign) {
  ScratchDir dir("campaign-shards");
  const std::string args = "--runs 7 --controllers asmc,pd --uncertainty uniform --seed 11";
  ASSERT_EQ(run_command(campaign("S1b", args, dir.path() / "all"), dir.path()).status, 0);
  for (const char* k : {"1", "2"})
    ASSERT_EQ(run_command(campaign("S1b", args + " --shard " + k + "/2",
                                   dir.path() / (std::string("shard") + k)),
                          dir.path())
                  .status,
              0);
  const auto merged =
      run_command(std::string("'") + REMORA_EXE + "' campaign-merge '" +
                      (dir.path() / "shard2").string() + "' '" + (dir.path() / "shard1").string() +
                      "' --out '" + (dir.path() / "merged").string() + "'",
                  dir.path());
  ASSERT_EQ(merged.status, 0) << merged.err;
  for (const char* f : {"runs.csv", "summary.json", "campaign.json"})
    EXPECT_EQ(read_file(dir.path() / "all" / f), read_file(dir.path() / "merged" / f)) << f;
  // The uniform reading: each run with s = +1 and s = -1.
  const std::string csv = read_file(dir.path() / "all/runs.csv");
  EXPECT_EQ(lines_of(csv).size(), 1u + 7u * 2u * 2u);
  EXPECT_NE(csv.find(",uniform,1,"), std::string::npos);
  EXPECT_NE(csv.find(",uniform,-1,"), std::string::npos);
}

// --shard K/N: two decimal integers, 1 <= K <= N, each within an int; anything else is refused
// before a run starts (exit 2, nothing written), never wrapped around to another shard.
TEST(Campaign, ShardOutsideOneToNOrBeyondAnIntIsRefused) {
  ScratchDir dir("campaign-bad-shard");
  for (const char* bad : {"0/4", "5/4", "1/0", "1/4294967297", "4294967297/4", "-1/4", "+1/4",
                          " 1/4", "1/4 ", "1/", "/4", "1/4/5", "a/b", "14", ""}) {
    const fs::path out = dir.path() / "out";
    const auto r = run_command(
        campaign("S1b", std::string("--runs 2 --controllers asmc --shard '") + bad + "'", out),
        dir.path());
    EXPECT_EQ(r.status, 2) << "--shard '" << bad << "': " << r.err;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "runs.csv")) << bad;
  }
}

// Every refused command line exits 2, CLI11's refusals too (its own codes are 100 and up), and a
// seed is an integer in [0, 2^64 - 1], never wrapped around (-1) nor read as a float (1e3).
TEST(Campaign, RefusedOptionsExitTwoAndSeedsAreWholeUnsignedIntegers) {
  ScratchDir dir("campaign-bad-options");
  const fs::path out = dir.path() / "out";
  for (const char* bad :
       {"--runs 0", "--runs 100000001", "--seed -1", "--seed 1e3", "--seed 99999999999999999999",
        "--seed ''", "--jobs 0", "--jobs 1099511627776", "--runs +5", "--runs ' 5'", "--jobs 1e3",
        "--runs 5.0", "--controllers xyz", "--uncertainty sometimes"}) {
    const auto r =
        run_command(campaign("S1b", std::string("--controllers asmc ") + bad, out), dir.path());
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << bad;
    EXPECT_FALSE(fs::exists(out / "runs.csv")) << bad;
  }
  const auto wrong_controller =
      run_command(std::string("'") + REMORA_EXE + "' run S1a --controller xyz --quiet --out '" +
                      out.string() + "'",
                  dir.path());
  EXPECT_EQ(wrong_controller.status, 2) << wrong_controller.err;
  EXPECT_NE(wrong_controller.err.find("--controller"), std::string::npos) << wrong_controller.err;
  // The largest seed is a seed.
  const auto largest = run_command(
      campaign("S1b", "--runs 1 --controllers asmc --seed 18446744073709551615", out), dir.path());
  EXPECT_EQ(largest.status, 0) << largest.err;
  EXPECT_NE(read_file(out / "campaign.json").find("18446744073709551615"), std::string::npos);
}

// A campaign folder edited by hand or by another program: a kept row with a word where a number
// belongs, a row of no run of the campaign's plan, a campaign.json that is empty, cut short, a
// folder, or of the wrong types. Each is refused before anything is written, naming the file (and
// the line and column or field), and the folder stays as it was.
class EditedCampaignFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<ScratchDir>("campaign-edited");
    folder_ = scratch_->path() / "c";
    ASSERT_EQ(run_command(campaign("S1b", kArgs, folder_), scratch_->path()).status, 0);
    csv_ = read_file(folder_ / "runs.csv");
    summary_ = read_file(folder_ / "summary.json");
    identity_ = read_file(folder_ / "campaign.json");
    lines_ = lines_of(csv_);
    ASSERT_EQ(lines_.size(), 7u);
    header_ = split(lines_[0]);
    for (std::size_t i = 1; i < lines_.size() && plain_ == 0; ++i)
      if (lines_[i].find('"') == std::string::npos) plain_ = i - 1;  // no quoted cause
    ASSERT_EQ(split(lines_[plain_ + 1]).size(), header_.size()) << "a row without a quoted field";
  }
  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream in(line);
    for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
    return fields;
  }
  static std::string join(const std::vector<std::string>& fields) {
    std::string line;
    for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + fields[i];
    return line;
  }
  std::size_t column(const std::string& name) const {
    const auto it = std::find(header_.begin(), header_.end(), name);
    EXPECT_NE(it, header_.end()) << name;
    return static_cast<std::size_t>(it - header_.begin());
  }
  // The row of run `i` (sorted by run: line i + 1), with `name` set to `value`.
  std::string row_with(std::size_t i, const std::string& name, const std::string& value) const {
    std::vector<std::string> f = split(lines_[i + 1]);
    f[column(name)] = value;
    return join(f);
  }
  void write_rows(const std::vector<std::string>& rows) const {
    std::string text;
    for (const std::string& r : rows) text += r + "\n";
    remora::test::write_file(folder_ / "runs.csv", text);
  }
  remora::test::CommandResult resume() const {
    return run_command(campaign("S1b", kArgs + std::string(" --resume"), folder_),
                       scratch_->path());
  }
  void expect_refused_and_untouched(const remora::test::CommandResult& r, const std::string& where,
                                    const std::string& what) const {
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(where), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << r.err;
    EXPECT_EQ(read_file(folder_ / "summary.json"), summary_) << "summary.json untouched";
  }
  static constexpr const char* kArgs = "--runs 6 --controllers asmc --seed 3";
  std::unique_ptr<ScratchDir> scratch_;
  fs::path folder_;
  std::string csv_, summary_, identity_;
  std::vector<std::string> lines_, header_;
  std::size_t plain_ = 0;  // a run whose row has no quoted field (a completed one)
};

TEST_F(EditedCampaignFolder, AWordInANumberColumnIsRefusedWithTheLineAndTheColumn) {
  write_rows({lines_[0], lines_[plain_ + 1], row_with(plain_, "margin_min", "abc")});
  const std::string before = read_file(folder_ / "runs.csv");
  expect_refused_and_untouched(resume(), (folder_ / "runs.csv").string() + ":3:",
                               "column 'margin_min' is 'abc', expected a number");
  EXPECT_EQ(read_file(folder_ / "runs.csv"), before) << "runs.csv untouched";
}

TEST_F(EditedCampaignFolder, ARowOutsideThePlanIsRefusedOnResumeAndMerge) {
  write_rows({lines_[0], lines_[1], row_with(plain_, "run", "999")});
  expect_refused_and_untouched(
      resume(), (folder_ / "runs.csv").string() + ":3:", "run 999 is not a run of shard 1/1");
  write_rows({lines_[0], lines_[1], row_with(plain_, "controller", "smc")});
  expect_refused_and_untouched(
      resume(), (folder_ / "runs.csv").string() + ":3:", "column 'controller' is 'smc'");
  // Merge: run 99 in place of the campaign's last run.
  std::vector<std::string> rows(lines_.begin(), lines_.end() - 1);
  rows.push_back(row_with(plain_, "run", "99"));
  write_rows(rows);
  const auto merged =
      run_command(std::string("'") + REMORA_EXE + "' campaign-merge '" + folder_.string() +
                      "' --out '" + (scratch_->path() / "m").string() + "'",
                  scratch_->path());
  EXPECT_EQ(merged.status, 2) << merged.err;
  EXPECT_NE(merged.err.find((folder_ / "runs.csv").string() + ":7:"), std::string::npos)
      << merged.err;
  EXPECT_FALSE(fs::exists(scratch_->path() / "m/runs.csv"));
}

TEST_F(EditedCampaignFolder, ABrokenCampaignJsonIsRefusedWithTheFileAndTheField) {
  const std::string id = (folder_ / "campaign.json").string();
  const auto merge = [&] {
    return run_command(std::string("'") + REMORA_EXE + "' campaign-merge '" + folder_.string() +
                           "' --out '" + (scratch_->path() / "m").string() + "'",
                       scratch_->path());
  };
  remora::test::write_file(id, "");
  expect_refused_and_untouched(resume(), id + ": ", "the file is empty");
  expect_refused_and_untouched(merge(), id + ": ", "the file is empty");
  remora::test::write_file(id, identity_.substr(0, identity_.size() / 2));
  expect_refused_and_untouched(resume(), id + ":", "not valid JSON");
  expect_refused_and_untouched(merge(), id + ":", "not valid JSON");
  std::string runs_as_text = identity_;
  const auto at = runs_as_text.find("\"runs\": 6");
  ASSERT_NE(at, std::string::npos) << identity_;
  runs_as_text.replace(at, std::string("\"runs\": 6").size(), "\"runs\": \"6\"");
  remora::test::write_file(id, runs_as_text);
  expect_refused_and_untouched(merge(), id + ": ", "field 'runs' is \"6\"");
  fs::remove(id);
  fs::create_directory(id);
  expect_refused_and_untouched(resume(), id + ": ", "it is a directory");
  expect_refused_and_untouched(merge(), id + ": ", "it is a directory");
  EXPECT_FALSE(fs::exists(scratch_->path() / "m/runs.csv"));
}

TEST_F(EditedCampaignFolder, AnIncompleteShardIsNamed) {
  write_rows({lines_[0], lines_[1], lines_[2]});
  const auto merged =
      run_command(std::string("'") + REMORA_EXE + "' campaign-merge '" + folder_.string() +
                      "' --out '" + (scratch_->path() / "m").string() + "'",
                  scratch_->path());
  EXPECT_EQ(merged.status, 2) << merged.err;
  EXPECT_NE(merged.err.find("shard 1/1 has 2 of its 6 rows"), std::string::npos) << merged.err;
}

// A full disk: the campaign stops at the first row it cannot write, says why (the errno text),
// and leaves whole rows that --resume continues from.
TEST(Campaign, FullDiskStopsAtTheFirstFailedRowAndLeavesWholeRows) {
  ScratchDir dir("campaign-full-disk");
  const fs::path small = dir.path() / "small";
  fs::create_directories(small);
  if (::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=24k") != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs (needs root): " << std::strerror(errno);
  const std::string args = "--runs 60 --controllers asmc --seed 2 --jobs 2";
  const auto r = run_command(campaign("S1b", args, small / "c"), dir.path());
  const std::string partial = read_file(small / "c/runs.csv");
  const bool summary_written = fs::exists(small / "c/summary.json");
  fs::copy(small / "c", dir.path() / "c");
  ::umount(small.c_str());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("runs.csv: a row could not be written: No space left on device"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(summary_written);
  const auto lines = lines_of(partial);
  ASSERT_GE(lines.size(), 2u) << "some rows fit";
  ASSERT_LT(lines.size(), 61u) << "not every row fits";
  EXPECT_EQ(partial.back(), '\n') << "no row cut short";
  for (const std::string& line : lines) EXPECT_EQ(field_count(line), field_count(lines[0]));
  // Resumed on a disk with room: the same rows as an uninterrupted campaign.
  const auto resumed =
      run_command(campaign("S1b", args + " --resume", dir.path() / "c"), dir.path());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  ASSERT_EQ(run_command(campaign("S1b", args, dir.path() / "whole"), dir.path()).status, 0);
  EXPECT_EQ(read_file(dir.path() / "c/runs.csv"), read_file(dir.path() / "whole/runs.csv"));
}

TEST(Campaign, MergeRefusesFoldersOfDifferentCampaignsAndMissingShards) {
  ScratchDir dir("campaign-refuse");
  ASSERT_EQ(run_command(campaign("S1b", "--runs 2 --controllers asmc --seed 1 --shard 1/2",
                                 dir.path() / "a"),
                        dir.path())
                .status,
            0);
  ASSERT_EQ(run_command(campaign("S1b", "--runs 2 --controllers asmc --seed 2 --shard 2/2",
                                 dir.path() / "b"),
                        dir.path())
                .status,
            0);
  const std::string merge = std::string("'") + REMORA_EXE + "' campaign-merge ";
  const auto mixed =
      run_command(merge + "'" + (dir.path() / "a").string() + "' '" + (dir.path() / "b").string() +
                      "' --out '" + (dir.path() / "m").string() + "'",
                  dir.path());
  EXPECT_EQ(mixed.status, 2);
  EXPECT_NE(mixed.err.find("another campaign"), std::string::npos) << mixed.err;
  EXPECT_NE(mixed.err.find((dir.path() / "b").string()), std::string::npos) << mixed.err;
  EXPECT_FALSE(fs::exists(dir.path() / "m/runs.csv"));
  const auto missing = run_command(
      merge + "'" + (dir.path() / "a").string() + "' --out '" + (dir.path() / "m").string() + "'",
      dir.path());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("shard 2/2 is missing"), std::string::npos) << missing.err;
}

// 12 draws of S3 per controller; 6 under the sanitizers, where each takes several times longer:
// the kill still comes after some rows and before the last.
constexpr int kKilledRuns = REMORA_SANITIZER_BUILD ? 6 : 12;

TEST(Campaign, KilledCampaignLeavesWholeRowsAndResumeCompletesIt) {
  ScratchDir dir("campaign-kill");
  const std::string runs = std::to_string(kKilledRuns);
  const std::string args = "--runs " + runs + " --controllers asmc,smc --seed 5 --jobs 2";
  const fs::path killed = dir.path() / "killed";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string scenario = kScenarios + "S3.yaml";
    const std::string out = killed.string();
    execl(REMORA_EXE, REMORA_EXE, "campaign", scenario.c_str(), "--runs", runs.c_str(),
          "--controllers", "asmc,smc", "--seed", "5", "--jobs", "2", "--uncertainty",
          "per_parameter", "--quiet", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait (bounded) until some rows are on disk, then SIGKILL it mid-campaign.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::size_t rows_seen = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    rows_seen = lines_of(read_file(killed / "runs.csv")).size();
    if (rows_seen >= kKilledRuns / 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the campaign finished before it could be killed";
  ASSERT_GE(rows_seen, static_cast<std::size_t>(kKilledRuns / 2));
  const std::string partial = read_file(killed / "runs.csv");
  const auto lines = lines_of(partial);
  ASSERT_GE(lines.size(), 2u);
  ASSERT_LT(lines.size(), 1u + 2u * kKilledRuns) << "killed before the end";
  EXPECT_EQ(partial.back(), '\n') << "no row cut short";
  for (const std::string& line : lines) EXPECT_EQ(field_count(line), field_count(lines[0])) << line;
  // Resume: only what is missing runs, and the result equals an uninterrupted campaign.
  const auto resumed = run_command(campaign("S3", args + " --resume", killed), dir.path());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(lines.size() - 1) + " kept"), std::string::npos)
      << resumed.out;
  ASSERT_EQ(run_command(campaign("S3", args, dir.path() / "whole"), dir.path()).status, 0);
  EXPECT_EQ(read_file(killed / "runs.csv"), read_file(dir.path() / "whole/runs.csv"));
  EXPECT_EQ(read_file(killed / "summary.json"), read_file(dir.path() / "whole/summary.json"));
  // Resuming with another seed is refused.
  const auto other = run_command(
      campaign("S3", "--runs " + runs + " --controllers asmc,smc --seed 6 --resume", killed),
      dir.path());
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("another campaign"), std::string::npos) << other.err;
}

// One writer per folder: a second campaign into the folder a campaign is writing is refused (the
// first one's rows stay), and a folder holding a finished campaign of other settings is refused
// unless --replace is given; the same campaign again is allowed.
TEST(Campaign, AFolderInUseOrHoldingAnotherCampaignIsRefused) {
  ScratchDir dir("campaign-lock");
  const fs::path out = dir.path() / "c";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string scenario = kScenarios + "S3.yaml";
    const std::string where = out.string();
    execl(REMORA_EXE, REMORA_EXE, "campaign", scenario.c_str(), "--runs", "12", "--controllers",
          "asmc,smc", "--seed", "5", "--jobs", "1", "--uncertainty", "per_parameter", "--quiet",
          "--out", where.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline &&
         lines_of(read_file(out / "runs.csv")).size() < 2)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const auto second =
      run_command(campaign("S1b", "--runs 2 --controllers asmc --seed 7", out), dir.path());
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the first campaign finished before the second started";
  EXPECT_EQ(second.status, 2) << second.err;
  EXPECT_NE(second.err.find("is in use by another remora process"), std::string::npos)
      << second.err;
  EXPECT_NE(read_file(out / "campaign.json").find("\"S3\""), std::string::npos)
      << "the first campaign's, not replaced";
  EXPECT_GE(lines_of(read_file(out / "runs.csv")).size(), 2u) << "the first campaign's rows";
  // Finished: another campaign is refused, the same one allowed, another with --replace too.
  const fs::path done = dir.path() / "done";
  const std::string first = "--runs 2 --controllers asmc --seed 7";
  const std::string other = "--runs 2 --controllers asmc --seed 8";
  ASSERT_EQ(run_command(campaign("S1b", first, done), dir.path()).status, 0);
  const std::string rows = read_file(done / "runs.csv");
  const auto refused = run_command(campaign("S1b", other, done), dir.path());
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_NE(refused.err.find("holds another campaign"), std::string::npos) << refused.err;
  EXPECT_EQ(read_file(done / "runs.csv"), rows) << "untouched";
  const auto same = run_command(campaign("S1b", first, done), dir.path());
  EXPECT_EQ(same.status, 0) << same.err;
  const auto replaced = run_command(campaign("S1b", other + " --replace", done), dir.path());
  EXPECT_EQ(replaced.status, 0) << replaced.err;
  EXPECT_NE(read_file(done / "campaign.json").find("\"seed\": 8"), std::string::npos);
}

// The plan is computed run by run, not built up front: a campaign of 10^8 runs in the uniform
// reading (6 * 10^8 tasks, once a 10 GB list and std::bad_alloc) starts and writes rows under a
// 1.5 GB address-space limit. Not under the sanitizers, whose shadow memory needs more.
TEST(Campaign, AHundredMillionRunsStartInBoundedMemory) {
  if (REMORA_SANITIZER_BUILD) GTEST_SKIP() << "the sanitizers reserve more than the limit";
  ScratchDir dir("campaign-huge");
  const fs::path out = dir.path() / "huge";
  const auto r =
      run_command("ulimit -v 1500000 && timeout -s KILL 4 " +
                      campaign("S1b", "--runs 100000000 --uncertainty uniform --jobs 1", out),
                  dir.path());
  EXPECT_EQ(r.status, 137) << "killed by the timeout, still running: " << r.err;
  EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
  EXPECT_NE(read_file(out / "campaign.json").find("\"runs\": 100000000"), std::string::npos);
  EXPECT_GE(lines_of(read_file(out / "runs.csv")).size(), 3u) << "rows were written";
}

// A campaign replaces a folder's files only once its first row is ready: one killed before
// (here, during a first run of 3000 simulated seconds) leaves the finished campaign it was
// told to --replace as it was.
TEST(Campaign, NothingIsReplacedBeforeTheFirstRowIsReady) {
  ScratchDir dir("campaign-first-row");
  const fs::path out = dir.path() / "c";
  ASSERT_EQ(
      run_command(campaign("S1b", "--runs 2 --controllers asmc --seed 7", out), dir.path()).status,
      0);
  const std::string identity = read_file(out / "campaign.json");
  const std::string rows = read_file(out / "runs.csv");
  std::string slow = read_file(kScenarios + "S1a.yaml");
  const std::size_t at = slow.find("\nduration: 10 ");
  ASSERT_NE(at, std::string::npos);
  slow.replace(at, std::string("\nduration: 10 ").size(), "\nduration: 3000 ");
  remora::test::write_file(dir.path() / "slow.yaml", slow);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string scenario = (dir.path() / "slow.yaml").string();
    const std::string where = out.string();
    execl(REMORA_EXE, REMORA_EXE, "campaign", scenario.c_str(), "--runs", "1", "--controllers",
          "asmc", "--jobs", "1", "--replace", "--quiet", "--out", where.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait (bounded) until it holds the folder, give it time to start its run, then SIGKILL it.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline &&
         read_file(out / ".remora.lock") != std::to_string(pid))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the campaign ended before it could be killed";
  EXPECT_EQ(read_file(out / "campaign.json"), identity) << "replaced before a row was ready";
  EXPECT_EQ(read_file(out / "runs.csv"), rows) << "replaced before a row was ready";
}

// The damping feed-forwards that cannot blow up (damping_feedforward.h): on per-parameter draws
// of S1b where the paper's law diverges in some, each of passive, reference and saturated
// completes every draw for all three controllers.
TEST(Campaign, TheRepairedDampingFeedforwardsCompleteEveryDrawOfS1b) {
  ScratchDir dir("campaign-feedforward");
  const std::string s1b = read_file(kScenarios + "S1b.yaml");
  const std::string at = "\n  kind: asmc\n";
  ASSERT_NE(s1b.find(at), std::string::npos);
  const std::string runs = REMORA_SANITIZER_BUILD ? "4" : "8";
  const auto completion = [&](const std::string& form) {
    std::string text = s1b;
    text.replace(text.find(at), at.size(), at + "  damping_feedforward: " + form + "\n");
    const fs::path file = dir.path() / (form + ".yaml");
    remora::test::write_file(file, text);
    const fs::path out = dir.path() / form;
    const auto r = run_command(std::string("'") + REMORA_EXE + "' campaign '" + file.string() +
                                   "' --runs " + runs +
                                   " --seed 11 --uncertainty per_parameter "
                                   "--quiet --out '" +
                                   out.string() + "'",
                               dir.path());
    EXPECT_EQ(r.status, 0) << form << ": " << r.err;
    std::vector<double> rates;
    const nlohmann::json summary = nlohmann::json::parse(read_file(out / "summary.json"));
    for (const auto& g : summary.at("groups"))
      rates.push_back(g.at("completion_rate").get<double>());
    EXPECT_EQ(rates.size(), 3u) << form;
    return rates;
  };
  const std::vector<double> paper = completion("nominal");
  EXPECT_LT(*std::min_element(paper.begin(), paper.end()), 1.0)
      << "draws where the paper's law diverges, or the test shows nothing";
  for (const char* form : {"passive", "reference", "saturated"})
    for (const double rate : completion(form)) EXPECT_EQ(rate, 1.0) << form;
}

// The fixed-step solver, the damping-only current and the measured current feed-forward, each
// set in the scenario file, change the campaign's runs (the same draws: seed 11), and every
// draw is a row whatever its outcome.
TEST(Campaign, TheSolverTheCouplingAndTheCurrentFeedforwardEachChangeTheRuns) {
  ScratchDir dir("campaign-explanations");
  const std::string s1b = read_file(kScenarios + "S1b.yaml");
  const std::string kind = "\n  kind: asmc\n", current = "\n  enabled: true\n  mu_c: 1";
  const std::string step = "step: 0.001\n";
  const auto runs_of = [&](const std::string& name, const std::string& text) {
    const fs::path file = dir.path() / (name + ".yaml");
    remora::test::write_file(file, text);
    const fs::path out = dir.path() / name;
    const auto r = run_command(std::string("'") + REMORA_EXE + "' campaign '" + file.string() +
                                   "' --runs 3 --seed 11 --controllers asmc,pd --uncertainty "
                                   "per_parameter --quiet --out '" +
                                   out.string() + "'",
                               dir.path());
    EXPECT_EQ(r.status, 0) << name << ": " << r.err;
    const std::string csv = read_file(out / "runs.csv");
    EXPECT_EQ(lines_of(csv).size(), 1u + 3u * 2u) << name;
    return csv;
  };
  const std::string paper = runs_of("paper", s1b);
  ASSERT_NE(s1b.find(step), std::string::npos);
  ASSERT_NE(s1b.find(kind), std::string::npos);
  ASSERT_NE(s1b.find(current), std::string::npos);
  std::string text = s1b;
  text.replace(text.find(step), step.size(), step + "plant_integrator: fixed_rk4\n");
  EXPECT_NE(runs_of("fixed_rk4", text), paper);
  text = s1b;
  text.replace(text.find(current), current.size(), "\n  coupling: damping_only" + current);
  EXPECT_NE(runs_of("damping_only", text), paper);
  text = s1b;
  text.replace(text.find(kind), kind.size(), kind + "  current_feedforward: measured\n");
  EXPECT_NE(runs_of("measured", text), paper);
}

// The fields of a runs.csv line; a quoted field (a failure's cause) may hold commas.
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (const char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      f.emplace_back();
    else
      f.back() += c;
  }
  return f;
}

// runs.csv carries the divergence prediction of each draw (`prediction`, `prediction_axis`)
// and the time its early warning fired (`early_warning`, empty when it did not): a `diverges`
// draw warns at its first step, and every warning comes before the run's end.
TEST(Campaign, EachRowHasThePredictionAndTheEarlyWarning) {
  ScratchDir dir("campaign-prediction");
  const auto r = run_command(
      campaign("S1b", "--runs 6 --uncertainty per_parameter", dir.path() / "c"), dir.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto lines = lines_of(read_file(dir.path() / "c/runs.csv"));
  ASSERT_EQ(lines.size(), 1u + 6u * 3u);
  const std::vector<std::string> header = fields(lines[0]);
  const auto column = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t prediction = column("prediction"), axis = column("prediction_axis"),
                    warning = column("early_warning"), end = column("end_time");
  ASSERT_LT(warning, header.size());
  int diverges = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = fields(lines[i]);
    ASSERT_EQ(f.size(), header.size()) << lines[i];
    const std::string& verdict = f[prediction];
    EXPECT_TRUE(verdict == "diverges" || verdict == "survives" || verdict == "marginal")
        << lines[i];
    EXPECT_EQ(f[axis].empty(), verdict == "survives") << lines[i];
    if (verdict == "diverges") {
      ++diverges;
      EXPECT_EQ(f[warning], "0.001") << "a diverges verdict warns at the first step";
    }
    if (!f[warning].empty()) {
      EXPECT_LE(std::stod(f[warning]), std::stod(f[end]) + 1e-3) << lines[i];
    }
  }
  EXPECT_GT(diverges, 0) << "S1b's per_parameter draws: some are predicted to diverge";
}

// --stop-on-warning ends each run at its early warning: those rows say `warned` and end when the
// warning fired; the rows of runs it never warned are those of the campaign without the flag.
TEST(Campaign, StopOnWarningEndsTheWarnedRunsAndLeavesTheOthers) {
  ScratchDir dir("campaign-stop-on-warning");
  const std::string args = "--runs 6 --uncertainty per_parameter";
  ASSERT_EQ(run_command(campaign("S1b", args, dir.path() / "plain"), dir.path()).status, 0);
  const auto r =
      run_command(campaign("S1b", args + " --stop-on-warning", dir.path() / "stop"), dir.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto plain = lines_of(read_file(dir.path() / "plain/runs.csv"));
  const auto stop = lines_of(read_file(dir.path() / "stop/runs.csv"));
  ASSERT_EQ(plain.size(), stop.size());
  EXPECT_EQ(plain[0], stop[0]) << "the same columns";
  const std::vector<std::string> header = fields(stop[0]);
  const auto column = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  int warned = 0;
  for (std::size_t i = 1; i < stop.size(); ++i) {
    const auto f = fields(stop[i]);
    if (f[column("early_warning")].empty()) {
      EXPECT_EQ(stop[i], plain[i]) << "a run without a warning is the same run";
      continue;
    }
    ++warned;
    EXPECT_EQ(f[column("outcome")], "warned") << stop[i];
    EXPECT_EQ(f[column("end_time")], f[column("early_warning")]) << stop[i];
  }
  EXPECT_GT(warned, 0);
  EXPECT_NE(read_file(dir.path() / "stop/campaign.json").find("\"stop_on_warning\": true"),
            std::string::npos);
}

TEST(Campaign, DivergentRunsAreRowsWithTheirCause) {
  // The paper's law under the per-parameter reading: the draws that lower N_rr diverge.
  ScratchDir dir("campaign-diverge");
  const auto r = run_command(campaign("S1b",
                                      "--runs 16 --controllers asmc --uncertainty "
                                      "per_parameter",
                                      dir.path() / "c"),
                             dir.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto lines = lines_of(read_file(dir.path() / "c/runs.csv"));
  int diverged = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].find(",completed,") != std::string::npos) continue;
    ++diverged;
    EXPECT_NE(lines[i].find("plant diverged at t ="), std::string::npos) << lines[i];
  }
  EXPECT_GT(diverged, 0);
  const auto summary = nlohmann::json::parse(read_file(dir.path() / "c/summary.json"));
  const auto& g = summary.at("groups").at(0);
  EXPECT_EQ(g.at("runs").get<int>(), 16);
  EXPECT_EQ(g.at("completed").get<int>(), 16 - diverged);
  EXPECT_NE(r.out.find("per_parameter"), std::string::npos) << "the printed table";
}

// --- the damping margin on hand-built draws (damping_margin.h) ---

using Model = remora::micro_auv::Model;

// Every scaled parameter (not the thruster directions) times `factor`.
Model::Params all_scaled(double factor) {
  Model::Params p;
  p.for_each([&](std::string_view name, double& value) {
    const bool direction = name.size() > 4 && name.substr(name.size() - 4, 3) == "_d_";
    if (!direction) value *= factor;
  });
  return p;
}

TEST(DampingMargin, HandBuiltDrawsHaveTheSignTheDerivationGives) {
  const Model::Params nominal;
  // All +15 %: the forces' allocation is unchanged (G = 1) and the damping 15 % larger: +0.15;
  // the moments' arms and their damping both scale: 0. Nothing feeds energy in.
  const auto up = remora::damping_margin<Model>(nominal, all_scaled(1.15));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(up.margin(i), 0.15, 1e-12) << i;
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(up.margin(i), 0.0, 1e-12) << i;
  EXPECT_FALSE(up.min < -1e-12);
  // All -15 %: the forces' damping is 15 % short of what is cancelled: -0.15 (surge first).
  const auto down = remora::damping_margin<Model>(nominal, all_scaled(0.85));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(down.margin(i), -0.15, 1e-12) << i;
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(down.margin(i), 0.0, 1e-12) << i;
  EXPECT_TRUE(down.predicts_divergence());
  // N_rr alone -15 % (the files' seed draws this): yaw is the worst axis, -0.15.
  Model::Params low_yaw = nominal;
  low_yaw.N_rr *= 0.85;
  const auto yaw = remora::damping_margin<Model>(nominal, low_yaw);
  EXPECT_NEAR(yaw.margin(5), -0.15, 1e-12);
  EXPECT_EQ(yaw.worst_axis, 5);
  EXPECT_TRUE(yaw.predicts_divergence());
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(yaw.margin(i), 0.0, 1e-12) << i;
  // The remedy: cancelling (1 - r)/(1 + r) of the nominal damping keeps that draw dissipative.
  const Model::Params cancelled =
      remora::with_damping_scaled(nominal, remora::guaranteed_damping_fraction(0.15));
  EXPECT_GT(remora::damping_margin<Model>(cancelled, low_yaw).min, 0.0);
  EXPECT_GT(remora::damping_margin<Model>(cancelled, all_scaled(0.85)).min, 0.0);
}

}  // namespace
