// The paper's scenarios in closed loop (spec §6), through the same runner as `remora run`:
// what holds is asserted; what the paper claims and we do not reproduce is asserted the way it
// is measured (the README reports both).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "remora/app/paper.h"
#include "remora/app/runner.h"
#include "remora/app/scenario.h"

namespace {

const std::string kScenarios = std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios/";

remora::Scenario scenario(const std::string& name, std::uint64_t seed,
                          remora::ControllerKind kind = remora::ControllerKind::asmc) {
  remora::Scenario s = remora::read_scenario_file(kScenarios + name + ".yaml");
  s.controller = kind;
  s.set_seed(seed);
  return s;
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
  // The surge and sway gains settle above the floor: they carry the current (spec §6).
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
  // The default route is 32.1 m long; at 0.5 m/s it takes about 62 s, longer than the 60 s of
  // S3, so the vehicle is on the last segment, not past it, when the run ends.
  EXPECT_LT(r.distance_to_last_waypoint, 3.0);
}

TEST(ClosedLoop, DrawsThatLowerTheYawDampingDivergeForEveryController) {
  // The files' seed (2019) draws N_rr -15 %: the controller's computed torque then feeds more yaw
  // damping forward than the plant dissipates, a perturbation growing as r|r| that no term of
  // eq. (46) can bound with the seed's 0.0045 kg m^2 of yaw inertia (README, "Reproduction").
  for (auto kind : {remora::ControllerKind::asmc, remora::ControllerKind::smc,
                    remora::ControllerKind::pd}) {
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
  // Plant integration: 4 RK4 substeps per 1 ms control step against 1 (the loop is the same).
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

// Table 3 on the seed study of one `remora paper` run (seeds 1..16, all three controllers on S1b,
// S2, S3), which ctest runs once for every test that needs it (the fixture paper_run), from its
// DIR/seed_study.csv.
struct SeedStudyRow {
  std::string scenario;
  remora::ControllerKind controller;
  std::uint64_t seed;
  double N_rr_factor;
  bool completed;
  remora::IndicatorSummary indicators;
};

std::vector<SeedStudyRow> read_seed_study(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return {};
  EXPECT_EQ(line,
            "scenario,controller,seed,N_rr_factor,completed,end_time,final_position_error,"
            "tau_norm_integral,sigma_norm_integral,tau_norm_kurtosis_pearson");
  std::vector<SeedStudyRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    if (f.size() != 10) {
      ADD_FAILURE() << "not 10 fields: " << line;
      continue;
    }
    SeedStudyRow r{f[0], remora::controller_kind_from_string(f[1]), std::stoull(f[2]),
                   std::stod(f[3]), f[4] == "1", {}};
    r.indicators.tau_norm_integral = std::stod(f[7]);
    r.indicators.sigma_norm_integral = std::stod(f[8]);
    r.indicators.tau_norm_kurtosis_pearson = std::stod(f[9]);
    rows.push_back(r);
  }
  return rows;
}

class Table3 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { rows_ = read_seed_study(REMORA_PAPER_RUN "/seed_study.csv"); }
  void SetUp() override {
    ASSERT_FALSE(rows_.empty()) << "no seed study in " REMORA_PAPER_RUN
                                   "/seed_study.csv: the ctest fixture paper_run writes it";
  }
  static std::vector<SeedStudyRow> rows_;
};
std::vector<SeedStudyRow> Table3::rows_;

TEST_F(Table3, AsmcHasTheSmallestSigmaIntegralOnEveryPairedSeed) {
  int paired = 0;
  std::uint64_t last_seed = 0;
  for (const auto& r : rows_) last_seed = std::max(last_seed, r.seed);
  EXPECT_EQ(last_seed, 16u) << "remora paper's default seed study";
  for (std::uint64_t seed = 1; seed <= last_seed; ++seed) {
    std::array<const remora::IndicatorSummary*, 3> ind{};
    int completed = 0;
    for (const auto& r : rows_)
      if (r.scenario == "S3" && r.seed == seed && r.completed) {
        ind[static_cast<std::size_t>(r.controller)] = &r.indicators;
        ++completed;
      }
    if (completed < 3) continue;
    ++paired;
    const auto claims = remora::check_table3(ind);
    EXPECT_TRUE(claims.asmc_smallest_sigma_integral) << "seed " << seed;
  }
  EXPECT_GE(paired, 3) << "too few seeds where every controller completes S3";
}

TEST_F(Table3, EveryDivergenceOfS1bComesWithALoweredYawDamping) {
  int s1b = 0;
  for (const auto& r : rows_)
    if (r.scenario == "S1b") {
      ++s1b;
      EXPECT_EQ(r.completed, r.N_rr_factor > 1.0)
          << remora::to_string(r.controller) << " seed " << r.seed;
    }
  EXPECT_EQ(s1b, 3 * 16) << "three controllers, seeds 1..16";
}

}  // namespace
