// One row of a campaign's runs.csv as typed values (docs/campaign.md, "runs.csv"): what the
// summary, the figures and the paper's report read of each run.
#pragma once

#include <array>
#include <limits>
#include <map>
#include <string>

#include "remora/app/indicators.h"

namespace remora {

/// The indicators drawn as box plots (runs.csv column names): kCampaignHeadlineIndicators.
inline constexpr std::array<const char*, kCampaignHeadlineIndicators.size()>
    kCampaignBoxIndicators = {kCampaignHeadlineIndicators[0]->key,
                              kCampaignHeadlineIndicators[1]->key,
                              kCampaignHeadlineIndicators[2]->key};

/// One row of runs.csv: what the summary, the figures and the report read of a run.
struct CampaignRow {
  int line = 0;  // in runs.csv (1: the header)
  long run = 0;
  int sign = 0;
  std::string controller, mode, outcome;
  double end_time = 0.0, margin_min = 0.0, margin_yaw = 0.0;
  bool predicted_divergence = false;
  /// The divergence prediction's verdict (`prediction`: diverges, survives, marginal; empty in
  /// a runs.csv written before the column) and when the early warning fired (`early_warning`;
  /// NaN: it did not, or no such column).
  std::string prediction;
  double early_warning = std::numeric_limits<double>::quiet_NaN();
  std::array<double, kCampaignBoxIndicators.size()> indicators{};
  /// Every field of the row that reads as a number (nan and inf included), by column name.
  std::map<std::string, double> numbers;
  /// numbers.at(column), or NaN when the row has no such number.
  double number(const std::string& column) const {
    const auto it = numbers.find(column);
    return it == numbers.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
  }
  /// The group's mode as summary.json names it: `uniform+` / `uniform-` by sign, else the mode.
  std::string mode_label() const;
};

}  // namespace remora
