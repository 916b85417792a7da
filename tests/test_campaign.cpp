// `remora campaign` and `remora campaign-merge`, through the command line: the same rows whatever
// --jobs, shards merged equal the unsharded campaign, a campaign killed with SIGKILL leaves whole
// rows and --resume completes it to the same bytes, divergent runs are rows with their cause,
// mismatched folders are refused; the summary statistics are checked against an independent
// Python computation (tests/campaign_check.py, run by ctest). And the damping margin of hand-built
// draws (damping_margin.h) has the sign its derivation gives.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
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
  return std::string("'") + REMORA_EXE + "' campaign '" + kScenarios + scenario + ".yaml' " +
         args + reading + " --quiet --out '" + out.string() + "'";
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
  const auto one = run_command(campaign("S1b", "--runs 8 --jobs 1", dir.path() / "one"), dir.path());
  ASSERT_EQ(one.status, 0) << one.err;
  const auto two = run_command(campaign("S1b", "--runs 8 --jobs 2", dir.path() / "two"), dir.path());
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
  const auto merged = run_command(std::string("'") + REMORA_EXE + "' campaign-merge '" +
                                      (dir.path() / "shard2").string() + "' '" +
                                      (dir.path() / "shard1").string() + "' --out '" +
                                      (dir.path() / "merged").string() + "'",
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
  for (const char* bad : {"--runs 0", "--runs 100000001", "--seed -1", "--seed 1e3",
                          "--seed 99999999999999999999", "--seed ''", "--jobs 0",
                          "--jobs 1099511627776", "--controllers xyz", "--uncertainty sometimes"}) {
    const auto r = run_command(campaign("S1b", std::string("--controllers asmc ") + bad, out),
                               dir.path());
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << bad;
    EXPECT_FALSE(fs::exists(out / "runs.csv")) << bad;
  }
  const auto wrong_controller = run_command(
      std::string("'") + REMORA_EXE + "' run S1a --controller xyz --quiet --out '" + out.string() +
          "'",
      dir.path());
  EXPECT_EQ(wrong_controller.status, 2) << wrong_controller.err;
  EXPECT_NE(wrong_controller.err.find("--controller"), std::string::npos) << wrong_controller.err;
  // The largest seed is a seed.
  const auto largest = run_command(
      campaign("S1b", "--runs 1 --controllers asmc --seed 18446744073709551615", out), dir.path());
  EXPECT_EQ(largest.status, 0) << largest.err;
  EXPECT_NE(read_file(out / "campaign.json").find("18446744073709551615"), std::string::npos);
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
  const auto mixed = run_command(merge + "'" + (dir.path() / "a").string() + "' '" +
                                     (dir.path() / "b").string() + "' --out '" +
                                     (dir.path() / "m").string() + "'",
                                 dir.path());
  EXPECT_EQ(mixed.status, 2);
  EXPECT_NE(mixed.err.find("another campaign"), std::string::npos) << mixed.err;
  EXPECT_NE(mixed.err.find((dir.path() / "b").string()), std::string::npos) << mixed.err;
  EXPECT_FALSE(fs::exists(dir.path() / "m/runs.csv"));
  const auto missing = run_command(merge + "'" + (dir.path() / "a").string() + "' --out '" +
                                       (dir.path() / "m").string() + "'",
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
    execl(REMORA_EXE, REMORA_EXE, "campaign", scenario.c_str(), "--runs", runs.c_str(), "--controllers",
          "asmc,smc", "--seed", "5", "--jobs", "2", "--uncertainty", "per_parameter", "--quiet",
          "--out", out.c_str(), static_cast<char*>(nullptr));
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
  for (const std::string& line : lines)
    EXPECT_EQ(field_count(line), field_count(lines[0])) << line;
  // Resume: only what is missing runs, and the result equals an uninterrupted campaign.
  const auto resumed = run_command(campaign("S3", args + " --resume", killed), dir.path());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(lines.size() - 1) + " kept"), std::string::npos)
      << resumed.out;
  ASSERT_EQ(run_command(campaign("S3", args, dir.path() / "whole"), dir.path()).status, 0);
  EXPECT_EQ(read_file(killed / "runs.csv"), read_file(dir.path() / "whole/runs.csv"));
  EXPECT_EQ(read_file(killed / "summary.json"), read_file(dir.path() / "whole/summary.json"));
  // Resuming with another seed is refused.
  const auto other = run_command(campaign("S3", "--runs " + runs + " --controllers asmc,smc --seed 6 --resume",
                                          killed),
                                 dir.path());
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("another campaign"), std::string::npos) << other.err;
}

TEST(Campaign, DivergentRunsAreRowsWithTheirCause) {
  // The paper's law under the per-parameter reading: the draws that lower N_rr diverge.
  ScratchDir dir("campaign-diverge");
  const auto r = run_command(campaign("S1b", "--runs 16 --controllers asmc --uncertainty "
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
