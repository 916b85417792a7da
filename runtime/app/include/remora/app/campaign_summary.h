// The summary of a campaign (docs/campaign.md, "summary.json"): per controller and mode, the
// completion with its Wilson interval, the damping margin's prediction against the outcome and
// the indicators' distributions over the completed runs; the paired differences ASMC − SMC and
// ASMC − CTC-PD. Computed as typed values from the campaign's rows, written as summary.json and
// printed as a table.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "remora/app/campaign_row.h"
#include "remora/app/statistics.h"

namespace remora {

/// The damping margin's sign (predicts divergence or not) against the outcome, in runs.
struct MarginPrediction {
  long predicted_diverge_and_diverged = 0;
  long predicted_diverge_but_completed = 0;
  long predicted_stable_but_diverged = 0;
  long predicted_stable_and_completed = 0;
  double accuracy = 0.0;  // the share of right predictions (0 when there are no runs)
};

/// One controller in one mode (`uniform+` / `uniform-` by sign, else the mode).
struct CampaignGroup {
  std::string controller, mode;
  long runs = 0, completed = 0;
  double completion_rate = 0.0;                     // completed / runs (0 when no runs)
  std::pair<double, double> completion_wilson95{};  // Wilson 95 % interval of the rate
  MarginPrediction margin_prediction;
  std::map<std::string, Distribution> indicators;  // by key, over the completed runs
};

/// ASMC minus another controller over the draws of one mode that every controller completed.
struct PairedDifference {
  Distribution difference;                // of the paired differences (mean, median used)
  std::pair<double, double> bootstrap95;  // percentile bootstrap of the mean
};
struct CampaignPairs {
  std::string mode, difference;  // difference: "asmc-smc" or "asmc-pd"
  long pairs = 0;
  std::map<std::string, PairedDifference> indicators;  // the headline indicators, by key
};

struct CampaignSummary {
  std::size_t rows = 0;
  std::vector<CampaignGroup> groups;  // modes in order of appearance, then controllers
  std::vector<CampaignPairs> paired;
};

/// The summary of a campaign's rows (in runs.csv's order); `seed` is the campaign's (the
/// bootstrap's stream derives from it).
CampaignSummary summarize_campaign(const std::vector<CampaignRow>& rows, std::uint64_t seed);

/// summary.json's text of a summary, and the summary a summary.json holds (std::invalid_argument
/// naming `where` and the field when it is not one).
std::string campaign_summary_json(const CampaignSummary& summary);
CampaignSummary parse_campaign_summary(const std::string& summary_json, const std::string& where);

/// The printed table of a summary.
std::string campaign_summary_table(const CampaignSummary& summary);

/// The same from files' text: the summary of a runs.csv's text, and the table of a
/// summary.json's text.
std::string campaign_summary_json(const std::string& runs_csv_text, std::uint64_t seed);
std::string campaign_summary_table(const std::string& summary_json);

}  // namespace remora
