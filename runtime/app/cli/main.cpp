// remora: the command line of the application.
//   remora model [--model NAME] [--vehicle FILE]     a built-in generated model: op counts, one
//                                                    evaluation
//   remora dynamics [--model NAME] [--vehicle FILE]  evaluate M, H, S, qddot on JSON lines from
//                                                    standard input
//   remora run SCENARIO          one scenario (a file or a built-in name): CSV time series and
//                                JSON summary
//   remora --version             the version and the built-in models' provenance
//   remora paper                 the paper's scenarios for the three controllers, Table 3 under
//                                both readings of the ±15 %, and a campaign summary
//   remora campaign SCENARIO.yaml  a Monte-Carlo campaign; campaign-merge combines its shards;
//                                  campaign-figures DIR draws a campaign folder's figures
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "remora/app/campaign.h"
#include "remora/app/campaign_figures.h"
#include "remora/app/enum_names.h"
#include "remora/app/figures.h"
#include "remora/app/integer_text.h"
#include "remora/app/mat_file.h"
#include "remora/app/paper.h"
#include "remora/app/progress.h"
#include "remora/app/report.h"
#include "remora/app/runner.h"
#include "remora/app/scenario.h"
#include "remora/app/time_series.h"
#include "remora/app/vehicle_registry.h"
#include "remora/vehicle_file/data_dir.h"

#ifndef REMORA_SCENARIOS_DIR
#define REMORA_SCENARIOS_DIR "runtime/app/scenarios"
#endif
#ifndef REMORA_PLOTS_DIR
#define REMORA_PLOTS_DIR "runtime/app/plots"
#endif

namespace {

std::string plots_dir() { return remora::data_dir("plots", REMORA_PLOTS_DIR); }

// The command line as typed, from the folder it was typed in, for the report.
std::string reproduce_command(int argc, char** argv) {
  auto quote = [](const std::string& a) {
    if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_-./=:,+@%") == std::string::npos)
      return a;
    std::string q = "'";
    for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::error_code ec;
  std::string command = "cd " + quote(std::filesystem::current_path(ec).string()) + " &&";
  for (int i = 0; i < argc; ++i) command += " " + quote(argv[i]);
  return command;
}

// The figures of one run, or why there are none.
void print_figures(const remora::FigureReport& f, const std::string& where) {
  if (!f.figures.empty())
    fmt::print("  drew {} figures (SVG and PNG) in {}\n", f.figures.size(), where);
  if (!f.skipped_reason.empty()) std::cerr << "remora: " << f.skipped_reason << "\n";
}

// --uncertainty's mode (checked by CLI11 already).
remora::UncertaintyParams::Mode parse_mode(const std::string& text) {
  return remora::from_name(text, remora::kUncertaintyModes)
      .value_or(remora::UncertaintyParams::Mode::per_parameter);
}

// The scenario a command line names: a file, or a built-in scenario by name (said on stdout).
std::string scenario_argument(const std::string& given, const std::string& scenarios_dir) {
  bool built_in = false;
  std::string path = remora::find_scenario_file(given, scenarios_dir, &built_in);
  if (built_in) fmt::print("scenario {}: the built-in {}\n", given, path);
  return path;
}

// What `remora run` changes of the scenario file: --controller, --seed, --uncertainty, --sign.
struct RunOverrides {
  std::string controller, seed, mode, sign;
};

void apply(const RunOverrides& o, remora::Scenario& s) {
  if (!o.controller.empty()) s.controller = remora::controller_kind_from_string(o.controller);
  if (!o.mode.empty()) {
    s.uncertainty.mode = parse_mode(o.mode);
    if (s.uncertainty.mode != remora::UncertaintyParams::Mode::uniform) s.uncertainty.sign = 0;
  }
  if (!o.sign.empty()) {
    if (o.sign != "1" && o.sign != "+1" && o.sign != "-1")
      throw std::invalid_argument("--sign: must be 1 or -1, got '" + o.sign + "'");
    if (s.uncertainty.mode != remora::UncertaintyParams::Mode::uniform)
      throw std::invalid_argument(fmt::format(
          "--sign applies only to the uniform reading; the scenario's is {} (add --uncertainty "
          "uniform)",
          remora::to_string(s.uncertainty.mode)));
    s.uncertainty.sign = o.sign == "-1" ? -1 : 1;
  }
  if (!o.seed.empty()) s.set_seed(remora::parse_seed(o.seed));
}

int run_one(const std::string& file, const RunOverrides& overrides, const std::string& out_dir,
            bool plot, bool quiet, bool mat, bool stop_on_warning) {
  remora::Scenario s = remora::read_scenario_file(file);
  apply(overrides, s);
  // The folder is this process's until it exits; the run's files are one transaction: CSV,
  // figures and waypoints first, the JSON summary last.
  const remora::OutputFolderLock lock(out_dir);
  remora::OutputTransaction output(out_dir);
  remora::RunOptions options;
  options.out_dir = out_dir;
  options.output = &output;
  options.mat = mat;  // committed with the CSV and JSON, or not at all
  options.stop_on_warning = stop_on_warning;
  remora::Progress progress(quiet);
  const std::string label = s.name + " " + remora::to_string(s.controller);
  if (progress.enabled()) options.progress = [&](double f) { progress.update(label, f); };
  const remora::RunResult r = remora::run_scenario(s, options);
  progress.clear();
  const auto& i = r.indicators;
  fmt::print("{} with {} (seed {}): {} at t = {:.3f} s\n", r.scenario, r.controller, r.seed,
             r.completed ? "completed" : "STOPPED", r.end_time);
  fmt::print(
      "  final position error {:.4g} m, int|tau|dt {:.4g} N s, int|sigma|dt {:.4g}, "
      "kurtosis |tau| {:.4g}\n",
      r.final_position_error, i.tau_norm_integral, i.sigma_norm_integral,
      i.tau_norm_kurtosis_pearson);
  if (r.saturated_time > 0.0)
    fmt::print(
        "  thrusters saturated {:.3g} s; allocation error |S(tau_applied - tau_cmd)| max "
        "{:.4g} (t = {:.3f} s), integral {:.4g}\n",
        r.saturated_time, r.allocation_error_max, r.allocation_error_max_time,
        r.allocation_error_integral);
  for (const auto& f : r.failures)
    fmt::print("  thruster {} failed at t = {:.3f} s: allocation rank {}{}\n", f.name, f.time,
               f.allocation_rank, f.message.empty() ? "" : "; " + f.message);
  remora::FigureReport figures;
  if (plot) {
    remora::RunResult staged = r;  // the figures read the CSV where it is until the commit
    staged.csv_path = output.temporary(std::filesystem::path(r.csv_path).filename().string());
    figures = remora::make_run_figures(
        staged, s, out_dir, plots_dir(),
        [&](const std::string& what, double done) { progress.update(what, done); }, &output);
    progress.clear();
  }
  output.commit();
  fmt::print("  wrote {} and {}\n", r.csv_path, r.json_path);
  if (mat) fmt::print("  wrote {}\n", r.mat_path);
  if (plot) print_figures(figures, out_dir);
  if (!r.completed) {
    std::cerr << "remora run: " << r.failure << "\n";
    return 3;
  }
  return 0;
}

// --draws N, --uniform-draws N: an integer in [0, kMaxPaperDraws], or an error naming the flag.
long parse_draws(const std::string& text, const char* flag = "--draws") {
  try {
    return remora::parse_integer<long>(text, flag, 0, remora::kMaxPaperDraws);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " (0: no campaign)");
  }
}

// A CLI11 check by parse_integer's rule, for an option CLI11 then converts itself.
template <class Integer>
CLI::Validator integer_in(Integer low, Integer high) {
  return CLI::Validator(
      [low, high](std::string& text) -> std::string {
        try {
          static_cast<void>(remora::parse_integer<Integer>(text, "value", low, high));
          return {};
        } catch (const std::invalid_argument& e) {
          return std::string(e.what()).substr(std::string("value: ").size());
        }
      },
      fmt::format("INT in [{}, {}]", low, high));
}

int run_paper(const std::string& scenarios_dir, const std::string& out_dir, long draws,
              long uniform_draws, long explanation_draws, bool quiet, bool figures_too, bool mat,
              const std::string& command) {
  // Every scenario file checked before the output folder is made or anything is run.
  const std::vector<remora::Scenario> scenarios = remora::read_paper_scenarios(scenarios_dir);
  const remora::OutputFolderLock lock(out_dir);  // and the temporaries of a killed run go
  remora::Progress progress(quiet);
  std::function<void(const std::string&, double)> show;
  if (progress.enabled())
    show = [&](const std::string& label, double f) { progress.update(label, f); };
  const remora::PaperResults results =
      remora::run_paper(scenarios, out_dir, show, draws, uniform_draws, mat, explanation_draws);
  progress.clear();
  const std::string report = remora::paper_report(results);
  remora::write_file_atomically(out_dir + "/paper.md", report);
  std::cout << report << "\nCSV, JSON and this report (paper.md) are in " << out_dir << "\n";
  if (!figures_too) return 0;
  // The figures and report.html / report.md.
  const remora::FigureReport figures =
      remora::make_paper_figures(results, out_dir, plots_dir(), show);
  progress.clear();
  remora::write_paper_report(results, figures, out_dir, command);
  print_figures(figures, out_dir);
  std::cout << "Report: " << out_dir << "/report.html (and report.md)\n";
  return 0;  // divergences are results of the reproduction, reported above
}

// The figures of a campaign folder (campaign_figures.h); false when some are missing.
bool draw_campaign_figures(const std::string& dir, bool quiet) {
  remora::Progress progress(quiet);
  const remora::FigureReport figures = remora::make_campaign_figures(
      dir, plots_dir(), [&](const std::string& what, double done) { progress.update(what, done); });
  progress.clear();
  print_figures(figures, dir);
  return figures.made;
}

int run_campaign_command(remora::CampaignOptions options, bool quiet, bool plot) {
  remora::Progress progress(quiet);
  std::mutex mutex;
  const auto start = std::chrono::steady_clock::now();
  if (progress.enabled())
    options.progress = [&](long done, long total) {
      const std::lock_guard<std::mutex> lock(mutex);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0.0;
      const double left = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
      progress.update(
          fmt::format("campaign {}/{} runs, {:.1f} runs/s, {:.0f} s left", done, total, rate, left),
          static_cast<double>(done) / static_cast<double>(total));
    };
  const remora::CampaignReport r = remora::run_campaign(options);
  progress.clear();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << r.table;
  fmt::print("{} runs in this shard ({} run now, {} kept) in {:.1f} s: {}, {}\n", r.tasks, r.ran,
             r.kept, seconds, r.runs_csv, r.summary_json);
  if (plot) draw_campaign_figures(options.out_dir, quiet);
  return 0;
}

// ----------------------------------------------------------------------------------------------
// The subcommands: each adds its options to its own state and returns what it does.

// What a subcommand does once the command line is parsed; its exit status.
using Action = std::function<int()>;
struct Subcommand {
  CLI::App* app;
  Action action;
};

// `remora model` and `remora dynamics`: a built-in generated model, described or evaluated.
std::vector<Subcommand> add_model_commands(CLI::App& app) {
  struct State {
    std::string vehicle_file, model_name = "micro_auv";
  };
  const auto state = std::make_shared<State>();
  std::vector<std::string> models;
  for (const auto& v : remora::built_in_vehicles()) models.emplace_back(v.name);
  CLI::App* model = app.add_subcommand("model",
                                       "show a built-in vehicle's generated model: op "
                                       "counts and one evaluation");
  CLI::App* dynamics = app.add_subcommand(
      "dynamics",
      "read JSON lines {\"q\",\"qdot\",\"tau\",\"vc\"} on standard input and write M, "
      "H, S and qddot for each");
  for (CLI::App* command : {model, dynamics}) {
    command->add_option("--model", state->model_name, "the built-in generated model")
        ->capture_default_str()
        ->check(CLI::IsMember(models));
    command->add_option("--vehicle", state->vehicle_file,
                        "evaluate with this vehicle file's values (same structure as the model)");
  }
  return {{model,
           [state] {
             remora::built_in_vehicle(state->model_name).describe(state->vehicle_file, std::cout);
             return 0;
           }},
          {dynamics, [state] {
             const auto& vehicle = remora::built_in_vehicle(state->model_name);
             return vehicle.evaluate_dynamics(state->vehicle_file, std::cin, std::cout,
                                              std::cerr) == 0
                        ? 0
                        : 1;
           }}};
}

// `remora run SCENARIO`.
Subcommand add_run_command(CLI::App& app, const std::shared_ptr<std::string>& scenarios_dir) {
  struct State {
    std::string scenario_file, out_dir = "out";
    RunOverrides overrides;
    bool plot = false, quiet = false, mat = false, stop_on_warning = false;
  };
  const auto s = std::make_shared<State>();
  CLI::App* run = app.add_subcommand("run", "run one scenario: CSV time series and JSON summary");
  run->add_option("scenario", s->scenario_file,
                  "scenario file (YAML), or a built-in scenario's name (S1a, S1b, S2, S3, ...)")
      ->required();
  run->add_option("--controller", s->overrides.controller, "override the scenario's controller")
      ->check(CLI::IsMember(remora::names(remora::kControllerKinds)));
  run->add_option("--seed", s->overrides.seed,
                  "override the scenario's seed (an integer in [0, 2^64 - 1])");
  run->add_option("--uncertainty", s->overrides.mode,
                  "override the scenario's reading of the ±15 %: per_parameter, uniform or "
                  "uniform_range")
      ->check(CLI::IsMember(remora::names(remora::kUncertaintyModes)));
  run->add_option("--sign", s->overrides.sign,
                  "the uniform reading's one sign for every parameter: 1 or -1");
  run->add_option("--out", s->out_dir, "output folder")->capture_default_str();
  run->add_flag("--plot", s->plot, "also draw the run's figures (SVG and PNG, with gnuplot)");
  run->add_flag("--quiet", s->quiet, "no progress display");
  run->add_flag("--mat", s->mat, "also write a MATLAB .mat file beside the CSV");
  run->add_flag("--stop-on-warning", s->stop_on_warning,
                "stop the run when its divergence early warning fires (outcome: warned)");
  return {run, [s, scenarios_dir] {
            return run_one(scenario_argument(s->scenario_file, *scenarios_dir), s->overrides,
                           s->out_dir, s->plot, s->quiet, s->mat, s->stop_on_warning);
          }};
}

// `remora paper`: the paper's scenarios, campaigns and report; `--scenarios` sets the folder
// the other subcommands find built-in scenarios in too.
Subcommand add_paper_command(CLI::App& app, const std::shared_ptr<std::string>& scenarios_dir,
                             int argc, char** argv) {
  struct State {
    std::string out_dir = "out/paper", draws = "256", uniform_draws, explanation_draws;
    bool quiet = false, mat = false, no_figures = false;
  };
  const auto s = std::make_shared<State>();
  CLI::App* paper = app.add_subcommand(
      "paper",
      "run S1a, S1b, S2, S3 for ASMC, SMC and CTC-PD; print Table 3 and the paper's "
      "observations beside ours");
  paper->add_option("--out", s->out_dir, "output folder")->capture_default_str();
  paper
      ->add_option("--draws", s->draws,
                   "campaign draws per perturbed scenario in the per_parameter reading; "
                   "0: no campaign")
      ->capture_default_str();
  paper->add_option("--uniform-draws", s->uniform_draws,
                    "campaign draws per perturbed scenario in the uniform reading, each with "
                    "s = +1 and -1 (only the current differs between them); default 32, or "
                    "--draws if fewer; 0: none");
  paper->add_option(
      "--explanation-draws", s->explanation_draws,
      "campaign draws per perturbed scenario for each explanation of the paper's "
      "success (one-sign reading, fixed-step solver, damping-only current, and "
      "their combinations); default 32, or --draws if fewer (none with --draws 0); 0: "
      "the seed runs only");
  paper->add_option("--scenarios", *scenarios_dir, "folder of S1a.yaml, S1b.yaml, S2.yaml, S3.yaml")
      ->capture_default_str();
  paper->add_flag("--quiet", s->quiet, "no progress display");
  paper->add_flag("--mat", s->mat, "also write a MATLAB .mat file beside each run's CSV");
  paper->add_flag("--no-figures", s->no_figures,
                  "write the runs and paper.md only: no figures, no report.html / report.md");
  return {paper, [s, scenarios_dir, argc, argv] {
            return run_paper(
                *scenarios_dir, s->out_dir, parse_draws(s->draws),
                s->uniform_draws.empty() ? -1 : parse_draws(s->uniform_draws, "--uniform-draws"),
                s->explanation_draws.empty()
                    ? -1
                    : parse_draws(s->explanation_draws, "--explanation-draws"),
                s->quiet, !s->no_figures, s->mat, reproduce_command(argc, argv));
          }};
}

// `remora campaign SCENARIO`.
Subcommand add_campaign_command(CLI::App& app, const std::shared_ptr<std::string>& scenarios_dir) {
  struct State {
    remora::CampaignOptions options;
    std::string controllers = "asmc,smc,pd", mode, shard = "1/1", seed, simd = "on";
    CLI::Option* seed_option = nullptr;
    bool quiet = false, plot = false;
  };
  const auto s = std::make_shared<State>();
  CLI::App* campaign = app.add_subcommand(
      "campaign",
      "a Monte-Carlo campaign: N parameter draws and currents for each controller, "
      "on all cores; runs.csv, summary.json");
  campaign
      ->add_option("scenario", s->options.scenario_file,
                   "scenario file (YAML), or a built-in scenario's name")
      ->required();
  campaign->add_option("--runs", s->options.runs, "number of runs (draws)")
      ->capture_default_str()
      ->check(integer_in(1L, remora::kMaxCampaignRuns));
  campaign->add_option("--controllers", s->controllers, "comma-separated: asmc,smc,pd")
      ->capture_default_str();
  campaign
      ->add_option("--uncertainty", s->mode,
                   "per_parameter, uniform (each run with s = +1 and s = -1) or "
                   "uniform_range (default: the scenario's)")
      ->check(CLI::IsMember(remora::names(remora::kUncertaintyModes)));
  s->seed_option = campaign->add_option(
      "--seed", s->seed, "campaign seed, an integer in [0, 2^64 - 1] (default: the scenario's)");
  campaign->add_option("--jobs", s->options.jobs, "worker threads (default: all cores)")
      ->check(integer_in(1, remora::kMaxCampaignJobs));
  campaign
      ->add_option("--simd", s->simd,
                   "on: each worker runs several draws at once in SIMD lanes where the processor "
                   "has them (AVX2: 4), the same rows bit for bit; off: one at a time")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  campaign
      ->add_option("--shard", s->shard,
                   "run only the K-th of N deterministic slices of the runs, K/N")
      ->capture_default_str();
  campaign->add_flag("--resume", s->options.resume,
                     "keep the whole rows of OUT/runs.csv and run only what is missing");
  campaign->add_flag("--stop-on-warning", s->options.stop_on_warning,
                     "stop each run when its divergence early warning fires (outcome: warned)");
  campaign->add_flag("--replace", s->options.replace,
                     "replace the campaign of other settings that OUT holds");
  campaign->add_option("--out", s->options.out_dir, "output folder")->capture_default_str();
  campaign->add_flag("--quiet", s->quiet, "no progress display");
  campaign->add_flag("--plot", s->plot,
                     "also draw the campaign's figures into OUT (SVG and PNG, with gnuplot)");
  return {campaign, [s, scenarios_dir] {
            remora::CampaignOptions o = s->options;
            o.controllers.clear();
            std::stringstream list(s->controllers);
            for (std::string name; std::getline(list, name, ',');)
              o.controllers.push_back(remora::controller_kind_from_string(name));
            if (*s->seed_option) o.seed = remora::parse_seed(s->seed);
            o.scenario_file = scenario_argument(o.scenario_file, *scenarios_dir);
            if (!s->mode.empty()) o.mode = parse_mode(s->mode);
            o.simd = s->simd == "on";
            const std::optional<remora::Shard> shard = remora::parse_shard(s->shard);
            if (!shard)
              throw std::invalid_argument("--shard must be K/N with 1 <= K <= N, e.g. 1/4, got '" +
                                          s->shard + "'");
            o.shard = shard->k;
            o.shards = shard->n;
            return run_campaign_command(o, s->quiet, s->plot);
          }};
}

// `remora campaign-merge DIRS...`.
Subcommand add_merge_command(CLI::App& app) {
  struct State {
    std::vector<std::string> dirs;
    std::string out_dir = "out/campaign";
    bool plot = false, quiet = false;
  };
  const auto s = std::make_shared<State>();
  CLI::App* merge =
      app.add_subcommand("campaign-merge",
                         "combine the shard folders of one campaign into one runs.csv and "
                         "summary.json (the same as the unsharded campaign)");
  merge->add_option("dirs", s->dirs, "the shard folders")->required();
  merge->add_option("--out", s->out_dir, "output folder")->capture_default_str();
  merge->add_flag("--plot", s->plot,
                  "also draw the campaign's figures into OUT (SVG and PNG, with gnuplot)");
  merge->add_flag("--quiet", s->quiet, "no progress display");
  return {merge, [s] {
            const remora::CampaignReport r = remora::merge_campaigns(s->dirs, s->out_dir);
            std::cout << r.table << "merged " << s->dirs.size() << " shards, " << r.tasks
                      << " rows: " << r.runs_csv << ", " << r.summary_json << "\n";
            if (s->plot) draw_campaign_figures(s->out_dir, s->quiet);
            return 0;
          }};
}

// `remora campaign-figures DIR`.
Subcommand add_campaign_figures_command(CLI::App& app) {
  struct State {
    std::string dir;
    bool quiet = false;
  };
  const auto s = std::make_shared<State>();
  CLI::App* figures =
      app.add_subcommand("campaign-figures",
                         "draw (again) the figures of a campaign folder from its runs.csv and "
                         "summary.json");
  figures->add_option("dir", s->dir, "the campaign folder")->required();
  figures->add_flag("--quiet", s->quiet, "no progress display");
  return {figures, [s] { return draw_campaign_figures(s->dir, s->quiet) ? 0 : 1; }};
}

}  // namespace

int main(int argc, char** argv) try {  // the try: nothing escapes main, even from the set-up
  CLI::App app{"remora: model-based control of small underwater vehicles"};
  app.require_subcommand(1);
  std::vector<Subcommand> commands = add_model_commands(app);
  app.set_version_flag(
      "--version", [] { return remora::version_report(); },
      "print the version and the built-in generated models' provenance");
  const auto scenarios_dir =
      std::make_shared<std::string>(remora::data_dir("scenarios", REMORA_SCENARIOS_DIR));
  commands.push_back(add_run_command(app, scenarios_dir));
  commands.push_back(add_paper_command(app, scenarios_dir, argc, argv));
  commands.push_back(add_campaign_command(app, scenarios_dir));
  commands.push_back(add_merge_command(app));
  commands.push_back(add_campaign_figures_command(app));
  // A command line CLI11 refuses exits 2, as every other refusal does (CLI11's own codes are
  // 100 and up); --help and --version exit 0.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const Subcommand& c : commands)
      if (*c.app) return c.action();
  } catch (const std::exception& e) {
    std::cerr << "remora: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
} catch (const std::exception& e) {
  std::cerr << "remora: error: " << e.what() << "\n";
  return 2;
}
