// `remora paper`'s explanations of why the paper's figures show no divergence (docs/campaign.md,
// "The paper's success, explained"): each explanation's runs at the scenario files' seeds and
// its campaigns, and the report's table of them beside the paper's values.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "remora/app/campaign_figures.h"
#include "remora/app/indicators.h"
#include "remora/app/paper.h"
#include "remora/app/report_templates.h"
#include "remora/app/statistics.h"
#include "remora/app/time_series.h"

namespace remora {

namespace mu = kainjow::mustache;

namespace {

constexpr const std::array<ControllerKind, 3>& kControllers = kControllerKinds;
constexpr std::array<const char*, 3> kPerturbed = {"S1b", "S2", "S3"};

// The paper's values the table compares with (its section 5 and Table 3).
constexpr double kPaperS1bDeviation = 0.2;            // [m] §5.2.1, Figure 7
constexpr double kPaperS2AxisError = 1e-2;            // [m] per axis, §5.2.2, Figure 9
constexpr double kPaperSmcOverAsmc = 4.83e6 / 4.0e6;  // Table 3's ∫‖σ‖ dt, SMC over ASMC
constexpr double kEffortSpread = 0.10;  // "about equal": the paper's own spread is 5 %
// A ratio "near the paper's": within this factor of it either way.
constexpr double kRatioFactor = 1.5;
// Completion "as the paper's figures": at least this share of the draws.
constexpr double kCompletionShare = 0.95;

Scenario explained(const Scenario& base, const Explanation& e) {
  Scenario s = base;
  if (s.uncertainty.enabled) {
    s.uncertainty.mode = e.reading.mode;
    s.uncertainty.sign = e.reading.sign;
  }
  s.plant_integrator = e.integrator;
  if (e.integrator == Integrator::fixed_rk4) s.plant_substeps = 1;
  s.current.coupling = e.coupling;
  return s;
}

const Scenario& scenario_named(const std::vector<Scenario>& bases, const std::string& name) {
  for (const Scenario& s : bases)
    if (s.name == name) return s;
  throw std::invalid_argument("paper: no scenario " + name);
}

// The campaign rows of an explanation, by scenario.
std::map<std::string, std::vector<CampaignRow>> rows_of(const PaperExplanation& e) {
  std::map<std::string, std::vector<CampaignRow>> rows;
  for (const PaperCampaign& c : e.campaigns) rows[c.scenario] = c.result.rows;
  return rows;
}

double median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  return quantile_of_sorted(values, 0.5);
}

// One measured quantity of a row: at the seed, over the draws (a median, or a share), and
// whether it is as the paper's.
struct Measured {
  std::string text;
  bool as_paper = false;
};

std::string number_text(double v, const char* unit = "") {
  return std::isfinite(v) ? fmt::format("{:.3g}{}", v, unit) : std::string("–");
}

std::string share_text(long k, long n) {
  if (n == 0) return "–";
  return fmt::format("{}/{} = {:.0f} %", k, n,
                     100.0 * static_cast<double>(k) / static_cast<double>(n));
}

Measured completion_at_seed(const PaperExplanation& e) {
  long k = 0, n = 0;
  for (const PaperRun& r : e.runs) {
    if (r.scenario.name == "S1a") continue;
    ++n;
    k += r.result.completed;
  }
  return {share_text(k, n), k == n};
}

Measured completion_over_draws(const std::map<std::string, std::vector<CampaignRow>>& rows) {
  long k = 0, n = 0;
  for (const auto& [scenario, list] : rows)
    for (const CampaignRow& r : list) {
      ++n;
      k += r.outcome == "completed";
    }
  return {share_text(k, n),
          n > 0 && static_cast<double>(k) >= kCompletionShare * static_cast<double>(n)};
}

// An ASMC quantity: at the seed, and its median over the completed draws. As the paper's when
// `holds` holds for the median (or, without draws, for the seed's value).
Measured asmc_quantity(const PaperExplanation& e,
                       const std::map<std::string, std::vector<CampaignRow>>& rows,
                       const std::string& scenario, const char* unit,
                       const std::function<double(const RunResult&)>& at_seed,
                       const std::function<double(const CampaignRow&)>& in_draw,
                       const std::function<bool(double)>& holds) {
  const RunResult& seed = e.get(scenario, ControllerKind::asmc).result;
  const double seed_value = seed.completed ? at_seed(seed) : std::nan("");
  std::vector<double> values;
  const auto it = rows.find(scenario);
  if (it != rows.end())
    for (const CampaignRow& r : it->second)
      if (r.controller == "asmc" && r.outcome == "completed") values.push_back(in_draw(r));
  const std::string seed_text =
      seed.completed ? number_text(seed_value, unit) : std::string("diverged");
  if (it == rows.end() || it->second.empty()) return {seed_text, holds(seed_value)};
  const double m = median(values);
  return {fmt::format("{}; {} ({} draws)", seed_text, number_text(m, unit), values.size()),
          holds(m)};
}

// S3's three controllers at the seed and in each draw where all three completed.
struct S3Triples {
  std::optional<std::array<IndicatorSummary, 3>> at_seed;
  std::vector<std::array<IndicatorSummary, 3>> in_draws;
};

S3Triples s3_triples(const PaperExplanation& e,
                     const std::map<std::string, std::vector<CampaignRow>>& rows) {
  S3Triples t;
  std::array<IndicatorSummary, 3> seed{};
  bool all = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const RunResult& r = e.get("S3", kControllers[i]).result;
    all = all && r.completed;
    seed[i] = r.indicators;
  }
  if (all) t.at_seed = seed;
  const auto it = rows.find("S3");
  if (it == rows.end()) return t;
  t.in_draws = completed_triples(it->second);
  return t;
}

// A Table 3 ordering: at the seed, and the share of the paired draws in which it holds. As the
// paper's when it holds in more than half of them (without draws: at the seed).
Measured ordering(const S3Triples& t, bool has_draws,
                  const std::function<bool(const Table3Claims&)>& holds) {
  const auto claim = [&](const std::array<IndicatorSummary, 3>& x) {
    return holds(check_table3({&x[0], &x[1], &x[2]}));
  };
  const std::string seed = t.at_seed ? (claim(*t.at_seed) ? "holds" : "fails") : "–";
  if (!has_draws) return {seed, t.at_seed && claim(*t.at_seed)};
  const auto k = static_cast<long>(std::count_if(t.in_draws.begin(), t.in_draws.end(), claim));
  const auto n = static_cast<long>(t.in_draws.size());
  return {fmt::format("{}; {}", seed, share_text(k, n)), 2 * k > n};
}

Measured smc_over_asmc(const S3Triples& t, bool has_draws) {
  const auto ratio = [](const std::array<IndicatorSummary, 3>& x) {
    return x[1].sigma_norm_integral / x[0].sigma_norm_integral;
  };
  const auto near = [](double r) {
    return std::isfinite(r) && r >= kPaperSmcOverAsmc / kRatioFactor &&
           r <= kPaperSmcOverAsmc * kRatioFactor;
  };
  const double seed = t.at_seed ? ratio(*t.at_seed) : std::nan("");
  if (!has_draws) return {number_text(seed), near(seed)};
  std::vector<double> values(t.in_draws.size());
  std::transform(t.in_draws.begin(), t.in_draws.end(), values.begin(), ratio);
  const double m = median(values);
  return {fmt::format("{}; {} ({} draws)", number_text(seed), number_text(m), values.size()),
          near(m)};
}

// One explanation's row: the eight cells of the table, each with whether it is as the paper's.
std::array<Measured, 8> explanation_cells(const PaperExplanation& e, bool has_draws) {
  const auto rows = rows_of(e);
  const RunResult& s1a = e.get("S1a", ControllerKind::asmc).result;
  const S3Triples triples = s3_triples(e, rows);
  return {
      completion_at_seed(e),
      has_draws ? completion_over_draws(rows) : Measured{"–", false},
      asmc_quantity(
          e, rows, "S1b", " m",
          [&](const RunResult& r) { return (r.final_q.head<2>() - s1a.final_q.head<2>()).norm(); },
          [&](const CampaignRow& r) {
            return std::hypot(r.number(kFinalX.key) - s1a.final_q(0),
                              r.number(kFinalY.key) - s1a.final_q(1));
          },
          [](double v) { return v >= 0.5 * kPaperS1bDeviation && v <= 2 * kPaperS1bDeviation; }),
      asmc_quantity(
          e, rows, "S2", " m", [](const RunResult& r) { return kFinalPositionError.of(r); },
          [](const CampaignRow& r) { return r.number(kFinalPositionError.key); },
          [](double v) { return v <= 2 * kPaperS2AxisError * std::sqrt(3.0); }),
      ordering(triples, has_draws,
               [](const Table3Claims& c) { return c.asmc_smallest_sigma_integral; }),
      ordering(triples, has_draws, [](const Table3Claims& c) { return c.asmc_smallest_kurtosis; }),
      ordering(triples, has_draws,
               [](const Table3Claims& c) { return c.effort_spread <= kEffortSpread; }),
      smc_over_asmc(triples, has_draws)};
}

// The table's rows, one per explanation, and the names of those as the paper in the most
// columns (every one of a tie, quoted).
struct ExplanationRows {
  mu::data rows{mu::data::type::list};
  std::string closest;
  int best = 0;
};

ExplanationRows explanation_rows(const PaperResults& results, std::size_t columns) {
  ExplanationRows out;
  std::vector<std::pair<int, std::string>> scores;
  for (const PaperExplanation& e : results.explanations) {
    int score = 0;
    std::vector<mu::data> cells;
    for (const Measured& m : explanation_cells(e, results.explanation_draws > 0)) {
      cells.emplace_back(mu::object{{"text", m.text}, {"as_paper", m.as_paper}});
      score += m.as_paper;
    }
    out.rows.push_back(mu::object{{"name", e.explanation.name},
                                  {"cells", template_list(cells)},
                                  {"score", std::to_string(score)},
                                  {"columns", std::to_string(columns)}});
    scores.emplace_back(score, e.explanation.name);
  }
  out.best = std::max_element(scores.begin(), scores.end())->first;
  for (const auto& [score, name] : scores)
    if (score == out.best) out.closest += (out.closest.empty() ? "" : ", ") + ("\"" + name + "\"");
  return out;
}

}  // namespace

const PaperRun& PaperExplanation::get(const std::string& scenario,
                                      ControllerKind controller) const {
  for (const PaperRun& r : runs)
    if (r.scenario.name == scenario && (scenario == "S1a" || r.scenario.controller == controller))
      return r;
  throw std::invalid_argument(fmt::format("paper: explanation '{}' has no run {} {}",
                                          explanation.name, scenario, to_string(controller)));
}

long paper_explanation_draws(long draws, long explanation_draws) {
  if (explanation_draws == -1) return std::min(draws, kDefaultPaperExplanationDraws);
  if (explanation_draws < 0 || explanation_draws > kMaxPaperDraws)
    throw std::invalid_argument(
        fmt::format("--explanation-draws: must be an integer in [0, {}], got {}", kMaxPaperDraws,
                    explanation_draws));
  return explanation_draws;
}

std::vector<PaperExplanation> run_paper_explanations(
    const std::vector<Scenario>& bases, const std::string& out_dir, long draws,
    const std::function<void(const std::string&, double)>& progress) {
  if (draws < 0 || draws > kMaxPaperDraws)
    throw std::invalid_argument(fmt::format(
        "--explanation-draws: must be an integer in [0, {}], got {}", kMaxPaperDraws, draws));
  std::vector<PaperExplanation> out;
  std::mutex mutex;
  for (const Explanation& e : kPaperExplanations) {
    PaperExplanation x;
    x.explanation = e;
    const auto run = [&](const Scenario& base, ControllerKind kind) {
      Scenario s = explained(base, e);
      s.controller = kind;
      const std::string label = fmt::format("{} {} ({})", s.name, to_string(kind), e.name);
      RunOptions options;
      if (progress) options.progress = [&](double f) { progress(label, f); };
      RunResult r = run_scenario(s, options);
      x.runs.push_back({std::move(s), std::move(r)});
    };
    run(scenario_named(bases, "S1a"), ControllerKind::asmc);
    for (const char* name : kPerturbed)
      for (ControllerKind kind : kControllers) run(scenario_named(bases, name), kind);
    if (draws > 0) {
      for (const char* name : kPerturbed) {
        const Scenario& base = scenario_named(bases, name);
        PaperCampaign campaign;
        campaign.scenario = base.name;
        campaign.file = std::filesystem::path(base.file).filename().string();
        campaign.mode = e.reading.mode;
        CampaignOptions options;
        options.scenario_file = base.file;
        options.runs = draws;
        options.mode = e.reading.mode;
        options.plant_integrator = e.integrator;
        options.current_coupling = e.coupling;
        const std::string label =
            fmt::format("campaign {} ({}), {} draws", base.name, e.name, draws);
        if (progress)
          options.progress = [&](long done, long total) {
            const std::lock_guard<std::mutex> lock(mutex);
            progress(label, static_cast<double>(done) / static_cast<double>(total));
          };
        campaign.result = compute_campaign(options);
        if (!out_dir.empty()) {
          campaign.dir = fmt::format("{}/campaign/{}/explained_{}", out_dir, base.name, e.slug);
          const OutputFolderLock lock(campaign.dir);
          OutputTransaction output(campaign.dir);
          output.write("runs.csv", campaign.result.runs_csv);
          output.write("campaign.json", campaign.result.campaign_json);
          output.write("summary.json", campaign.result.summary_json, /*marker=*/true);
          output.commit();
        }
        x.campaigns.push_back(std::move(campaign));
      }
    }
    out.push_back(std::move(x));
  }
  return out;
}

std::string paper_explanations_section(const PaperResults& results) {
  if (results.explanations.empty()) return {};
  constexpr std::size_t kColumns = 8;  // explanation_cells()
  const ExplanationRows rows = explanation_rows(results, kColumns);
  return render_report_template(
      "explanations",
      mu::object{{"has_draws", results.explanation_draws > 0},
                 {"draws", std::to_string(results.explanation_draws)},
                 {"completion_share", fmt::format("{:.0f}", 100 * kCompletionShare)},
                 {"ratio_factor", fmt::format("{:g}", kRatioFactor)},
                 {"smc_over_asmc", fmt::format("{:.2f}", kPaperSmcOverAsmc)},
                 {"effort_spread", fmt::format("{:.0f}", 100 * kEffortSpread)},
                 {"s1b_deviation", fmt::format("{:g}", kPaperS1bDeviation)},
                 {"s2_axis_error", fmt::format("{:g}", kPaperS2AxisError)},
                 {"explanations", rows.rows},
                 {"closest", rows.closest},
                 {"best", std::to_string(rows.best)},
                 {"columns", std::to_string(kColumns)}});
}

}  // namespace remora
