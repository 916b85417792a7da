#include "remora/app/campaign_summary.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "remora/app/indicators.h"
#include "remora/app/json.h"
#include "remora/app/reading.h"
#include "remora/app/scenario.h"
#include "remora/io/csv.h"

namespace remora {

using nlohmann::json;

namespace {

constexpr const char* kStatistics =
    "completion: Wilson 95 % interval; quantiles: linear interpolation (NumPy's default); std: "
    "sample (n - 1); paired: ASMC minus the other on the runs all controllers completed, "
    "percentile bootstrap of the mean (2000 resamples)";

bool completed(const CampaignRow& r) { return r.outcome == "completed"; }

// The modes (by label) and the controllers of the rows, in order of appearance.
std::pair<std::vector<std::string>, std::vector<std::string>> modes_and_controllers(
    const std::vector<CampaignRow>& rows) {
  std::vector<std::string> labels, controllers;
  for (const CampaignRow& r : rows) {
    if (std::find(labels.begin(), labels.end(), r.mode_label()) == labels.end())
      labels.push_back(r.mode_label());
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end())
      controllers.push_back(r.controller);
  }
  return {labels, controllers};
}

CampaignGroup group_of(const std::vector<CampaignRow>& rows, const std::string& mode,
                       const std::string& controller) {
  CampaignGroup g;
  g.controller = controller;
  g.mode = mode;
  long table[2][2] = {{0, 0}, {0, 0}};  // [predicted][diverged]
  std::map<std::string, std::vector<double>> values;
  for (const CampaignRow& r : rows) {
    if (r.mode_label() != mode || r.controller != controller) continue;
    ++g.runs;
    g.completed += completed(r);
    ++table[r.predicted_divergence ? 1 : 0][completed(r) ? 0 : 1];
    if (!completed(r)) continue;
    for (const Indicator* ind : kIndicators)
      if (ind->summarised) values[ind->key].push_back(r.number(ind->key));
  }
  const double n = static_cast<double>(g.runs);
  g.completion_rate = g.runs > 0 ? static_cast<double>(g.completed) / n : 0.0;
  g.completion_wilson95 = wilson_interval(g.completed, g.runs);
  g.margin_prediction = {table[1][1], table[1][0], table[0][1], table[0][0],
                         g.runs > 0 ? static_cast<double>(table[1][1] + table[0][0]) / n : 0.0};
  for (const Indicator* ind : kIndicators)
    if (ind->summarised) g.indicators[ind->key] = describe(values[ind->key]);
  return g;
}

CampaignPairs pairs_of(const std::vector<CampaignRow>& rows, const std::string& mode,
                       const std::vector<std::string>& controllers, const char* other,
                       std::uint64_t seed) {
  std::map<std::pair<long, int>, std::map<std::string, const CampaignRow*>> by_run;
  for (const CampaignRow& r : rows)
    if (r.mode_label() == mode) by_run[{r.run, r.sign}][r.controller] = &r;
  CampaignPairs p;
  p.mode = mode;
  p.difference = std::string("asmc-") + other;
  for (const Indicator* ind : kCampaignHeadlineIndicators) {
    std::vector<double> d;
    for (const auto& run : by_run) {
      const std::map<std::string, const CampaignRow*>& by_controller = run.second;
      bool all = by_controller.size() == controllers.size();
      for (const auto& entry : by_controller) all = all && completed(*entry.second);
      if (!all) continue;
      d.push_back(by_controller.at("asmc")->number(ind->key) -
                  by_controller.at(other)->number(ind->key));
    }
    p.pairs = static_cast<long>(d.size());
    p.indicators[ind->key] = {describe(d), bootstrap_mean_interval(d, derived_seed(seed, 4))};
  }
  return p;
}

json distribution_json(const Distribution& d) {
  return {{"n", d.n},
          {"mean", json_number(d.mean)},
          {"std", json_number(d.std)},
          {"median", json_number(d.median)},
          {"p5", json_number(d.p5)},
          {"p95", json_number(d.p95)},
          {"worst", json_number(d.worst)}};
}

json group_json(const CampaignGroup& g) {
  json indicators = json::object();
  for (const auto& entry : g.indicators) indicators[entry.first] = distribution_json(entry.second);
  const MarginPrediction& m = g.margin_prediction;
  return {{"controller", g.controller},
          {"mode", g.mode},
          {"runs", g.runs},
          {"completed", g.completed},
          {"completion_rate", g.completion_rate},
          {"completion_rate_wilson95", {g.completion_wilson95.first, g.completion_wilson95.second}},
          {"margin_prediction",
           {{"predicted_diverge_and_diverged", m.predicted_diverge_and_diverged},
            {"predicted_diverge_but_completed", m.predicted_diverge_but_completed},
            {"predicted_stable_but_diverged", m.predicted_stable_but_diverged},
            {"predicted_stable_and_completed", m.predicted_stable_and_completed},
            {"accuracy", m.accuracy}}},
          {"indicators", indicators}};
}

json pairs_json(const CampaignPairs& p) {
  json differences = json::object();
  for (const auto& entry : p.indicators) {
    const PairedDifference& d = entry.second;
    differences[entry.first] = {
        {"mean", json_number(d.difference.mean)},
        {"median", json_number(d.difference.median)},
        {"bootstrap95", {json_number(d.bootstrap95.first), json_number(d.bootstrap95.second)}}};
  }
  return {{"mode", p.mode},
          {"difference", p.difference},
          {"pairs", p.pairs},
          {"indicators", differences}};
}

// A number of summary.json: null is NaN (what json_number writes for a non-finite value).
double number_of(const json& v) { return v.is_null() ? std::nan("") : v.get<double>(); }

Distribution distribution_of(const json& j) {
  Distribution d;
  d.n = j.at("n").get<long>();
  d.mean = number_of(j.at("mean"));
  d.std = number_of(j.at("std"));
  d.median = number_of(j.at("median"));
  d.p5 = number_of(j.at("p5"));
  d.p95 = number_of(j.at("p95"));
  d.worst = number_of(j.at("worst"));
  return d;
}

CampaignGroup group_from_json(const json& j) {
  CampaignGroup g;
  g.controller = j.at("controller").get<std::string>();
  g.mode = j.at("mode").get<std::string>();
  g.runs = j.at("runs").get<long>();
  g.completed = j.at("completed").get<long>();
  g.completion_rate = j.at("completion_rate").get<double>();
  const json& ci = j.at("completion_rate_wilson95");
  g.completion_wilson95 = {ci.at(0).get<double>(), ci.at(1).get<double>()};
  const json& m = j.at("margin_prediction");
  g.margin_prediction = {m.at("predicted_diverge_and_diverged").get<long>(),
                         m.at("predicted_diverge_but_completed").get<long>(),
                         m.at("predicted_stable_but_diverged").get<long>(),
                         m.at("predicted_stable_and_completed").get<long>(),
                         m.at("accuracy").get<double>()};
  for (const auto& entry : j.at("indicators").items())
    g.indicators[entry.key()] = distribution_of(entry.value());
  return g;
}

CampaignPairs pairs_from_json(const json& j) {
  CampaignPairs p;
  p.mode = j.at("mode").get<std::string>();
  p.difference = j.at("difference").get<std::string>();
  p.pairs = j.at("pairs").get<long>();
  for (const auto& entry : j.at("indicators").items()) {
    PairedDifference d;
    d.difference.mean = number_of(entry.value().at("mean"));
    d.difference.median = number_of(entry.value().at("median"));
    const json& b = entry.value().at("bootstrap95");
    d.bootstrap95 = {number_of(b.at(0)), number_of(b.at(1))};
    p.indicators[entry.key()] = d;
  }
  return p;
}

// The rows of runs.csv's text with the fields the summary reads (the campaign checked the rest
// as it read the file); std::invalid_argument when a summarised field is not a number.
std::vector<CampaignRow> summary_rows_of_text(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> columns = csv::split(line);
  std::map<std::string, std::size_t> at;
  for (std::size_t i = 0; i < columns.size(); ++i) at[columns[i]] = i;
  const auto number = [](const std::string& field) {
    const std::optional<double> value = csv::parse_number(field);
    if (!value) throw std::invalid_argument("not a number: '" + field + "'");
    return *value;
  };
  std::vector<CampaignRow> rows;
  while (std::getline(in, line)) {
    const auto f = csv::split(line);
    CampaignRow r;
    r.run = std::stol(f[at.at("run")]);
    r.sign = std::stoi(f[at.at("sign")]);
    r.controller = f[at.at("controller")];
    r.mode = f[at.at("mode")];
    r.outcome = f[at.at("outcome")];
    r.predicted_divergence = f[at.at("predicted_divergence")] == "1";
    for (const Indicator* ind : kIndicators)
      if (ind->summarised) r.numbers[ind->key] = number(f[at.at(ind->key)]);
    r.margin_min = number(f[at.at("margin_min")]);
    rows.push_back(std::move(r));
  }
  return rows;
}

// A summary number as the table prints it: 4 significant digits, "–" for none.
std::string table_number(double v) {
  return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("–");
}

}  // namespace

CampaignSummary summarize_campaign(const std::vector<CampaignRow>& rows, std::uint64_t seed) {
  CampaignSummary s;
  s.rows = rows.size();
  const auto [labels, controllers] = modes_and_controllers(rows);
  for (const std::string& mode : labels)
    for (const std::string& controller : controllers)
      s.groups.push_back(group_of(rows, mode, controller));
  const bool has_asmc =
      std::find(controllers.begin(), controllers.end(), "asmc") != controllers.end();
  for (const std::string& mode : labels)
    for (const char* other : {"smc", "pd"})
      if (has_asmc && std::find(controllers.begin(), controllers.end(), other) != controllers.end())
        s.paired.push_back(pairs_of(rows, mode, controllers, other, seed));
  return s;
}

std::string campaign_summary_json(const CampaignSummary& s) {
  json groups = json::array(), paired = json::array();
  for (const CampaignGroup& g : s.groups) groups.push_back(group_json(g));
  for (const CampaignPairs& p : s.paired) paired.push_back(pairs_json(p));
  const json summary = {
      {"rows", s.rows}, {"groups", groups}, {"paired", paired}, {"statistics", kStatistics}};
  return summary.dump(2) + "\n";
}

CampaignSummary parse_campaign_summary(const std::string& text, const std::string& where) {
  try {
    const json j = json::parse(text);
    CampaignSummary s;
    s.rows = j.at("rows").get<std::size_t>();
    for (const json& g : j.at("groups")) s.groups.push_back(group_from_json(g));
    for (const json& p : j.at("paired")) s.paired.push_back(pairs_from_json(p));
    return s;
  } catch (const json::exception& e) {
    throw std::invalid_argument(where + ": not a campaign summary (" + e.what() + ")");
  }
}

std::string campaign_summary_table(const CampaignSummary& s) {
  std::string out =
      fmt::format("{:<14} {:<6} {:>6} {:>20} {:>12} {:>12} {:>12} {:>10}\n", "mode", "ctrl", "runs",
                  "completed [95% CI]", "med ∫|σ|dt", "med ∫|τ|dt", "med kurt", "margin ok");
  for (const CampaignGroup& g : s.groups) {
    const auto median = [&](const Indicator* ind) {
      return table_number(g.indicators.at(ind->key).median);
    };
    out += fmt::format(
        "{:<14} {:<6} {:>6} {:>6.1f}% [{:.1f}, {:.1f}] {:>12} {:>12} {:>12} {:>9.1f}%\n", g.mode,
        g.controller, g.runs, 100.0 * g.completion_rate, 100.0 * g.completion_wilson95.first,
        100.0 * g.completion_wilson95.second, median(kCampaignHeadlineIndicators[0]),
        median(kCampaignHeadlineIndicators[1]), median(kCampaignHeadlineIndicators[2]),
        100.0 * g.margin_prediction.accuracy);
  }
  for (const CampaignPairs& p : s.paired) {
    const PairedDifference& d = p.indicators.at(kSigmaNormIntegral.key);
    out += fmt::format("{:<14} {} over {} paired runs: mean Δ∫|σ|dt {} [{}, {}]\n", p.mode,
                       p.difference, p.pairs, table_number(d.difference.mean),
                       table_number(d.bootstrap95.first), table_number(d.bootstrap95.second));
  }
  return out;
}

std::string campaign_summary_json(const std::string& runs_csv_text, std::uint64_t seed) {
  return campaign_summary_json(summarize_campaign(summary_rows_of_text(runs_csv_text), seed));
}

std::string campaign_summary_table(const std::string& summary_json) {
  return campaign_summary_table(parse_campaign_summary(summary_json, "summary.json"));
}

}  // namespace remora
