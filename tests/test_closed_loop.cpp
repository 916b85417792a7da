// The paper's scenarios in closed loop (equations.md §6), through the same runner as `remora run`:
// what holds is asserted; what the paper claims and we do not reproduce is asserted the way it
// is measured (the README reports both).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "remora/app/paper.h"
#include "remora/app/runner.h"
#include "remora/app/scenario.h"

namespace {

const std::string kScenarios = std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios/";

// A scenario file at `seed` in the per_parameter reading of the ±15 % (each parameter its own
// sign, drawn from the seed), which the tests below are about; the files' own is uniform, s = +1.
remora::Scenario scenario(const std::string& name, std::uint64_t seed,
                          remora::ControllerKind kind = remora::ControllerKind::asmc) {
  remora::Scenario s = remora::read_scenario_file(kScenarios + name + ".yaml");
  s.controller = kind;
  s.uncertainty.mode = remora::UncertaintyParams::Mode::per_parameter;
  s.uncertainty.sign = 0;
  s.set_seed(seed);
  return s;
}

// The scenario files reproduce the paper by default: S1b, S2 and S3 read the ±15 % as one sign
// for every parameter, +15 % (docs/closed-loop.md, "Two readings of the ±15 %"). That the
// paper's law then completes them with every controller is asserted on `remora paper`'s runs
// below (Table3.EveryReadingRunsBesideTheFilesOne...).
TEST(ClosedLoop, TheScenarioFilesReadTheUncertaintyAsOneSignForAll) {
  for (const char* name : {"S1b", "S2", "S3"}) {
    const remora::Scenario file = remora::read_scenario_file(kScenarios + name + ".yaml");
    EXPECT_TRUE(file.uncertainty.enabled) << name;
    EXPECT_EQ(file.uncertainty.mode, remora::UncertaintyParams::Mode::uniform) << name;
    EXPECT_EQ(file.uncertainty.sign, 1) << name;
  }
}

double factor_of(const remora::RunResult& r, const std::string& name) {
  for (const auto& d : r.draw)
    if (d.name == name) return d.factor;
  return 0.0;
}

// Seed 1 draws N_rr +15 % (the plant damps yaw more than the controller's model expects).
constexpr std::uint64_t kGoodSeed = 1;

TEST(ClosedLoop, S1bHoldsTheSurgeAndTheGainsSettleAgainstTheCurrent) {
  const auto r = remora::run_scenario(scenario("S1b", kGoodSeed), {});
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_EQ(factor_of(r, "N_rr"), 1.15);
  // Velocity regulation: sigma bounded, surge held near 1 m/s in the body frame.
  EXPECT_LT(r.final_position_error, 0.05) << "e = q - x_d at 10 s";
  const double u = std::hypot(r.final_qdot(0), r.final_qdot(1));
  EXPECT_NEAR(u, 1.0, 0.05) << "ground speed at 10 s";
  // The surge and sway gains settle above the floor: they carry the current (equations.md §6).
  EXPECT_GT(r.final_K(0), 10 * 0.01);
  EXPECT_GT(r.final_K(1), 10 * 0.01);
}

TEST(ClosedLoop, S2ReturnsToItsPositionAfterTheCurrentSwitchesOn) {
  const auto r = remora::run_scenario(scenario("S2", kGoodSeed), {});
  ASSERT_TRUE(r.completed) << r.failure;
  std::cout << "[ measured ] S2 final position error " << r.final_position_error << " m\n";
  EXPECT_LT(r.final_position_error, 0.05) << "the paper reports about 1e-2 m per axis";
  EXPECT_LT(r.final_q.head<3>().norm(), 0.05);
}

TEST(ClosedLoop, S3FollowsTheRouteWithBoundedCrossTrackError) {
  const auto r = remora::run_scenario(scenario("S3", kGoodSeed), {});
  ASSERT_TRUE(r.completed) << r.failure;
  std::cout << "[ measured ] S3 max cross-track " << r.indicators.max_cross_track_error
            << " m, distance to last waypoint " << r.distance_to_last_waypoint << " m\n";
  EXPECT_LT(r.indicators.max_cross_track_error, 1.5);
  // The distance to the active segment's line reads about R = 1 m after each switch; the route
  // itself stays nearer.
  EXPECT_GT(r.indicators.max_active_line_distance, 0.9);
  EXPECT_LT(r.indicators.max_cross_track_error, r.indicators.max_active_line_distance);
  // The default route is 32.1 m long; at 0.5 m/s it takes about 62 s, longer than the 60 s of
  // S3, so the vehicle is on the last segment, not past it, when the run ends.
  EXPECT_LT(r.distance_to_last_waypoint, 3.0);
}

TEST(ClosedLoop, DrawsThatLowerTheYawDampingDivergeForEveryController) {
  // The files' seed (2019) draws N_rr -15 %: the controller's computed torque then feeds more yaw
  // damping forward than the plant dissipates, a perturbation growing as r|r| that no term of
  // eq. (46) can bound with the seed's 0.0045 kg m^2 of yaw inertia (README, "Reproduction").
  for (auto kind :
       {remora::ControllerKind::asmc, remora::ControllerKind::smc, remora::ControllerKind::pd}) {
    const auto r = remora::run_scenario(scenario("S1b", 2019, kind), {});
    EXPECT_EQ(factor_of(r, "N_rr"), 0.85);
    EXPECT_FALSE(r.completed) << remora::to_string(kind);
    EXPECT_LT(r.end_time, 1.0) << remora::to_string(kind);
    EXPECT_NE(r.failure.find("yaw rate"), std::string::npos) << r.failure;
  }
}

TEST(ClosedLoop, S3ConvergesInTheStepSize) {
  auto base = scenario("S3", kGoodSeed);
  const auto at_1ms = remora::run_scenario(base, {});
  // Plant integration: 4 substeps per 1 ms control step against 1 (the loop is the same).
  auto finer_plant = base;
  finer_plant.plant_substeps = 4;
  const auto plant4 = remora::run_scenario(finer_plant, {});
  // The whole loop at 0.5 ms: a different sampled-data controller, so a looser agreement.
  auto finer_loop = base;
  finer_loop.step = 0.5e-3;
  const auto loop2 = remora::run_scenario(finer_loop, {});
  ASSERT_TRUE(at_1ms.completed && plant4.completed && loop2.completed);
  constexpr double kPlantPosition = 5e-3;  // [m] after 60 s and ~30 m: RK4 error, measured 2e-3
  constexpr double kPlantEffort = 1e-3;    // relative, measured 3e-4
  constexpr double kLoopPosition = 0.1;    // [m], measured 0.045
  constexpr double kLoopEffort = 0.03;     // relative, measured 0.014
  EXPECT_LT((at_1ms.final_q.head<3>() - plant4.final_q.head<3>()).norm(), kPlantPosition);
  EXPECT_NEAR(plant4.indicators.tau_norm_integral / at_1ms.indicators.tau_norm_integral, 1.0,
              kPlantEffort);
  EXPECT_LT((at_1ms.final_q.head<3>() - loop2.final_q.head<3>()).norm(), kLoopPosition);
  EXPECT_NEAR(loop2.indicators.tau_norm_integral / at_1ms.indicators.tau_norm_integral, 1.0,
              kLoopEffort);
}

// One perturbed scenario with each controller for seeds 1..8 (another current and another
// ±15 % draw each), the scenario files' per_parameter reading.
struct SeedRun {
  remora::ControllerKind controller;
  std::uint64_t seed;
  remora::RunResult result;
};
std::vector<SeedRun> seed_runs(const std::string& name) {
  std::vector<SeedRun> runs;
  for (std::uint64_t seed = 1; seed <= 8; ++seed)
    for (remora::ControllerKind kind : remora::kControllerKinds)
      runs.push_back({kind, seed, remora::run_scenario(scenario(name, seed, kind), {})});
  return runs;
}

TEST(Table3, AsmcHasTheSmallestSigmaIntegralOnEveryPairedSeed) {
  const std::vector<SeedRun> runs = seed_runs("S3");
  int paired = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    std::array<const remora::IndicatorSummary*, 3> ind{};
    int completed = 0;
    for (const auto& r : runs)
      if (r.seed == seed && r.result.completed) {
        ind[static_cast<std::size_t>(r.controller)] = &r.result.indicators;
        ++completed;
      }
    if (completed < 3) continue;
    ++paired;
    const auto claims = remora::check_table3(ind);
    EXPECT_TRUE(claims.asmc_smallest_sigma_integral) << "seed " << seed;
  }
  EXPECT_GE(paired, 3) << "too few seeds where every controller completes S3";
}

TEST(Table3, EveryDivergenceOfS1bComesWithALoweredYawDamping) {
  for (const auto& r : seed_runs("S1b"))
    EXPECT_EQ(r.result.completed, factor_of(r.result, "N_rr") > 1.0)
        << remora::to_string(r.controller) << " seed " << r.seed << ": " << r.result.failure;
}

// `remora paper` runs each perturbed scenario at the files' seed in the files' reading (uniform,
// s = +1) and again in the other readings, per_parameter and uniform with s = -1: other plants,
// other numbers. Its uniform campaigns have their own count (--uniform-draws; its draws differ
// only by the current): by default kDefaultPaperUniformDraws, or --draws when that is fewer.
// One run_paper serves both (under the sanitizers it is among the suite's longest tests).
TEST(Table3, EveryReadingRunsBesideTheFilesOneAndTheUniformCampaignsHaveTheirOwnDraws) {
  const remora::PaperResults results = remora::run_paper(kScenarios, "", {}, 2, 1);
  EXPECT_EQ(results.runs.size(), 4u * 3u) << "S1a, S1b, S2, S3 x 3";
  EXPECT_EQ(results.other_runs.size(), 3u * 2u * 3u) << "S1b, S2, S3 x 2 other readings x 3";
  const std::vector<remora::Reading> readings = results.readings();
  ASSERT_EQ(readings.size(), 3u);
  EXPECT_TRUE(remora::same_reading(readings[0], {remora::UncertaintyParams::Mode::uniform, 1}))
      << "the files' reading first";
  for (const char* name : {"S1b", "S2", "S3"})
    for (remora::ControllerKind kind : remora::kControllerKinds) {
      const remora::PaperRun& own = results.get(name, kind);
      EXPECT_EQ(&own, &results.get(name, kind, readings[0]));
      // The scenario file as shipped: the paper's law completes it, as the paper's figures do.
      ASSERT_TRUE(own.result.completed) << name << " " << own.result.failure;
      EXPECT_EQ(own.result.end_time, own.scenario.duration) << name;
      std::array<double, 3> sigma{};
      for (std::size_t i = 0; i < 3; ++i) {
        const remora::PaperRun& run = results.get(name, kind, readings[i]);
        EXPECT_TRUE(remora::same_reading(remora::reading_of(run), readings[i])) << name;
        int low = 0, high = 0;
        for (const auto& d : run.result.draw) {
          low += d.factor == 0.85;
          high += d.factor == 1.15;
        }
        if (readings[i].mode == remora::UncertaintyParams::Mode::per_parameter) {
          EXPECT_GT(low, 0) << name << ": per_parameter draws both signs";
          EXPECT_GT(high, 0) << name;
          continue;  // it diverges at the files' seed (ClosedLoop tests)
        }
        EXPECT_EQ(run.result.uniform_sign, readings[i].sign) << name;
        EXPECT_EQ(readings[i].sign > 0 ? low : high, 0) << name << ": one sign for all";
        ASSERT_TRUE(run.result.completed) << name << " " << run.result.failure;
        sigma[i] = run.result.indicators.sigma_norm_integral;
      }
      EXPECT_NE(sigma[0], sigma[2]) << name << ": s = +1 and s = -1 are other plants";
    }
  // S1a has no draw: its one run stands for every reading.
  EXPECT_EQ(&results.get("S1a", remora::ControllerKind::asmc, remora::kPaperReadings[0]),
            &results.get("S1a", remora::ControllerKind::asmc));

  EXPECT_EQ(results.draws, 2);
  EXPECT_EQ(results.uniform_draws, 1);
  ASSERT_EQ(results.campaigns.size(), 6u) << "S1b, S2, S3 x per_parameter, uniform";
  for (const remora::PaperCampaign& c : results.campaigns) {
    const bool uniform = c.mode == remora::UncertaintyParams::Mode::uniform;
    const long rows =
        static_cast<long>(std::count(c.result.runs_csv.begin(), c.result.runs_csv.end(), '\n') - 1);
    EXPECT_EQ(rows, uniform ? 1 * 2 * 3 : 2 * 3) << c.scenario << ": draws x signs x 3";
  }
  const std::string report = remora::paper_report(results);
  EXPECT_NE(report.find("## Campaign: 2 draws per scenario in the per_parameter reading, 1 in "
                        "the uniform one"),
            std::string::npos);
  EXPECT_EQ(report.rfind("## The paper's claims, checked", 0), 0u) << "the summary first";
  // Unless told (-1), the uniform campaigns take the default, or --draws when that is fewer.
  EXPECT_EQ(remora::paper_uniform_draws(256, -1), remora::kDefaultPaperUniformDraws);
  EXPECT_EQ(remora::paper_uniform_draws(3, -1), 3);
  EXPECT_EQ(remora::paper_uniform_draws(3, 100), 100);
  EXPECT_EQ(remora::paper_uniform_draws(0, -1), 0);
  EXPECT_THROW(remora::paper_uniform_draws(1, -2), std::invalid_argument);
  EXPECT_THROW(remora::run_paper(kScenarios, "", {}, -1), std::invalid_argument);
  EXPECT_THROW(remora::run_paper(kScenarios, "", {}, 1, -2), std::invalid_argument);
}

}  // namespace
