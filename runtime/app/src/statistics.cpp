#include "remora/app/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace remora {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

std::pair<double, double> wilson_interval(long successes, long n) {
  if (n <= 0) return {0.0, 1.0};
  constexpr double z = 1.959963984540054;  // the 97.5 % quantile of the standard normal
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double denominator = 1.0 + z * z / nn;
  const double centre = (p + z * z / (2.0 * nn)) / denominator;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn)) / denominator;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return sorted[below] + fraction * (sorted[above] - sorted[below]);
}

Distribution describe(std::vector<double> values) {
  Distribution d;
  d.n = static_cast<long>(values.size());
  if (values.empty()) {
    d.mean = d.std = d.median = d.p5 = d.p95 = d.worst = kNaN;
    return d;
  }
  std::sort(values.begin(), values.end());
  d.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(d.n);
  double squares = 0.0;
  for (double v : values) squares += (v - d.mean) * (v - d.mean);
  d.std = d.n > 1 ? std::sqrt(squares / static_cast<double>(d.n - 1)) : 0.0;
  d.median = quantile_of_sorted(values, 0.5);
  d.p5 = quantile_of_sorted(values, 0.05);
  d.p95 = quantile_of_sorted(values, 0.95);
  d.worst = values.back();
  return d;
}

std::pair<double, double> bootstrap_mean_interval(const std::vector<double>& values,
                                                  std::uint64_t seed, int resamples) {
  if (values.empty()) return {kNaN, kNaN};
  std::mt19937_64 rng(seed);
  const std::uint64_t n = values.size();
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (double& mean : means) {
    double sum = 0.0;
    for (std::uint64_t k = 0; k < n; ++k) {
      std::uint64_t bits = rng();
      while (bits >= limit) bits = rng();  // rejection: every index equally likely
      sum += values[static_cast<std::size_t>(bits % n)];
    }
    mean = sum / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  return {quantile_of_sorted(means, 0.025), quantile_of_sorted(means, 0.975)};
}

}  // namespace remora
