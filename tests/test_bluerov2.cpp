// The BlueROV2 Heavy (generator/vehicles/bluerov2_heavy.yaml) in the controller and the
// closed loop. (Its generated model goes through the oracle, identity and hand-case tests with the
// other vehicles: test_generated_vs_newton_euler.cpp, test_lagrange_from_energies.cpp,
// test_physics_identities.cpp, test_hand_cases.cpp, test_no_allocation.cpp.)
//   - allocation: S is 6x8 of rank 6; the controller's structured S^+ = B^+ J^{-T} is the
//     Moore–Penrose (minimum-norm) pseudo-inverse of S(q): equal to an SVD pseudo-inverse and to
//     S^T (S S^T)^{-1}, a right inverse (S S^+ = I) whose image lies in the row space of S
//     ((I - S^+ S) S^+ = 0), so adding any null-space motion of the thrusters costs norm;
//   - runtime/app/scenarios/bluerov2_S3.yaml completes with ASMC at the file's seed and at seeds
//     1–16, finishing the route;
//   - runtime/app/scenarios/bluerov2_S2.yaml holds position within the bounds stated below.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "oracle/pseudo_inverse.h"
#include "random_pose.h"
#include "bluerov2_heavy/model.hpp"
#include "remora/control/controller.h"
#include "remora/app/runner.h"
#include "remora/app/scenario.h"

namespace remora {
namespace {

using Rov = bluerov2_heavy::Model;
using RovPinv = Eigen::Matrix<double, Rov::num_thrusters, 6>;

const std::string kScenarios = std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios/";

/// Two algorithms for the same pseudo-inverse in double, S of condition ~10 (singular values
/// 2 … 0.24 at q = 0, down to ~0.1 at |theta| < 1.2): ~1e-15 expected; 1e-10 as test_controller.
constexpr double kPseudoInverseTolerance = 1e-10;

RovPinv svd_pseudo_inverse(const Rov::InputMatrix& S) { return oracle::svd_pseudo_inverse(S); }

using test::random_pose;

TEST(BlueRov2Heavy, StructuredPseudoInverseIsTheMinimumNormOne) {
  static_assert(Rov::num_thrusters == 8, "S is 6x8");
  const Rov::Params params;
  const SlidingModeController<Rov> controller(params, SlidingModeGains::asmc(), Vector6::Zero());
  EXPECT_EQ(controller.allocation_pseudo_inverse().rows(), 8);
  Rov::InputMatrix B;
  Rov::input_matrix(params, Vector6::Zero(), &B);
  EXPECT_LT((B - controller.allocation()).cwiseAbs().maxCoeff(), 1e-15);

  std::mt19937_64 rng(20190611);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst_svd = 0.0, worst_normal = 0.0, worst_identity = 0.0, worst_row_space = 0.0;
  double smallest_norm_gain = 1e300;
  for (int k = 0; k < 100; ++k) {
    const Vector6 q = random_pose(rng);
    Rov::InputMatrix S;
    Rov::input_matrix(params, q, &S);
    const RovPinv structured = controller.input_matrix_pseudo_inverse(q);
    // Against the SVD pseudo-inverse and the normal-equations form S^T (S S^T)^{-1}.
    worst_svd = std::max(worst_svd, (structured - svd_pseudo_inverse(S)).cwiseAbs().maxCoeff());
    const Matrix6 SSt = S * S.transpose();
    const RovPinv normal = S.transpose() * SSt.llt().solve(Matrix6::Identity());
    worst_normal = std::max(worst_normal, (structured - normal).cwiseAbs().maxCoeff());
    // A right inverse: S S^+ = I (rank 6).
    worst_identity =
        std::max(worst_identity, (S * structured - Matrix6::Identity()).cwiseAbs().maxCoeff());
    // Minimum norm: S^+ w lies in the row space of S, (I - S^+ S) S^+ = 0 ...
    const Eigen::Matrix<double, 8, 8> P_null =
        Eigen::Matrix<double, 8, 8>::Identity() - structured * S;
    worst_row_space = std::max(worst_row_space, (P_null * structured).cwiseAbs().maxCoeff());
    // ... so any other solution tau + n, S n = 0, of S tau = w is longer.
    Vector6 w;
    for (int i = 0; i < 6; ++i) w(i) = 10.0 * unit(rng);
    const Rov::ThrustVector tau = structured * w;
    Rov::ThrustVector n;
    for (int i = 0; i < 8; ++i) n(i) = unit(rng);
    n = P_null * n;  // a null-space motion of the thrusters
    ASSERT_GT(n.norm(), 1e-3);
    ASSERT_LT((S * n).norm(), 1e-10 * n.norm());
    smallest_norm_gain = std::min(smallest_norm_gain, (tau + n).squaredNorm() - tau.squaredNorm());
  }
  std::printf(
      "bluerov2_heavy (6x8), 100 attitudes: max |B^+ J^-T - pinv_SVD(S)| = %.3e, "
      "max |B^+ J^-T - S^T (S S^T)^-1| = %.3e, max |S S^+ - I| = %.3e, max |(I - S^+ S) S^+| = "
      "%.3e, min (|tau + n|^2 - |tau|^2) = %.3e N^2\n",
      worst_svd, worst_normal, worst_identity, worst_row_space, smallest_norm_gain);
  EXPECT_LT(worst_svd, kPseudoInverseTolerance);
  EXPECT_LT(worst_normal, kPseudoInverseTolerance);
  EXPECT_LT(worst_identity, kPseudoInverseTolerance);
  EXPECT_LT(worst_row_space, kPseudoInverseTolerance);
  EXPECT_GT(smallest_norm_gain, 0.0) << "a null-space motion made the allocation shorter";
}

Scenario scenario(const std::string& name, std::uint64_t seed, ControllerKind kind) {
  Scenario s = read_scenario_file(kScenarios + name + ".yaml");
  s.controller = kind;
  s.set_seed(seed);
  return s;
}

constexpr std::uint64_t kFileSeed = 2019;  // the scenario files' seed

TEST(BlueRov2Heavy, S3CompletesWithAsmcAtTheFileSeed) {
  const Scenario file = read_scenario_file(kScenarios + "bluerov2_S3.yaml");
  ASSERT_EQ(file.vehicle, "bluerov2_heavy");
  ASSERT_EQ(file.seed, kFileSeed);
  ASSERT_EQ(file.controller, ControllerKind::asmc);
  const RunResult r = run_scenario(file, {});
  ASSERT_TRUE(r.completed) << r.failure;
  std::printf(
      "bluerov2_S3, ASMC, seed %llu: finished %d, distance to the last waypoint %.3f m, max "
      "cross-track %.3f m, final |e| %.4f m, int |tau| dt %.1f N s, int |sigma| dt %.3f\n",
      static_cast<unsigned long long>(r.seed), r.route_finished ? 1 : 0,
      r.distance_to_last_waypoint, r.indicators.max_cross_track_error, r.final_position_error,
      r.indicators.tau_norm_integral, r.indicators.sigma_norm_integral);
  EXPECT_EQ(r.vehicle, "bluerov2_heavy");
  EXPECT_EQ(r.thruster_names.size(), 8u);
  EXPECT_DOUBLE_EQ(r.end_time, file.duration);
  // The route is 64.2 m at 0.5 m/s (~128 s) in a 140 s run: the last waypoint is reached (the
  // guidance switches at R = 2 m from it and then holds), and the vehicle stays on the route.
  EXPECT_TRUE(r.route_finished);
  EXPECT_LT(r.distance_to_last_waypoint, file.route.value().los.radius + 0.1);
  // The LOS corner cut is R at most at the waypoints; measured 2.000 m.
  EXPECT_LT(r.indicators.max_cross_track_error, 2.5);
  // The desired trajectory is tracked: |q - x_d| at the end is sqrt(3) mu / lambda = 0.0173 m
  // (ASMC holds |sigma_i| at mu), measured 0.0173 m.
  EXPECT_LT(r.final_position_error, 0.05);
}

// Unlike the seed micro-AUV (README: every draw with N_rr -15 % diverges), the BlueROV2 Heavy's
// yaw inertia (J_zz + J_zz^a = 0.59 kg m^2 against N_rr = 1.5 N m s^2) absorbs the ±15 % draw:
// every seed completes. Measured: 16/16 for ASMC, SMC and CTC-PD alike. Seeds 1-16 in two halves,
// so that ctest can run them side by side; each half draws N_rr -15 % at least once.
void expect_s3_completes_with_asmc(std::uint64_t first_seed, std::uint64_t last_seed) {
  int completed = 0, finished = 0, with_lower_yaw_damping = 0;
  for (std::uint64_t seed = first_seed; seed <= last_seed; ++seed) {
    const RunResult r = run_scenario(scenario("bluerov2_S3", seed, ControllerKind::asmc), {});
    EXPECT_TRUE(r.completed) << "seed " << seed << ": " << r.failure;
    completed += r.completed ? 1 : 0;
    finished += r.route_finished ? 1 : 0;
    for (const auto& d : r.draw)
      if (d.name == "N_rr" && d.factor < 1.0 && r.completed) ++with_lower_yaw_damping;
  }
  const int seeds = static_cast<int>(last_seed - first_seed + 1);
  std::printf(
      "bluerov2_S3, ASMC, seeds %d-%d: %d completed, %d finished the route, %d of them "
      "with N_rr -15 %%\n",
      static_cast<int>(first_seed), static_cast<int>(last_seed), completed, finished,
      with_lower_yaw_damping);
  EXPECT_EQ(completed, seeds);
  EXPECT_EQ(finished, seeds);
  EXPECT_GT(with_lower_yaw_damping, 0) << "no draw with the lower yaw damping was exercised";
}

// 140 s of S3 per seed: under the sanitizers (REMORA_SANITIZER_BUILD) the first four seeds of
// each half, the same assertions.
constexpr std::uint64_t kSeedsPerHalf = REMORA_SANITIZER_BUILD ? 4 : 8;
TEST(BlueRov2Heavy, S3CompletesWithAsmcAtSeedsOneToEight) {
  expect_s3_completes_with_asmc(1, kSeedsPerHalf);
}
TEST(BlueRov2Heavy, S3CompletesWithAsmcAtSeedsNineToSixteen) {
  expect_s3_completes_with_asmc(9, 8 + kSeedsPerHalf);
}

/// Reads the x, y, z columns of a run's CSV: the position error of S2, where x_d = q0 = 0.
std::vector<std::pair<double, double>> position_error_series(const std::string& csv_path) {
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) header.push_back(cell);
  }
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t ct = column("t"), cx = column("x"), cy = column("y"), cz = column("z");
  EXPECT_LT(std::max({ct, cx, cy, cz}), header.size()) << "columns t, x, y, z in " << csv_path;
  std::vector<std::pair<double, double>> series;  // (t, |p|)
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() != header.size()) continue;
    series.emplace_back(v[ct], std::sqrt(v[cx] * v[cx] + v[cy] * v[cy] + v[cz] * v[cz]));
  }
  return series;
}

// Stated bounds for S2 (hold position, current switched on at 1 s), ASMC, the file's seed and
// seeds 1–16:
//   |p(t)| <= 0.10 m over the whole run (measured max 0.078 m, seed 1, at t = 0.58 s, before the
//   current: the ±15 % draw of m, g, rho and Vol leaves the plant up to 70 N off neutral — seed 1:
//   70.5 N buoyant; nominal 0.98 N heavy — which the controller's model does not know, while K
//   still adapts from K_min);
//   |p(t)| <= 0.02 m for t >= 5 s (measured max 0.0176 m) — ASMC holds |sigma_i| at mu = 0.01
//   and at rest sigma = lambda e, so each axis settles at mu / lambda: sqrt(3) 0.01 = 0.0173 m.
constexpr double kS2WholeRunBound = 0.10;  // [m]
constexpr double kS2SettledBound = 0.02;   // [m]
constexpr double kS2SettleTime = 5.0;      // [s]

TEST(BlueRov2Heavy, S2HoldsPositionWithinTheStatedBound) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("remora_test_bluerov2_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  double worst_run = 0.0, worst_settled = 0.0, worst_final = 0.0;
  std::vector<std::uint64_t> seeds = {kFileSeed};
  for (std::uint64_t seed = 1; seed <= 16; ++seed) seeds.push_back(seed);
  for (const std::uint64_t seed : seeds) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    RunOptions options;
    options.out_dir = (dir / std::to_string(seed)).string();
    std::filesystem::create_directories(options.out_dir);
    const RunResult r = run_scenario(scenario("bluerov2_S2", seed, ControllerKind::asmc), options);
    ASSERT_TRUE(r.completed) << r.failure;
    const auto series = position_error_series(r.csv_path);
    ASSERT_GT(series.size(), 900u);
    for (const auto& [t, e] : series) {
      worst_run = std::max(worst_run, e);
      if (t >= kS2SettleTime) worst_settled = std::max(worst_settled, e);
    }
    worst_final = std::max(worst_final, r.final_q.head<3>().norm());
    EXPECT_LT(r.final_position_error, kS2SettledBound);
  }
  std::filesystem::remove_all(dir);
  std::printf(
      "bluerov2_S2, ASMC, seeds 2019 and 1-16: max |p| %.4f m (bound %.2f), for "
      "t >= %.0f s %.4f m (bound %.2f), at 10 s %.4f m\n",
      worst_run, kS2WholeRunBound, kS2SettleTime, worst_settled, kS2SettledBound, worst_final);
  EXPECT_LT(worst_run, kS2WholeRunBound);
  EXPECT_LT(worst_settled, kS2SettledBound);
  EXPECT_LT(worst_final, kS2SettledBound);
}

}  // namespace
}  // namespace remora
