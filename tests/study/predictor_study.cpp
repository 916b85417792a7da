// How well divergence_prediction.h predicts the runs of a per-parameter campaign: for each
// scenario and controller, runs 0..N-1 of the campaign (the same draws and currents,
// campaign.h), the verdict before each run against how it ended, and the early warning by
// t = --by against how it ended, its threshold chosen on the even runs and measured on the odd.
//
//   predictor_study --scenarios DIR [--scenario S1b]... [--controllers asmc,smc,pd] [--runs N]
//                   [--first I] [--uniform +1|-1] [--by 0.05] [--runs-csv FILE]
// (--first: runs I..I+N-1; --uniform: the uniform reading with that sign instead of
// per-parameter draws)
// (--runs-csv: one row per run with the verdict, the rays and the warning's first crossing time
// of every threshold of the grid, for other analyses)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "micro_auv/model.hpp"
#include "remora/app/campaign.h"
#include "remora/app/runner.h"
#include "remora/app/scenario.h"
#include "remora/control/damping_margin.h"
#include "remora/control/divergence_prediction.h"
#include "remora/control/uncertainty.h"

namespace {

using Model = remora::micro_auv::Model;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The warning's thresholds tried: 10 per decade from 1e-3 to 1e3.
std::vector<double> threshold_grid() {
  std::vector<double> grid;
  for (int i = -30; i <= 30; ++i) grid.push_back(std::pow(10.0, i / 10.0));
  return grid;
}

struct Row {
  long run = 0;
  bool completed = true;
  std::string outcome;
  double end_time = 0.0;
  double first_step = kInf;  // the time of the first state observed [s]
  int runaway_axis = -1;     // of a failed run: argmax |ν_i| at its last finite state
  remora::DivergencePrediction prediction;
  double damping_margin = 0.0;
  std::vector<double> first_crossing;  // per grid threshold, the first time the index >= it [s]
  double predict_seconds = 0.0, warning_seconds = 0.0, run_seconds = 0.0;
  double rays_seconds = 0.0, frozen_seconds = 0.0;  // the prediction's two parts
};

double min_attitude_escape(const remora::DivergencePrediction& p) {
  double r = kInf;
  for (const remora::EscapeRay& ray : p.rays)
    if (ray.attitude()) r = std::min(r, ray.escape_speed);
  return r;
}

// The reading of the ±15 %: per_parameter, or uniform with the sign `uniform_sign` (±1).
Row run_one(const remora::Scenario& base, remora::ControllerKind kind, long run,
            const std::vector<double>& grid, int uniform_sign) {
  remora::Scenario s = base;
  s.controller = kind;
  s.set_seed(remora::campaign_run_seed(base.seed, run));
  s.uncertainty.mode = uniform_sign == 0 ? remora::UncertaintyParams::Mode::per_parameter
                                         : remora::UncertaintyParams::Mode::uniform;
  s.uncertainty.sign = uniform_sign;
  const Model::Params nominal;
  const auto perturbed = remora::perturb_parameters(nominal, s.uncertainty);
  const bool quadratic_feedforward =
      s.damping_feedforward == remora::DampingFeedforward::nominal ||
      s.damping_feedforward == remora::DampingFeedforward::guaranteed;
  const Model::Params controller_params =
      s.damping_feedforward == remora::DampingFeedforward::guaranteed
          ? remora::with_damping_scaled(nominal,
                                        remora::guaranteed_damping_fraction(s.uncertainty.relative))
          : nominal;
  const Model::Params fed_forward = quadratic_feedforward
                                        ? controller_params
                                        : remora::with_damping_scaled(controller_params, 0.0);

  Row row;
  row.run = run;
  const auto t0 = std::chrono::steady_clock::now();
  row.prediction = remora::predict_divergence<Model>(fed_forward, perturbed.params, s.gains(),
                                                     remora::initial_command(s),
                                                     remora::frozen_loop_settings(s));
  const auto t1 = std::chrono::steady_clock::now();
  row.predict_seconds = std::chrono::duration<double>(t1 - t0).count();
  {  // the two parts of the prediction's cost, again, separately
    const remora::MismatchField<Model> field(fed_forward, perturbed.params);
    const auto a = std::chrono::steady_clock::now();
    static_cast<void>(remora::escape_rays(field, remora::DivergenceThresholds{}.growth_tolerance));
    const auto b = std::chrono::steady_clock::now();
    static_cast<void>(remora::frozen_loop(field, remora::initial_command(s), s.gains(),
                                          remora::frozen_loop_settings(s)));
    const auto c = std::chrono::steady_clock::now();
    row.rays_seconds = std::chrono::duration<double>(b - a).count();
    row.frozen_seconds = std::chrono::duration<double>(c - b).count();
  }

  remora::DivergenceWarning warning(row.prediction, kInf);
  row.first_crossing.assign(grid.size(), kInf);
  std::size_t crossed = 0;  // the grid is increasing: the thresholds below it have fired
  remora::Vector6 last_nu = remora::Vector6::Zero();
  double warning_seconds = 0.0;
  remora::RunOptions options;
  options.observe_plant = [&](double t, const remora::PlantState& x) {
    row.first_step = std::min(row.first_step, t);
    const auto w0 = std::chrono::steady_clock::now();
    static_cast<void>(warning.update(t, x.q, x.qdot));
    warning_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    while (crossed < grid.size() && warning.index() >= grid[crossed])
      row.first_crossing[crossed++] = t;
    last_nu = remora::body_velocity(x.q, x.qdot);
  };
  const auto r0 = std::chrono::steady_clock::now();
  const remora::RunResult result =
      remora::run_closed_loop<Model>(s, nominal, remora::thruster_names_of<Model>(), options);
  row.run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
  row.warning_seconds = warning_seconds;
  row.completed = result.completed;
  row.outcome = remora::to_string(result.outcome);
  row.end_time = result.end_time;
  row.damping_margin = result.margin.min;
  if (!row.completed) last_nu.cwiseAbs().maxCoeff(&row.runaway_axis);
  return row;
}

// How "fired by `by`" predicts a failed run, over the runs of one parity (-1: all). A failed run
// counts as caught only if the warning fired at a state the plant still integrated.
struct WarningScore {
  long tp = 0, fp = 0, fn = 0, tn = 0;
  long late = 0;  // failed runs whose warning came only after their end
  [[nodiscard]] long total() const { return tp + fp + fn + tn; }
  [[nodiscard]] double accuracy() const {
    return total() ? static_cast<double>(tp + tn) / static_cast<double>(total()) : 0.0;
  }
};

struct Group {
  std::string scenario, controller;
  std::vector<Row> rows;
};

// `on_verdict`: DivergenceWarning's fire_on_verdict (a `diverges` draw fires at its first step).
WarningScore score(const std::vector<const Row*>& rows, std::size_t threshold, double by,
                   int parity, bool on_verdict) {
  WarningScore w;
  for (const Row* r : rows) {
    if (parity >= 0 && r->run % 2 != parity) continue;
    const double t = on_verdict && r->prediction.verdict == remora::DivergenceVerdict::diverges
                         ? r->first_step
                         : r->first_crossing[threshold];
    const bool fired = std::isfinite(t) && t <= by + 1e-12;
    if (!r->completed) {
      if (fired && t <= r->end_time) {
        ++w.tp;
      } else {
        ++w.fn;
        if (fired) ++w.late;
      }
    } else {
      (fired ? w.fp : w.tn) += 1;
    }
  }
  return w;
}

// The threshold index with the best accuracy on the even runs: the middle of its plateau.
std::size_t choose_threshold(const std::vector<const Row*>& rows, std::size_t grid_size, double by,
                             bool on_verdict) {
  double best = -1.0;
  for (std::size_t i = 0; i < grid_size; ++i)
    best = std::max(best, score(rows, i, by, 0, on_verdict).accuracy());
  std::size_t lo = grid_size, hi = 0;
  for (std::size_t i = 0; i < grid_size; ++i)
    if (score(rows, i, by, 0, on_verdict).accuracy() >= best - 1e-12) {
      lo = std::min(lo, i);
      hi = std::max(hi, i);
    }
  return (lo + hi) / 2;
}

std::vector<const Row*> pointers(const std::vector<Row>& rows) {
  std::vector<const Row*> p;
  p.reserve(rows.size());
  for (const Row& r : rows) p.push_back(&r);
  return p;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double percent(long a, long b) {
  return b ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : 0.0;
}

void print_verdicts(const std::vector<Group>& groups) {
  fmt::print(
      "\n## Pre-run verdict (all runs)\n\n"
      "| scenario | controller | runs | failed | diverges: failed / completed | "
      "survives: completed / failed | marginal: completed / failed | right (non-marginal) "
      "| marginal | damping_margin's sign right |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Group& g : groups) {
    long c[3][2] = {{0, 0}, {0, 0}, {0, 0}};  // verdict x (completed, failed)
    long margin_right = 0;
    for (const Row& r : g.rows) {
      c[static_cast<int>(r.prediction.verdict)][r.completed ? 0 : 1] += 1;
      margin_right += (r.damping_margin < 0.0) == !r.completed;
    }
    const long n = static_cast<long>(g.rows.size());
    const long decided = c[0][0] + c[0][1] + c[1][0] + c[1][1];
    fmt::print(
        "| {} | {} | {} | {} | {} / {} | {} / {} | {} / {} | {:.1f} % | {:.1f} % | "
        "{:.1f} % |\n",
        g.scenario, g.controller, n, c[0][1] + c[1][1] + c[2][1], c[0][1], c[0][0], c[1][0],
        c[1][1], c[2][0], c[2][1], percent(c[0][1] + c[1][0], decided),
        percent(c[2][0] + c[2][1], n), percent(margin_right, n));
  }
}

void print_warnings(const std::vector<Group>& groups, const std::vector<double>& grid, double by,
                    bool on_verdict, const char* title) {
  std::vector<const Row*> all;
  for (const Group& g : groups)
    for (const Row& r : g.rows) all.push_back(&r);
  const std::size_t pooled = choose_threshold(all, grid.size(), by, on_verdict);
  fmt::print(
      "\n## Early warning by t = {} s ({}); thresholds chosen on the even runs, measured "
      "on the odd runs\n\npooled threshold {:.3g} (train {:.1f} %)\n\n"
      "| scenario | controller | test runs | failed | own threshold | test right (own) | "
      "fired: failed / completed | not fired: completed / failed | late | test right "
      "(pooled) | median lead [s] |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
      by, title, grid[pooled], 100.0 * score(all, pooled, by, 0, on_verdict).accuracy());
  for (const Group& g : groups) {
    const std::vector<const Row*> rows = pointers(g.rows);
    const std::size_t own = choose_threshold(rows, grid.size(), by, on_verdict);
    const WarningScore test = score(rows, own, by, 1, on_verdict);
    const WarningScore test_pooled = score(rows, pooled, by, 1, on_verdict);
    std::vector<double> lead;
    for (const Row* r : rows) {
      const double t = on_verdict && r->prediction.verdict == remora::DivergenceVerdict::diverges
                           ? r->first_step
                           : r->first_crossing[own];
      if (r->run % 2 == 1 && !r->completed && t <= std::min(by, r->end_time))
        lead.push_back(r->end_time - t);
    }
    fmt::print(
        "| {} | {} | {} | {} | {:.3g} | {:.1f} % | {} / {} | {} / {} | {} | {:.1f} % | "
        "{:.3f} |\n",
        g.scenario, g.controller, test.total(), test.tp + test.fn, grid[own],
        100.0 * test.accuracy(), test.tp, test.fp, test.tn, test.fn, test.late,
        100.0 * test_pooled.accuracy(), median(lead));
  }
}

void print_costs(const std::vector<Group>& groups) {
  fmt::print(
      "\n## Cost (medians)\n\n| scenario | controller | prediction [us per draw] | "
      "rays [us] | frozen loop [us] | warning [us per step] | run [ms] |\n"
      "|---|---|---:|---:|---:|---:|---:|\n");
  for (const Group& g : groups) {
    std::vector<double> predict, rays, frozen, warn_per_step, run;
    for (const Row& r : g.rows) {
      predict.push_back(r.predict_seconds);
      rays.push_back(r.rays_seconds);
      frozen.push_back(r.frozen_seconds);
      warn_per_step.push_back(r.warning_seconds / std::max(1.0, r.end_time / 1e-3));
      run.push_back(r.run_seconds);
    }
    fmt::print("| {} | {} | {:.0f} | {:.0f} | {:.0f} | {:.3f} | {:.1f} |\n", g.scenario,
               g.controller, 1e6 * median(predict), 1e6 * median(rays), 1e6 * median(frozen),
               1e6 * median(warn_per_step), 1e3 * median(run));
  }
}

void write_rows(std::ofstream& out, const std::string& scenario, const char* controller,
                const std::vector<Row>& rows, const std::vector<double>& grid, bool header) {
  if (header) {
    out << "scenario,controller,run,completed,outcome,end_time,runaway_axis,verdict,worst_axis,"
           "translation_yaw_growth,attitude_growth,min_attitude_escape,rays,damping_margin,"
           "frozen_escapes,frozen_time,frozen_axis,frozen_peak,ray_list";
    for (double g : grid) out << fmt::format(",fired_at_{:.3g}", g);
    out << "\n";
  }
  for (const Row& r : rows) {
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}", scenario, controller, r.run,
                       r.completed ? 1 : 0, r.outcome, r.end_time, r.runaway_axis,
                       remora::to_string(r.prediction.verdict), r.prediction.worst_axis,
                       r.prediction.translation_yaw_growth, r.prediction.attitude_growth,
                       min_attitude_escape(r.prediction), r.prediction.rays.size(),
                       r.damping_margin);
    out << fmt::format(",{},{},{},{},", r.prediction.frozen.escapes ? 1 : 0,
                       r.prediction.frozen.escape_time, r.prediction.frozen.axis,
                       r.prediction.frozen.peak);
    for (const remora::EscapeRay& ray : r.prediction.rays)
      out << fmt::format("{}:{:.4g}:{:.4g}:[{:.3f}];", ray.axis, ray.growth, ray.escape_speed,
                         fmt::join(ray.direction, " "));
    for (double t : r.first_crossing) out << "," << t;
    out << "\n";
  }
}

int study(int argc, char** argv) {
  std::string dir = "runtime/app/scenarios", csv;
  std::vector<std::string> scenarios;
  std::vector<remora::ControllerKind> controllers;
  long runs = 100, first = 0;
  double by = 0.05;
  int uniform_sign = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "predictor_study: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scenarios") {
      dir = value();
    } else if (a == "--scenario") {
      scenarios.push_back(value());
    } else if (a == "--controllers") {
      const std::string list = value();
      std::size_t at = 0;
      while (at <= list.size()) {
        const std::size_t comma = std::min(list.find(',', at), list.size());
        controllers.push_back(remora::controller_kind_from_string(list.substr(at, comma - at)));
        at = comma + 1;
      }
    } else if (a == "--runs") {
      runs = std::stol(value());
    } else if (a == "--first") {
      first = std::stol(value());
    } else if (a == "--uniform") {
      const std::string sign = value();
      if (sign != "+1" && sign != "-1") {
        std::fprintf(stderr, "predictor_study: --uniform takes +1 or -1\n");
        return 2;
      }
      uniform_sign = sign == "+1" ? 1 : -1;
    } else if (a == "--by") {
      by = std::stod(value());
    } else if (a == "--runs-csv") {
      csv = value();
    } else {
      std::fprintf(stderr, "predictor_study: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (scenarios.empty()) scenarios = {"S1b", "S2", "S3"};
  if (controllers.empty())
    controllers.assign(remora::kControllerKinds.begin(), remora::kControllerKinds.end());
  const std::vector<double> grid = threshold_grid();
  std::ofstream out;
  if (!csv.empty()) out.open(csv);
  bool header = true;
  std::vector<Group> groups;
  for (const std::string& name : scenarios) {
    const remora::Scenario base = remora::read_scenario_file(dir + "/" + name + ".yaml");
    for (remora::ControllerKind kind : controllers) {
      Group g{name, remora::to_string(kind), {}};
      for (long run = first; run < first + runs; ++run)
        g.rows.push_back(run_one(base, kind, run, grid, uniform_sign));
      if (out.is_open()) {
        write_rows(out, g.scenario, g.controller.c_str(), g.rows, grid, header);
        header = false;
        out.flush();
      }
      groups.push_back(std::move(g));
    }
  }
  fmt::print("# predictor_study: runs {}..{} of each scenario and controller, {} draws\n", first,
             first + runs - 1,
             uniform_sign == 0 ? "per-parameter" : (uniform_sign > 0 ? "uniform +" : "uniform -"));
  print_verdicts(groups);
  print_warnings(groups, grid, by, false, "the state alone, fired at or before it");
  print_warnings(groups, grid, kInf, false, "the state alone, fired at any time before the end");
  print_warnings(groups, grid, by, true,
                 "fire_on_verdict: a `diverges` verdict fires at once, the state decides the rest");
  print_costs(groups);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return study(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "predictor_study: %s\n", e.what());
    return 2;
  }
}
