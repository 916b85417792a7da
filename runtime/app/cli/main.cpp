// remora: the command line of the application.
//   remora model [--model NAME] [--vehicle FILE]     a built-in generated model: op counts, one
//                                                    evaluation
//   remora dynamics [--model NAME] [--vehicle FILE]  evaluate M, H, S, qddot on JSON lines from
//                                                    standard input
//   remora run SCENARIO.yaml     one scenario: CSV time series and JSON summary
//   remora paper                 the paper's scenarios for the three controllers, Table 3
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <unistd.h>

#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "remora/app/figures.h"
#include "remora/app/paper.h"
#include "remora/app/progress.h"
#include "remora/app/report.h"
#include "remora/app/runner.h"
#include "remora/app/scenario.h"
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

int run_one(const std::string& file, const std::string& controller, long long seed,
            const std::string& out_dir, bool plot, bool quiet) {
  remora::Scenario s = remora::read_scenario_file(file);
  if (!controller.empty()) s.controller = remora::controller_kind_from_string(controller);
  if (seed >= 0) {
    s.set_seed(static_cast<std::uint64_t>(seed));
  }
  std::filesystem::create_directories(out_dir);
  remora::RunOptions options;
  options.out_dir = out_dir;
  remora::Progress progress(quiet);
  const std::string label = s.name + " " + remora::to_string(s.controller);
  if (progress.enabled()) options.progress = [&](double f) { progress.update(label, f); };
  const remora::RunResult r = remora::run_scenario(s, options);
  progress.clear();
  const auto& i = r.indicators;
  fmt::print("{} with {} (seed {}): {} at t = {:.3f} s\n", r.scenario, r.controller, r.seed,
             r.completed ? "completed" : "STOPPED", r.end_time);
  fmt::print("  final position error {:.4g} m, int|tau|dt {:.4g} N s, int|sigma|dt {:.4g}, "
             "kurtosis |tau| {:.4g}\n",
             r.final_position_error, i.tau_norm_integral, i.sigma_norm_integral,
             i.tau_norm_kurtosis_pearson);
  if (r.saturated_time > 0.0)
    fmt::print("  thrusters saturated {:.3g} s; allocation error |S(tau_applied - tau_cmd)| max "
               "{:.4g} (t = {:.3f} s), integral {:.4g}\n",
               r.saturated_time, r.allocation_error_max, r.allocation_error_max_time,
               r.allocation_error_integral);
  for (const auto& f : r.failures)
    fmt::print("  thruster {} failed at t = {:.3f} s: allocation rank {}{}\n", f.name, f.time,
               f.allocation_rank, f.message.empty() ? "" : "; " + f.message);
  fmt::print("  wrote {} and {}\n", r.csv_path, r.json_path);
  if (plot) {
    const remora::FigureReport f = remora::make_run_figures(
        r, s, out_dir, plots_dir(),
        [&](const std::string& what, double done) { progress.update(what, done); });
    progress.clear();
    print_figures(f, out_dir);
  }
  if (!r.completed) {
    std::cerr << "remora run: " << r.failure << "\n";
    return 3;
  }
  return 0;
}

int run_paper(const std::string& scenarios_dir, const std::string& out_dir, int seeds,
              bool quiet, bool figures_too, const std::string& command) {
  std::filesystem::create_directories(out_dir);
  remora::Progress progress(quiet);
  std::function<void(const std::string&, double)> show;
  if (progress.enabled()) show = [&](const std::string& label, double f) { progress.update(label, f); };
  const remora::PaperResults results =
      remora::run_paper(scenarios_dir, out_dir, show, seeds);
  progress.clear();
  const std::string report = remora::paper_report(results);
  remora::write_file_atomically(out_dir + "/paper.md", report);
  std::cout << report << "\nCSV, JSON and this report (paper.md) are in " << out_dir << "\n";
  if (!figures_too) return 0;
  // The figures and report.html / report.md.
  const remora::FigureReport figures = remora::make_paper_figures(
      results, out_dir, plots_dir(), show);
  progress.clear();
  remora::write_paper_report(results, figures, out_dir, command);
  print_figures(figures, out_dir);
  std::cout << "Report: " << out_dir << "/report.html (and report.md)\n";
  return 0;  // divergences are results of the reproduction, reported above
}

}  // namespace

int main(int argc, char** argv) try {  // the try: nothing escapes main, even from the set-up
  CLI::App app{"remora: model-based control of small underwater vehicles"};
  app.require_subcommand(1);

  std::string vehicle_file, model_name = "micro_auv";
  std::vector<std::string> models;
  for (const auto& v : remora::built_in_vehicles()) models.emplace_back(v.name);
  CLI::App* model = app.add_subcommand("model", "show a built-in vehicle's generated model: op "
                                                "counts and one evaluation");
  CLI::App* dynamics = app.add_subcommand(
      "dynamics", "read JSON lines {\"q\",\"qdot\",\"tau\",\"vc\"} on standard input and write M, "
                  "H, S and qddot for each");
  for (CLI::App* command : {model, dynamics}) {
    command->add_option("--model", model_name, "the built-in generated model")
        ->capture_default_str()
        ->check(CLI::IsMember(models));
    command->add_option("--vehicle", vehicle_file,
                        "evaluate with this vehicle file's values (same structure as the model)");
  }
  std::string scenario_file, controller, out_dir = "out";
  long long seed = -1;
  CLI::App* run = app.add_subcommand("run", "run one scenario: CSV time series and JSON summary");
  run->add_option("scenario", scenario_file, "scenario file (YAML)")->required();
  run->add_option("--controller", controller, "override the scenario's controller")
      ->check(CLI::IsMember({"asmc", "smc", "pd"}));
  run->add_option("--seed", seed, "override the scenario's seed")->check(CLI::NonNegativeNumber);
  run->add_option("--out", out_dir, "output folder")->capture_default_str();
  bool plot = false, quiet = false;
  run->add_flag("--plot", plot, "also draw the run's figures (SVG and PNG, with gnuplot)");
  run->add_flag("--quiet", quiet, "no progress display");

  std::string scenarios_dir = remora::data_dir("scenarios", REMORA_SCENARIOS_DIR);
  std::string paper_out = "out/paper";
  CLI::App* paper = app.add_subcommand(
      "paper", "run S1a, S1b, S2, S3 for ASMC, SMC and CTC-PD; print Table 3 and the paper's "
               "observations beside ours");
  paper->add_option("--out", paper_out, "output folder")->capture_default_str();
  int paper_seeds = 16;
  paper->add_option("--seeds", paper_seeds,
                    "also run the perturbed scenarios for seeds 1..N (0: only the files' seeds)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  paper->add_option("--scenarios", scenarios_dir, "folder of S1a.yaml, S1b.yaml, S2.yaml, S3.yaml")
      ->capture_default_str();
  paper->add_flag("--quiet", quiet, "no progress display");
  bool no_figures = false;
  paper->add_flag("--no-figures", no_figures,
                  "write the runs and paper.md only: no figures, no report.html / report.md");
  CLI11_PARSE(app, argc, argv);

  try {
    if (*model) {
      remora::built_in_vehicle(model_name).describe(vehicle_file, std::cout);
      return 0;
    }
    if (*dynamics) {
      const auto& vehicle = remora::built_in_vehicle(model_name);
      return vehicle.evaluate_dynamics(vehicle_file, std::cin, std::cout, std::cerr) == 0 ? 0 : 1;
    }
    if (*run) return run_one(scenario_file, controller, seed, out_dir, plot, quiet);
    if (*paper)
      return run_paper(scenarios_dir, paper_out, paper_seeds, quiet, !no_figures,
                       reproduce_command(argc, argv));
  } catch (const std::exception& e) {
    std::cerr << "remora: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
} catch (const std::exception& e) {
  std::cerr << "remora: error: " << e.what() << "\n";
  return 2;
}
