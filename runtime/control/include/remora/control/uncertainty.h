// Parametric uncertainty of the plant (equations.md §6, paper §5.1): every parameter of the plant
// is multiplied by 1 + r s, r = 0.15, s = ±1 drawn per parameter from a seed ("increased or
// decreased arbitrarily by 15 %"), or s uniform in [-1, 1] as an option. The controller keeps
// the nominal values.
//
// Which parameters: every field of the generated Params (for_each order), and the thruster
// angles. A thruster direction is not scaled component by component: that would change |d| (a
// thrust gain error, not an angle error), and "±15 % of alpha_i" (Table 1) is an angle. A
// thruster whose direction has a horizontal part has its azimuth alpha = atan2(d_y, d_x)
// multiplied by its factor (drawn in the `<thruster>_d_x` slot), d_z and |d| kept; a vertical
// thruster (no azimuth) keeps its direction. Thruster positions (Table 1's b_si, b_dj) are
// perturbed component by component. Everything else is too, rho, g and volume included (each
// independently: weight and buoyancy then no longer balance to the nominal 0.8 N). Zero-valued
// parameters stay zero (0 × factor), e.g. r_B and the zero linear damping terms.
//
// Three readings of "increased or decreased arbitrarily by 15 %" (equations.md §6), Mode:
//   per_parameter  s = ±1 drawn for each parameter (the default),
//   uniform        one s = +1 or -1 for every parameter of the run (`sign`, or drawn),
//   uniform_range  s uniform in [-1, 1) for each parameter.
//
// Reproducibility: one value is drawn from std::mt19937_64(seed) for EVERY parameter in
// declaration order, including those it is not applied to, so a parameter's factor depends only
// on the seed and its index. The draw uses the raw 64-bit output (sign: the top bit; uniform:
// the top 53 bits), not std::uniform_real_distribution (implementation-defined), so the same
// seed gives the same draw with any standard library.
//
// Control library: links fmt only.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace remora {

struct UncertaintyParams {
  enum class Mode {
    per_parameter,  // s = ±1 per parameter: factor 1 - relative or 1 + relative (equations.md §6)
    uniform,        // one s = ±1 for every parameter of the run (`sign`; 0: drawn)
    uniform_range,  // s uniform in [-1, 1) per parameter: factor in [1 - r, 1 + r)
  };
  double relative = 0.15;  // r, finite, in [0, 1): a factor must stay positive
  Mode mode = Mode::per_parameter;
  int sign = 0;            // uniform: +1 or -1; 0 draws it from the seed (the first draw's top bit)
  std::uint64_t seed = 1;  // seeds std::mt19937_64
  bool enabled = true;     // false: the nominal parameters, factor 1, nothing drawn
};

/// "per_parameter", "uniform", "uniform_range".
[[nodiscard]] const char* to_string(UncertaintyParams::Mode mode) noexcept;

/// How a draw applies to one parameter.
enum class Perturbation {
  scaled,   // perturbed = nominal * factor
  azimuth,  // a direction component of a thruster whose azimuth was scaled by the factor
  fixed,    // not perturbed (a vertical thruster's direction, or uncertainty disabled)
};

/// "scaled", "azimuth", "fixed".
[[nodiscard]] const char* to_string(Perturbation how) noexcept;

/// One parameter of a draw.
struct ParameterDraw {
  std::string name;
  double nominal = 0.0;
  double factor = 1.0;     // the factor drawn for it (for a direction: its thruster's angle's)
  double perturbed = 0.0;  // nominal * factor when scaled; the new component when azimuth
  Perturbation how = Perturbation::scaled;
};

/// One thruster angle of a draw: the azimuth alpha = atan2(d_y, d_x) of Table 1 [rad].
struct AngleDraw {
  std::string thruster;
  double nominal = 0.0;  // [rad]
  double factor = 1.0;
  double perturbed = 0.0;  // nominal * factor [rad]
};

template <class Params>
struct PerturbedParams {
  Params params;                    // the perturbed plant parameters
  std::vector<ParameterDraw> draw;  // one entry per parameter, in for_each order
  std::vector<AngleDraw> angles;    // one per thruster with an azimuth, in for_each order
  int sign = 0;                     // the run's s in uniform mode, else 0
};

/// Checks the uncertainty's settings.
/// @param params the relative size, the mode, the sign and the seed.
/// @throws std::invalid_argument naming the field and value when relative is not finite or not
///   in [0, 1).
void validate(const UncertaintyParams& params);

/// Whether a generated parameter name is a thruster direction component: the generator names
/// them `<thruster>_d_x`, `_d_y`, `_d_z` (runtime/vehicle_file/src/vehicle_file.cpp); no fixed
/// parameter name ends that way.
[[nodiscard]] bool is_thruster_direction_component(std::string_view name) noexcept;

/// The run's s in uniform mode: `params.sign` when it is ±1, else drawn from the seed (the top
/// bit of the first value of std::mt19937_64(seed)). 0 in the other modes or when disabled.
[[nodiscard]] int uniform_sign(const UncertaintyParams& params);

/// `count` factors 1 + relative s from std::mt19937_64(seed), one draw each (see the top of this
/// file). All 1 when disabled.
/// @param params the relative size, the mode, the sign and the seed.
/// @param count how many factors.
/// @return the factors, in draw order.
/// @throws std::invalid_argument for invalid params (see validate).
[[nodiscard]] std::vector<double> draw_factors(const UncertaintyParams& params, std::size_t count);

/// The perturbed parameters and the draw (equations.md §6): scaled parameters, thruster azimuths
/// perturbed as angles (the top of this file); zero parameters stay zero. The same nominal and
/// seed give the same result.
/// @param nominal the vehicle's nominal parameters.
/// @param uncertainty the relative size, the mode, the sign and the seed.
/// @return the perturbed parameters, each parameter's and each thruster angle's factor, and s.
/// @throws std::invalid_argument for invalid uncertainty settings (see validate).
template <class Params>
[[nodiscard]] PerturbedParams<Params> perturb_parameters(const Params& nominal,
                                                         const UncertaintyParams& uncertainty) {
  std::vector<std::string> names;
  std::vector<double> values;
  nominal.for_each([&](std::string_view name, const double& value) {
    names.emplace_back(name);
    values.push_back(value);
  });
  const std::vector<double> factors = draw_factors(uncertainty, names.size());

  PerturbedParams<Params> result{nominal, {}, {}, uniform_sign(uncertainty)};
  result.draw.reserve(names.size());
  std::vector<double> perturbed = values;
  std::vector<Perturbation> how(names.size(), Perturbation::scaled);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!is_thruster_direction_component(names[i])) {
      perturbed[i] = values[i] * factors[i];  // equations.md §6: 0 stays 0
      continue;
    }
    how[i] = Perturbation::fixed;
    if (names[i].compare(names[i].size() - 4, 4, "_d_x") != 0) continue;
    // The thruster's direction: <t>_d_x, <t>_d_y, <t>_d_z, in that order (the generator's).
    if (i + 2 >= names.size()) continue;
    const std::string thruster = names[i].substr(0, names[i].size() - 4);
    if (names[i + 1] != thruster + "_d_y" || names[i + 2] != thruster + "_d_z") continue;
    const double d_x = values[i], d_y = values[i + 1];
    const double horizontal = std::hypot(d_x, d_y);
    if (!(horizontal > 1e-12) || !uncertainty.enabled) continue;  // vertical: no azimuth
    const double alpha = std::atan2(d_y, d_x);
    const double alpha_perturbed = alpha * factors[i];  // Table 1's ±15 % of alpha_i
    perturbed[i] = horizontal * std::cos(alpha_perturbed);
    perturbed[i + 1] = horizontal * std::sin(alpha_perturbed);
    how[i] = how[i + 1] = Perturbation::azimuth;
    result.angles.push_back({thruster, alpha, factors[i], alpha_perturbed});
  }
  std::size_t i = 0;
  result.params.for_each([&](std::string_view, double& value) {
    value = perturbed[i];
    double factor = factors[i];
    if (how[i] == Perturbation::fixed) factor = 1.0;
    if (is_thruster_direction_component(names[i]) && how[i] != Perturbation::fixed) {
      const std::size_t x = names[i].back() == 'x' ? i : i - 1;  // the angle's slot, <t>_d_x
      factor = factors[x];
    }
    result.draw.push_back({names[i], values[i], factor, perturbed[i], how[i]});
    ++i;
  });
  return result;
}

}  // namespace remora
