// The stages of plan_campaign_figures one at a time (campaign_figures.h): the groups and their
// places on the x axis, the tick labels, the completed values of a box, a box plot's y range and
// the margin figures' x range, each against values worked out by hand from a few rows.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "remora/app/campaign_figures.h"

namespace {

using remora::CampaignRow;
using remora::ControllerKind;
using remora::FigureGroup;

CampaignRow row(const std::string& controller, const std::string& mode, int sign,
                const std::string& outcome = "completed", double indicator = 0.0) {
  CampaignRow r;
  r.controller = controller;
  r.mode = mode;
  r.sign = sign;
  r.outcome = outcome;
  r.indicators.fill(indicator);
  return r;
}

// A group of completed rows holding `values` as their first box indicator.
struct Box {
  std::vector<CampaignRow> rows;
  std::vector<FigureGroup> groups;
  explicit Box(const std::vector<double>& values) {
    for (double v : values) rows.push_back(row("asmc", "per_parameter", 0, "completed", v));
    FigureGroup g;
    g.controller = "asmc";
    g.label = "per_parameter";
    g.kind = 1;
    g.x = 1.0;
    for (const CampaignRow& r : rows) g.rows.push_back(&r);
    groups.push_back(g);
  }
};

TEST(CampaignGroups, ModesInTheirOrderControllersInThePapersOrderAGapBetweenModes) {
  // Modes as runs.csv lists them: uniform with s = -1 first, then s = +1; no ASMC run in the second
  // mode.
  const std::vector<CampaignRow> rows = {row("pd", "uniform", -1), row("asmc", "uniform", -1),
                                         row("pd", "uniform", -1), row("pd", "uniform", 1)};
  const std::vector<std::string> labels = remora::campaign_mode_labels(rows);
  EXPECT_EQ(labels, (std::vector<std::string>{"uniform-", "uniform+"}));
  const std::vector<ControllerKind> kinds = remora::campaign_controllers(rows);
  EXPECT_EQ(kinds, (std::vector<ControllerKind>{ControllerKind::asmc, ControllerKind::pd}));

  const std::vector<FigureGroup> groups = remora::campaign_groups(rows, labels, kinds);
  ASSERT_EQ(groups.size(), 3U);
  // x: 1 and 2 in the first mode, then half a slot of gap; the empty (asmc, uniform+) takes none.
  EXPECT_EQ(groups[0].controller, "asmc");
  EXPECT_EQ(groups[0].label, "uniform-");
  EXPECT_EQ(groups[0].kind, 1);
  EXPECT_DOUBLE_EQ(groups[0].x, 1.0);
  EXPECT_EQ(groups[0].rows.size(), 1U);
  EXPECT_EQ(groups[1].controller, "pd");
  EXPECT_EQ(groups[1].kind, 3);
  EXPECT_DOUBLE_EQ(groups[1].x, 2.0);
  ASSERT_EQ(groups[1].rows.size(), 2U);
  EXPECT_EQ(groups[1].rows[0], &rows[0]);
  EXPECT_EQ(groups[1].rows[1], &rows[2]);
  EXPECT_EQ(groups[2].controller, "pd");
  EXPECT_EQ(groups[2].label, "uniform+");
  EXPECT_DOUBLE_EQ(groups[2].x, 3.5);
  EXPECT_EQ(groups[2].rows.size(), 1U);
}

TEST(CampaignTicks, NameTheControllerAndTheModeAndTheCountOnTheirLines) {
  const std::vector<CampaignRow> rows = {row("asmc", "uniform", 1), row("smc", "uniform", 1),
                                         row("smc", "uniform", -1)};
  const std::vector<FigureGroup> groups = remora::campaign_groups(
      rows, remora::campaign_mode_labels(rows), remora::campaign_controllers(rows));
  EXPECT_EQ(remora::campaign_ticks(groups, false, {}), R"("ASMC" 1, "SMC" 2, "SMC" 3.5)");
  EXPECT_EQ(remora::campaign_ticks(
                groups, true,
                [](const FigureGroup& g) { return "n = " + std::to_string(g.rows.size()); }),
            R"("ASMC\nuniform+\nn = 1" 1, "SMC\nuniform+\nn = 1" 2, "SMC\nuniform-\nn = 1" 3.5)");
}

TEST(CompletedValues, OnlyTheFiniteValuesOfCompletedRunsInIncreasingOrder) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<CampaignRow> rows = {row("asmc", "per_parameter", 0, "completed", 3.0),
                                         row("asmc", "per_parameter", 0, "diverged", 1.0),
                                         row("asmc", "per_parameter", 0, "completed", nan),
                                         row("asmc", "per_parameter", 0, "completed", -2.0),
                                         row("asmc", "per_parameter", 0, "warned", 0.5),
                                         row("asmc", "per_parameter", 0, "completed", 2.5)};
  FigureGroup g;
  for (const CampaignRow& r : rows) g.rows.push_back(&r);
  EXPECT_EQ(remora::completed_values(g, 0), (std::vector<double>{-2.0, 2.5, 3.0}));
}

TEST(BoxPlotRange, HoldsTheWhiskersAndLabelsAnExtremeFarBeyondThemAtTheEdge) {
  // 0, 1, ..., 20 and 1000: 22 values, type-7 p5 = 1.05 and p95 = 19.95 (position 21 p), a whisker
  // span of 18.9. The range runs from the smallest value 0 (within 0.6 spans below p5) to p95 + 0.6
  // * 18.9 = 31.29 (1000 is further out), padded by 8 % of its width 31.29.
  std::vector<double> values;
  for (int i = 0; i <= 20; ++i) values.push_back(i);
  values.push_back(1000.0);
  const Box box(values);
  const remora::BoxPlotRange range = remora::box_plot_range(box.groups, 0);
  EXPECT_FALSE(range.empty);
  EXPECT_NEAR(range.lo, -0.08 * 31.29, 1e-9);
  EXPECT_NEAR(range.hi, 31.29 * 1.08, 1e-9);
  // The maximum at the top edge, 4 % of the range below it; the minimum 0 is inside the range.
  const std::string prefix = "set label 11 \"↑ max 1000\" at 1, ";
  ASSERT_EQ(range.edge_labels.rfind(prefix, 0), 0U) << range.edge_labels;
  const double y = std::stod(range.edge_labels.substr(prefix.size()));
  EXPECT_NEAR(y, range.hi - 0.04 * (range.hi - range.lo), 1e-9);
  EXPECT_EQ(range.edge_labels.find("min"), std::string::npos) << range.edge_labels;
}

TEST(BoxPlotRange, WithoutACompletedRunIsTheUnitRangeAndEmpty) {
  Box box({});
  box.rows.push_back(row("asmc", "per_parameter", 0, "diverged", 5.0));
  box.groups[0].rows = {&box.rows.back()};
  const remora::BoxPlotRange range = remora::box_plot_range(box.groups, 0);
  EXPECT_TRUE(range.empty);
  EXPECT_EQ(range.lo, 0.0);
  EXPECT_EQ(range.hi, 1.0);
  EXPECT_EQ(range.edge_labels, "");
}

TEST(MarginAxisRange, HoldsZeroAndEveryFiniteMarginPaddedByFivePercent) {
  auto margins = [](const std::vector<double>& m) {
    std::vector<CampaignRow> rows;
    for (double v : m) {
      rows.push_back(row("asmc", "per_parameter", 0));
      rows.back().margin_min = v;
    }
    return remora::margin_axis_range(rows);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Span 0.8: a pad of 0.04 on each side; the NaN is left out.
  auto range = margins({-0.2, 0.6, nan});
  EXPECT_NEAR(range.first, -0.24, 1e-12);
  EXPECT_NEAR(range.second, 0.64, 1e-12);
  // Positive margins only: the range still starts at 0.
  range = margins({0.5, 0.25});
  EXPECT_NEAR(range.first, -0.025, 1e-12);
  EXPECT_NEAR(range.second, 0.525, 1e-12);
  // No finite margin: [0, 0] with the smallest pad, 1e-3.
  range = margins({nan, HUGE_VAL});
  EXPECT_DOUBLE_EQ(range.first, -1e-3);
  EXPECT_DOUBLE_EQ(range.second, 1e-3);
}

}  // namespace
