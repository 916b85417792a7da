// A campaign computed in memory hands its caller typed values (CampaignResult::rows and
// ::summary): they are what a reader of its files gets back from runs.csv and summary.json, and
// the summary's counts are those of the rows.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "remora/app/campaign.h"
#include "remora/app/campaign_figures.h"
#include "remora/app/campaign_summary.h"

namespace {

const std::string kScenarios = std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios/";

// S1b in both readings: per_parameter draws diverge in part (rows with causes), uniform ones
// split by sign.
const remora::CampaignResult& campaign(remora::UncertaintyParams::Mode mode) {
  static std::map<remora::UncertaintyParams::Mode, remora::CampaignResult> results;
  auto it = results.find(mode);
  if (it == results.end()) {
    remora::CampaignOptions o;
    o.scenario_file = kScenarios + "S1b.yaml";
    o.runs = 6;
    o.mode = mode;
    o.jobs = 2;
    it = results.emplace(mode, remora::compute_campaign(o)).first;
  }
  return it->second;
}

bool same_number(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void expect_same_rows(const std::vector<remora::CampaignRow>& typed,
                      const std::vector<remora::CampaignRow>& read) {
  ASSERT_EQ(typed.size(), read.size());
  for (std::size_t i = 0; i < typed.size(); ++i) {
    const remora::CampaignRow& a = typed[i];
    const remora::CampaignRow& b = read[i];
    SCOPED_TRACE("runs.csv line " + std::to_string(b.line));
    EXPECT_EQ(a.line, b.line);
    EXPECT_EQ(a.run, b.run);
    EXPECT_EQ(a.sign, b.sign);
    EXPECT_EQ(a.controller, b.controller);
    EXPECT_EQ(a.mode, b.mode);
    EXPECT_EQ(a.outcome, b.outcome);
    EXPECT_TRUE(same_number(a.end_time, b.end_time));
    EXPECT_TRUE(same_number(a.margin_min, b.margin_min));
    EXPECT_TRUE(same_number(a.margin_yaw, b.margin_yaw));
    EXPECT_EQ(a.predicted_divergence, b.predicted_divergence);
    EXPECT_EQ(a.prediction, b.prediction);
    EXPECT_TRUE(same_number(a.early_warning, b.early_warning));
    for (std::size_t k = 0; k < a.indicators.size(); ++k)
      EXPECT_TRUE(same_number(a.indicators[k], b.indicators[k]))
          << remora::kCampaignBoxIndicators[k];
    ASSERT_EQ(a.numbers.size(), b.numbers.size());
    for (const auto& entry : b.numbers) {
      ASSERT_EQ(a.numbers.count(entry.first), 1U) << entry.first;
      EXPECT_TRUE(same_number(a.numbers.at(entry.first), entry.second)) << entry.first;
    }
  }
}

TEST(CampaignResult, ItsRowsAreWhatRunsCsvReadsBack) {
  for (const auto mode :
       {remora::UncertaintyParams::Mode::per_parameter, remora::UncertaintyParams::Mode::uniform}) {
    const remora::CampaignResult& c = campaign(mode);
    expect_same_rows(c.rows, remora::parse_campaign_rows(c.runs_csv, "runs.csv"));
  }
}

TEST(CampaignResult, ItsSummaryIsSummaryJsonAndTheFilesSummary) {
  for (const auto mode :
       {remora::UncertaintyParams::Mode::per_parameter, remora::UncertaintyParams::Mode::uniform}) {
    const remora::CampaignResult& c = campaign(mode);
    EXPECT_EQ(remora::campaign_summary_json(c.summary), c.summary_json);
    // The summary of the file's text, through the other reader of runs.csv.
    const std::uint64_t seed = remora::read_scenario_file(kScenarios + "S1b.yaml").seed;
    EXPECT_EQ(remora::campaign_summary_json(c.runs_csv, seed), c.summary_json);
    // summary.json read back is the same summary.
    const remora::CampaignSummary read =
        remora::parse_campaign_summary(c.summary_json, "summary.json");
    EXPECT_EQ(remora::campaign_summary_json(read), c.summary_json);
    EXPECT_EQ(remora::campaign_summary_table(read), c.table);
  }
}

TEST(CampaignSummary, CountsEachGroupsRunsAndCompletions) {
  const remora::CampaignResult& c = campaign(remora::UncertaintyParams::Mode::uniform);
  ASSERT_EQ(c.summary.groups.size(), 6U) << "uniform+ and uniform- for three controllers";
  for (const remora::CampaignGroup& g : c.summary.groups) {
    long runs = 0, completed = 0;
    for (const remora::CampaignRow& r : c.rows)
      if (r.controller == g.controller && r.mode_label() == g.mode) {
        ++runs;
        completed += r.outcome == "completed";
      }
    EXPECT_EQ(g.runs, runs) << g.controller << " " << g.mode;
    EXPECT_EQ(g.completed, completed) << g.controller << " " << g.mode;
    EXPECT_EQ(g.runs, 6);
    EXPECT_DOUBLE_EQ(g.completion_rate, static_cast<double>(completed) / static_cast<double>(runs));
    EXPECT_LE(g.completion_wilson95.first, g.completion_rate);
    EXPECT_GE(g.completion_wilson95.second, g.completion_rate);
  }
  EXPECT_EQ(c.summary.rows, c.rows.size());
  EXPECT_EQ(c.summary.paired.size(), 4U) << "ASMC − SMC and ASMC − CTC-PD per sign";
}

TEST(CampaignSummary, ASummaryJsonThatIsNotOneIsRefusedNamingTheFile) {
  try {
    remora::parse_campaign_summary(R"({"rows": 1, "groups": [{"controller": "asmc"}]})",
                                   "dir/summary.json");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dir/summary.json"), std::string::npos) << e.what();
  }
}

}  // namespace
