#include "remora/app/paper.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>

#include "remora/app/campaign_figures.h"
#include "remora/app/indicators.h"
#include "remora/app/report_templates.h"
#include "remora/app/statistics.h"
#include "remora/app/time_series.h"

namespace remora {

namespace fs = std::filesystem;
namespace mu = kainjow::mustache;
using nlohmann::json;

namespace {

constexpr std::array<const char*, 4> kScenarios = {"S1a", "S1b", "S2", "S3"};
constexpr const std::array<ControllerKind, 3>& kControllers = kControllerKinds;

// The controllers' names, in kControllers' order: the header cells of a table per controller.
std::vector<std::string> controller_names() {
  std::vector<std::string> names;
  names.reserve(kControllers.size());
  for (ControllerKind k : kControllers) names.emplace_back(display_name(k));
  return names;
}

}  // namespace

const std::array<Table3Indicator, 3> kPaperTable3 = {{
    {kTable3Indicators[0]->name,
     [](const IndicatorSummary& x) { return x.*kTable3Indicators[0]->summary_field; },
     {5.67e8, 5.58e8, 5.4e8}},
    {kTable3Indicators[1]->name,
     [](const IndicatorSummary& x) { return x.*kTable3Indicators[1]->summary_field; },
     {4.0e6, 4.83e6, 16.7e6}},
    {kTable3Indicators[2]->name,
     [](const IndicatorSummary& x) { return x.*kTable3Indicators[2]->summary_field; },
     {3.01, 10.87, 5.03}},
}};

Reading reading_of(const PaperRun& run) {
  const UncertaintyParams::Mode mode = run.scenario.uncertainty.mode;
  return {mode, mode == UncertaintyParams::Mode::uniform ? run.result.uniform_sign : 0};
}

bool same_reading(const Reading& a, const Reading& b) {
  return a.mode == b.mode && (a.mode != UncertaintyParams::Mode::uniform || a.sign == b.sign);
}

const PaperRun& PaperResults::get(const std::string& scenario, ControllerKind controller) const {
  for (const PaperRun& r : runs)
    if (r.scenario.name == scenario && r.scenario.controller == controller) return r;
  throw std::out_of_range("no run " + scenario + "/" + to_string(controller));
}

const PaperRun& PaperResults::get(const std::string& scenario, ControllerKind controller,
                                  const Reading& reading) const {
  for (const std::vector<PaperRun>* list : {&runs, &other_runs})
    for (const PaperRun& r : *list)
      if (r.scenario.name == scenario && r.scenario.controller == controller &&
          (!r.scenario.uncertainty.enabled || same_reading(reading_of(r), reading)))
        return r;  // a scenario without a draw has one run for every reading
  throw std::out_of_range("no run " + scenario + "/" + to_string(controller) + " (" +
                          reading_label(reading) + ")");
}

std::vector<Reading> PaperResults::readings() const {
  std::vector<Reading> out;
  for (const PaperRun& r : runs)
    if (r.scenario.name == "S3") {
      out.push_back(reading_of(r));
      break;
    }
  for (const Reading& reading : kPaperReadings)
    if (out.empty() || !same_reading(out.front(), reading)) out.push_back(reading);
  return out;
}

long paper_uniform_draws(long draws, long uniform_draws) {
  if (uniform_draws == -1) return std::min(draws, kDefaultPaperUniformDraws);
  if (uniform_draws < 0 || uniform_draws > kMaxPaperDraws)
    throw std::invalid_argument(fmt::format(
        "--uniform-draws: must be an integer in [0, {}], got {}", kMaxPaperDraws, uniform_draws));
  return uniform_draws;
}

std::vector<Scenario> read_paper_scenarios(const std::string& dir) {
  std::vector<Scenario> scenarios;
  scenarios.reserve(kScenarios.size());
  for (const char* name : kScenarios)
    scenarios.push_back(read_scenario_file(dir + "/" + name + ".yaml"));
  return scenarios;
}

PaperResults run_paper(const std::string& dir, const std::string& out_dir,
                       const std::function<void(const std::string&, double)>& progress, long draws,
                       long uniform_draws) {
  return run_paper(read_paper_scenarios(dir), out_dir, progress, draws, uniform_draws);
}

PaperResults run_paper(const std::vector<Scenario>& bases, const std::string& out_dir,
                       const std::function<void(const std::string&, double)>& progress, long draws,
                       long uniform_draws, bool mat, std::optional<long> explanation_draws) {
  if (draws < 0 || draws > kMaxPaperDraws)
    throw std::invalid_argument(
        fmt::format("--draws: must be an integer in [0, {}], got {}", kMaxPaperDraws, draws));
  uniform_draws = paper_uniform_draws(draws, uniform_draws);
  // The default with no campaign at all (--draws 0): no explanations either.
  if (explanation_draws && *explanation_draws == -1 && draws == 0) explanation_draws.reset();
  if (explanation_draws) explanation_draws = paper_explanation_draws(draws, *explanation_draws);
  PaperResults results;
  results.draws = draws;
  results.uniform_draws = uniform_draws;
  for (const Scenario& base : bases) {
    for (ControllerKind kind : kControllers) {
      Scenario s = base;
      s.controller = kind;
      const std::string label = fmt::format("{} {}", s.name, to_string(kind));
      RunOptions options;
      options.out_dir = out_dir;
      options.mat = mat && !out_dir.empty();
      if (progress) options.progress = [&](double f) { progress(label, f); };
      RunResult r = run_scenario(s, options);
      results.runs.push_back({std::move(s), std::move(r)});
    }
  }
  // The other readings of the ±15 % at the same seeds; per_parameter's files for its figure.
  for (const Scenario& base : bases) {
    if (!base.uncertainty.enabled) continue;
    for (const Reading& reading : kPaperReadings) {
      if (same_reading(reading, {base.uncertainty.mode, base.uncertainty.sign})) continue;
      for (ControllerKind kind : kControllers) {
        Scenario s = base;
        s.controller = kind;
        s.uncertainty.mode = reading.mode;
        s.uncertainty.sign = reading.sign;
        const std::string label =
            fmt::format("{} {} {}", s.name, to_string(kind), reading_label(reading));
        RunOptions options;
        if (reading.mode == UncertaintyParams::Mode::per_parameter) {
          options.out_dir = out_dir;
          options.file_stem = fmt::format("{}_{}_per_parameter", s.name, to_string(kind));
          options.mat = mat && !out_dir.empty();
        }
        if (progress) options.progress = [&](double f) { progress(label, f); };
        RunResult r = run_scenario(s, options);
        results.other_runs.push_back({std::move(s), std::move(r)});
      }
    }
  }
  // The campaigns: each on every core, written as one transaction per folder.
  std::mutex mutex;
  for (const Scenario& base : bases) {
    if (!base.uncertainty.enabled && !base.current.enabled) continue;  // S1a: nothing to draw
    struct Planned {
      UncertaintyParams::Mode mode;
      long runs;
      bool repaired;  // under kRepairedDampingFeedforward
    };
    std::vector<Planned> modes;
    if (draws > 0) modes.push_back({UncertaintyParams::Mode::per_parameter, draws, false});
    if (base.uncertainty.enabled && uniform_draws > 0)
      modes.push_back({UncertaintyParams::Mode::uniform, uniform_draws, false});
    // The per_parameter draws once more under the repaired law, the same seeds.
    if (draws > 0) modes.push_back({UncertaintyParams::Mode::per_parameter, draws, true});
    for (const auto& [mode, runs, repaired] : modes) {
      PaperCampaign campaign;
      campaign.scenario = base.name;
      campaign.file = fs::path(base.file).filename().string();
      campaign.mode = mode;
      CampaignOptions options;
      options.scenario_file = base.file;
      options.runs = runs;
      options.mode = mode;
      if (repaired) {
        campaign.damping_feedforward = kRepairedDampingFeedforward;
        options.damping_feedforward = kRepairedDampingFeedforward;
      }
      const std::string folder =
          repaired ? fmt::format("{}_{}", to_string(mode), to_string(kRepairedDampingFeedforward))
                   : std::string(to_string(mode));
      const std::string label = fmt::format("campaign {} {}, {} draws", base.name, folder, runs);
      if (progress)
        options.progress = [&](long done, long total) {
          const std::lock_guard<std::mutex> lock(mutex);
          progress(label, static_cast<double>(done) / static_cast<double>(total));
        };
      campaign.result = compute_campaign(options);
      if (!out_dir.empty()) {
        campaign.dir = out_dir + "/campaign/" + base.name + "/" + folder;
        const OutputFolderLock lock(campaign.dir);  // creates it, removes stale temporaries
        OutputTransaction output(campaign.dir);
        output.write("runs.csv", campaign.result.runs_csv);
        output.write("campaign.json", campaign.result.campaign_json);
        output.write("summary.json", campaign.result.summary_json, /*marker=*/true);
        output.commit();
      }
      (repaired ? results.repaired : results.campaigns).push_back(std::move(campaign));
    }
  }
  if (explanation_draws) {
    results.explanation_draws = *explanation_draws;
    results.explanations = run_paper_explanations(bases, out_dir, *explanation_draws, progress);
  }
  return results;
}

Table3Claims check_table3(const std::array<const IndicatorSummary*, 3>& ind) {
  std::array<double, 3> effort{}, sigma{}, kurtosis{};
  for (std::size_t i = 0; i < 3; ++i) {
    effort[i] = ind[i]->tau_norm_integral;
    sigma[i] = ind[i]->sigma_norm_integral;
    kurtosis[i] = ind[i]->tau_norm_kurtosis_pearson;
  }
  const auto [lo, hi] = std::minmax_element(effort.begin(), effort.end());
  return {true, sigma[0] < sigma[1] && sigma[0] < sigma[2],
          kurtosis[0] < kurtosis[1] && kurtosis[0] < kurtosis[2], (*hi - *lo) / *lo};
}

namespace {

Table3Claims table3_claims(const std::array<const RunResult*, 3>& runs) {
  std::array<const IndicatorSummary*, 3> ind{};
  bool completed = true;
  for (std::size_t i = 0; i < 3; ++i) {
    ind[i] = &runs[i]->indicators;
    completed = completed && runs[i]->completed;
  }
  Table3Claims claims = check_table3(ind);
  claims.computable = completed;
  return claims;
}

}  // namespace

std::vector<std::array<IndicatorSummary, 3>> completed_triples(
    const std::vector<CampaignRow>& rows) {
  std::map<std::pair<long, int>, std::array<const CampaignRow*, 3>> pairs;
  for (const CampaignRow& r : rows)
    pairs[{r.run, r.sign}][static_cast<std::size_t>(controller_kind_from_string(r.controller))] =
        &r;
  std::vector<std::array<IndicatorSummary, 3>> triples;
  for (const auto& [key, triple] : pairs) {
    if (std::any_of(triple.begin(), triple.end(),
                    [](const CampaignRow* r) { return !r || r->outcome != "completed"; }))
      continue;
    std::array<IndicatorSummary, 3> ind{};
    for (std::size_t i = 0; i < 3; ++i) {
      for (const Indicator* t : kTable3Indicators)
        ind[i].*t->summary_field = triple[i]->number(t->key);
    }
    triples.push_back(ind);
  }
  return triples;
}

Table3Claims check_table3(const PaperResults& results) {
  return table3_claims({&results.get("S3", kControllers[0]).result,
                        &results.get("S3", kControllers[1]).result,
                        &results.get("S3", kControllers[2]).result});
}

Table3Claims check_table3(const PaperResults& results, const Reading& reading) {
  std::array<const IndicatorSummary*, 3> ind{};
  bool completed = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const RunResult& r = results.get("S3", kControllers[i], reading).result;
    ind[i] = &r.indicators;
    completed = completed && r.completed;
  }
  Table3Claims claims = check_table3(ind);
  claims.computable = completed;
  return claims;
}

namespace {

// "completed", or where and why the run stopped, short enough for a table cell.
std::string outcome(const RunResult& r) {
  if (r.completed) return "completed";
  const auto colon = r.failure.find(':');
  const auto semicolon = r.failure.find(';');
  std::string cause =
      r.failure.substr(colon == std::string::npos ? 0 : colon + 2,
                       semicolon == std::string::npos ? std::string::npos : semicolon - colon - 2);
  return fmt::format("diverged at t = {:.3g} s ({})", r.end_time, cause);
}

// A diverged run's cell: its indicators cover only the start of the run.
std::string short_outcome(const RunResult& r) {
  return r.completed ? std::string("completed")
                     : fmt::format("– (diverged at t = {:.3g} s)", r.end_time);
}

// The rows of the report's Table 3: the paper's three (kPaperTable3, with its published
// values), then the other indicators of the run's JSON.
struct Table3Row {
  const Indicator* indicator;
  const std::array<double, 3>* paper;
};

const std::array<Table3Row, 9> kTable3Rows = {{
    {&kTauNormIntegral, &kPaperTable3[0].paper},
    {&kSigmaNormIntegral, &kPaperTable3[1].paper},
    {&kTauNormKurtosis, &kPaperTable3[2].paper},
    {&kTauNormExcessKurtosis, nullptr},
    {&kTauNormSquaredIntegral, nullptr},
    {&kSigmaNormRms, nullptr},
    {&kTauTotalVariation, nullptr},
    {&kMaxCrossTrackError, nullptr},
    {&kMaxActiveLineDistance, nullptr},
}};

// Table 3 under every reading, the cells of its rows: per indicator one row per reading, our
// three values (a diverged run has none) and the paper's.
mu::data table3_rows(const PaperResults& results) {
  std::vector<mu::data> rows;
  const auto add = [&](const std::vector<std::string>& cells) {
    rows.emplace_back(mu::object{{"cells", template_strings(cells)}});
  };
  for (const Reading& reading : results.readings()) {
    std::vector<std::string> cells = {"outcome", reading_label(reading)};
    for (ControllerKind k : kControllers)
      cells.push_back(short_outcome(results.get("S3", k, reading).result));
    cells.insert(cells.end(), {"completed", "completed", "completed"});
    add(cells);
  }
  for (const Table3Row& row : kTable3Rows)
    for (const Reading& reading : results.readings()) {
      std::vector<std::string> cells = {row.indicator->labelled(), reading_label(reading)};
      for (ControllerKind k : kControllers) {
        const RunResult& r = results.get("S3", k, reading).result;
        cells.push_back(r.completed ? fmt::format("{:.4g}", row.indicator->of(r)) : "–");
      }
      for (std::size_t i = 0; i < 3; ++i)
        cells.push_back(row.paper ? fmt::format("{:.3g}", (*row.paper)[i]) : "–");
      add(cells);
    }
  return template_list(rows);
}

// The paper's claims on Table 3 under each reading, or why they are not computable.
mu::data table3_claims(const PaperResults& results) {
  std::vector<mu::data> claims;
  for (const Reading& reading : results.readings()) {
    const Table3Claims c = check_table3(results, reading);
    mu::data claim = mu::object{{"reading", reading_label(reading)},
                                {"computable", c.computable},
                                {"effort_spread", fmt::format("{:.1f}", 100 * c.effort_spread)},
                                {"sigma_holds", c.asmc_smallest_sigma_integral},
                                {"kurtosis_holds", c.asmc_smallest_kurtosis}};
    std::vector<mu::data> outcomes;
    outcomes.reserve(kControllers.size());
    for (ControllerKind k : kControllers)
      outcomes.emplace_back(mu::object{{"controller", display_name(k)},
                                       {"outcome", outcome(results.get("S3", k, reading).result)}});
    claim.set("outcomes", template_list(outcomes));
    claims.push_back(std::move(claim));
  }
  return template_list(claims);
}

// The section-5 observation of one scenario (ASMC) under one reading, for a table cell (a bar
// inside it written \|).
std::string observed(const PaperResults& results, const std::string& scenario,
                     const Reading& reading) {
  const PaperRun& run = results.get(scenario, ControllerKind::asmc, reading);
  const RunResult& r = run.result;
  if (!run.scenario.uncertainty.enabled && !same_reading(reading, results.readings().front()))
    return "the same run (no parameter draw)";
  if (!r.completed) return outcome(r);
  if (scenario == "S1a")
    return fmt::format(
        "peak K_11 = {:.3g} at t = {:.3g} s; K_11(10 s) = {:.3g} (K_min = {}); "
        "u(10 s) = {:.4f} m/s",
        r.K11_peak, r.K11_peak_time, r.final_K(0), run.scenario.gains_asmc.K_min, r.final_qdot(0));
  if (scenario == "S1b") {
    const RunResult& s1a = results.get("S1a", ControllerKind::asmc).result;
    return fmt::format("K(10 s) = [{:.3g}]; xy deviation from S1a = {:.3g} m",
                       fmt::join(r.final_K.data(), r.final_K.data() + 6, ", "),
                       (r.final_q.head<2>() - s1a.final_q.head<2>()).norm());
  }
  return fmt::format(
      "max \\|σ_i\\| below 10 μ after t = {:.3g} s; final position error [{:.2g}, "
      "{:.2g}, {:.2g}] m (norm {:.3g} m)",
      r.sigma_settle_time, r.final_error(0), r.final_error(1), r.final_error(2),
      r.final_position_error);
}

// A number of a campaign's summary (not finite when there was nothing to summarise: summary.json
// writes null) for a table cell.
std::string summary_number(double v) {
  return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("–");
}

// "median [p5, p95]" of one indicator of a summary's group.
std::string spread_cell(const Distribution& d) {
  if (d.n == 0) return "–";
  return fmt::format("{} [{}, {}]", summary_number(d.median), summary_number(d.p5),
                     summary_number(d.p95));
}

// A campaign group's completion: "k/n = x % [low, high]" with the Wilson 95 % interval.
std::string completion_cell(const CampaignGroup& g) {
  return fmt::format("{}/{} = {:.1f} % [{:.1f}, {:.1f}]", g.completed, g.runs,
                     100.0 * g.completion_rate, 100.0 * g.completion_wilson95.first,
                     100.0 * g.completion_wilson95.second);
}

// The rows of the campaign section's table, one per group of every campaign.
mu::data campaign_groups(const PaperResults& results) {
  std::vector<mu::data> rows;
  for (const PaperCampaign& c : results.campaigns)
    for (const CampaignGroup& g : c.result.summary.groups) {
      const auto spread = [&](const Indicator* ind) {
        return spread_cell(g.indicators.at(ind->key));
      };
      rows.emplace_back(
          mu::object{{"scenario", c.scenario},
                     {"reading", reading_label_of_mode_label(g.mode)},
                     {"controller", display_name(controller_kind_from_string(g.controller))},
                     {"completed", completion_cell(g)},
                     {"sigma", spread(kCampaignHeadlineIndicators[0])},
                     {"effort", spread(kCampaignHeadlineIndicators[1])},
                     {"kurtosis", spread(kCampaignHeadlineIndicators[2])},
                     {"margin", fmt::format("{:.1f} %", 100.0 * g.margin_prediction.accuracy)}});
    }
  return template_list(rows);
}

// The rows of the paired differences, ASMC minus each other controller, of every campaign.
mu::data campaign_pairs(const PaperResults& results) {
  std::vector<mu::data> rows;
  for (const PaperCampaign& c : results.campaigns)
    for (const CampaignPairs& p : c.result.summary.paired) {
      const auto cell = [&](const Indicator* ind) {
        const PairedDifference& d = p.indicators.at(ind->key);
        if (p.pairs == 0) return std::string("–");
        return fmt::format("{} [{}, {}]", summary_number(d.difference.mean),
                           summary_number(d.bootstrap95.first),
                           summary_number(d.bootstrap95.second));
      };
      rows.emplace_back(
          mu::object{{"scenario", c.scenario},
                     {"reading", reading_label_of_mode_label(p.mode)},
                     {"other", display_name(controller_kind_from_string(p.difference.substr(5)))},
                     {"pairs", std::to_string(p.pairs)},
                     {"sigma", cell(kCampaignHeadlineIndicators[0])},
                     {"effort", cell(kCampaignHeadlineIndicators[1])},
                     {"kurtosis", cell(kCampaignHeadlineIndicators[2])}});
    }
  return template_list(rows);
}

std::string campaign_section(const PaperResults& results) {
  return render_report_template("campaign",
                                mu::object{{"same_draws", results.draws == results.uniform_draws},
                                           {"draws", std::to_string(results.draws)},
                                           {"uniform_draws", std::to_string(results.uniform_draws)},
                                           {"groups", campaign_groups(results)},
                                           {"paired", campaign_pairs(results)}});
}

// The per_parameter campaigns under the repaired law beside the paper's, group by group.
std::string repaired_law_section(const PaperResults& results) {
  std::vector<mu::data> rows;
  for (const PaperCampaign& r : results.repaired) {
    const PaperCampaign* paper = nullptr;
    for (const PaperCampaign& c : results.campaigns)
      if (c.scenario == r.scenario && c.mode == r.mode) paper = &c;
    for (const CampaignGroup& g : r.result.summary.groups) {
      std::string before = "–", before_sigma = "–";
      if (paper != nullptr)
        for (const CampaignGroup& o : paper->result.summary.groups)
          if (o.controller == g.controller && o.mode == g.mode) {
            before =
                fmt::format("{}/{} = {:.1f} %", o.completed, o.runs, 100.0 * o.completion_rate);
            before_sigma = spread_cell(o.indicators.at(kSigmaNormIntegral.key));
          }
      rows.emplace_back(
          mu::object{{"scenario", r.scenario},
                     {"controller", display_name(controller_kind_from_string(g.controller))},
                     {"paper_completed", before},
                     {"completed", completion_cell(g)},
                     {"paper_sigma", before_sigma},
                     {"sigma", spread_cell(g.indicators.at(kSigmaNormIntegral.key))}});
    }
  }
  return render_report_template("repaired_law",
                                mu::object{{"form", to_string(kRepairedDampingFeedforward)},
                                           {"groups", template_list(rows)}});
}

// --- the summary: the paper's claims, checked per reading ---

enum class Verdict { holds, refuted, undecided };

const char* verdict_text(Verdict v) {
  switch (v) {
    case Verdict::holds: return "holds";
    case Verdict::refuted: return "refuted";
    case Verdict::undecided: return "undecided";
  }
  return "";
}

// A claim tested on k of n cases (draws, or paired draws): holds when the Wilson 95 % interval of
// k/n lies above one half, refuted when below, else undecided.
Verdict verdict_of(long k, long n) {
  if (n == 0) return Verdict::undecided;
  const auto [low, high] = wilson_interval(k, n);
  if (low > 0.5) return Verdict::holds;
  if (high < 0.5) return Verdict::refuted;
  return Verdict::undecided;
}

struct Cell {
  std::string text;
  Verdict verdict = Verdict::undecided;
};

// "k/n = x % [low, high]" with the Wilson 95 % interval.
std::string fraction_text(long k, long n) {
  if (n == 0) return "0 cases";
  const auto [low, high] = wilson_interval(k, n);
  return fmt::format("{}/{} = {:.0f} % [{:.0f}, {:.0f}]", k, n,
                     100.0 * static_cast<double>(k) / static_cast<double>(n), 100.0 * low,
                     100.0 * high);
}

// "median [2.5 %, 97.5 %]" of the values (type-7 quantiles), three significant digits.
std::string range_text(std::vector<double> values, const char* unit = "") {
  if (values.empty()) return "–";
  std::sort(values.begin(), values.end());
  return fmt::format("{:.3g} [{:.3g}, {:.3g}]{}", quantile_of_sorted(values, 0.5),
                     quantile_of_sorted(values, 0.025), quantile_of_sorted(values, 0.975), unit);
}

constexpr double kWarningBy = 0.05;  // [s] when the early warning counts as given

// The runs of one controller in a campaign's mode: by the predictor's verdict, and by whether
// the early warning fired by kWarningBy; each split into [failed, completed].
struct PredictorCounts {
  std::map<std::string, std::array<long, 2>> verdict;
  std::array<std::array<long, 2>, 2> warned{};  // [fired by][failed, completed]

  long of(const char* v, std::size_t completed) const {
    const auto it = verdict.find(v);
    return it == verdict.end() ? 0L : it->second[completed];
  }
};

std::array<PredictorCounts, 3> predictor_counts(const std::vector<CampaignRow>& rows,
                                                const std::string& mode) {
  std::array<PredictorCounts, 3> counts{};
  for (const CampaignRow& r : rows) {
    if (r.mode_label() != mode) continue;
    PredictorCounts& n =
        counts[static_cast<std::size_t>(controller_kind_from_string(r.controller))];
    const std::size_t completed = r.outcome == "completed" ? 1 : 0;
    ++n.verdict[r.prediction.empty() ? "–" : r.prediction][completed];
    const bool fired = r.early_warning <= kWarningBy;  // NaN: not fired
    ++n.warned[fired ? 0 : 1][completed];
  }
  return counts;
}

// "right; marginal x %" of the non-marginal verdicts.
std::string predictor_right(const PredictorCounts& n) {
  const long right = n.of("diverges", 0) + n.of("survives", 1);
  const long all = right + n.of("diverges", 1) + n.of("survives", 0);
  const long marginal = n.of("marginal", 0) + n.of("marginal", 1);
  if (all + marginal == 0) return "–";
  return fmt::format("{}; marginal {:.0f} %", fraction_text(right, all),
                     100.0 * static_cast<double>(marginal) / static_cast<double>(all + marginal));
}

// One table of the predictor section: its rows, each a cell per controller.
mu::data predictor_table(const PaperCampaign& c, const std::string& mode) {
  const std::array<PredictorCounts, 3> counts = predictor_counts(c.result.rows, mode);
  const auto cells = [&](const std::function<std::string(const PredictorCounts&)>& cell) {
    std::vector<std::string> out;
    out.reserve(counts.size());
    for (const PredictorCounts& n : counts) out.push_back(cell(n));
    return template_strings(out);
  };
  const auto failed_completed = [](const std::array<long, 2>& v) {
    return fmt::format("{} / {}", v[0], v[1]);
  };
  mu::data table = mu::object{{"scenario", c.scenario},
                              {"reading", reading_label_of_mode_label(mode)},
                              {"controllers", template_strings(controller_names())}};
  for (const char* verdict : {"diverges", "survives", "marginal"})
    table.set(verdict, cells([&](const PredictorCounts& n) {
                return failed_completed({n.of(verdict, 0), n.of(verdict, 1)});
              }));
  table.set("right", cells(predictor_right));
  table.set("warned",
            cells([&](const PredictorCounts& n) { return failed_completed(n.warned[0]); }));
  table.set("not_warned",
            cells([&](const PredictorCounts& n) { return failed_completed(n.warned[1]); }));
  table.set("warning_right", cells([](const PredictorCounts& n) {
              return fraction_text(
                  n.warned[0][0] + n.warned[1][1],
                  n.warned[0][0] + n.warned[0][1] + n.warned[1][0] + n.warned[1][1]);
            }));
  return table;
}

// The divergence predictor's verdicts and early warnings against the outcomes of the campaigns'
// draws, per scenario and reading: 2x2 tables (plus the marginal row) per controller.
std::string predictor_section(const PaperResults& results) {
  std::vector<mu::data> tables;
  for (const PaperCampaign& c : results.campaigns) {
    std::vector<std::string> modes;
    for (const CampaignRow& r : c.result.rows)
      if (std::find(modes.begin(), modes.end(), r.mode_label()) == modes.end())
        modes.push_back(r.mode_label());
    for (const std::string& mode : modes) tables.push_back(predictor_table(c, mode));
  }
  return render_report_template("predictor",
                                mu::object{{"warning_by", fmt::format("{:g}", kWarningBy)},
                                           {"tables", template_list(tables)}});
}

// The campaign rows of a scenario under a reading, by (scenario, mode label); parsed once.
class CampaignRows {
 public:
  explicit CampaignRows(const PaperResults& results) {
    for (const PaperCampaign& c : results.campaigns)
      for (const CampaignRow& r : c.result.rows) rows_[{c.scenario, r.mode_label()}].push_back(r);
  }
  const std::vector<CampaignRow>& of(const std::string& scenario, const Reading& reading) const {
    static const std::vector<CampaignRow> none;
    const auto it =
        rows_.find({scenario, campaign_mode_label(to_string(reading.mode), reading.sign)});
    return it == rows_.end() ? none : it->second;
  }

 private:
  std::map<std::pair<std::string, std::string>, std::vector<CampaignRow>> rows_;
};

// A quantity claim on one run of ASMC: its value, and whether the claim holds for it.
struct QuantityClaim {
  const char* scenario;
  const char* unit;
  std::function<double(const RunResult&)> at_seed;    // the files'-seed run
  std::function<double(const CampaignRow&)> in_draw;  // a campaign row
  std::function<bool(double)> holds;
};

// The files'-seed value, the campaign's distribution over completed ASMC draws, and the share
// of all draws (a diverged one fails the claim) in which it holds.
Cell quantity_cell(const PaperResults& results, const CampaignRows& campaigns,
                   const QuantityClaim& claim, const Reading& reading) {
  const RunResult& seed_run = results.get(claim.scenario, ControllerKind::asmc, reading).result;
  Cell cell;
  std::string at_seed = seed_run.completed
                            ? fmt::format("{:.3g}{}", claim.at_seed(seed_run), claim.unit)
                            : fmt::format("diverged at t = {:.3g} s", seed_run.end_time);
  std::vector<double> values;
  long n = 0, k = 0;
  for (const CampaignRow& r : campaigns.of(claim.scenario, reading)) {
    if (r.controller != "asmc") continue;
    ++n;
    if (r.outcome != "completed") continue;
    const double v = claim.in_draw(r);
    values.push_back(v);
    k += claim.holds(v);
  }
  if (n == 0) {
    const bool ok = seed_run.completed && claim.holds(claim.at_seed(seed_run));
    cell.text = "at the seed " + at_seed + " (no campaign)";
    cell.verdict = ok ? Verdict::holds : Verdict::refuted;
    return cell;
  }
  cell.text =
      fmt::format("at the seed {}; over the draws {} ({}/{} completed); holds in {}", at_seed,
                  range_text(values, claim.unit), values.size(), n, fraction_text(k, n));
  cell.verdict = verdict_of(k, n);
  return cell;
}

// A Table 3 claim on S3's three controllers: at the files' seed, and over the campaign's paired
// draws (every controller completed).
Cell ordering_cell(const PaperResults& results, const CampaignRows& campaigns,
                   const std::function<bool(const Table3Claims&)>& holds, const Reading& reading) {
  const Table3Claims at_seed = check_table3(results, reading);
  long n = 0, k = 0;
  for (const std::array<IndicatorSummary, 3>& ind :
       completed_triples(campaigns.of("S3", reading))) {
    ++n;
    k += holds(check_table3({&ind[0], &ind[1], &ind[2]}));
  }
  Cell cell;
  const std::string seed_text =
      at_seed.computable ? (holds(at_seed) ? "holds" : "fails") : "not computable (diverged)";
  if (campaigns.of("S3", reading).empty()) {
    cell.text = "at the seed " + seed_text + " (no campaign)";
    cell.verdict = at_seed.computable && holds(at_seed) ? Verdict::holds : Verdict::refuted;
    return cell;
  }
  cell.text = fmt::format("at the seed {}; in the paired draws {}", seed_text, fraction_text(k, n));
  cell.verdict = n == 0 ? Verdict::refuted : verdict_of(k, n);
  return cell;
}

constexpr double kPaperK11Peak = 4.7;       // §5.2.1, Figure 5
constexpr double kPaperS1bDeviation = 0.2;  // [m] §5.2.1, Figure 7
constexpr double kPaperS2SettleTime = 5.0;  // [s] §5.2.2, Figure 8
constexpr double kPaperS2AxisError = 1e-2;  // [m] §5.2.2, Figure 9
constexpr double kEffortSpread = 0.10;      // "about equal": the paper's own spread is 5 %

// The summary's data: per claim (its key in summary.mustache) a cell per reading and the
// verdict over the readings.
class SummaryClaims {
 public:
  explicit SummaryClaims(const std::vector<Reading>& readings) : readings_(readings) {
    std::vector<std::string> labels;
    labels.reserve(readings.size());
    for (const Reading& reading : readings) labels.push_back(reading_label(reading));
    data_.set("readings", template_strings(labels));
  }
  void add(const char* key, const std::function<Cell(const Reading&)>& measure) {
    std::vector<mu::data> cells;
    std::vector<Verdict> verdicts;
    for (const Reading& reading : readings_) {
      const Cell c = measure(reading);
      verdicts.push_back(c.verdict);
      cells.emplace_back(mu::object{{"text", c.text}, {"verdict", verdict_text(c.verdict)}});
    }
    const bool same = std::all_of(verdicts.begin(), verdicts.end(),
                                  [&](Verdict v) { return v == verdicts.front(); });
    data_.set(key, mu::object{{"cells", template_list(cells)},
                              {"overall",
                               same ? verdict_text(verdicts.front()) : "depends on the reading"}});
  }
  mu::data& data() { return data_; }

 private:
  std::vector<Reading> readings_;
  mu::data data_;
};

// S1a's claim: one deterministic run for every reading.
Cell s1a_peak_cell(const PaperResults& results) {
  const RunResult& s1a = results.get("S1a", ControllerKind::asmc).result;
  const double K_min = results.get("S1a", ControllerKind::asmc).scenario.gains_asmc.K_min;
  const bool ok = std::abs(s1a.K11_peak / kPaperK11Peak - 1.0) <= 0.2 && s1a.K11_peak_time <= 0.6 &&
                  s1a.final_K(0) <= K_min * (1 + 1e-9);
  return Cell{fmt::format("peak {:.3g} at t = {:.3g} s; K_11(end) = {:.3g}", s1a.K11_peak,
                          s1a.K11_peak_time, s1a.final_K(0)),
              s1a.completed && ok ? Verdict::holds : Verdict::refuted};
}

// The claims on a quantity of one scenario's ASMC run: S1b's deviation, S2's settling and final
// error, S3's tracking.
void add_quantity_claims(const PaperResults& results, const CampaignRows& campaigns,
                         double route_radius, SummaryClaims& claims) {
  const RunResult& s1a = results.get("S1a", ControllerKind::asmc).result;
  const std::array<std::pair<const char*, QuantityClaim>, 4> quantities = {{
      {"s1b_deviation",
       {"S1b", " m",
        [&](const RunResult& r) { return (r.final_q.head<2>() - s1a.final_q.head<2>()).norm(); },
        [&](const CampaignRow& r) {
          return std::hypot(r.number(kFinalX.key) - s1a.final_q(0),
                            r.number(kFinalY.key) - s1a.final_q(1));
        },
        [](double v) { return v >= 0.5 * kPaperS1bDeviation && v <= 2 * kPaperS1bDeviation; }}},
      {"s2_settling",
       {"S2", " s", [](const RunResult& r) { return kSigmaSettleTime.of(r); },
        [](const CampaignRow& r) { return r.number(kSigmaSettleTime.key); },
        [](double v) { return v <= 1.2 * kPaperS2SettleTime; }}},
      {"s2_final_error",
       {"S2", " m", [](const RunResult& r) { return kFinalPositionError.of(r); },
        [](const CampaignRow& r) { return r.number(kFinalPositionError.key); },
        [](double v) { return v <= 2 * kPaperS2AxisError * std::sqrt(3.0); }}},
      {"s3_tracking",
       {"S3", " m", [](const RunResult& r) { return kMaxCrossTrackError.of(r); },
        [](const CampaignRow& r) { return r.number(kMaxCrossTrackError.key); },
        [route_radius](double v) { return v <= route_radius; }}},
  }};
  for (const auto& q : quantities)
    claims.add(q.first,
               [&](const Reading& r) { return quantity_cell(results, campaigns, q.second, r); });
}

// Table 3's claims on S3's three controllers.
void add_ordering_claims(const PaperResults& results, const CampaignRows& campaigns,
                         SummaryClaims& claims) {
  const std::array<std::pair<const char*, bool (*)(const Table3Claims&)>, 3> orderings = {{
      {"table3_sigma", [](const Table3Claims& c) { return c.asmc_smallest_sigma_integral; }},
      {"table3_kurtosis", [](const Table3Claims& c) { return c.asmc_smallest_kurtosis; }},
      {"table3_effort", [](const Table3Claims& c) { return c.effort_spread <= kEffortSpread; }},
  }};
  for (const auto& o : orderings)
    claims.add(o.first,
               [&](const Reading& r) { return ordering_cell(results, campaigns, o.second, r); });
}

std::string summary_section(const PaperResults& results) {
  const CampaignRows campaigns(results);
  const std::optional<Route>& s3_route = results.get("S3", ControllerKind::asmc).scenario.route;
  const double R = s3_route ? s3_route->los.radius : 1.0;
  SummaryClaims claims(results.readings());
  claims.add("s1a_peak", [&](const Reading&) { return s1a_peak_cell(results); });
  add_quantity_claims(results, campaigns, R, claims);
  add_ordering_claims(results, campaigns, claims);
  claims.data().set("route_radius", fmt::format("{:g}", R));
  claims.data().set("effort_spread", fmt::format("{:.0f}", 100 * kEffortSpread));
  return render_report_template("summary", claims.data());
}

}  // namespace

namespace {

std::string table3_section(const PaperResults& results) {
  return render_report_template(
      "table3",
      mu::object{{"seed", std::to_string(results.get("S3", ControllerKind::asmc).scenario.seed)},
                 {"files_reading", reading_label(results.readings().front())},
                 {"rows", table3_rows(results)},
                 {"claims", table3_claims(results)}});
}

std::string observations_section(const PaperResults& results) {
  std::vector<std::string> readings;
  for (const Reading& reading : results.readings()) readings.push_back(reading_label(reading));
  mu::data data = mu::object{{"readings", template_strings(readings)}};
  for (const char* scenario : {"S1a", "S1b", "S2"}) {
    std::vector<std::string> cells;
    for (const Reading& reading : results.readings())
      cells.push_back(observed(results, scenario, reading));
    data.set(scenario, template_strings(cells));
  }
  return render_report_template("observations", data);
}

std::string runs_section(const PaperResults& results) {
  std::vector<mu::data> rows;
  for (const std::vector<PaperRun>* list : {&results.runs, &results.other_runs})
    for (const PaperRun& r : *list)
      rows.emplace_back(mu::object{
          {"scenario", r.scenario.name},
          {"reading", r.scenario.uncertainty.enabled ? reading_label(reading_of(r)) : "no draw"},
          {"controller", display_name(r.scenario.controller)},
          {"outcome", outcome(r.result)},
          {"position_error", fmt::format("{:.3g}", r.result.final_position_error)},
          {"effort", fmt::format("{:.4g}", r.result.indicators.tau_norm_integral)},
          {"sigma", fmt::format("{:.4g}", r.result.indicators.sigma_norm_integral)},
          {"kurtosis", fmt::format("{:.4g}", r.result.indicators.tau_norm_kurtosis_pearson)}});
  return render_report_template("runs", mu::object{{"runs", template_list(rows)}});
}

}  // namespace

PaperReportParts paper_report_parts(const PaperResults& results) {
  PaperReportParts parts;
  parts.summary = summary_section(results);
  parts.table3 = table3_section(results);
  parts.observations = observations_section(results);
  if (!results.campaigns.empty())
    parts.campaign = campaign_section(results) + predictor_section(results);
  if (!results.repaired.empty()) parts.campaign += repaired_law_section(results);
  parts.explanations = paper_explanations_section(results);
  parts.runs = runs_section(results);
  return parts;
}

std::string paper_report(const PaperResults& results) {
  const PaperReportParts p = paper_report_parts(results);
  return p.summary + "\n" + p.table3 + "\n" + p.observations + p.campaign +
         (p.explanations.empty() ? "" : "\n" + p.explanations) + p.runs;
}

}  // namespace remora
