// Gauss–Markov water current (equations.md §3): reproducibility, switch-on, exact discretisation,
// stationary statistics of both noise models, direction, validation, no allocation in update().
#include "remora/control/current.h"

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.h"  // replaces operator new: one per test program

namespace remora {
namespace {

// The recursion contracts (a < 1), so rounding stays below eps / (1 - a) ≈ 2e-13 at h = 1 ms.
constexpr double kExactTol = 1e-12;
// Statistical checks allow this many standard errors: a fixed seed makes them deterministic, and
// 5 sigma keeps them valid for any seed (and any std::normal_distribution) with near certainty.
constexpr double kSigmas = 5.0;

std::vector<double> speeds(const CurrentParams& params, int steps, double h) {
  GaussMarkovCurrent current(params);
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(steps));
  for (int i = 0; i < steps; ++i) {
    (void)current.update(i * h, h);
    out.push_back(current.speed());
  }
  return out;
}

struct SampleStats {
  double mean = 0.0;
  double std = 0.0;
};

// Mean and std of Vc over `steps` steps after `burn_in` steps (Welford's one-pass update).
SampleStats run_stats(const CurrentParams& params, double h, long burn_in, long steps) {
  GaussMarkovCurrent current(params);
  long i = 0;
  for (; i < burn_in; ++i) (void)current.update(static_cast<double>(i) * h, h);
  double mean = 0.0;
  double m2 = 0.0;
  for (long n = 1; n <= steps; ++n, ++i) {
    (void)current.update(static_cast<double>(i) * h, h);
    const double x = current.speed();
    const double delta = x - mean;
    mean += delta / static_cast<double>(n);
    m2 += delta * (x - mean);
  }
  return {mean, std::sqrt(m2 / static_cast<double>(steps))};
}

// Standard errors of the sample mean and sample std of N consecutive values of a stationary AR(1)
// with coefficient a and std s: Var(mean) ≈ s^2 (1 + a) / (N (1 - a)),
// Var(s_hat) / s^2 ≈ (1 + a^2) / (2 N (1 - a^2)) (Gaussian AR(1), large N).
double mean_standard_error(double s, double a, long n) {
  return s * std::sqrt((1.0 + a) / (static_cast<double>(n) * (1.0 - a)));
}
double std_relative_standard_error(double a, long n) {
  return std::sqrt((1.0 + a * a) / (2.0 * static_cast<double>(n) * (1.0 - a * a)));
}

std::string message_of(const CurrentParams& params) {
  try {
    GaussMarkovCurrent current(params);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

TEST(GaussMarkovCurrent, SameSeedSameSequenceDifferentSeedDifferent) {
  CurrentParams params;
  params.seed = 42;
  const std::vector<double> a = speeds(params, 2000, 1e-3);
  const std::vector<double> b = speeds(params, 2000, 1e-3);
  EXPECT_EQ(a, b);
  params.seed = 43;
  const std::vector<double> c = speeds(params, 2000, 1e-3);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differing += (a[i] != c[i]);
  EXPECT_EQ(differing, a.size());  // every step draws, so every value differs

  // reset() replays the same sequence.
  params.seed = 42;
  GaussMarkovCurrent current(params);
  for (int i = 0; i < 500; ++i) (void)current.update(i * 1e-3, 1e-3);
  current.reset();
  EXPECT_FALSE(current.switched_on());
  EXPECT_EQ(current.speed(), 0.0);
  for (int i = 0; i < 2000; ++i) {
    (void)current.update(i * 1e-3, 1e-3);
    ASSERT_EQ(current.speed(), a[static_cast<std::size_t>(i)]) << "step " << i;
  }
}

TEST(GaussMarkovCurrent, ZeroBeforeSwitchOnThenStartsFromInitialSpeed) {
  CurrentParams params;
  params.switch_on_time = 1.0;
  params.initial_speed = 0.25;
  const double h = 1e-3;
  GaussMarkovCurrent current(params);
  double t = 0.0;  // accumulated, as a simulator would: 1000 sums of 1e-3 are not exactly 1
  for (int i = 0; i < 1000; ++i, t += h) {
    const Eigen::Vector3d v = current.update(t, h);
    ASSERT_TRUE(v.isZero(0.0)) << "step " << i << " t = " << t;
    ASSERT_EQ(current.speed(), 0.0);
  }
  EXPECT_FALSE(current.switched_on());
  EXPECT_NE(t, 1.0);  // the midpoint rule must absorb this round-off
  const Eigen::Vector3d first = current.update(t, h);
  EXPECT_TRUE(current.switched_on());
  EXPECT_NEAR(first.norm(), 0.25, 1e-15);

  // The state did not evolve before switch-on: the sequence equals one switched on at t = 0.
  CurrentParams at_zero = params;
  at_zero.switch_on_time = 0.0;
  GaussMarkovCurrent reference(at_zero);
  EXPECT_EQ((reference.update(0.0, h) - first).norm(), 0.0);
  for (int i = 1; i < 100; ++i) {
    const Eigen::Vector3d v = current.update(1.0 + i * h, h);
    const Eigen::Vector3d v_ref = reference.update(i * h, h);
    ASSERT_EQ((v - v_ref).norm(), 0.0) << "step " << i;
  }
}

TEST(GaussMarkovCurrent, DisabledIsAlwaysZero) {
  CurrentParams params;
  params.enabled = false;
  params.initial_speed = 1.0;
  GaussMarkovCurrent current(params);
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(current.update(i * 1e-3, 1e-3).isZero(0.0));
  EXPECT_EQ(current.speed(), 0.0);
}

// With w_std = 0: Vc(t) = V0 e^{-mu t} + w_mean/mu (1 - e^{-mu t}) exactly (any h: the
// discretisation is exact, unlike Euler's).
TEST(GaussMarkovCurrent, ExactDiscretisationOfTheMean) {
  for (const auto noise :
       {CurrentParams::Noise::per_step_hold, CurrentParams::Noise::white_noise_consistent}) {
    CurrentParams params;
    params.w_std = 0.0;
    params.noise = noise;
    const double h = 1e-3;
    const std::vector<double> v = speeds(params, 5000, h);
    for (int n : {1, 10, 1000, 5000}) {
      const double t = n * h;
      EXPECT_NEAR(v[static_cast<std::size_t>(n - 1)], 1.0 * (1.0 - std::exp(-t)), kExactTol)
          << "t = " << t;
    }
    // mu = 2, w_mean = 0.7, V0 = 3, coarse step h = 0.25: after 8 steps (t = 2 s).
    params.mu_c = 2.0;
    params.w_mean = 0.7;
    params.initial_speed = 3.0;
    const std::vector<double> coarse = speeds(params, 8, 0.25);
    const double expected = 3.0 * std::exp(-4.0) + 0.35 * (1.0 - std::exp(-4.0));
    EXPECT_NEAR(coarse.back(), expected, kExactTol);
  }
}

// Per-step hold at h = 1 ms: AR(1) with a = e^{-mu h}, b = (1 - a)/mu; stationary variance
// b^2 w_std^2 / (1 - a^2) = (w_std/mu)^2 (1 - a)/(1 + a) (derived in current.cpp). Computed here
// from that expression, not from stationary_speed_std() (which is checked against it).
TEST(GaussMarkovCurrent, PerStepHoldStationaryStatistics) {
  const double h = 1e-3;
  // mu_c = 1 (Table 1), then mu_c = 4, where 1/mu and 1/sqrt(mu) scalings differ by 2x.
  for (const double mu : {1.0, 4.0}) {
    CurrentParams params;  // w_mean = 1, w_std = 0.5
    params.mu_c = mu;
    params.initial_speed = params.w_mean / mu;  // start at the stationary mean
    params.seed = 7;
    const double a = std::exp(-mu * h);
    const double expected_std = params.w_std / mu * std::sqrt((1.0 - a) / (1.0 + a));
    EXPECT_NEAR(expected_std, params.w_std * std::sqrt(h / (2.0 * mu)), 1e-5 * expected_std)
        << "small-h approximation";
    EXPECT_NEAR(stationary_speed_std(params, h), expected_std, 1e-15);

    const long burn_in = 10000;                     // 10 s >> 1/(2 mu): the variance transient
    const long n = mu == 1.0 ? 10000000 : 2000000;  // 10^4 s, 2000 s
    const SampleStats stats = run_stats(params, h, burn_in, n);
    std::printf("per-step hold, mu_c = %g, h = 1 ms: mean %.6f m/s, std %.6f m/s (theory %.6f)\n",
                mu, stats.mean, stats.std, expected_std);
    EXPECT_NEAR(stats.mean, params.w_mean / mu, kSigmas * mean_standard_error(expected_std, a, n));
    EXPECT_NEAR(stats.std, expected_std,
                kSigmas * std_relative_standard_error(a, n) * expected_std);
  }
}

// White-noise-consistent: stationary std w_std / sqrt(2 mu) = 0.35355 at every h. The same
// duration (10^4 s) at 1 ms and 10 ms gives the same relative standard error (about 0.7 %).
TEST(GaussMarkovCurrent, WhiteNoiseConsistentStdDoesNotDependOnStep) {
  CurrentParams params;
  params.noise = CurrentParams::Noise::white_noise_consistent;
  params.initial_speed = 1.0;
  params.seed = 11;
  const double expected_std = params.w_std / std::sqrt(2.0 * params.mu_c);
  const double duration = 1e4;
  double measured[2] = {0.0, 0.0};
  double relative_error[2] = {0.0, 0.0};
  const double steps[2] = {1e-3, 1e-2};
  for (int k = 0; k < 2; ++k) {
    const double h = steps[k];
    EXPECT_DOUBLE_EQ(stationary_speed_std(params, h), expected_std);
    const double a = std::exp(-params.mu_c * h);
    const long n = std::lround(duration / h);
    const SampleStats stats = run_stats(params, h, std::lround(10.0 / h), n);
    std::printf("white-noise consistent, h = %g s: mean %.5f m/s, std %.5f m/s (theory %.5f)\n", h,
                stats.mean, stats.std, expected_std);
    relative_error[k] = std_relative_standard_error(a, n);
    measured[k] = stats.std;
    EXPECT_NEAR(stats.mean, 1.0, kSigmas * mean_standard_error(expected_std, a, n));
    EXPECT_NEAR(stats.std, expected_std, kSigmas * relative_error[k] * expected_std);
  }
  const double difference_error = std::hypot(relative_error[0], relative_error[1]) * expected_std;
  EXPECT_NEAR(measured[0], measured[1], kSigmas * difference_error);

  // Whereas the per-step hold's std grows like sqrt(h): at 10 ms it is sqrt(10) times larger.
  params.noise = CurrentParams::Noise::per_step_hold;
  EXPECT_NEAR(stationary_speed_std(params, 1e-2) / stationary_speed_std(params, 1e-3),
              std::sqrt(10.0), 1e-4);
}

TEST(GaussMarkovCurrent, DirectionIsAUnitVector) {
  CurrentParams params;
  params.initial_speed = 1.0;
  GaussMarkovCurrent current(params);
  const double r = 1.0 / std::sqrt(2.0);
  EXPECT_NEAR((current.direction_w() - Eigen::Vector3d(r, r, 0.0)).norm(), 0.0, 1e-15);
  for (int i = 0; i < 100; ++i) {
    const double held = i == 0 ? params.initial_speed : current.speed();
    const Eigen::Vector3d v = current.update(i * 1e-3, 1e-3);
    ASSERT_NEAR(v.norm(), std::abs(held), 1e-14);  // |v_c| = |Vc| (equations.md §3)
  }
  params.direction_w = Eigen::Vector3d(0.0, 0.0, 5.0);
  EXPECT_EQ(GaussMarkovCurrent(params).direction_w(), Eigen::Vector3d(0.0, 0.0, 1.0));
}

TEST(GaussMarkovCurrent, InvalidParamsThrowNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CurrentParams p;
  p.mu_c = 0.0;
  EXPECT_EQ(message_of(p), "current: mu_c must be finite and > 0, got 0");
  p = CurrentParams{};
  p.mu_c = -2.0;
  EXPECT_NE(message_of(p).find("mu_c"), std::string::npos);
  p = CurrentParams{};
  p.w_std = -0.5;
  EXPECT_NE(message_of(p).find("w_std must be finite and >= 0, got -0.5"), std::string::npos);
  p = CurrentParams{};
  p.w_mean = nan;
  EXPECT_NE(message_of(p).find("w_mean"), std::string::npos);
  p = CurrentParams{};
  p.direction_w = Eigen::Vector3d::Zero();
  EXPECT_NE(message_of(p).find("direction_w must be finite and non-zero, got (0, 0, 0)"),
            std::string::npos);
  p = CurrentParams{};
  p.direction_w = Eigen::Vector3d(1.0, nan, 0.0);
  EXPECT_NE(message_of(p).find("direction_w"), std::string::npos);
  p = CurrentParams{};
  p.initial_speed = nan;
  EXPECT_NE(message_of(p).find("initial_speed"), std::string::npos);
  p = CurrentParams{};
  p.switch_on_time = std::numeric_limits<double>::infinity();
  EXPECT_NE(message_of(p).find("switch_on_time"), std::string::npos);

  GaussMarkovCurrent current{CurrentParams{}};
  EXPECT_THROW((void)current.update(0.0, 0.0), std::invalid_argument);
  EXPECT_THROW((void)current.update(0.0, -1e-3), std::invalid_argument);
  EXPECT_THROW((void)current.update(nan, 1e-3), std::invalid_argument);
}

TEST(GaussMarkovCurrent, UpdateDoesNotAllocate) {
  for (const auto noise :
       {CurrentParams::Noise::per_step_hold, CurrentParams::Noise::white_noise_consistent}) {
    CurrentParams params;
    params.noise = noise;
    params.switch_on_time = 0.05;
    GaussMarkovCurrent current(params);
    double sum = 0.0;
    const std::size_t before = g_allocation_count;
    for (int i = 0; i < 100; ++i) sum += current.update(i * 1e-3, 1e-3).sum();
    EXPECT_EQ(g_allocation_count - before, 0u);
    EXPECT_TRUE(std::isfinite(sum));
    EXPECT_TRUE(current.switched_on());
  }
  // The counter does see allocations (so the check above is not vacuous).
  const std::size_t before = g_allocation_count;
  // (A direct call: new-expressions and std::allocator may be elided by the compiler.)
  ::operator delete(::operator new(16));
  const std::size_t probed = g_allocation_count;
  EXPECT_GT(probed, before);
}

}  // namespace
}  // namespace remora
