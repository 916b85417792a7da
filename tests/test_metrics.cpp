// Indicators (equations.md §7): hand-computed integrals, RMS, kurtosis and total variation;
// validation; no allocation in add().
#include "remora/control/metrics.h"

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "allocation_counter.h"  // replaces operator new: one per test program

namespace remora {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// Sums of a few hundred terms of exact decimal values: rounding stays far below this.
constexpr double kTol = 1e-10;

Vector6d sigma_of(double a, double b, double c) {
  Vector6d s;
  s << a, b, c, 0.0, 0.0, 0.0;
  return s;
}

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

// tau = (3,4): |tau| = 5; sigma = (1,2,2,0,0,0): |sigma| = 3; h = 0.01, 500 steps: T = 5 s.
TEST(Indicators, ConstantSignals) {
  Indicators indicators(2);
  const Eigen::VectorXd tau = vec({3.0, 4.0});
  const Vector6d sigma = sigma_of(1.0, 2.0, 2.0);
  const double h = 0.01;
  for (int i = 0; i < 500; ++i) {
    indicators.add(i * h, h, tau, sigma, i == 123 ? 0.75 : 0.1 * (i % 5));  // max 0.75
  }
  const IndicatorSummary s = indicators.summary();
  EXPECT_EQ(s.sample_count, 500u);
  EXPECT_NEAR(s.duration, 5.0, kTol);
  EXPECT_EQ(s.start_time, 0.0);
  EXPECT_NEAR(s.end_time, 5.0, kTol);
  EXPECT_NEAR(s.tau_norm_integral, 25.0, kTol);           // 5 N x 5 s
  EXPECT_NEAR(s.tau_norm_squared_integral, 125.0, kTol);  // 25 N^2 x 5 s
  EXPECT_NEAR(s.sigma_norm_integral, 15.0, kTol);         // 3 x 5 s
  EXPECT_NEAR(s.sigma_norm_rms, 3.0, kTol);
  EXPECT_EQ(s.tau_total_variation_rate, 0.0);
  EXPECT_TRUE(std::isnan(s.tau_norm_kurtosis_pearson));  // constant |tau|: m2 = 0, undefined
  EXPECT_TRUE(std::isnan(s.tau_norm_kurtosis_excess));
  EXPECT_DOUBLE_EQ(s.max_cross_track_error, 0.75);
}

// |tau| = 1, 2, 3, 4, 100: mean 22, deviations -21 -20 -19 -18 78;
// m2 = 7610/5 = 1522, m4 = 37604834/5; kurtosis = 5 * 37604834 / 7610^2 = 18802417/5791210.
TEST(Indicators, KurtosisOfASmallSample) {
  constexpr double kPearson = 18802417.0 / 5791210.0;  // 3.2467164893...
  const double values[] = {1.0, 2.0, 3.0, 4.0, 100.0};

  Indicators scalar(1);
  for (int i = 0; i < 5; ++i) scalar.add(i * 0.1, 0.1, vec({values[i]}), Vector6d::Zero(), 0.0);
  const IndicatorSummary s = scalar.summary();
  EXPECT_NEAR(s.tau_norm_kurtosis_pearson, kPearson, 1e-13);
  EXPECT_NEAR(s.tau_norm_kurtosis_pearson, 3.2467164893001637, 1e-13);
  EXPECT_NEAR(s.tau_norm_kurtosis_excess, kPearson - 3.0, 1e-13);
  EXPECT_NEAR(s.tau_norm_integral, 110.0 * 0.1, kTol);

  // The norm is what counts: tau = x (0.6, -0.8) has |tau| = x.
  Indicators vector(2);
  for (int i = 0; i < 5; ++i) {
    vector.add(i * 0.1, 0.1, vec({0.6 * values[i], -0.8 * values[i]}), Vector6d::Zero(), 0.0);
  }
  EXPECT_NEAR(vector.summary().tau_norm_kurtosis_pearson, kPearson, 1e-12);

  // Numerically sound: the same sample offset by 1e9 (raw-moment formulas lose every digit).
  Indicators offset(1);
  for (int i = 0; i < 5; ++i)
    offset.add(i * 0.1, 0.1, vec({1e9 + values[i]}), Vector6d::Zero(), 0.0);
  EXPECT_NEAR(offset.summary().tau_norm_kurtosis_pearson, kPearson, 1e-6);
}

// A symmetric two-point distribution (|tau| alternating 1, 3) has kurtosis 1 (excess -2).
TEST(Indicators, KurtosisOfATwoPointDistribution) {
  Indicators indicators(1);
  for (int i = 0; i < 1000; ++i) {
    indicators.add(i * 1e-3, 1e-3, vec({i % 2 == 0 ? 1.0 : 3.0}), Vector6d::Zero(), 0.0);
  }
  EXPECT_NEAR(indicators.summary().tau_norm_kurtosis_pearson, 1.0, 1e-12);
  EXPECT_NEAR(indicators.summary().tau_norm_kurtosis_excess, -2.0, 1e-12);
}

// tau = (2,-1) for 5 steps, (-2,1) for 5 steps, 4 periods, h = 0.01: T = 0.4 s, 7 switches of
// 1-norm |4| + |2| = 6: total variation 42, rate 105 N/s. |tau| = sqrt(5) throughout.
TEST(Indicators, TotalVariationOfASquareWave) {
  Indicators indicators(2);
  const Eigen::VectorXd high = vec({2.0, -1.0});
  const Eigen::VectorXd low = vec({-2.0, 1.0});
  for (int i = 0; i < 40; ++i) {
    indicators.add(i * 0.01, 0.01, (i / 5) % 2 == 0 ? high : low, sigma_of(0.0, 0.0, 1.0), 0.0);
  }
  const IndicatorSummary s = indicators.summary();
  EXPECT_NEAR(s.duration, 0.4, kTol);
  EXPECT_NEAR(s.tau_total_variation_rate, 105.0, 1e-9);
  EXPECT_NEAR(s.tau_norm_integral, std::sqrt(5.0) * 0.4, kTol);
  EXPECT_NEAR(s.tau_norm_squared_integral, 5.0 * 0.4, kTol);
  EXPECT_NEAR(s.sigma_norm_rms, 1.0, kTol);
}

// Rectangle rule with each sample's own step: tau = 1 over 0.1 s, then 2 over 0.3 s.
// int |tau| = 0.7, int |tau|^2 = 1.3; sigma 1 then 3: int = 1.0, rms = sqrt((0.1 + 2.7)/0.4).
TEST(Indicators, RectangleRuleWithUnequalSteps) {
  Indicators indicators(1);
  indicators.add(2.0, 0.1, vec({1.0}), sigma_of(1.0, 0.0, 0.0), 0.0);
  indicators.add(2.1, 0.3, vec({-2.0}), sigma_of(0.0, -3.0, 0.0), 0.0);
  const IndicatorSummary s = indicators.summary();
  EXPECT_NEAR(s.duration, 0.4, 1e-15);
  EXPECT_DOUBLE_EQ(s.start_time, 2.0);
  EXPECT_NEAR(s.end_time, 2.4, 1e-15);
  EXPECT_NEAR(s.tau_norm_integral, 0.7, 1e-15);
  EXPECT_NEAR(s.tau_norm_squared_integral, 1.3, 1e-15);
  EXPECT_NEAR(s.sigma_norm_integral, 1.0, 1e-15);
  EXPECT_NEAR(s.sigma_norm_rms, std::sqrt(2.8 / 0.4), 1e-14);
  EXPECT_NEAR(s.tau_total_variation_rate, 3.0 / 0.4, 1e-14);
}

TEST(Indicators, EmptyAndReset) {
  Indicators indicators(3);
  IndicatorSummary s = indicators.summary();
  EXPECT_EQ(s.sample_count, 0u);
  EXPECT_EQ(s.duration, 0.0);
  EXPECT_EQ(s.tau_norm_integral, 0.0);
  EXPECT_TRUE(std::isnan(s.sigma_norm_rms));
  EXPECT_TRUE(std::isnan(s.tau_total_variation_rate));
  EXPECT_TRUE(std::isnan(s.tau_norm_kurtosis_pearson));

  indicators.add(0.0, 0.5, vec({1.0, 2.0, 2.0}), sigma_of(1.0, 0.0, 0.0), 2.0);
  indicators.add(0.5, 0.5, vec({0.0, 0.0, 0.0}), sigma_of(1.0, 0.0, 0.0), 1.0);
  s = indicators.summary();
  EXPECT_NEAR(s.tau_norm_integral, 1.5, 1e-15);
  EXPECT_NEAR(s.tau_total_variation_rate, 5.0, 1e-15);
  indicators.reset();
  s = indicators.summary();
  EXPECT_EQ(s.sample_count, 0u);
  EXPECT_EQ(s.tau_norm_integral, 0.0);
  EXPECT_EQ(s.max_cross_track_error, 0.0);
  // After reset the first sample has no predecessor: no total variation from the old samples.
  indicators.add(0.0, 1.0, vec({1.0, 0.0, 0.0}), sigma_of(0.0, 0.0, 0.0), 0.0);
  EXPECT_EQ(indicators.summary().tau_total_variation_rate, 0.0);
}

TEST(Indicators, NaNCrossTrackErrorIsNotHidden) {
  Indicators indicators(1);
  indicators.add(0.0, 0.1, vec({1.0}), Vector6d::Zero(), 0.5);
  indicators.add(0.1, 0.1, vec({1.0}), Vector6d::Zero(), std::numeric_limits<double>::quiet_NaN());
  indicators.add(0.2, 0.1, vec({1.0}), Vector6d::Zero(), 2.0);
  EXPECT_TRUE(std::isnan(indicators.summary().max_cross_track_error));
}

// The cross-track error (to the route) and the distance to the active segment's line are two
// maxima, each of its own samples; the five-argument add() gives both the same sample.
TEST(Indicators, CrossTrackErrorAndActiveLineDistanceAreSeparateMaxima) {
  Indicators indicators(1);
  indicators.add(0.0, 0.1, vec({1.0}), Vector6d::Zero(), 0.2, 0.9);
  indicators.add(0.1, 0.1, vec({1.0}), Vector6d::Zero(), 0.3, 0.1);
  EXPECT_EQ(indicators.summary().max_cross_track_error, 0.3);
  EXPECT_EQ(indicators.summary().max_active_line_distance, 0.9);
  indicators.add(0.2, 0.1, vec({1.0}), Vector6d::Zero(), 1.5);
  EXPECT_EQ(indicators.summary().max_cross_track_error, 1.5);
  EXPECT_EQ(indicators.summary().max_active_line_distance, 1.5);
  indicators.add(0.3, 0.1, vec({1.0}), Vector6d::Zero(), 0.0,
                 std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(indicators.summary().max_cross_track_error, 1.5);
  EXPECT_TRUE(std::isnan(indicators.summary().max_active_line_distance));
}

TEST(Indicators, Validation) {
  try {
    Indicators bad(0);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "indicators: tau_size must be >= 1, got 0");
  }
  Indicators indicators(6);
  try {
    indicators.add(0.0, 1e-3, vec({1.0, 2.0}), Vector6d::Zero(), 0.0);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "indicators: tau must have 6 values, got 2");
  }
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(6);
  EXPECT_THROW(indicators.add(0.0, 0.0, tau, Vector6d::Zero(), 0.0), std::invalid_argument);
  EXPECT_THROW(
      indicators.add(0.0, std::numeric_limits<double>::quiet_NaN(), tau, Vector6d::Zero(), 0.0),
      std::invalid_argument);
  EXPECT_EQ(indicators.sample_count(), 0u);
}

TEST(Indicators, AddDoesNotAllocate) {
  Indicators indicators(6);
  Eigen::VectorXd tau(6);  // allocated before the measured window
  Eigen::Matrix<double, 6, 1> tau_fixed;
  const std::size_t before = g_allocation_count;
  for (int i = 0; i < 200; ++i) {
    tau.setConstant(std::sin(0.1 * i));
    tau_fixed.setConstant(std::cos(0.1 * i));
    indicators.add(i * 1e-3, 1e-3, tau, sigma_of(0.1 * i, 0.0, 0.0), 0.01 * i);
    indicators.add(i * 1e-3, 1e-3, tau_fixed, sigma_of(0.1 * i, 0.0, 0.0), 0.01 * i);
  }
  const IndicatorSummary s = indicators.summary();
  EXPECT_EQ(g_allocation_count - before, 0u);
  EXPECT_EQ(s.sample_count, 400u);
  EXPECT_TRUE(std::isfinite(s.tau_norm_kurtosis_pearson));
  // The counter does see allocations (so the check above is not vacuous).
  const std::size_t after = g_allocation_count;
  // (A direct call: new-expressions and std::allocator may be elided by the compiler.)
  ::operator delete(::operator new(16));
  const std::size_t probed = g_allocation_count;
  EXPECT_GT(probed, after);
}

}  // namespace
}  // namespace remora
