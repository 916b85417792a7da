// The enums the scenario files, the command line and runs.csv spell out, read back through their
// own to_string: each name is written once, beside its enum. A list here holds the values a
// reader accepts, in the order its messages list them.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "remora/app/runner.h"
#include "remora/app/scenario.h"
#include "remora/control/controller.h"
#include "remora/control/current.h"
#include "remora/control/damping_feedforward.h"
#include "remora/control/divergence_prediction.h"
#include "remora/control/plant.h"
#include "remora/control/uncertainty.h"

namespace remora {

inline constexpr std::array<UncertaintyParams::Mode, 3> kUncertaintyModes = {
    UncertaintyParams::Mode::per_parameter, UncertaintyParams::Mode::uniform,
    UncertaintyParams::Mode::uniform_range};
inline constexpr std::array<Integrator, 3> kIntegrators = {Integrator::rk4, Integrator::exponential,
                                                           Integrator::fixed_rk4};
inline constexpr std::array<DampingFeedforward, 5> kDampingFeedforwards = {
    DampingFeedforward::nominal, DampingFeedforward::guaranteed, DampingFeedforward::passive,
    DampingFeedforward::reference, DampingFeedforward::saturated};
inline constexpr std::array<CurrentCoupling, 2> kCurrentCouplings = {CurrentCoupling::relative,
                                                                     CurrentCoupling::damping_only};
inline constexpr std::array<CurrentFeedforward, 2> kCurrentFeedforwards = {
    CurrentFeedforward::none, CurrentFeedforward::measured};
inline constexpr std::array<RunOutcome, 5> kRunOutcomes = {
    RunOutcome::completed, RunOutcome::diverged, RunOutcome::singular, RunOutcome::too_stiff,
    RunOutcome::warned};
inline constexpr std::array<DivergenceVerdict, 3> kDivergenceVerdicts = {
    DivergenceVerdict::diverges, DivergenceVerdict::survives, DivergenceVerdict::marginal};

/// The value among `values` whose to_string is `name`, or nullopt.
template <class Enum, std::size_t N>
std::optional<Enum> from_name(const std::string& name, const std::array<Enum, N>& values) {
  for (const Enum value : values)
    if (name == to_string(value)) return value;
  return std::nullopt;
}

/// The names of `values`, in their order.
template <class Enum, std::size_t N>
std::vector<std::string> names(const std::array<Enum, N>& values) {
  std::vector<std::string> out;
  out.reserve(N);
  for (const Enum value : values) out.emplace_back(to_string(value));
  return out;
}

/// The names of `values` for a message: "a, b or c".
template <class Enum, std::size_t N>
std::string names_or(const std::array<Enum, N>& values) {
  std::string text;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) text += i + 1 < N ? ", " : " or ";
    text += to_string(values[i]);
  }
  return text;
}

}  // namespace remora
