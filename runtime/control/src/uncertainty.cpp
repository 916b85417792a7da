#include "remora/control/uncertainty.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

namespace remora {

void validate(const UncertaintyParams& params) {
  if (!(std::isfinite(params.relative) && params.relative >= 0.0 && params.relative < 1.0)) {
    throw std::invalid_argument(
        fmt::format("uncertainty: relative must be finite and in [0, 1), got {}", params.relative));
  }
  using Mode = UncertaintyParams::Mode;
  if (params.mode != Mode::per_parameter && params.mode != Mode::uniform &&
      params.mode != Mode::uniform_range) {
    throw std::invalid_argument(
        fmt::format("uncertainty: mode must be per_parameter, uniform or uniform_range, got {}",
                    static_cast<int>(params.mode)));
  }
  if (params.sign != 0 && params.sign != 1 && params.sign != -1) {
    throw std::invalid_argument(
        fmt::format("uncertainty: sign must be +1, -1 or 0 (drawn), got {}", params.sign));
  }
}

const char* to_string(UncertaintyParams::Mode mode) noexcept {
  switch (mode) {
    case UncertaintyParams::Mode::per_parameter: return "per_parameter";
    case UncertaintyParams::Mode::uniform: return "uniform";
    case UncertaintyParams::Mode::uniform_range: return "uniform_range";
  }
  return "?";
}

const char* to_string(Perturbation how) noexcept {
  switch (how) {
    case Perturbation::scaled: return "scaled";
    case Perturbation::azimuth: return "azimuth";
    case Perturbation::fixed: return "fixed";
  }
  return "?";
}

int uniform_sign(const UncertaintyParams& params) {
  if (!params.enabled || params.mode != UncertaintyParams::Mode::uniform) return 0;
  if (params.sign == 1 || params.sign == -1) return params.sign;
  std::mt19937_64 rng(params.seed);
  return (rng() >> 63) != 0 ? 1 : -1;
}

bool is_thruster_direction_component(std::string_view name) noexcept {
  constexpr std::string_view kSuffixes[] = {"_d_x", "_d_y", "_d_z"};
  for (const std::string_view suffix : kSuffixes) {
    if (name.size() > suffix.size() && name.substr(name.size() - suffix.size()) == suffix) {
      return true;
    }
  }
  return false;
}

std::vector<double> draw_factors(const UncertaintyParams& params, std::size_t count) {
  validate(params);
  std::vector<double> factors(count, 1.0);
  if (!params.enabled) return factors;
  const int run_sign = uniform_sign(params);
  std::mt19937_64 rng(params.seed);
  for (double& factor : factors) {
    const std::uint64_t bits = rng();
    double s = 0.0;
    if (params.mode == UncertaintyParams::Mode::uniform) {
      s = run_sign;  // equations.md §6, the one-sign reading
    } else if (params.mode == UncertaintyParams::Mode::per_parameter) {
      s = (bits >> 63) != 0 ? 1.0 : -1.0;  // equations.md §6: s = ±1, the top bit
    } else {
      // The top 53 bits as a double in [0, 1) (exact), mapped to [-1, 1).
      const double unit = static_cast<double>(bits >> 11) * 0x1.0p-53;
      s = 2.0 * unit - 1.0;
    }
    factor = 1.0 + params.relative * s;
  }
  return factors;
}

}  // namespace remora
