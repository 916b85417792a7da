// Thrusters as they are, and thruster failure:
// - the actuator model (remora/control/thrusters.h): limits never exceeded, forward and reverse apart;
//   the dead zone; the first-order lag against the exact exponential; failed at zero; no heap
//   allocation in update();
// - the ASMC anti-windup (controller.h): K does not grow while saturated, may still decrease;
// - reconfiguration (SlidingModeController::set_failed_thrusters): the seed vehicle (exactly
//   actuated) names its lost DOFs, the over-actuated test vehicle keeps rank 6;
// - the closed loop (runner.h): generous limits give the ideal run bit for bit (S1a); tight limits
//   report the allocation error and, with the anti-windup, no gain winds up (S1b, seed 1);
//   S3_limited.yaml (realistic limits) completes and loses the route as the README says; a
//   failure is reported as lost DOFs (seed vehicle) or held through (over-actuated vehicles, S2);
// - the scenario's `thrusters:` section and the vehicle file's limits reaching a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <bitset>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <ostream>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/run_command.h"
#include "remora/control/controller.h"
#include "micro_auv/model.hpp"
#include "remora/app/closed_loop.h"
#include "remora/app/runner.h"
#include "remora/app/scenario.h"
#include "remora/control/thrusters.h"
#include "tilted_auv/model.hpp"
#include "bluerov2_heavy/model.hpp"

// Counts heap allocations, to prove ThrusterBank::update() and the controller's step with the
#include "allocation_counter.h"  // replaces operator new: one per test program

namespace remora {
namespace {

namespace fs = std::filesystem;
using Micro = micro_auv::Model;
using Tilted = tilted_auv::Model;

const std::string kScenarios = std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios/";
constexpr double kStep = 1e-3;  // equations.md §6: 1 kHz

/// A shipped scenario at another seed (both derived streams follow, as `remora run --seed`).
// A scenario file at `seed` in the per_parameter reading (each parameter its own sign, from the
// seed), whose draws the tests below describe; the files' own reading is uniform, s = +1.
Scenario scenario(const std::string& name, std::uint64_t seed) {
  Scenario s = read_scenario_file(kScenarios + name + ".yaml");
  s.uncertainty.mode = UncertaintyParams::Mode::per_parameter;
  s.uncertainty.sign = 0;
  s.set_seed(seed);
  return s;
}

ThrusterLimits limits(double max_forward, double max_reverse, double dead_zone = 0.0,
                      double time_constant = 0.0) {
  ThrusterLimits l;
  l.max_forward = max_forward;
  l.max_reverse = max_reverse;
  l.dead_zone = dead_zone;
  l.time_constant = time_constant;
  return l;
}

ThrusterLimitsOverride override_all(double max_forward, double max_reverse, double dead_zone,
                                    double time_constant) {
  ThrusterLimitsOverride o;
  o.max_forward = max_forward;
  o.max_reverse = max_reverse;
  o.dead_zone = dead_zone;
  o.time_constant = time_constant;
  return o;
}

/// The generated model's thruster names as strings.
template <std::size_t N>
std::vector<std::string> names_of(const std::array<std::string_view, N>& names) {
  return std::vector<std::string>(names.begin(), names.end());
}

// ------------------------------------------------------------------------------------------
// The actuator model.

TEST(ThrusterBank, AppliedThrustNeverExceedsALimitForwardOrReverse) {
  // Forward and reverse differ; with and without the lag; random commands far beyond both.
  for (const double T : {0.0, 0.05}) {
    ThrusterBank<3> bank({limits(5.0, 4.0, 0.2, T), limits(2.0, 7.0, 0.0, T),
                          limits(ThrusterLimits::kUnlimited, 1.0, 0.0, T)});
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> command(-50.0, 50.0);
    for (int k = 0; k < 20000; ++k) {
      const Eigen::Vector3d cmd(command(rng), command(rng), command(rng));
      const Eigen::Vector3d& applied = bank.update(cmd, kStep);
      ASSERT_LE(applied(0), 5.0) << k;
      ASSERT_GE(applied(0), -4.0) << k;
      ASSERT_LE(applied(1), 2.0) << k;
      ASSERT_GE(applied(1), -7.0) << k;
      ASSERT_GE(applied(2), -1.0) << k;
      // Saturated exactly when some command is beyond its thruster's range.
      const bool clipped =
          cmd(0) > 5.0 || cmd(0) < -4.0 || cmd(1) > 2.0 || cmd(1) < -7.0 || cmd(2) < -1.0;
      ASSERT_EQ(bank.saturated(), clipped) << k;
    }
    // Both limits are reached (so the bounds above are not vacuous): a sustained command far
    // beyond each, for 1 s = 20 T, brings the thrust to the limit (exactly when T = 0).
    const double reach = T == 0.0 ? 0.0 : 1e-6;
    for (const double sign : {1.0, -1.0}) {
      Eigen::Vector3d applied;
      for (int k = 0; k < 1000; ++k)
        applied = bank.update(Eigen::Vector3d::Constant(50.0 * sign), kStep);
      if (sign > 0) {
        EXPECT_NEAR(applied(0), 5.0, reach);
        EXPECT_NEAR(applied(1), 2.0, reach);
        EXPECT_NEAR(applied(2), 50.0, reach) << "no forward limit on thruster 2";
      } else {
        EXPECT_NEAR(applied(0), -4.0, reach);
        EXPECT_NEAR(applied(1), -7.0, reach);
        EXPECT_NEAR(applied(2), -1.0, reach);
      }
    }
  }
}

TEST(ThrusterBank, DeadZoneZeroesSmallCommands) {
  ThrusterBank<1> bank({limits(5.0, 4.0, 0.3)});
  for (const double c : {0.0, 0.1, -0.1, 0.2999, -0.2999}) {
    EXPECT_EQ(bank.update(Eigen::Matrix<double, 1, 1>(c), kStep)(0), 0.0) << c;
    EXPECT_FALSE(bank.saturated());
  }
  // At and beyond the dead zone the command passes unchanged (no offset), up to the limits.
  for (const double c : {0.3, -0.3, 1.7, -3.9})
    EXPECT_EQ(bank.update(Eigen::Matrix<double, 1, 1>(c), kStep)(0), c) << c;
  EXPECT_EQ(bank.update(Eigen::Matrix<double, 1, 1>(6.0), kStep)(0), 5.0);
  EXPECT_TRUE(bank.saturated());
}

TEST(ThrusterBank, FirstOrderLagMatchesTheExactExponential) {
  // A constant target c from rest: tau(t) = c (1 - exp(-t/T)) at every step t = k h, for steps
  // h that are not divisors of T as well. Discretisation exact: only round-off remains.
  for (const double h : {1e-3, 2.5e-3, 0.013}) {
    constexpr double T = 0.05, c = 3.0;
    ThrusterBank<1> bank({limits(5.0, 4.0, 0.0, T)});
    double worst = 0.0;
    for (int k = 1; k <= 400; ++k) {
      const double tau = bank.update(Eigen::Matrix<double, 1, 1>(c), h)(0);
      worst = std::max(worst, std::abs(tau - c * (1.0 - std::exp(-k * h / T))));
    }
    EXPECT_LT(worst, 1e-14) << "h = " << h;
  }
  // A target that jumps: the response restarts from where it is, towards the new target.
  ThrusterBank<1> bank({limits(5.0, 4.0, 0.0, 0.05)});
  double tau = 0.0;
  for (int k = 0; k < 100; ++k) tau = bank.update(Eigen::Matrix<double, 1, 1>(2.0), kStep)(0);
  const double from = tau;
  for (int k = 1; k <= 100; ++k) {
    tau = bank.update(Eigen::Matrix<double, 1, 1>(-1.0), kStep)(0);
    ASSERT_NEAR(tau, -1.0 + (from + 1.0) * std::exp(-k * kStep / 0.05), 1e-14) << k;
  }
  // T = 0: the (clipped) command itself, bit for bit.
  ThrusterBank<1> instant({limits(5.0, 4.0)});
  for (const double c : {0.1, 1.0 / 3.0, -2.718281828, 4.999999999})
    EXPECT_EQ(instant.update(Eigen::Matrix<double, 1, 1>(c), kStep)(0), c);
}

TEST(ThrusterBank, IdealBankReturnsTheCommandAndAFailedThrusterGivesZero) {
  ThrusterBank<6> bank;
  EXPECT_TRUE(bank.ideal());
  Eigen::Matrix<double, 6, 1> cmd;
  cmd << 1e9, -1e9, 1e-300, -0.0, 3.3, -7.7;
  EXPECT_EQ(bank.update(cmd, kStep), cmd);
  EXPECT_FALSE(bank.saturated());
  bank.set_failed(2);
  bank.set_failed(4);
  const Eigen::Matrix<double, 6, 1> applied = bank.update(cmd, kStep);
  EXPECT_EQ(applied(2), 0.0);
  EXPECT_EQ(applied(4), 0.0);
  EXPECT_EQ(applied(0), cmd(0));
  EXPECT_EQ(bank.failed().count(), 2u);
  EXPECT_THROW(bank.set_failed(6), std::out_of_range);
  // A failed thruster's saturation does not count (its command is not realised anyway).
  ThrusterBank<2> clipped({limits(1.0, 1.0), limits(1.0, 1.0)});
  clipped.set_failed(1);
  (void)clipped.update(Eigen::Vector2d(0.5, 10.0), kStep);
  EXPECT_FALSE(clipped.saturated());
}

TEST(ThrusterBank, InvalidLimitsAreRefusedNamingTheField) {
  const auto message = [](const ThrusterLimits& l) {
    try {
      validate(l, "thruster 's1'");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message(limits(0.0, 4.0)).find("thruster 's1': max_forward must be > 0"),
            std::string::npos);
  EXPECT_NE(message(limits(5.0, -1.0)).find("max_reverse must be > 0"), std::string::npos);
  EXPECT_NE(message(limits(5.0, std::nan(""))).find("max_reverse"), std::string::npos);
  EXPECT_NE(message(limits(5.0, 4.0, -0.1)).find("dead_zone must be finite and >= 0"),
            std::string::npos);
  EXPECT_NE(message(limits(5.0, 4.0, 4.0)).find("dead_zone must be below"), std::string::npos);
  EXPECT_NE(message(limits(5.0, 4.0, 0.0, -1.0)).find("time_constant"), std::string::npos);
  EXPECT_EQ(message(limits(5.0, 4.0, 0.1, 0.05)), "no exception");
  EXPECT_THROW(ThrusterBank<1>({limits(5.0, 4.0, 0.0, std::nan(""))}), std::invalid_argument);
}

// ------------------------------------------------------------------------------------------
// Anti-windup (controller.h): Kdot_i = min(Kdot_i, 0) while saturated.

TEST(AntiWindup, SaturatedAdaptationDoesNotGrowButMayDecrease) {
  const SlidingModeGains g = SlidingModeGains::asmc();
  Vector6 K;
  K << 3.0, 3.0, g.K_min, g.K_min, 5.0, 0.5;
  Vector6 sigma;
  sigma << 1.0, 1e-4, 1.0, 1e-4, -2.0, -1e-3;  // above, below, above, below, above, below mu
  const Vector6 free = adaptation_step(K, sigma, g, kStep, false);
  const Vector6 held = adaptation_step(K, sigma, g, kStep, true);
  EXPECT_EQ(free, adaptation_step(K, sigma, g, kStep)) << "the default is not saturated";
  EXPECT_DOUBLE_EQ(free(0), 3.0 + kStep * g.k_alpha);  // grows when free
  EXPECT_EQ(held(0), 3.0);                             // ... not when saturated
  EXPECT_EQ(held(1), free(1));                         // decreases either way
  EXPECT_LT(held(1), 3.0);
  EXPECT_GT(free(2), g.K_min);  // the floor branch Kdot = K_min pushes up when free
  EXPECT_EQ(held(2), g.K_min);  // ... and is held when saturated
  EXPECT_EQ(held(3), g.K_min);
  EXPECT_EQ(held(4), 5.0);
  EXPECT_EQ(held(5), free(5));
  EXPECT_LT(held(5), 0.5);
}

TEST(AntiWindup, TheControllerUsesTheFlagForItsNextAdaptation) {
  const Micro::Params p;
  SlidingModeController<Micro> c(p, SlidingModeGains::asmc(), Vector6::Zero());
  Vector6 V_d = Vector6::Zero();
  V_d(0) = 1.0;  // sigma_1 = -1: K_11 grows when free
  (void)c.update(Vector6::Zero(), Vector6::Zero(), V_d, kStep, true);
  EXPECT_EQ(c.K()(0), c.gains().K_min);
  EXPECT_TRUE(c.actuators_saturated());
  (void)c.update(Vector6::Zero(), Vector6::Zero(), V_d, kStep);  // the flag stays as set
  EXPECT_EQ(c.K()(0), c.gains().K_min);
  c.set_actuators_saturated(false);
  (void)c.update(Vector6::Zero(), Vector6::Zero(), V_d, kStep);
  EXPECT_GT(c.K()(0), c.gains().K_min);
  c.reset(Vector6::Zero());
  EXPECT_FALSE(c.actuators_saturated());
}

// ------------------------------------------------------------------------------------------
// Reconfiguration.

TEST(Reconfiguration, TheExactlyActuatedSeedVehicleNamesItsLostDofs) {
  const Micro::Params p;
  SlidingModeController<Micro> c(p, SlidingModeGains::asmc(), Vector6::Zero());
  const auto names = names_of(micro_auv::kThrusterNames);
  for (int j = 0; j < Micro::num_thrusters; ++j) {
    SlidingModeController<Micro>::ThrusterMask failed;
    failed.set(static_cast<std::size_t>(j));
    const AllocationStatus status = c.set_failed_thrusters(failed, names);  // does not throw
    std::printf("seed vehicle without %s: %s\n", names[static_cast<std::size_t>(j)].c_str(),
                status.message.c_str());
    EXPECT_EQ(status.rank, 5) << names[static_cast<std::size_t>(j)];
    ASSERT_FALSE(status.lost.empty());
    EXPECT_NE(status.message.find("'" + names[static_cast<std::size_t>(j)] + "' failed"),
              std::string::npos)
        << status.message;
    // The failed thruster is never commanded.
    EXPECT_LT(c.allocation_pseudo_inverse().row(j).cwiseAbs().maxCoeff(), 1e-12);
  }
  // The lateral thruster s3 is the only sway actuator: without it sway (with yaw) is lost.
  SlidingModeController<Micro>::ThrusterMask s3;
  s3.set(2);
  const AllocationStatus& status = c.set_failed_thrusters(s3, names);
  std::vector<std::string> lost;
  lost.reserve(status.lost.size());
  for (const LostAxis& a : status.lost) lost.emplace_back(a.name);
  EXPECT_NE(std::find(lost.begin(), lost.end(), "sway"), lost.end()) << status.message;
  EXPECT_EQ(std::find(lost.begin(), lost.end(), "heave"), lost.end()) << status.message;
  EXPECT_EQ(c.allocation_status().rank, 5);
  // All three vertical thrusters: heave, roll and pitch, as the constructor's message says.
  SlidingModeController<Micro>::ThrusterMask vertical;
  vertical.set(3).set(4).set(5);
  EXPECT_EQ(c.set_failed_thrusters(vertical, names).rank, 3);
  EXPECT_NE(
      c.allocation_status().message.find("cannot produce heave (1.00), roll (1.00), pitch (1.00)"),
      std::string::npos)
      << c.allocation_status().message;
  // No failure: the construction's B^+ again, and the controller still runs.
  const auto original = SlidingModeController<Micro>(p, SlidingModeGains::asmc(), Vector6::Zero())
                            .allocation_pseudo_inverse();
  EXPECT_TRUE(c.set_failed_thrusters({}).full_rank());
  EXPECT_EQ(c.allocation_pseudo_inverse(), original);
  EXPECT_TRUE(c.allocation_status().message.empty());
}

TEST(Reconfiguration, TheOverActuatedVehicleKeepsRankSixWithAnyOneThrusterFailed) {
  const Tilted::Params p;
  SlidingModeController<Tilted> c(p, SlidingModeGains::asmc(), Vector6::Zero());
  for (int j = 0; j < Tilted::num_thrusters; ++j) {
    SlidingModeController<Tilted>::ThrusterMask failed;
    failed.set(static_cast<std::size_t>(j));
    const AllocationStatus& status = c.set_failed_thrusters(failed);
    EXPECT_EQ(status.rank, 6) << j;
    EXPECT_TRUE(status.lost.empty()) << j;
    // Still an exact right inverse, without the failed column.
    EXPECT_LT((c.active_allocation() * c.allocation_pseudo_inverse() - Matrix6::Identity())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-10)
        << j;
    EXPECT_LT(c.allocation_pseudo_inverse().row(j).cwiseAbs().maxCoeff(), 1e-12) << j;
    EXPECT_EQ(c.active_allocation().col(j), Vector6::Zero());
  }
}

// ------------------------------------------------------------------------------------------
// No heap allocation on the per-step path.

TEST(NoAllocation, ThrusterBankUpdateAndTheSaturatedControllerStep) {
  ThrusterBank<Micro::num_thrusters> bank;
  std::array<ThrusterLimits, Micro::num_thrusters> l;
  l.fill(limits(5.0, 4.0, 0.1, 0.05));
  bank = ThrusterBank<Micro::num_thrusters>(l);
  bank.set_failed(1);
  const Micro::Params p;
  SlidingModeController<Micro> c(p, SlidingModeGains::asmc(), Vector6::Zero());
  SlidingModeController<Micro>::ThrusterMask failed;
  failed.set(1);
  (void)c.set_failed_thrusters(failed);  // allocates: an event, not the per-step path
  Vector6 V_d;
  V_d << 1.0, 0.0, 0.1, 0.0, 0.0, 0.3;
  double sum = 0.0;
  const std::size_t before = g_allocation_count;
  for (int k = 0; k < 200; ++k) {
    const auto& out = c.update(Vector6::Zero(), Vector6::Zero(), V_d, kStep, bank.saturated());
    sum += bank.update(out.tau, kStep).sum();
  }
  EXPECT_EQ(g_allocation_count - before, 0u);
  EXPECT_TRUE(std::isfinite(sum));
  const std::size_t check = g_allocation_count;
  ::operator delete(::operator new(16));
  EXPECT_GT(g_allocation_count, check) << "the counter sees allocations";
}

// ------------------------------------------------------------------------------------------
// Closed loop: limits.

TEST(ThrusterLimitsClosedLoop, GenerousLimitsGiveTheIdealRunBitForBit) {
  // S1a (exact model, no current): 1e6 N both ways, no dead zone, T = 0.
  test::ScratchDir dir("thrusters-generous");
  const Scenario ideal = scenario("S1a", 1);
  Scenario generous = ideal;
  generous.thrusters.limits = override_all(1e6, 1e6, 0.0, 0.0);
  RunOptions a, b;
  a.out_dir = (dir.path() / "ideal").string();
  b.out_dir = (dir.path() / "generous").string();
  fs::create_directories(a.out_dir);
  fs::create_directories(b.out_dir);
  const RunResult r_ideal = run_scenario(ideal, a);
  const RunResult r_generous = run_scenario(generous, b);
  ASSERT_TRUE(r_ideal.completed && r_generous.completed);
  EXPECT_EQ(r_generous.thruster_limits.front().max_forward, 1e6);
  EXPECT_TRUE(r_ideal.thruster_limits.front().ideal());
  // The whole time series, byte for byte (t, q, qdot, nu, tau, sigma, K, ..., applied thrust,
  // allocation error), and the results.
  const std::string csv_ideal = test::read_file(r_ideal.csv_path);
  EXPECT_GT(csv_ideal.size(), 100000u);
  EXPECT_EQ(csv_ideal, test::read_file(r_generous.csv_path));
  EXPECT_EQ(r_ideal.final_q, r_generous.final_q);
  EXPECT_EQ(r_ideal.final_qdot, r_generous.final_qdot);
  EXPECT_EQ(r_ideal.final_K, r_generous.final_K);
  EXPECT_EQ(r_ideal.K11_peak, r_generous.K11_peak);
  EXPECT_EQ(r_ideal.indicators.tau_norm_integral, r_generous.indicators.tau_norm_integral);
  EXPECT_EQ(r_ideal.indicators.sigma_norm_integral, r_generous.indicators.sigma_norm_integral);
  EXPECT_EQ(r_generous.allocation_error_max, 0.0);
  EXPECT_EQ(r_generous.saturated_time, 0.0);
}

// S1b at seed 1 (a draw that completes with ideal thrusters) with every thruster at +-2 N.
struct TightRun {
  RunResult with_anti_windup, without;
};
const TightRun& tight_s1b() {
  static const TightRun runs = [] {
    Scenario s = scenario("S1b", 1);
    s.thrusters.limits = override_all(2.0, 2.0, 0.0, 0.0);
    TightRun r;
    r.with_anti_windup = run_scenario(s, {});
    s.thrusters.anti_windup = false;
    r.without = run_scenario(s, {});
    return r;
  }();
  return runs;
}

TEST(ThrusterLimitsClosedLoop, TightLimitsReportTheAllocationError) {
  const RunResult& r = tight_s1b().with_anti_windup;
  ASSERT_TRUE(r.completed) << r.failure;
  std::printf(
      "S1b seed 1, +-2 N: allocation error max %.4g (t = %.3f s), integral %.4g, "
      "saturated %.3f s of 10\n",
      r.allocation_error_max, r.allocation_error_max_time, r.allocation_error_integral,
      r.saturated_time);
  EXPECT_GT(r.allocation_error_max, 0.1);
  EXPECT_GT(r.allocation_error_integral, 0.0);
  EXPECT_GT(r.saturated_time, 1.0);
  // The JSON summary carries it.
  const auto j = nlohmann::json::parse(summary_json(r, scenario("S1b", 1)));
  EXPECT_EQ(j["actuators"]["allocation_error"]["max"].get<double>(), r.allocation_error_max);
  EXPECT_EQ(j["actuators"]["limits"][0]["max_forward"].get<double>(), 2.0);
  EXPECT_FALSE(j["actuators"]["ideal"].get<bool>());
}

TEST(ThrusterLimitsClosedLoop, WithTheAntiWindupNoGainWindsUp) {
  const RunResult& with = tight_s1b().with_anti_windup;
  const RunResult& without = tight_s1b().without;
  ASSERT_TRUE(with.completed) << with.failure;
  std::printf(
      "S1b seed 1, +-2 N: max_i K_i peak %.4g with the anti-windup, %.4g without; "
      "final K_11 %.4g / %.4g\n",
      with.K_peak.maxCoeff(), without.K_peak.maxCoeff(), with.final_K(0), without.final_K(0));
  // At +-2 N the seed vehicle is saturated for the whole run (its seed-1 draw alone makes it
  // 14.5 N buoyant, against 3 x 2 N of vertical thrust). With the anti-windup every K_i stays
  // below kBound = 10 K_min over the whole run (measured: 0.01001 = K_min (1 + h), the one free
  // step at t = 0 before any command was clipped).
  const double kBound = 10.0 * SlidingModeGains::asmc().K_min;
  EXPECT_LT(with.K_peak.maxCoeff(), kBound);
  // Without it they grow at k_alpha for as long as the thrusters are clipped: without bound, up
  // to k_alpha x 10 s = 160 by the end (measured 159.9).
  EXPECT_GT(without.K_peak.maxCoeff(), 100.0);
  EXPECT_NEAR(without.K_peak.maxCoeff(), 16.0 * 10.0, 1.0);
}

// runtime/app/scenarios/S3_limited.yaml (README, "What realistic thrust limits do to the paper's
// S3"): S3 at seed 1 with +5 N / -4 N and T = 0.05 s runs to the end, clipped nearly all the
// time, and the current wins; the anti-windup keeps the gains bounded.
TEST(ThrusterLimitsClosedLoop, S3WithRealisticLimitsCompletesButLosesTheRoute) {
  const Scenario s = read_scenario_file(kScenarios + "S3_limited.yaml");
  const RunResult r = run_scenario(s, {});
  std::printf(
      "S3_limited: %s, saturated %.3g s, max cross-track %.4g m, %.4g m from the last "
      "waypoint, allocation error max %.4g / integral %.4g, K peak %.4g\n",
      r.completed ? "completed" : "stopped", r.saturated_time, r.indicators.max_cross_track_error,
      r.distance_to_last_waypoint, r.allocation_error_max, r.allocation_error_integral,
      r.K_peak.maxCoeff());
  ASSERT_TRUE(r.completed) << r.failure;
  for (const ThrusterLimits& l : r.thruster_limits) {
    EXPECT_EQ(l.max_forward, 5.0);
    EXPECT_EQ(l.max_reverse, 4.0);
    EXPECT_EQ(l.time_constant, 0.05);
  }
  EXPECT_GT(r.saturated_time, 50.0);                    // measured 59.8 s of 60
  EXPECT_GT(r.indicators.max_cross_track_error, 10.0);  // measured 37.3 m (ideal: 1.00 m)
  EXPECT_GT(r.distance_to_last_waypoint, 10.0);         // measured 47.8 m (ideal: 1.42 m)
  EXPECT_GT(r.allocation_error_integral, 100.0);        // measured 2369
  EXPECT_LT(r.K_peak.maxCoeff(), 10.0);                 // measured 2.51 (ideal run: 622)
}

// ------------------------------------------------------------------------------------------
// Closed loop: failure.

TEST(ThrusterFailureClosedLoop, TheSeedVehicleReportsTheDofsItLoses) {
  // S2 at seed 1 with the lateral thruster s3 failing at t = 5 s.
  test::ScratchDir dir("thrusters-failure");
  Scenario s = scenario("S2", 1);
  s.thrusters.failures.push_back({"s3", -1, 5.0, 0, "thrusters.failures[0].thruster"});
  RunOptions options;
  options.out_dir = dir.path().string();
  const RunResult r = run_scenario(s, options);
  std::printf("S2 seed 1, s3 failed at 5 s: %s at t = %.3f s, final position error %.4g m%s%s\n",
              r.completed ? "completed" : "stopped", r.end_time, r.final_position_error,
              r.completed ? "" : ": ", r.failure.c_str());
  ASSERT_EQ(r.failures.size(), 1u);
  const ThrusterFailureEvent& f = r.failures.front();
  EXPECT_EQ(f.name, "s3");
  EXPECT_EQ(f.thruster, 2);
  EXPECT_DOUBLE_EQ(f.time, 5.0);
  EXPECT_EQ(f.allocation_rank, 5);
  std::vector<std::string> lost;
  lost.reserve(f.lost_dofs.size());
  for (const LostAxis& a : f.lost_dofs) lost.emplace_back(a.name);
  EXPECT_NE(std::find(lost.begin(), lost.end(), "sway"), lost.end()) << f.message;
  EXPECT_NE(f.message.find("cannot produce"), std::string::npos);
  EXPECT_EQ(r.final_allocation.rank, 5);
  // The run goes on and holds position (measured 0.0173 m, as without the failure) but not
  // heading: the lost direction is almost pure yaw (measured psi(10 s) = -1.51 rad).
  EXPECT_TRUE(r.completed) << r.failure;
  EXPECT_LT(r.final_position_error, 0.05);
  EXPECT_GT(std::abs(r.final_q(5)), 0.5);
  // The JSON names them, with the time.
  const auto j = nlohmann::json::parse(test::read_file(r.json_path));
  const auto& failure = j["actuators"]["failures"][0];
  EXPECT_EQ(failure["thruster"], "s3");
  EXPECT_EQ(failure["time"].get<double>(), 5.0);
  EXPECT_EQ(failure["allocation_rank"].get<int>(), 5);
  EXPECT_EQ(failure["lost_dofs"][0]["axis"].get<std::string>(), lost.front());
  EXPECT_EQ(j["actuators"]["final_allocation_rank"].get<int>(), 5);
  // The CSV's allocation_rank column drops from 6 to 5 at t = 5 s; the thruster gives 0 after.
  const std::string csv = test::read_file(r.csv_path);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.substr(header.size() - std::string(",allocation_rank,allocation_error").size()),
            ",allocation_rank,allocation_error");
  EXPECT_NE(csv.find("\n4.99,"), std::string::npos);
  const auto line_at = [&](const std::string& t) {
    const auto at = csv.find("\n" + t + ",");
    return csv.substr(at + 1, csv.find('\n', at + 1) - at - 1);
  };
  const auto field = [](const std::string& line, int from_end) {
    std::vector<std::string> cells;
    std::size_t start = 0;
    for (std::size_t c = 0; c <= line.size(); ++c)
      if (c == line.size() || line[c] == ',') {
        cells.push_back(line.substr(start, c - start));
        start = c + 1;
      }
    return std::stod(cells[cells.size() - 1 - static_cast<std::size_t>(from_end)]);
  };
  EXPECT_EQ(field(line_at("4.99"), 1), 6.0);
  if (r.end_time > 5.5) {
    EXPECT_EQ(field(line_at("5.5"), 1), 5.0);
    EXPECT_EQ(field(line_at("5.5"), 2 + 3), 0.0) << "tau_applied_s3 (3rd of 6 applied columns)";
  }
}

// Over-actuated vehicles: S2-style position holding (S2 at seed 1, the current switched on at
// 1 s) with one thruster failed at t = 3 s; every thruster in turn. What is tested is the
// reallocation, on the nominal plant: with seed 1's +-15 % draw, whose thruster angles are
// perturbed too, the tilted test vehicle diverges within 0.2 s of losing vert_fwd_stbd, with the
// paper's damping feed-forward or the guaranteed one alike — the remaining allocation leans on
// the tilted thruster, whose direction the controller then knows only to +-15 % in angle
// (docs/thrusters.md).
struct OverActuatedCase {
  const char* vehicle;
  RunResult (*run)(const Scenario&);  // the closed loop with the vehicle's built-in values
  int num_thrusters;
  double position_bound;  // [m], final |e_xyz| with any one thruster failed
};

// The closed loop of a vehicle with its built-in values and thruster names.
template <class Model, const auto& kNames>
RunResult run_vehicle(const Scenario& s) {
  return run_closed_loop<Model>(s, typename Model::Params{}, names_of(kNames), {});
}

// One line per vehicle:
// name, closed loop, number of thrusters, bound on the final position error [m].
const OverActuatedCase kOverActuated[] = {
    {"tilted_auv", &run_vehicle<Tilted, tilted_auv::kThrusterNames>, Tilted::num_thrusters, 0.05},
    {"bluerov2_heavy", &run_vehicle<bluerov2_heavy::Model, bluerov2_heavy::kThrusterNames>,
     bluerov2_heavy::Model::num_thrusters, 0.05},
};

void PrintTo(const OverActuatedCase& c, std::ostream* os) { *os << c.vehicle; }

class OverActuatedFailure : public ::testing::TestWithParam<OverActuatedCase> {};

TEST_P(OverActuatedFailure, HoldsPositionWithAnyOneThrusterFailed) {
  const OverActuatedCase& c = GetParam();
  Scenario base = scenario("S2", 1);
  base.uncertainty.enabled = false;
  const RunResult healthy = c.run(base);
  ASSERT_TRUE(healthy.completed) << c.vehicle << ": " << healthy.failure;
  std::printf("%s S2 seed 1 nominal plant, no failure: final position error %.4g m\n", c.vehicle,
              healthy.final_position_error);
  for (int j = 0; j < c.num_thrusters; ++j) {
    Scenario s = base;
    s.thrusters.failures.push_back({"", j, 3.0, 0, "thrusters.failures[0].thruster"});
    const RunResult r = c.run(s);
    ASSERT_EQ(r.failures.size(), 1u);
    std::printf(
        "%s S2 seed 1, %s failed at 3 s: %s, final position error %.4g m, max|sigma| "
        "%.3g, rank %d\n",
        c.vehicle, r.failures[0].name.c_str(), r.completed ? "completed" : "STOPPED",
        r.final_position_error, r.final_sigma.cwiseAbs().maxCoeff(), r.failures[0].allocation_rank);
    EXPECT_TRUE(r.completed) << r.failures[0].name << ": " << r.failure;
    EXPECT_EQ(r.failures[0].allocation_rank, 6) << r.failures[0].name;
    EXPECT_TRUE(r.failures[0].lost_dofs.empty()) << r.failures[0].message;
    EXPECT_LT(r.final_position_error, c.position_bound) << r.failures[0].name;
  }
}

INSTANTIATE_TEST_SUITE_P(Vehicles, OverActuatedFailure, ::testing::ValuesIn(kOverActuated),
                         [](const ::testing::TestParamInfo<OverActuatedCase>& info) {
                           return std::string(info.param.vehicle);
                         });

// ------------------------------------------------------------------------------------------
// The scenario's `thrusters:` section, and the vehicle file's limits reaching a run.

std::string s1b_text() { return test::read_file(kScenarios + "S1b.yaml"); }

TEST(ScenarioThrusters, TheSectionIsRead) {
  const std::string text = s1b_text() +
                           "thrusters:\n"
                           "  limits: {max_forward: 5, max_reverse: 4, dead_zone: 0.1, "
                           "time_constant: 0.05}\n"
                           "  failures:\n"
                           "    - {thruster: s3, time: 2.5}\n"
                           "    - {thruster: 4, time: 7}\n"
                           "  anti_windup: false\n";
  const Scenario s = parse_scenario(text, "t.yaml");
  ASSERT_TRUE(s.thrusters.limits.any());
  EXPECT_EQ(s.thrusters.limits.max_forward.value(), 5.0);
  EXPECT_EQ(s.thrusters.limits.max_reverse.value(), 4.0);
  EXPECT_EQ(s.thrusters.limits.dead_zone.value(), 0.1);
  EXPECT_EQ(s.thrusters.limits.time_constant.value(), 0.05);
  ASSERT_EQ(s.thrusters.failures.size(), 2u);
  EXPECT_EQ(s.thrusters.failures[0].thruster, "s3");
  EXPECT_EQ(s.thrusters.failures[0].time, 2.5);
  EXPECT_EQ(s.thrusters.failures[1].index, 4);
  EXPECT_FALSE(s.thrusters.anti_windup);
  // Absent: ideal, no failure, anti-windup on.
  const Scenario plain = parse_scenario(s1b_text(), "t.yaml");
  EXPECT_FALSE(plain.thrusters.limits.any());
  EXPECT_TRUE(plain.thrusters.failures.empty());
  EXPECT_TRUE(plain.thrusters.anti_windup);
  // The shipped S3 with limits.
  const Scenario limited = read_scenario_file(kScenarios + "S3_limited.yaml");
  EXPECT_EQ(limited.thrusters.limits.max_forward.value(), 5.0);
  EXPECT_EQ(limited.thrusters.limits.max_reverse.value(), 4.0);
  EXPECT_EQ(limited.thrusters.limits.time_constant.value(), 0.05);
  EXPECT_EQ(limited.seed, 1u);
}

testing::AssertionResult refused(const std::string& section, int line_in_section,
                                 const std::string& field, const std::string& reason) {
  const std::string base = s1b_text();
  const int base_lines = static_cast<int>(std::count(base.begin(), base.end(), '\n'));
  try {
    parse_scenario(base + section, "bad.yaml");
  } catch (const ScenarioFileError& e) {
    const std::string what = e.what();
    if (e.line() == base_lines + line_in_section && e.field() == field &&
        what.find(reason) != std::string::npos)
      return testing::AssertionSuccess();
    return testing::AssertionFailure() << "got " << what << " (line " << e.line() << ")";
  }
  return testing::AssertionFailure() << "accepted";
}

TEST(ScenarioThrusters, BadInputIsRefusedWithFileLineAndField) {
  EXPECT_TRUE(
      refused("thrusters:\n  limit: {max_forward: 5}\n", 2, "thrusters.limit", "unknown key"));
  EXPECT_TRUE(refused("thrusters:\n  limits: {max_forward: 5, peak: 9}\n", 2,
                      "thrusters.limits.peak", "unknown key"));
  EXPECT_TRUE(refused("thrusters:\n  limits:\n    max_forward: -5\n", 3,
                      "thrusters.limits.max_forward", "must be > 0"));
  EXPECT_TRUE(refused("thrusters:\n  limits:\n    max_reverse: 0\n", 3,
                      "thrusters.limits.max_reverse", "must be > 0"));
  EXPECT_TRUE(refused("thrusters:\n  limits:\n    time_constant: -0.1\n", 3,
                      "thrusters.limits.time_constant", "must be >= 0"));
  EXPECT_TRUE(refused("thrusters:\n  limits:\n    max_forward: 1\n    dead_zone: 2\n", 4,
                      "thrusters.limits.dead_zone", "must be below max_forward"));
  EXPECT_TRUE(refused("thrusters:\n  failures:\n    - {thruster: s3}\n", 3,
                      "thrusters.failures[0].time", "missing"));
  EXPECT_TRUE(refused("thrusters:\n  failures:\n    - {thruster: s3, time: -1}\n", 3,
                      "thrusters.failures[0].time", "must be >= 0"));
  EXPECT_TRUE(refused("thrusters:\n  failures:\n    - {thruster: -2, time: 1}\n", 3,
                      "thrusters.failures[0].thruster", "integer >= 0"));
  EXPECT_TRUE(refused("thrusters:\n  failures:\n    - {thruster: 1.5, time: 1}\n", 3,
                      "thrusters.failures[0].thruster", "integer >= 0"));
  EXPECT_TRUE(
      refused("thrusters:\n  anti_windup: maybe\n", 2, "thrusters.anti_windup", "true or false"));
}

TEST(ScenarioThrusters, AnUnknownThrusterIsRefusedWhenTheRunStarts) {
  for (const std::string& which : {std::string("s9"), std::string("6")}) {
    const std::string text =
        s1b_text() + "thrusters:\n  failures:\n    - {thruster: " + which + ", time: 1}\n";
    const Scenario s = parse_scenario(text, "bad.yaml");
    try {
      (void)run_scenario(s, {});
      ADD_FAILURE() << "accepted " << which;
    } catch (const ScenarioFileError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.field(), "thrusters.failures[0].thruster");
      EXPECT_EQ(e.line(), static_cast<int>(std::count(text.begin(), text.end(), '\n')));
      EXPECT_NE(what.find("has no thruster"), std::string::npos) << what;
      EXPECT_NE(what.find("0 s1, 1 s2, 2 s3, 3 d1, 4 d2, 5 d3"), std::string::npos) << what;
    }
  }
  const std::string twice = s1b_text() +
                            "thrusters:\n  failures:\n    - {thruster: s3, time: 1}\n"
                            "    - {thruster: 2, time: 2}\n";
  EXPECT_THROW((void)run_scenario(parse_scenario(twice, "bad.yaml"), {}), ScenarioFileError);
}

TEST(ScenarioThrusters, TheVehicleFilesLimitsReachTheRunAndTheScenarioOverridesThem) {
  test::ScratchDir dir("thrusters-vehicle");
  std::string vehicle =
      test::read_file(std::string(REMORA_SOURCE_DIR) + "/generator/vehicles/micro_auv.yaml");
  // Limits on s1 only: max_forward 3 N, time constant 0.1 s.
  const std::string anchor = "  - name: s1\n";
  const auto at = vehicle.find(anchor);
  ASSERT_NE(at, std::string::npos);
  vehicle.insert(at + anchor.size(),
                 "    max_forward: {value: 3, unit: N, source: \"test\"}\n"
                 "    time_constant: {value: 0.1, unit: s}\n");
  const fs::path file = dir.path() / "limited.yaml";
  test::write_file(file, vehicle);
  Scenario s = scenario("S1a", 1);
  s.duration = 1.0;
  s.vehicle_file = file.string();
  const RunResult r = run_scenario(s, {});
  ASSERT_EQ(r.thruster_limits.size(), 6u);
  EXPECT_EQ(r.thruster_limits[0].max_forward, 3.0);
  EXPECT_EQ(r.thruster_limits[0].time_constant, 0.1);
  EXPECT_TRUE(r.thruster_limits[0].max_reverse == ThrusterLimits::kUnlimited);
  EXPECT_TRUE(r.thruster_limits[1].ideal());
  // The scenario's section replaces the fields it gives, for every thruster.
  s.thrusters.limits.max_reverse = 4.0;
  s.thrusters.limits.time_constant = 0.0;
  const RunResult both = run_scenario(s, {});
  EXPECT_EQ(both.thruster_limits[0].max_forward, 3.0);
  EXPECT_EQ(both.thruster_limits[0].max_reverse, 4.0);
  EXPECT_EQ(both.thruster_limits[0].time_constant, 0.0);
  EXPECT_EQ(both.thruster_limits[1].max_reverse, 4.0);
  EXPECT_TRUE(both.thruster_limits[1].max_forward == ThrusterLimits::kUnlimited);
  // A scenario dead zone above the file's 3 N maximum is refused, naming the thruster.
  s.thrusters.limits.dead_zone = 3.5;
  try {
    (void)run_scenario(s, {});
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("thruster 's1': dead_zone must be below"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace remora
