// Closed loops in SIMD lanes (closed_loop_lanes.h) against the same runs one at a time: a lane
// engine's substep against the plant's own, bit for bit; run_in_lanes' results (every field of
// the run's JSON summary, the final state's bits) against run_closed_loop's, with lanes that
// end early and are refilled, and a scenario that cannot step in parts, for both built-in
// vehicles; a campaign's files with `simd` on and off, on one and two threads. Skipped where the
// processor has no lanes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bluerov2_heavy/model.hpp"
#include "micro_auv/model.hpp"
#include "random_pose.h"
#include "remora/app/campaign.h"
#include "remora/app/closed_loop_lanes.h"

namespace {

namespace fs = std::filesystem;
using Micro = remora::micro_auv::Model;
using remora::Vector6;

const std::string kScenarios = std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios/";

bool same_bits(double a, double b) {
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof a);
  std::memcpy(&y, &b, sizeof b);
  return x == y;
}

void expect_same_bits(const Vector6& got, const Vector6& want, const std::string& what) {
  for (int k = 0; k < 6; ++k)
    EXPECT_TRUE(same_bits(got(k), want(k)))
        << what << "(" << k << "): " << got(k) << " against " << want(k);
}

class Lanes : public ::testing::Test {
 protected:
  void SetUp() override {
    engine_ = remora::make_lane_substeps<Micro>();
    if (!engine_) GTEST_SKIP() << "no SIMD lanes on this processor or build";
  }
  std::unique_ptr<remora::LaneSubsteps<Micro>> engine_;
};

// Four plants of four draws at random states, stiff and mild, each stepped by Plant::step and by
// its parts with the substeps on the engine's lanes.
TEST_F(Lanes, TheEnginesSubstepIsThePlantsBitForBit) {
  const std::size_t n = engine_->lanes();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> velocity(-1.5, 1.5), thrust(-10.0, 10.0);
  int with_substeps = 0;  // trials in which a lane took more than one substep
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<remora::Plant<Micro>> scalar, parts;
    std::vector<Micro::ThrustVector> tau(n);
    std::vector<Eigen::Vector3d> v_c(n);
    for (std::size_t i = 0; i < n; ++i) {
      remora::UncertaintyParams u;
      u.enabled = true;
      u.relative = 0.15;
      u.mode = remora::UncertaintyParams::Mode::per_parameter;
      u.seed = static_cast<std::uint64_t>(100 * trial) + i;
      const Micro::Params p = remora::perturb_parameters(Micro::Params{}, u).params;
      remora::PlantState x;
      x.q = remora::test::random_pose(rng);
      x.q(4) *= 0.5;  // away from the Euler singularity
      // Trial by trial faster, up to yaw rates that need several substeps.
      for (int k = 0; k < 6; ++k) x.qdot(k) = velocity(rng) * (1.0 + trial / 3.0);
      for (int k = 0; k < Micro::num_thrusters; ++k) tau[i](k) = thrust(rng);
      for (int k = 0; k < 3; ++k) v_c[i](k) = 0.3 * velocity(rng);
      scalar.emplace_back(p, remora::PlantSettings{}, x);
      parts.emplace_back(p, remora::PlantSettings{}, x);
      engine_->set_params(i, p);
    }
    std::vector<int> substeps(n);
    int most = 0;
    for (std::size_t i = 0; i < n; ++i) {
      substeps[i] = parts[i].begin_step(v_c[i]);
      most = std::max(most, substeps[i]);
    }
    std::vector<remora::LaneSubstepInput<Micro::num_thrusters>> in(n);
    std::vector<remora::LaneSubstepOutput> out(n);
    for (int j = 0; j < most; ++j) {
      for (std::size_t i = 0; i < n; ++i) {
        if (j >= substeps[i]) continue;
        const auto s = parts[i].substep_start_of(j, v_c[i]);
        remora::lane_substep_input<Micro::num_thrusters>(
            parts[i].substep_length(), s.rates, s.frame, s.nu_r, parts[i].state().q,
            parts[i].state().qdot, v_c[i], tau[i], in[i]);
      }
      engine_->run(in.data(), out.data());
      for (std::size_t i = 0; i < n; ++i)
        if (j < substeps[i]) parts[i].end_substep(remora::substep_end_of(out[i]));
    }
    for (std::size_t i = 0; i < n; ++i) {
      SCOPED_TRACE("trial " + std::to_string(trial) + ", lane " + std::to_string(i) + ", " +
                   std::to_string(substeps[i]) + " substeps");
      bool scalar_diverged = false, parts_diverged = false;
      try {
        (void)scalar[i].step(tau[i], v_c[i]);
      } catch (const remora::PlantDiverged&) {
        scalar_diverged = true;
      }
      try {
        (void)parts[i].end_step(tau[i], v_c[i]);
      } catch (const remora::PlantDiverged&) {
        parts_diverged = true;
      }
      EXPECT_EQ(parts_diverged, scalar_diverged);  // the plant keeps the state it reached
      EXPECT_EQ(parts[i].last_substeps(), scalar[i].last_substeps());
      expect_same_bits(parts[i].state().q, scalar[i].state().q, "q");
      expect_same_bits(parts[i].state().qdot, scalar[i].state().qdot, "qdot");
    }
    if (most > 1) ++with_substeps;
  }
  EXPECT_GT(with_substeps, 5) << "too few steps of several substeps";
}

// `base` at seeds 1 to `seeds`, each with every controller.
std::vector<remora::Scenario> seeds_by_controllers(const remora::Scenario& base,
                                                   std::uint64_t seeds) {
  std::vector<remora::Scenario> scenarios;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed)
    for (const remora::ControllerKind controller : remora::kControllerKinds) {
      remora::Scenario s = base;
      s.controller = controller;
      s.set_seed(seed);
      scenarios.push_back(s);
    }
  return scenarios;
}

// S3 shortened to 12 s, 6 seeds × 3 controllers: runs that end at different steps (too stiff
// after 0.1–0.2 s, completed at 12 s), so that lanes retire and refill; one run on the classical
// RK4, which cannot step in parts and runs on its own.
std::vector<remora::Scenario> mixed_scenarios() {
  remora::Scenario s3 = remora::read_scenario_file(kScenarios + "S3.yaml");
  s3.duration = 12.0;
  s3.uncertainty.enabled = true;
  s3.uncertainty.mode = remora::UncertaintyParams::Mode::per_parameter;
  std::vector<remora::Scenario> scenarios = seeds_by_controllers(s3, 6);
  scenarios[5].plant_integrator = remora::Integrator::rk4;
  return scenarios;
}

// Runs `scenarios` through run_in_lanes on `engine` and checks each against run_closed_loop;
// returns how many ended each way.
template <class Model>
std::map<remora::RunOutcome, int> expect_lanes_match_runs_one_at_a_time(
    remora::LaneSubsteps<Model>& engine, const std::vector<remora::Scenario>& scenarios) {
  const remora::RunOptions options;
  std::map<long, remora::RunResult> got;
  std::size_t next = 0;
  remora::run_in_lanes<Model>(
      engine,
      [&]() -> std::optional<remora::LaneTask> {
        if (next == scenarios.size()) return std::nullopt;
        const long tag = static_cast<long>(next);
        return remora::LaneTask{tag, scenarios[next++]};
      },
      [&](const remora::LaneTask& t, remora::RunResult&& r) { got.emplace(t.tag, std::move(r)); },
      [&](const remora::LaneTask& t, const std::exception& e) {
        ADD_FAILURE() << "run " << t.tag << " threw: " << e.what();
      },
      options);
  EXPECT_EQ(got.size(), scenarios.size());
  std::map<remora::RunOutcome, int> outcomes;
  for (std::size_t i = 0; i < scenarios.size() && i < got.size(); ++i) {
    SCOPED_TRACE("scenario " + std::to_string(i));
    const remora::RunResult want = remora::run_closed_loop<Model>(
        scenarios[i], typename Model::Params{}, remora::thruster_names_of<Model>(), options, {});
    const remora::RunResult& r = got.at(static_cast<long>(i));
    EXPECT_EQ(remora::summary_json(r, scenarios[i]), remora::summary_json(want, scenarios[i]));
    expect_same_bits(r.final_q, want.final_q, "final_q");
    expect_same_bits(r.final_qdot, want.final_qdot, "final_qdot");
    EXPECT_EQ(r.rk4_substeps, want.rk4_substeps);
    ++outcomes[r.outcome];
  }
  return outcomes;
}

TEST_F(Lanes, EveryRunIsRunClosedLoopsBitForBit) {
  const auto outcomes = expect_lanes_match_runs_one_at_a_time<Micro>(*engine_, mixed_scenarios());
  EXPECT_GE(outcomes.size(), 2u) << "every run ended the same way: no lane was refilled early";
}

// The other built-in vehicle's engine: its S3, shortened to 6 s, two seeds × three controllers.
TEST_F(Lanes, TheBlueRov2sRunsAreTheirsBitForBitToo) {
  using BlueRov2 = remora::bluerov2_heavy::Model;
  const auto engine = remora::make_lane_substeps<BlueRov2>();
  ASSERT_NE(engine, nullptr);
  remora::Scenario file = remora::read_scenario_file(kScenarios + "bluerov2_S3.yaml");
  file.duration = 6.0;
  const std::vector<remora::Scenario> scenarios = seeds_by_controllers(file, 2);
  EXPECT_FALSE(expect_lanes_match_runs_one_at_a_time<BlueRov2>(*engine, scenarios).empty());
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST_F(Lanes, ACampaignsFilesAreTheSameWithAndWithoutLanes) {
  const fs::path root = fs::temp_directory_path() / ("remora_lanes_" + std::to_string(::getpid()));
  fs::remove_all(root);
  std::map<std::string, std::string> runs_csv, summary;
  for (const bool simd : {false, true})
    for (const int jobs : {1, 2}) {
      remora::CampaignOptions o;
      o.scenario_file = kScenarios + "S3.yaml";
      o.runs = REMORA_SANITIZER_BUILD ? 3 : 6;
      o.mode = remora::UncertaintyParams::Mode::per_parameter;
      o.jobs = jobs;
      o.simd = simd;
      const std::string name = std::string(simd ? "on" : "off") + std::to_string(jobs);
      o.out_dir = (root / name).string();
      const remora::CampaignReport r = remora::run_campaign(o);
      ASSERT_EQ(r.ran, r.tasks);
      runs_csv[name] = read_file(r.runs_csv);
      summary[name] = read_file(r.summary_json);
    }
  fs::remove_all(root);
  for (const char* name : {"off2", "on1", "on2"}) {
    EXPECT_EQ(runs_csv.at(name), runs_csv.at("off1")) << name;
    EXPECT_EQ(summary.at(name), summary.at("off1")) << name;
  }
}

}  // namespace
