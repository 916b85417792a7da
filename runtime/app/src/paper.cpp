#include "remora/app/paper.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "remora/app/time_series.h"

namespace remora {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::array<const char*, 4> kScenarios = {"S1a", "S1b", "S2", "S3"};
constexpr const std::array<ControllerKind, 3>& kControllers = kControllerKinds;

}  // namespace

const std::array<Table3Indicator, 3> kPaperTable3 = {{
    {"∫‖τ‖ dt [N s]", [](const IndicatorSummary& x) { return x.tau_norm_integral; },
     {5.67e8, 5.58e8, 5.4e8}},
    {"∫‖σ‖ dt", [](const IndicatorSummary& x) { return x.sigma_norm_integral; },
     {4.0e6, 4.83e6, 16.7e6}},
    {"kurtosis of ‖τ‖", [](const IndicatorSummary& x) { return x.tau_norm_kurtosis_pearson; },
     {3.01, 10.87, 5.03}},
}};

std::string reading_label(const Reading& reading) {
  if (reading.mode != UncertaintyParams::Mode::uniform) return to_string(reading.mode);
  return reading.sign > 0 ? "uniform, s = +1" : "uniform, s = −1";
}

const PaperRun& PaperResults::get(const std::string& scenario, ControllerKind controller,
                                  const Reading& reading) const {
  const PaperRun* own = nullptr;
  for (const PaperRun& r : runs)
    if (r.scenario.name == scenario && r.scenario.controller == controller) own = &r;
  if (reading.mode == UncertaintyParams::Mode::uniform) {
    for (const PaperRun& r : uniform_runs)
      if (r.scenario.name == scenario && r.scenario.controller == controller &&
          r.scenario.uncertainty.sign == reading.sign)
        return r;
    if (own && !own->scenario.uncertainty.enabled) return *own;  // no draw: one run for all
    own = nullptr;
  }
  if (!own)
    throw std::out_of_range("no run " + scenario + "/" + to_string(controller) + " (" +
                            reading_label(reading) + ")");
  return *own;
}

long paper_uniform_draws(long draws, long uniform_draws) {
  if (uniform_draws == -1) return std::min(draws, kDefaultPaperUniformDraws);
  if (uniform_draws < 0 || uniform_draws > kMaxPaperDraws)
    throw std::invalid_argument(fmt::format("--uniform-draws: must be an integer in [0, {}], got {}",
                                            kMaxPaperDraws, uniform_draws));
  return uniform_draws;
}

PaperResults run_paper(const std::string& dir, const std::string& out_dir,
                       const std::function<void(const std::string&, double)>& progress,
                       long draws, long uniform_draws) {
  if (draws < 0 || draws > kMaxPaperDraws)
    throw std::invalid_argument(
        fmt::format("--draws: must be an integer in [0, {}], got {}", kMaxPaperDraws, draws));
  uniform_draws = paper_uniform_draws(draws, uniform_draws);
  PaperResults results;
  results.draws = draws;
  results.uniform_draws = uniform_draws;
  std::vector<Scenario> bases;
  for (const char* name : kScenarios) {
    bases.push_back(read_scenario_file(dir + "/" + name + ".yaml"));
    for (ControllerKind kind : kControllers) {
      Scenario s = bases.back();
      s.controller = kind;
      const std::string label = fmt::format("{} {}", s.name, to_string(kind));
      RunOptions options;
      options.out_dir = out_dir;
      if (progress) options.progress = [&](double f) { progress(label, f); };
      RunResult r = run_scenario(s, options);
      results.runs.push_back({std::move(s), std::move(r)});
    }
  }
  // The other reading of the ±15 %: one sign for every parameter, s = +1 and s = -1.
  for (const Scenario& base : bases) {
    if (!base.uncertainty.enabled) continue;
    for (const Reading& reading : kPaperReadings) {
      if (reading.mode != UncertaintyParams::Mode::uniform) continue;
      for (ControllerKind kind : kControllers) {
        Scenario s = base;
        s.controller = kind;
        s.uncertainty.mode = reading.mode;
        s.uncertainty.sign = reading.sign;
        const std::string label =
            fmt::format("{} {} {}", s.name, to_string(kind), reading_label(reading));
        RunOptions options;
        if (progress) options.progress = [&](double f) { progress(label, f); };
        RunResult r = run_scenario(s, options);
        results.uniform_runs.push_back({std::move(s), std::move(r)});
      }
    }
  }
  // The campaigns: each on every core, written as one transaction per folder.
  std::mutex mutex;
  for (const Scenario& base : bases) {
    if (!base.uncertainty.enabled && !base.current.enabled) continue;  // S1a: nothing to draw
    std::vector<std::pair<UncertaintyParams::Mode, long>> modes;
    if (draws > 0) modes.emplace_back(UncertaintyParams::Mode::per_parameter, draws);
    if (base.uncertainty.enabled && uniform_draws > 0)
      modes.emplace_back(UncertaintyParams::Mode::uniform, uniform_draws);
    for (const auto& [mode, runs] : modes) {
      PaperCampaign campaign;
      campaign.scenario = base.name;
      campaign.file = fs::path(base.file).filename().string();
      campaign.mode = mode;
      CampaignOptions options;
      options.scenario_file = base.file;
      options.runs = runs;
      options.mode = mode;
      const std::string label =
          fmt::format("campaign {} {}, {} draws", base.name, to_string(mode), runs);
      if (progress)
        options.progress = [&](long done, long total) {
          const std::lock_guard<std::mutex> lock(mutex);
          progress(label, static_cast<double>(done) / static_cast<double>(total));
        };
      campaign.result = compute_campaign(options);
      if (!out_dir.empty()) {
        campaign.dir = out_dir + "/campaign/" + base.name + "/" + to_string(mode);
        const OutputFolderLock lock(campaign.dir);  // creates it, removes stale temporaries
        OutputTransaction output(campaign.dir);
        output.write("runs.csv", campaign.result.runs_csv);
        output.write("campaign.json", campaign.result.campaign_json);
        output.write("summary.json", campaign.result.summary_json, /*marker=*/true);
        output.commit();
      }
      results.campaigns.push_back(std::move(campaign));
    }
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
  std::string cause = r.failure.substr(colon == std::string::npos ? 0 : colon + 2,
                                       semicolon == std::string::npos ? std::string::npos
                                                                      : semicolon - colon - 2);
  return fmt::format("diverged at t = {:.3g} s ({})", r.end_time, cause);
}

// A diverged run's cell: its indicators cover only the start of the run.
std::string short_outcome(const RunResult& r) {
  return r.completed ? std::string("completed")
                     : fmt::format("– (diverged at t = {:.3g} s)", r.end_time);
}

struct Indicator {
  const char* label;
  double (*get)(const IndicatorSummary&);
  const std::array<double, 3>* paper;
};

const std::array<Indicator, 8> kIndicators = {{
    {"∫‖τ‖ dt [N s]", [](const IndicatorSummary& x) { return x.tau_norm_integral; }, &kPaperTable3[0].paper},
    {"∫‖σ‖ dt", [](const IndicatorSummary& x) { return x.sigma_norm_integral; }, &kPaperTable3[1].paper},
    {"kurtosis of ‖τ‖ (plain, normal = 3)",
     [](const IndicatorSummary& x) { return x.tau_norm_kurtosis_pearson; }, &kPaperTable3[2].paper},
    {"excess kurtosis of ‖τ‖", [](const IndicatorSummary& x) { return x.tau_norm_kurtosis_excess; },
     nullptr},
    {"∫‖τ‖² dt [N² s]", [](const IndicatorSummary& x) { return x.tau_norm_squared_integral; },
     nullptr},
    {"RMS ‖σ‖", [](const IndicatorSummary& x) { return x.sigma_norm_rms; }, nullptr},
    {"total variation of τ [N/s]",
     [](const IndicatorSummary& x) { return x.tau_total_variation_rate; }, nullptr},
    {"max cross-track error [m]", [](const IndicatorSummary& x) { return x.max_cross_track_error; },
     nullptr},
}};

// Table 3 under every reading: per indicator one row per reading, our three values (a diverged
// run has none) and the paper's.
std::string table3(const PaperResults& results) {
  std::string out =
      "| indicator | reading | ASMC | SMC | CTC-PD | paper ASMC | paper SMC | paper CTC-PD |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const Reading& reading : kPaperReadings) {
    out += "| outcome | " + reading_label(reading) + " ";
    for (ControllerKind k : kControllers)
      out += "| " + short_outcome(results.get("S3", k, reading).result) + " ";
    out += "| completed | completed | completed |\n";
  }
  for (const Indicator& ind : kIndicators)
    for (const Reading& reading : kPaperReadings) {
      out += fmt::format("| {} | {} ", ind.label, reading_label(reading));
      for (ControllerKind k : kControllers) {
        const RunResult& r = results.get("S3", k, reading).result;
        out += r.completed ? fmt::format("| {:.4g} ", ind.get(r.indicators)) : std::string("| – ");
      }
      for (std::size_t i = 0; i < 3; ++i)
        out += ind.paper ? fmt::format("| {:.3g} ", (*ind.paper)[i]) : std::string("| – ");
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
  if (reading.mode == UncertaintyParams::Mode::uniform && !run.scenario.uncertainty.enabled)
    return "as per_parameter (no parameter draw)";
  if (!r.completed) return outcome(r);
  if (scenario == "S1a")
    return fmt::format("peak K_11 = {:.3g} at t = {:.3g} s; K_11(10 s) = {:.3g} (K_min = {}); "
                       "u(10 s) = {:.4f} m/s",
                       r.K11_peak, r.K11_peak_time, r.final_K(0), run.scenario.gains_asmc.K_min,
                       r.final_qdot(0));
  if (scenario == "S1b") {
    const RunResult& s1a = results.get("S1a", ControllerKind::asmc).result;
    return fmt::format("K(10 s) = [{:.3g}]; xy deviation from S1a = {:.3g} m",
                       fmt::join(r.final_K.data(), r.final_K.data() + 6, ", "),
                       (r.final_q.head<2>() - s1a.final_q.head<2>()).norm());
  }
  return fmt::format("max \\|σ_i\\| below 10 μ after t = {:.3g} s; final position error [{:.2g}, "
                     "{:.2g}, {:.2g}] m (norm {:.3g} m)",
                     r.sigma_settle_time, r.final_error(0), r.final_error(1), r.final_error(2),
                     r.final_position_error);
}

// A number of summary.json (null when there was nothing to summarise) for a table cell.
std::string summary_number(const json& v) {
  return v.is_null() ? std::string("–") : fmt::format("{:.4g}", v.get<double>());
}

// "median [p5, p95]" of one indicator of a summary.json group.
std::string spread_cell(const json& indicator) {
  if (indicator.at("n").get<long>() == 0) return "–";
  return fmt::format("{} [{}, {}]", summary_number(indicator.at("median")),
                     summary_number(indicator.at("p5")), summary_number(indicator.at("p95")));
}

// summary.json's mode label ("per_parameter", "uniform+", "uniform-") as a reading.
std::string summary_reading(const std::string& mode) {
  if (mode == "uniform+") return reading_label({UncertaintyParams::Mode::uniform, 1});
  if (mode == "uniform-") return reading_label({UncertaintyParams::Mode::uniform, -1});
  return mode;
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
          : fmt::format("`remora campaign SCENARIO.yaml --runs N --uncertainty MODE` (N = {} for "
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
    const json summary = json::parse(c.result.summary_json);
    for (const json& g : summary.at("groups")) {
      const json& ci = g.at("completion_rate_wilson95");
      const json& ind = g.at("indicators");
      out += fmt::format(
          "| {} | {} | {} | {}/{} = {:.1f} % [{:.1f}, {:.1f}] | {} | {} | {} | {:.1f} % |\n",
          c.scenario, summary_reading(g.at("mode").get<std::string>()),
          display_name(controller_kind_from_string(g.at("controller").get<std::string>())),
          g.at("completed").get<long>(), g.at("runs").get<long>(),
          100.0 * g.at("completion_rate").get<double>(), 100.0 * ci[0].get<double>(),
          100.0 * ci[1].get<double>(), spread_cell(ind.at("int_sigma_norm_dt")),
          spread_cell(ind.at("int_tau_norm_dt")), spread_cell(ind.at("kurtosis_tau_norm_plain")),
          100.0 * g.at("margin_prediction").at("accuracy").get<double>());
    }
    for (const json& p : summary.at("paired")) {
      const auto cell = [&](const char* name) {
        const json& d = p.at("indicators").at(name);
        if (p.at("pairs").get<long>() == 0) return std::string("–");
        return fmt::format("{} [{}, {}]", summary_number(d.at("mean")),
                           summary_number(d.at("bootstrap95")[0]),
                           summary_number(d.at("bootstrap95")[1]));
      };
      const std::string other = p.at("difference").get<std::string>().substr(5);
      paired += fmt::format("| {} | {} | ASMC − {} | {} | {} | {} | {} |\n", c.scenario,
                            summary_reading(p.at("mode").get<std::string>()),
                            display_name(controller_kind_from_string(other)),
                            p.at("pairs").get<long>(), cell("int_sigma_norm_dt"),
                            cell("int_tau_norm_dt"), cell("kurtosis_tau_norm_plain"));
    }
  }
  return out + paired;
}

}  // namespace

std::string paper_report(const PaperResults& results) {
  std::string out;
  const PaperRun& s3a = results.get("S3", ControllerKind::asmc);
  out += fmt::format(
      "## Table 3 — S3 path following at the scenario files' seed ({}), under both readings of "
      "the ±15 %\n\n"
      "The paper: \"all the parameters in Table 1 have been increased or decreased arbitrarily "
      "by 15 %\". per_parameter (the scenario files' reading): each parameter its own sign, "
      "drawn from the seed; uniform: one sign s for every parameter, s = +1 and s = −1 (the "
      "plant's damping and the controller's nominal feed-forward then scale together). The "
      "paper's absolute values are not reproducible from its text (units unstated, spec §7); "
      "its claim is the ordering. A run that diverged has no value.\n\n",
      s3a.scenario.seed);
  out += table3(results);
  out += "\nThe paper's claims on these numbers:\n\n";
  for (const Reading& reading : kPaperReadings) {
    const Table3Claims claims = check_table3(results, reading);
    out += "- " + reading_label(reading) + ": ";
    if (claims.computable) {
      out += claims_text(claims) + ".\n";
    } else {
      out += "not computable:";
      for (ControllerKind k : kControllers)
        out += fmt::format(" {} {};", display_name(k),
                           outcome(results.get("S3", k, reading).result));
      out += "\n";
    }
  }

  out += "\n## Section 5 observations (ASMC, at the scenario files' seeds, under both "
         "readings)\n\n| scenario | the paper |";
  for (const Reading& reading : kPaperReadings) out += " " + reading_label(reading) + " |";
  out += "\n|---|---|---|---|---|\n";
  const std::array<std::pair<const char*, const char*>, 3> claims = {{
      {"S1a", "K_11 rises from K_min to ≈ 4.7 within t ∈ [0, 0.6] s, then decays to K_min"},
      {"S1b", "gains settle at non-zero values that cancel the current; xy deviation from S1a "
              "≈ 0.2 m"},
      {"S2", "steady state again by t ≈ 5 s; final position error ≈ 1e-2 m in each direction"},
  }};
  for (const auto& [scenario, paper] : claims) {
    out += fmt::format("| {} | {} |", scenario, paper);
    for (const Reading& reading : kPaperReadings)
      out += " " + observed(results, scenario, reading) + " |";
    out += "\n";
  }

  out += "\n## Every run at the scenario files' seeds\n\n"
         "| scenario | reading | controller | outcome | final position error [m] | ∫‖τ‖ dt | "
         "∫‖σ‖ dt | kurtosis ‖τ‖ |\n|---|---|---|---|---|---|---|---|\n";
  const auto row = [&](const PaperRun& r, const std::string& reading) {
    out += fmt::format("| {} | {} | {} | {} | {:.3g} | {:.4g} | {:.4g} | {:.4g} |\n",
                       r.scenario.name, reading, display_name(r.scenario.controller),
                       outcome(r.result), r.result.final_position_error,
                       r.result.indicators.tau_norm_integral,
                       r.result.indicators.sigma_norm_integral,
                       r.result.indicators.tau_norm_kurtosis_pearson);
  };
  for (const PaperRun& r : results.runs)
    row(r, r.scenario.uncertainty.enabled ? to_string(r.scenario.uncertainty.mode) : "no draw");
  for (const PaperRun& r : results.uniform_runs)
    row(r, reading_label({r.scenario.uncertainty.mode, r.scenario.uncertainty.sign}));

  if (!results.campaigns.empty()) out += campaign_section(results);
  return out;
}

}  // namespace remora
