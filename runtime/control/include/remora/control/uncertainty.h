// Parametric uncertainty of the plant (spec §6, paper §5.1): every parameter of the plant is
// multiplied by 1 + r s, r = 0.15, s = ±1 drawn per parameter from a seed ("increased or
// decreased arbitrarily by 15 %"), or s uniform in [-1, 1] as an option. The controller keeps
// the nominal values.
//
// Which parameters: every field of the generated Params (for_each order) EXCEPT the thruster
// direction components `<thruster>_d_x/_d_y/_d_z`. The paper perturbs the angles alpha_i of
// Table 1, not the components of the unit vector [cos a, sin a, 0]; scaling the components
// independently would change the thrust magnitude |d| (a 6×6 allocation error of up to 15 % in
// gain, not in angle), which is not what "±15 % of alpha" means, and vertical thrusters have no
// alpha at all. Kept simple: directions are untouched. Thruster positions (Table 1's b_si, b_dj)
// are perturbed component by component. Everything else is too, rho, g and volume included
// (each independently, as the spec says "every Table 1 parameter": weight and buoyancy then no
// longer balance to the nominal 0.8 N). Zero-valued parameters stay zero (0 × factor), e.g.
// r_B and the zero linear damping terms of the seed vehicle.
//
// Reproducibility: one value is drawn from std::mt19937_64(seed) for EVERY parameter in
// declaration order, including those it is not applied to, so a parameter's factor depends only
// on the seed and its index. The draw uses the raw 64-bit output (sign: the top bit; uniform:
// the top 53 bits), not std::uniform_real_distribution (implementation-defined), so the same
// seed gives the same draw with any standard library.
//
// Runtime code: links fmt only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace remora {

struct UncertaintyParams {
  enum class Draw {
    sign,     // s = ±1: factor 1 - relative or 1 + relative (spec §6)
    uniform,  // s uniform in [-1, 1): factor in [1 - relative, 1 + relative)
  };
  double relative = 0.15;  // r, finite, in [0, 1): a factor must stay positive
  Draw draw = Draw::sign;
  std::uint64_t seed = 1;  // seeds std::mt19937_64
  bool enabled = true;     // false: the nominal parameters, factor 1, nothing drawn
};

/// One parameter of a draw.
struct ParameterDraw {
  std::string name;
  double nominal = 0.0;
  double factor = 1.0;     // 1 for parameters that are not perturbed (directions, disabled)
  double perturbed = 0.0;  // nominal * factor
};

template <class Params>
struct PerturbedParams {
  Params params;                    // the perturbed plant parameters
  std::vector<ParameterDraw> draw;  // one entry per parameter, in for_each order
};

/// Throws std::invalid_argument naming the field and value when relative is not finite or not in
/// [0, 1).
void validate(const UncertaintyParams& params);

/// Whether a generated parameter name is a thruster direction component: the generator names
/// them `<thruster>_d_x`, `_d_y`, `_d_z` (generator/vehicle_file.cpp); no fixed parameter name
/// ends that way.
[[nodiscard]] bool is_thruster_direction_component(std::string_view name) noexcept;

/// `count` factors 1 + relative s from std::mt19937_64(seed), one draw each (see the top of this
/// file). All 1 when disabled. Validates `params`.
[[nodiscard]] std::vector<double> draw_factors(const UncertaintyParams& params, std::size_t count);

/// The perturbed parameters and the draw (spec §6). Directions keep factor 1; zero parameters
/// stay zero. The same nominal and seed give the same result. Validates `uncertainty`.
template <class Params>
[[nodiscard]] PerturbedParams<Params> perturb_parameters(const Params& nominal,
                                                         const UncertaintyParams& uncertainty) {
  std::size_t count = 0;
  nominal.for_each([&](std::string_view, const double&) { ++count; });
  const std::vector<double> factors = draw_factors(uncertainty, count);

  PerturbedParams<Params> result{nominal, {}};
  result.draw.reserve(count);
  std::size_t i = 0;
  result.params.for_each([&](std::string_view name, double& value) {
    const double factor = is_thruster_direction_component(name) ? 1.0 : factors[i];
    const double nominal_value = value;
    value = nominal_value * factor;  // spec §6: 0 stays 0
    result.draw.push_back({std::string(name), nominal_value, factor, value});
    ++i;
  });
  return result;
}

}  // namespace remora
