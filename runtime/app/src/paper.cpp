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
#include "remora/app/statistics.h"
#include "remora/app/time_series.h"

namespace remora {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::array<const char*, 4> kScenarios = {"S1a", "S1b", "S2", "S3"};
constexpr const std::array<ControllerKind, 3>& kControllers = kControllerKinds;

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

// Table 3 under every reading: per indicator one row per reading, our three values (a diverged
// run has none) and the paper's.
std::string table3(const PaperResults& results) {
  std::string out =
      "| indicator | reading | ASMC | SMC | CTC-PD | paper ASMC | paper SMC | paper CTC-PD |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const Reading& reading : results.readings()) {
    out += "| outcome | " + reading_label(reading) + " ";
    for (ControllerKind k : kControllers)
      out += "| " + short_outcome(results.get("S3", k, reading).result) + " ";
    out += "| completed | completed | completed |\n";
  }
  for (const Table3Row& row : kTable3Rows)
    for (const Reading& reading : results.readings()) {
      out += fmt::format("| {} | {} ", row.indicator->labelled(), reading_label(reading));
      for (ControllerKind k : kControllers) {
        const RunResult& r = results.get("S3", k, reading).result;
        out += r.completed ? fmt::format("| {:.4g} ", row.indicator->of(r)) : std::string("| – ");
      }
      for (std::size_t i = 0; i < 3; ++i)
        out += row.paper ? fmt::format("| {:.3g} ", (*row.paper)[i]) : std::string("| – ");
      out += "|\n";
    }
  return out;
}

std::string claims_text(const Table3Claims& c) {
  return fmt::format(
      "about equal control effort — spread of ∫‖τ‖ dt {:.1f} %; ASMC has the smallest ∫‖σ‖ dt — "
      "{}; ASMC has the smallest kurtosis of ‖τ‖ — {}",
      100 * c.effort_spread, c.asmc_smallest_sigma_integral ? "holds" : "does NOT hold",
      c.asmc_smallest_kurtosis ? "holds" : "does NOT hold");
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

std::string campaign_section(const PaperResults& results) {
  const std::string heading =
      results.draws == results.uniform_draws
          ? fmt::format("{} draws per scenario and reading", results.draws)
          : fmt::format("{} draws per scenario in the per_parameter reading, {} in the uniform one",
                        results.draws, results.uniform_draws);
  const std::string command =
      results.draws == results.uniform_draws
          ? fmt::format("`remora campaign SCENARIO.yaml --runs {} --uncertainty MODE`",
                        results.draws)
          : fmt::format(
                "`remora campaign SCENARIO.yaml --runs N --uncertainty MODE` (N = {} for "
                "per_parameter, {} for uniform)",
                results.draws, results.uniform_draws);
  std::string out = fmt::format(
      "\n## Campaign: {}\n\n"
      "`remora campaign` (docs/campaign.md) run in-process: draw i of a scenario has its own "
      "±15 % parameter draw and its own current, derived from the scenario file's seed and i "
      "only, and the three controllers meet the same ones (paired). The per_parameter reading "
      "draws a sign per parameter; the uniform reading runs every draw with s = +1 and s = −1 "
      "(one sign for all parameters, so only the current differs between its draws, and fewer "
      "draws serve: `--uniform-draws`). Completion "
      "with its Wilson 95 % interval; ∫‖σ‖ dt, ∫‖τ‖ dt and the plain kurtosis of ‖τ‖ (Table 3's "
      "indicators) as median [p5, p95] over the completed runs; the damping margin's sign "
      "against the outcome. Each campaign's rows and summary are in "
      "campaign/SCENARIO/MODE/ (runs.csv, summary.json, campaign.json), the same bytes as "
      "{} writes.\n\n"
      "| scenario | reading | controller | completed [95 % CI] | ∫‖σ‖ dt | ∫‖τ‖ dt [N s] | "
      "kurtosis of ‖τ‖ | margin's sign right |\n|---|---|---|---|---|---|---|---|\n",
      heading, command);
  std::string paired =
      "\nPaired differences over the draws all three controllers completed (mean and "
      "percentile-bootstrap 95 % interval of ASMC minus the other; negative: ASMC smaller):\n\n"
      "| scenario | reading | difference | pairs | Δ∫‖σ‖ dt | Δ∫‖τ‖ dt [N s] | Δ kurtosis of "
      "‖τ‖ |\n|---|---|---|---|---|---|---|\n";
  for (const PaperCampaign& c : results.campaigns) {
    for (const CampaignGroup& g : c.result.summary.groups) {
      const auto spread = [&](const Indicator* ind) {
        return spread_cell(g.indicators.at(ind->key));
      };
      out += fmt::format(
          "| {} | {} | {} | {}/{} = {:.1f} % [{:.1f}, {:.1f}] | {} | {} | {} | {:.1f} % |\n",
          c.scenario, reading_label_of_mode_label(g.mode),
          display_name(controller_kind_from_string(g.controller)), g.completed, g.runs,
          100.0 * g.completion_rate, 100.0 * g.completion_wilson95.first,
          100.0 * g.completion_wilson95.second, spread(kCampaignHeadlineIndicators[0]),
          spread(kCampaignHeadlineIndicators[1]), spread(kCampaignHeadlineIndicators[2]),
          100.0 * g.margin_prediction.accuracy);
    }
    for (const CampaignPairs& p : c.result.summary.paired) {
      const auto cell = [&](const Indicator* ind) {
        const PairedDifference& d = p.indicators.at(ind->key);
        if (p.pairs == 0) return std::string("–");
        return fmt::format("{} [{}, {}]", summary_number(d.difference.mean),
                           summary_number(d.bootstrap95.first),
                           summary_number(d.bootstrap95.second));
      };
      const std::string other = p.difference.substr(5);
      paired += fmt::format(
          "| {} | {} | ASMC − {} | {} | {} | {} | {} |\n", c.scenario,
          reading_label_of_mode_label(p.mode), display_name(controller_kind_from_string(other)),
          p.pairs, cell(kCampaignHeadlineIndicators[0]), cell(kCampaignHeadlineIndicators[1]),
          cell(kCampaignHeadlineIndicators[2]));
    }
  }
  return out + paired;
}

// The per_parameter campaigns under the repaired law beside the paper's, group by group.
std::string repaired_law_section(const PaperResults& results) {
  const char* form = to_string(kRepairedDampingFeedforward);
  std::string out = fmt::format(
      "\n## The repaired law on the per_parameter draws\n\n"
      "The same draws (the same parameters and currents) with `controller.damping_feedforward: "
      "{}`: the damping eq. (43) feeds forward is the nominal damping of the reference "
      "velocity ν_r = J (q̇_d − λ e), D_n(ν_r) ν_r, not D_n(ν) ν: it does not grow with the "
      "measured velocity at all, so the plant's own quadratic damping wins at high speed "
      "(docs/campaign.md, \"Damping feed-forwards that cannot blow up\", where it completes "
      "every draw and costs nothing on the nominal plant). Rows and summaries in "
      "campaign/SCENARIO/per_parameter_{}/.\n\n"
      "| scenario | controller | paper's law completed | repaired completed [95 % CI] | "
      "∫‖σ‖ dt, paper's law | ∫‖σ‖ dt, repaired |\n|---|---|---|---|---|---|\n",
      form, form);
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
      out += fmt::format("| {} | {} | {} | {}/{} = {:.1f} % [{:.1f}, {:.1f}] | {} | {} |\n",
                         r.scenario, display_name(controller_kind_from_string(g.controller)),
                         before, g.completed, g.runs, 100.0 * g.completion_rate,
                         100.0 * g.completion_wilson95.first, 100.0 * g.completion_wilson95.second,
                         before_sigma, spread_cell(g.indicators.at(kSigmaNormIntegral.key)));
    }
  }
  return out;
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

// The divergence predictor's verdicts and early warnings against the outcomes of the campaigns'
// draws, per scenario and reading: 2x2 tables (plus the marginal row) per controller.
std::string predictor_section(const PaperResults& results) {
  constexpr double kWarningBy = 0.05;  // [s]
  std::string out = fmt::format(
      "\n## The divergence predictor on the campaigns' draws\n\n"
      "Before each run, the divergence prediction (docs/campaign.md, \"A predictor and an early "
      "warning\") gives the draw a verdict from its finite-escape rays and its frozen loop: "
      "`diverges`, `survives`, or `marginal` (only roll or pitch rays, which a route's turn or the "
      "current's fluctuation may or may not kick the run into). During the run, its early warning "
      "fires at the first step of a `diverges` draw, or when the state's balance along a ray "
      "reaches the threshold. Each table counts the campaign's runs (runs.csv's `prediction` and "
      "`early_warning` against `outcome`: failed is any outcome but completed); right "
      "(non-marginal) counts the `diverges` that failed and the `survives` that completed; the "
      "warning is right by t = {:g} s when it fired by then in a run that failed, or did not in "
      "one "
      "that completed.\n",
      kWarningBy);
  for (const PaperCampaign& c : results.campaigns) {
    const std::vector<CampaignRow>& rows = c.result.rows;
    std::vector<std::string> modes;
    for (const CampaignRow& r : rows)
      if (std::find(modes.begin(), modes.end(), r.mode_label()) == modes.end())
        modes.push_back(r.mode_label());
    for (const std::string& mode : modes) {
      out += fmt::format("\n**{}, {}** (runs failed / completed)\n\n| |", c.scenario,
                         reading_label_of_mode_label(mode));
      for (ControllerKind k : kControllers) out += fmt::format(" {} |", display_name(k));
      out += "\n|---|";
      for (std::size_t i = 0; i < kControllers.size(); ++i) out += "---|";
      out += "\n";
      struct Counts {
        std::map<std::string, std::array<long, 2>> verdict;  // verdict -> [failed, completed]
        std::array<std::array<long, 2>, 2> warned{};         // [fired by][failed, completed]
      };
      std::array<Counts, 3> counts{};
      for (const CampaignRow& r : rows) {
        if (r.mode_label() != mode) continue;
        Counts& n = counts[static_cast<std::size_t>(controller_kind_from_string(r.controller))];
        const std::size_t completed = r.outcome == "completed" ? 1 : 0;
        ++n.verdict[r.prediction.empty() ? "–" : r.prediction][completed];
        const bool fired = r.early_warning <= kWarningBy;  // NaN: not fired
        ++n.warned[fired ? 0 : 1][completed];
      }
      const auto row = [&](const std::string& label, const auto& cell) {
        out += "| " + label + " |";
        for (const Counts& n : counts) out += " " + cell(n) + " |";
        out += "\n";
      };
      for (const char* verdict : {"diverges", "survives", "marginal"})
        row(fmt::format("predicted `{}`", verdict), [&](const Counts& n) {
          const auto it = n.verdict.find(verdict);
          const std::array<long, 2> v = it == n.verdict.end() ? std::array<long, 2>{} : it->second;
          return fmt::format("{} / {}", v[0], v[1]);
        });
      row("right (non-marginal)", [&](const Counts& n) {
        const auto get = [&](const char* v, std::size_t i) {
          const auto it = n.verdict.find(v);
          return it == n.verdict.end() ? 0L : it->second[i];
        };
        const long right = get("diverges", 0) + get("survives", 1);
        const long all = right + get("diverges", 1) + get("survives", 0);
        const long marginal = get("marginal", 0) + get("marginal", 1);
        return all + marginal == 0 ? std::string("–")
                                   : fmt::format("{}; marginal {:.0f} %", fraction_text(right, all),
                                                 100.0 * static_cast<double>(marginal) /
                                                     static_cast<double>(all + marginal));
      });
      row(fmt::format("warned by t = {:g} s", kWarningBy),
          [&](const Counts& n) { return fmt::format("{} / {}", n.warned[0][0], n.warned[0][1]); });
      row("not warned",
          [&](const Counts& n) { return fmt::format("{} / {}", n.warned[1][0], n.warned[1][1]); });
      row("warning right", [&](const Counts& n) {
        return fraction_text(n.warned[0][0] + n.warned[1][1],
                             n.warned[0][0] + n.warned[0][1] + n.warned[1][0] + n.warned[1][1]);
      });
    }
  }
  return out;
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

std::string summary_section(const PaperResults& results) {
  const CampaignRows campaigns(results);
  const std::vector<Reading> readings = results.readings();
  const RunResult& s1a = results.get("S1a", ControllerKind::asmc).result;
  const double K_min = results.get("S1a", ControllerKind::asmc).scenario.gains_asmc.K_min;
  const std::optional<Route>& s3_route = results.get("S3", ControllerKind::asmc).scenario.route;
  const double R = s3_route ? s3_route->los.radius : 1.0;

  std::string out =
      "## The paper's claims, checked\n\n"
      "One row per claim of the paper's section 5 and Table 3: the paper's statement, the "
      "criterion Remora applies to it (the paper's \"≈\" read as stated), and per reading of the "
      "±15 % Remora's number for ASMC at the scenario files' seed and over the campaign's draws "
      "(median [2.5 %, 97.5 %] over the completed draws) with the share of draws in which the "
      "claim holds (a diverged draw fails it; Wilson 95 % interval). A claim holds when that "
      "interval lies above one half, is refuted when below, and is undecided otherwise; S1a has "
      "no draw, so its one run decides.\n\n"
      "| claim | the paper | criterion |";
  for (const Reading& reading : readings) out += " " + reading_label(reading) + " |";
  out += " verdict |\n|---|---|---|";
  for (std::size_t i = 0; i < readings.size(); ++i) out += "---|";
  out += "---|\n";
  const auto add_row = [&](const std::string& claim, const std::string& paper,
                           const std::string& criterion,
                           const std::function<Cell(const Reading&)>& measure) {
    out += fmt::format("| {} | {} | {} |", claim, paper, criterion);
    std::vector<Verdict> verdicts;
    for (const Reading& reading : readings) {
      const Cell c = measure(reading);
      verdicts.push_back(c.verdict);
      out += fmt::format(" {} — **{}** |", c.text, verdict_text(c.verdict));
    }
    const bool same = std::all_of(verdicts.begin(), verdicts.end(),
                                  [&](Verdict v) { return v == verdicts.front(); });
    out += fmt::format(" {} |\n", same ? verdict_text(verdicts.front()) : "depends on the reading");
  };

  // S1a: one deterministic run for every reading.
  add_row("S1a: K₁₁'s peak",
          "K_11 rises from K_min to ≈ 4.7 within t ∈ [0, 0.6] s, then decays "
          "to K_min",
          "peak within ±20 % of 4.7 at t ≤ 0.6 s; K_11(end) = K_min", [&](const Reading&) {
            const bool ok = std::abs(s1a.K11_peak / kPaperK11Peak - 1.0) <= 0.2 &&
                            s1a.K11_peak_time <= 0.6 && s1a.final_K(0) <= K_min * (1 + 1e-9);
            return Cell{fmt::format("peak {:.3g} at t = {:.3g} s; K_11(end) = {:.3g}", s1a.K11_peak,
                                    s1a.K11_peak_time, s1a.final_K(0)),
                        s1a.completed && ok ? Verdict::holds : Verdict::refuted};
          });
  const QuantityClaim deviation{
      "S1b", " m",
      [&](const RunResult& r) { return (r.final_q.head<2>() - s1a.final_q.head<2>()).norm(); },
      [&](const CampaignRow& r) {
        return std::hypot(r.number(kFinalX.key) - s1a.final_q(0),
                          r.number(kFinalY.key) - s1a.final_q(1));
      },
      [](double v) { return v >= 0.5 * kPaperS1bDeviation && v <= 2 * kPaperS1bDeviation; }};
  add_row("S1b: deviation from S1a",
          "the xy trajectories with and without disturbance deviate by "
          "≈ 0.2 m",
          "xy distance of the end points within [0.1, 0.4] m",
          [&](const Reading& r) { return quantity_cell(results, campaigns, deviation, r); });
  const QuantityClaim settle{"S2", " s", [](const RunResult& r) { return kSigmaSettleTime.of(r); },
                             [](const CampaignRow& r) { return r.number(kSigmaSettleTime.key); },
                             [](double v) { return v <= 1.2 * kPaperS2SettleTime; }};
  add_row("S2: settling", "steady state again by t ≈ 5 s after the current starts at 1 s",
          "max_i \\|σ_i\\| below 10 μ from t ≤ 6 s on",
          [&](const Reading& r) { return quantity_cell(results, campaigns, settle, r); });
  const QuantityClaim final_error{
      "S2", " m", [](const RunResult& r) { return kFinalPositionError.of(r); },
      [](const CampaignRow& r) { return r.number(kFinalPositionError.key); },
      [](double v) { return v <= 2 * kPaperS2AxisError * std::sqrt(3.0); }};
  add_row("S2: final error", "final position error ≈ 1e-2 m in each direction",
          "‖e(end)‖ ≤ 2e-2 √3 m",
          [&](const Reading& r) { return quantity_cell(results, campaigns, final_error, r); });
  const QuantityClaim tracking{
      "S3", " m", [](const RunResult& r) { return kMaxCrossTrackError.of(r); },
      [](const CampaignRow& r) { return r.number(kMaxCrossTrackError.key); },
      [R](double v) { return v <= R; }};
  add_row("S3: tracking", "ASMC keeps the AUV on the route at constant speed despite the current",
          fmt::format("max distance to the route ≤ R = {:g} m", R),
          [&](const Reading& r) { return quantity_cell(results, campaigns, tracking, r); });
  add_row("Table 3: ∫‖σ‖ dt", "ASMC 4.0e6 < SMC 4.83e6 < CTC-PD 16.7e6",
          "ASMC's the smallest of the three", [&](const Reading& r) {
            return ordering_cell(
                results, campaigns,
                [](const Table3Claims& c) { return c.asmc_smallest_sigma_integral; }, r);
          });
  add_row("Table 3: kurtosis of ‖τ‖", "ASMC 3.01 < CTC-PD 5.03 < SMC 10.87",
          "ASMC's the smallest of the three", [&](const Reading& r) {
            return ordering_cell(
                results, campaigns, [](const Table3Claims& c) { return c.asmc_smallest_kurtosis; },
                r);
          });
  add_row("Table 3: ∫‖τ‖ dt", "about equal: 5.67e8, 5.58e8, 5.4e8 (spread 5 %)",
          fmt::format("spread (max − min) / min ≤ {:.0f} %", 100 * kEffortSpread),
          [&](const Reading& r) {
            return ordering_cell(
                results, campaigns,
                [](const Table3Claims& c) { return c.effort_spread <= kEffortSpread; }, r);
          });
  return out;
}

}  // namespace

PaperReportParts paper_report_parts(const PaperResults& results) {
  PaperReportParts parts;
  parts.summary = summary_section(results);
  const std::vector<Reading> readings = results.readings();
  const PaperRun& s3a = results.get("S3", ControllerKind::asmc);
  std::string& t3 = parts.table3;
  t3 += fmt::format(
      "## Table 3 — S3 path following at the scenario files' seed ({}), under both readings of "
      "the ±15 %\n\n"
      "The paper: \"all the parameters in Table 1 have been increased or decreased arbitrarily "
      "by 15 %\". {} is the scenario files' reading. uniform: one sign s for every parameter, "
      "s = +1 and s = −1 (the plant's damping and the controller's nominal feed-forward then "
      "scale together); per_parameter: each parameter its own sign, drawn from the seed. The "
      "paper's absolute values are not reproducible from its text (units unstated, equations.md "
      "§7); "
      "its claim is the ordering. A run that diverged has no value.\n\n",
      s3a.scenario.seed, reading_label(readings.front()));
  t3 += table3(results);
  t3 += "\nThe paper's claims on these numbers:\n\n";
  for (const Reading& reading : readings) {
    const Table3Claims claims = check_table3(results, reading);
    t3 += "- " + reading_label(reading) + ": ";
    if (claims.computable) {
      t3 += claims_text(claims) + ".\n";
    } else {
      t3 += "not computable:";
      for (ControllerKind k : kControllers)
        t3 +=
            fmt::format(" {} {};", display_name(k), outcome(results.get("S3", k, reading).result));
      t3 += "\n";
    }
  }

  std::string& obs = parts.observations;
  obs +=
      "## Section 5 observations (ASMC, at the scenario files' seeds, under both "
      "readings)\n\n| scenario | the paper |";
  for (const Reading& reading : readings) obs += " " + reading_label(reading) + " |";
  obs += "\n|---|---|";
  for (std::size_t i = 0; i < readings.size(); ++i) obs += "---|";
  obs += "\n";
  const std::array<std::pair<const char*, const char*>, 3> claims = {{
      {"S1a", "K_11 rises from K_min to ≈ 4.7 within t ∈ [0, 0.6] s, then decays to K_min"},
      {"S1b",
       "gains settle at non-zero values that cancel the current; xy deviation from S1a "
       "≈ 0.2 m"},
      {"S2", "steady state again by t ≈ 5 s; final position error ≈ 1e-2 m in each direction"},
  }};
  for (const auto& [scenario, paper] : claims) {
    obs += fmt::format("| {} | {} |", scenario, paper);
    for (const Reading& reading : readings)
      obs += " " + observed(results, scenario, reading) + " |";
    obs += "\n";
  }

  if (!results.campaigns.empty()) parts.campaign = campaign_section(results);
  if (!results.campaigns.empty()) parts.campaign += predictor_section(results);
  if (!results.repaired.empty()) parts.campaign += repaired_law_section(results);
  parts.explanations = paper_explanations_section(results);

  std::string& out = parts.runs;
  out +=
      "\n## Every run at the scenario files' seeds\n\n"
      "| scenario | reading | controller | outcome | final position error [m] | ∫‖τ‖ dt | "
      "∫‖σ‖ dt | kurtosis ‖τ‖ |\n|---|---|---|---|---|---|---|---|\n";
  const auto row = [&](const PaperRun& r) {
    out += fmt::format(
        "| {} | {} | {} | {} | {:.3g} | {:.4g} | {:.4g} | {:.4g} |\n", r.scenario.name,
        r.scenario.uncertainty.enabled ? reading_label(reading_of(r)) : "no draw",
        display_name(r.scenario.controller), outcome(r.result), r.result.final_position_error,
        r.result.indicators.tau_norm_integral, r.result.indicators.sigma_norm_integral,
        r.result.indicators.tau_norm_kurtosis_pearson);
  };
  for (const PaperRun& r : results.runs) row(r);
  for (const PaperRun& r : results.other_runs) row(r);
  return parts;
}

std::string paper_report(const PaperResults& results) {
  const PaperReportParts p = paper_report_parts(results);
  return p.summary + "\n" + p.table3 + "\n" + p.observations + p.campaign +
         (p.explanations.empty() ? "" : "\n" + p.explanations) + p.runs;
}

}  // namespace remora
