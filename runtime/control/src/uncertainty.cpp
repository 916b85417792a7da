#include "remora/control/uncertainty.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

namespace remora {

void validate(const UncertaintyParams& params) {
  if (!(std::isfinite(params.relative) && params.relative >= 0.0 && params.relative < 1.0)) {
    throw std::invalid_argument(fmt::format(
        "uncertainty: relative must be finite and in [0, 1), got {}", params.relative));
  }
  if (params.draw != UncertaintyParams::Draw::sign &&
      params.draw != UncertaintyParams::Draw::uniform) {
    throw std::invalid_argument(fmt::format("uncertainty: draw must be sign or uniform, got {}",
                                            static_cast<int>(params.draw)));
  }
}

bool is_thruster_direction_component(std::string_view name) noexcept {
  constexpr std::string_view kSuffixes[] = {"_d_x", "_d_y", "_d_z"};
  for (const std::string_view suffix : kSuffixes) {
    if (name.size() > suffix.size() &&
        name.substr(name.size() - suffix.size()) == suffix) {
      return true;
    }
  }
  return false;
}

std::vector<double> draw_factors(const UncertaintyParams& params, std::size_t count) {
  validate(params);
  std::vector<double> factors(count, 1.0);
  if (!params.enabled) return factors;
  std::mt19937_64 rng(params.seed);
  for (double& factor : factors) {
    const std::uint64_t bits = rng();
    double s = 0.0;
    if (params.draw == UncertaintyParams::Draw::sign) {
      s = (bits >> 63) != 0 ? 1.0 : -1.0;  // spec §6: s = ±1, the top bit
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
