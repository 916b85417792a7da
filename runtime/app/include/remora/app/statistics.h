// Statistics of a campaign's rows: the summaries `remora campaign` reports. Each is the
// textbook definition named in its comment, so that an independent computation on runs.csv
// (NumPy, awk) gives the same numbers.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace remora {

/// The Wilson score interval of a proportion `successes / n` at 95 % (z = 1.959964): (low,
/// high); (0, 1) when n = 0.
std::pair<double, double> wilson_interval(long successes, long n);

struct Distribution {
  long n = 0;
  double mean = 0.0;
  double std = 0.0;     // sample standard deviation (n - 1 in the denominator; 0 when n < 2)
  double median = 0.0;  // the quantiles interpolate linearly between order statistics
  double p5 = 0.0;      // (NumPy's default percentile, "linear" / R type 7)
  double p95 = 0.0;
  double worst = 0.0;  // the largest value (every indicator is a cost)
};

/// The distribution of `values` (NaN when empty).
Distribution describe(std::vector<double> values);

/// The q-quantile (0 <= q <= 1) of sorted values, linear interpolation (type 7).
double quantile_of_sorted(const std::vector<double>& sorted, double q);

/// A percentile-bootstrap 95 % interval of the mean of `values`: `resamples` resamples with
/// replacement drawn from std::mt19937_64(seed) (indices from the raw output, unbiased by
/// rejection), the 2.5 % and 97.5 % quantiles of their means. (NaN, NaN) when empty.
std::pair<double, double> bootstrap_mean_interval(const std::vector<double>& values,
                                                  std::uint64_t seed, int resamples = 2000);

}  // namespace remora
