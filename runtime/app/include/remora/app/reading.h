// A reading of the paper's "increased or decreased arbitrarily by 15 %" (scenario.h,
// `uncertainty.mode`) and its labels. The one rule of both labels: the uniform mode is told
// apart by its sign s, every other mode by its name alone.
#pragma once

#include <optional>
#include <string>

#include "remora/control/uncertainty.h"

namespace remora {

/// The scenario files' own reading, `per_parameter` (sign = 0), or `uniform` with one sign
/// s = +1 or s = -1 for every parameter.
struct Reading {
  UncertaintyParams::Mode mode = UncertaintyParams::Mode::per_parameter;
  int sign = 0;
};

/// The group label of a campaign row's reading, as summary.json names it: "uniform+" and
/// "uniform-" by sign for the uniform mode, else the mode ("per_parameter", "uniform_range").
std::string campaign_mode_label(const std::string& mode, int sign);

/// The report's label: "per_parameter", "uniform, s = +1", "uniform, s = −1".
std::string reading_label(const Reading& reading);

/// The report's label of a summary.json group label (campaign_mode_label's inverse): "uniform+"
/// reads "uniform, s = +1"; any other label is shown as it is.
std::string reading_label_of_mode_label(const std::string& mode_label);

}  // namespace remora
