#include "remora/app/campaign.h"
#include "remora/app/integer_text.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "remora/app/indicators.h"
#include "remora/app/json.h"
#include "remora/app/runner.h"
#include "remora/app/statistics.h"
#include "remora/app/time_series.h"
#include "remora/app/vehicle_registry.h"
#include "remora/io/csv.h"

#ifndef REMORA_VERSION
#define REMORA_VERSION "unknown"
#endif

namespace remora {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// One simulation of the campaign.
struct Task {
  long run = 0;
  int sign = 0;  // uniform mode: +1 or -1; else 0
  ControllerKind controller = ControllerKind::asmc;
};

// Sort key of a row: run, then s = +1 before -1, then the paper's controller order.
std::tuple<long, int, int> key_of(const Task& t) {
  return {t.run, -t.sign, static_cast<int>(t.controller)};
}

// A number of runs.csv, or std::invalid_argument.
double parse_number(const std::string& text) {
  const std::optional<double> value = csv::parse_number(text);
  if (!value) throw std::invalid_argument("not a number: '" + text + "'");
  return *value;
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

struct Campaign {
  Scenario scenario;
  std::uint64_t seed = 0;
  UncertaintyParams::Mode mode = UncertaintyParams::Mode::per_parameter;
  std::vector<int> signs;  // uniform: the scenario's sign, or +1 and -1; else {0}
  std::vector<ControllerKind> controllers;
  std::vector<std::string> columns;
  json identity;           // campaign.json without the shard
  RunOptions run_options;  // each run's: stop_on_warning
  bool simd = true;        // CampaignOptions::simd
};

std::vector<std::string> campaign_columns(const DrawPreview& draw) {
  std::vector<std::string> c = {"run",      "controller",   "mode",       "sign",
                                "run_seed", "current_seed", "draw_seed",  "outcome",
                                "end_time", "cause",        "margin_min", "margin_axis"};
  for (const char* axis : kWrenchAxisNames) c.push_back(std::string("margin_") + axis);
  c.emplace_back("predicted_divergence");
  c.emplace_back("prediction");
  c.emplace_back("prediction_axis");
  c.emplace_back("early_warning");
  for (const Indicator* ind : kIndicators)
    if (ind->in_runs_csv) c.emplace_back(ind->key);
  for (int i = 1; i <= 6; ++i) c.push_back("K_peak_" + std::to_string(i));
  for (const ParameterDraw& p : draw.parameters) c.push_back("factor_" + p.name);
  for (const AngleDraw& a : draw.angles) c.push_back("angle_factor_" + a.thruster);
  return c;
}

// One run's row of runs.csv as typed fields: each field's text, and its value when it is a
// number (what a reader of the file gets from the text).
struct RowFields {
  std::vector<std::string> text;
  std::vector<std::optional<double>> number;

  void add(std::string field) {
    text.push_back(std::move(field));
    number.emplace_back();
  }
  void add_number(double value) {
    text.push_back(csv::number(value));
    number.emplace_back(std::isnan(value) ? std::numeric_limits<double>::quiet_NaN() : value);
  }
  template <class Int>
  void add_integer(Int value) {
    text.push_back(std::to_string(value));
    number.emplace_back(static_cast<double>(value));
  }
};

RowFields row_fields(const Task& t, const Scenario& s, const RunResult& r) {
  RowFields f;
  f.add_integer(t.run);
  f.add(to_string(t.controller));
  f.add(to_string(s.uncertainty.mode));
  f.add_integer(t.sign);
  f.add_integer(s.seed);
  f.add_integer(s.current.seed);
  f.add_integer(s.uncertainty.seed);
  f.add(to_string(r.outcome));
  f.add_number(r.end_time);
  f.add(csv::field(r.failure));
  f.add_number(r.margin.min);
  f.add(r.margin.worst_axis >= 0 ? kWrenchAxisNames[static_cast<std::size_t>(r.margin.worst_axis)]
                                 : "");
  for (int a = 0; a < 6; ++a) f.add_number(r.margin.margin(a));
  f.add_integer(r.margin.predicts_divergence() ? 1 : 0);
  f.add(to_string(r.prediction.verdict));
  f.add(r.prediction.worst_axis >= 0
            ? kWrenchAxisNames[static_cast<std::size_t>(r.prediction.worst_axis)]
            : "");
  if (r.early_warning)
    f.add_number(*r.early_warning);
  else
    f.add("");
  for (const Indicator* ind : kIndicators)
    if (ind->in_runs_csv) f.add_number(ind->of(r));
  for (int i = 0; i < 6; ++i) f.add_number(r.K_peak(i));
  for (const ParameterDraw& p : r.draw) f.add_number(p.factor);
  for (const AngleDraw& a : r.angles) f.add_number(a.factor);
  return f;
}

std::string row_line(const RowFields& f) { return csv::line(f.text); }

// The typed row of a run (what parse_campaign_rows reads from its line), at `line` of runs.csv.
CampaignRow campaign_row_of(const std::vector<std::string>& columns, const RowFields& f, int line) {
  CampaignRow r;
  r.line = line;
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (const std::optional<double>& value = f.number[i]; value.has_value())
      r.numbers.emplace(columns[i], value.value());
  const auto text = [&](const char* column) -> const std::string& {
    const auto at = std::find(columns.begin(), columns.end(), column);
    return f.text.at(static_cast<std::size_t>(at - columns.begin()));
  };
  r.run = static_cast<long>(r.number("run"));
  r.sign = static_cast<int>(r.number("sign"));
  r.controller = text("controller");
  r.mode = text("mode");
  r.outcome = text("outcome");
  r.end_time = r.number("end_time");
  r.margin_min = r.number("margin_min");
  r.margin_yaw = r.number("margin_yaw");
  r.predicted_divergence = text("predicted_divergence") == "1";
  r.prediction = text("prediction");
  r.early_warning = r.number("early_warning");
  for (std::size_t i = 0; i < kCampaignBoxIndicators.size(); ++i)
    r.indicators[i] = r.number(kCampaignBoxIndicators[i]);
  return r;
}

}  // namespace

std::optional<Shard> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const std::string_view whole(text);
  const auto k = read_integer<int>(whole.substr(0, slash));
  const auto n = read_integer<int>(whole.substr(slash + 1));
  if (!k || !n || *k < 1 || *k > *n) return std::nullopt;
  return Shard{*k, *n};
}

namespace {

Campaign prepare(const CampaignOptions& o) {
  if (o.runs < 1 || o.runs > kMaxCampaignRuns)
    throw std::invalid_argument(
        fmt::format("campaign: --runs must be in [1, {}], got {}", kMaxCampaignRuns, o.runs));
  if (o.jobs < 0 || o.jobs > kMaxCampaignJobs)
    throw std::invalid_argument(
        fmt::format("campaign: --jobs must be in [0, {}] (0: every "
                    "core), got {}",
                    kMaxCampaignJobs, o.jobs));
  if (o.shards < 1 || o.shard < 1 || o.shard > o.shards)
    throw std::invalid_argument(
        fmt::format("campaign: --shard K/N needs 1 <= K <= N, got {}/{}", o.shard, o.shards));
  if (o.controllers.empty()) throw std::invalid_argument("campaign: no controller");
  Campaign c;
  c.scenario = read_scenario_file(o.scenario_file);  // bad input: FILE:LINE errors
  const std::string text = read_text_file(o.scenario_file);
  // --uncertainty replaces the file's reading, sign included: told uniform, both signs run; the
  // file's own uniform reading with a sign runs that sign only.
  if (o.mode) {
    c.scenario.uncertainty.mode = *o.mode;
    c.scenario.uncertainty.sign = 0;
  }
  if (o.damping_feedforward) c.scenario.damping_feedforward = *o.damping_feedforward;
  if (o.plant_integrator) {
    c.scenario.plant_integrator = *o.plant_integrator;
    if (*o.plant_integrator == Integrator::fixed_rk4) c.scenario.plant_substeps = 1;
  }
  if (o.current_coupling) c.scenario.current.coupling = *o.current_coupling;
  if (o.current_feedforward) c.scenario.current_feedforward = *o.current_feedforward;
  c.mode = c.scenario.uncertainty.mode;
  if (c.mode != UncertaintyParams::Mode::uniform)
    c.signs = {0};
  else if (c.scenario.uncertainty.sign != 0)
    c.signs = {c.scenario.uncertainty.sign};
  else
    c.signs = {1, -1};
  c.seed = o.seed.value_or(c.scenario.seed);
  for (ControllerKind k : kControllerKinds)  // the paper's order, each once
    if (std::find(o.controllers.begin(), o.controllers.end(), k) != o.controllers.end())
      c.controllers.push_back(k);
  const BuiltInVehicle& vehicle = built_in_vehicle(c.scenario.vehicle);
  c.columns = campaign_columns(vehicle.draw(c.scenario));
  json controllers = json::array();
  for (ControllerKind k : c.controllers) controllers.push_back(to_string(k));
  c.identity = {{"schema", "remora-campaign/1"},
                {"scenario", c.scenario.name},
                {"scenario_file", fs::path(o.scenario_file).filename().string()},
                {"scenario_fnv1a64", fmt::format("{:016x}", fnv1a(text))},
                {"seed", c.seed},
                {"runs", o.runs},
                {"mode", to_string(c.mode)},
                {"signs", c.signs},
                {"controllers", controllers},
                {"remora", REMORA_VERSION}};
  if (o.damping_feedforward) c.identity["damping_feedforward"] = to_string(*o.damping_feedforward);
  if (o.plant_integrator) c.identity["plant_integrator"] = to_string(*o.plant_integrator);
  if (o.current_coupling) c.identity["current_coupling"] = to_string(*o.current_coupling);
  if (o.current_feedforward) c.identity["current_feedforward"] = to_string(*o.current_feedforward);
  if (o.stop_on_warning) c.identity["stop_on_warning"] = true;
  c.run_options.stop_on_warning = o.stop_on_warning;
  c.simd = o.simd;
  return c;
}

// The tasks of one shard (runs K-1, K-1+N, ... below `runs`; each with every sign and
// controller), computed from their index: the plan takes the same memory whatever --runs is.
struct TaskPlan {
  long first_run = 0, runs = 0, stride = 1;
  std::vector<int> signs;
  std::vector<ControllerKind> controllers;

  long per_run() const { return static_cast<long>(signs.size() * controllers.size()); }
  long size() const {
    const long shard_runs = first_run < runs ? (runs - 1 - first_run) / stride + 1 : 0;
    return shard_runs * per_run();
  }
  Task at(long i) const {
    const long within = i % per_run();
    const auto n = static_cast<long>(controllers.size());
    return {first_run + (i / per_run()) * stride, signs[static_cast<std::size_t>(within / n)],
            controllers[static_cast<std::size_t>(within % n)]};
  }
};

TaskPlan tasks_of(const Campaign& c, long runs, int shard, int shards) {
  return {shard - 1, runs, shards, c.signs, c.controllers};
}

Scenario scenario_of(const Campaign& c, const Task& t) {
  Scenario s = c.scenario;
  s.controller = t.controller;
  s.set_seed(campaign_run_seed(c.seed, t.run));
  s.uncertainty.mode = c.mode;
  if (t.sign != 0) s.uncertainty.sign = t.sign;
  return s;
}

// What a row of one shard of a campaign may hold: runs K-1, K-1+N, ... below `runs`, the
// campaign's controllers, signs and mode (a row outside it is another campaign's, or edited).
struct RowPlan {
  long runs = 0;
  int shard = 1, shards = 1;
  std::vector<int> signs;
  std::vector<std::string> controllers;
  std::string mode;
};

// The columns the summary reads as numbers (campaign_summary_json), each checked as the file is
// read, so that a bad value is refused before anything is written.
bool is_number_column(const std::string& name) {
  if (name == "margin_min") return true;
  return std::any_of(kIndicators.begin(), kIndicators.end(),
                     [&](const Indicator* ind) { return ind->summarised && name == ind->key; });
}

// The whole rows of a runs.csv text (header checked), by task key; `where` names the file.
// Throws std::invalid_argument with `where:LINE` and the column for a row that is not whole,
// holds a value that is not a number where one belongs, or lies outside `plan`.
std::map<std::tuple<long, int, int>, std::string> rows_of(const std::string& text,
                                                          const std::vector<std::string>& columns,
                                                          const std::string& where,
                                                          const RowPlan& plan) {
  std::map<std::tuple<long, int, int>, std::string> rows;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line + "\n" != csv::line(columns))
    throw std::invalid_argument(where + ":1: the header is not this campaign's");
  // The columns a row is read by and the summary is made of, where they are written.
  const char* const leading[] = {"run", "controller", "mode", "sign"};
  for (std::size_t i = 0; i < std::size(leading); ++i)
    if (columns.size() <= i || columns[i] != leading[i])
      throw std::invalid_argument(
          fmt::format("{}:1: column {} of the header must be '{}'", where, i + 1, leading[i]));
  // A column named twice would be read by name in one place and by position in another.
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (std::find(columns.begin(), columns.begin() + static_cast<std::ptrdiff_t>(i), columns[i]) !=
        columns.begin() + static_cast<std::ptrdiff_t>(i))
      throw std::invalid_argument(
          fmt::format("{}:1: the header names column '{}' twice", where, columns[i]));
  std::vector<std::string> needed = {"outcome", "predicted_divergence", "margin_min"};
  for (const Indicator* ind : kIndicators)
    if (ind->summarised) needed.emplace_back(ind->key);
  for (const std::string& name : needed)
    if (std::find(columns.begin(), columns.end(), name) == columns.end())
      throw std::invalid_argument(fmt::format("{}:1: the header has no column '{}'", where, name));
  for (long number = 2; std::getline(in, line); ++number) {
    if (in.eof() && text.back() != '\n') break;  // a row cut short by a kill: run it again
    const std::string at = fmt::format("{}:{}: ", where, number);
    const std::vector<std::string> fields = csv::split(line);
    if (fields.size() != columns.size())
      throw std::invalid_argument(
          at + fmt::format("{} fields, expected {}", fields.size(), columns.size()));
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (!is_number_column(columns[i])) continue;
      try {
        (void)parse_number(fields[i]);
      } catch (const std::exception&) {
        throw std::invalid_argument(
            at + fmt::format("column '{}' is '{}', expected a number", columns[i], fields[i]));
      }
    }
    const auto integer = [&](std::size_t i, auto type) {
      const auto value = read_integer<decltype(type)>(fields[i]);
      if (!value)
        throw std::invalid_argument(
            at + fmt::format("column '{}' is '{}', expected an integer", columns[i], fields[i]));
      return *value;
    };
    const long run = integer(0, 0L);
    const int sign = integer(3, 0);
    if (run < 0 || run >= plan.runs || run % plan.shards != plan.shard - 1)
      throw std::invalid_argument(
          at + fmt::format("run {} is not a run of shard {}/{} of this campaign of {} runs", run,
                           plan.shard, plan.shards, plan.runs));
    if (std::find(plan.controllers.begin(), plan.controllers.end(), fields[1]) ==
        plan.controllers.end())
      throw std::invalid_argument(at + fmt::format("column 'controller' is '{}', not one of "
                                                   "this campaign's ({})",
                                                   fields[1], fmt::join(plan.controllers, ",")));
    if (fields[2] != plan.mode)
      throw std::invalid_argument(
          at + fmt::format("column 'mode' is '{}', this campaign's is '{}'", fields[2], plan.mode));
    if (std::find(plan.signs.begin(), plan.signs.end(), sign) == plan.signs.end())
      throw std::invalid_argument(at + fmt::format("column 'sign' is {}, not one of this "
                                                   "campaign's ({})",
                                                   sign, fmt::join(plan.signs, ",")));
    const Task t{run, sign, controller_kind_from_string(fields[1])};
    if (!rows.emplace(key_of(t), line + "\n").second)
      throw std::invalid_argument(at +
                                  fmt::format("a second row for run {} with {}", run, fields[1]));
  }
  return rows;
}

// A campaign folder's campaign.json: a JSON object, or std::invalid_argument naming the file (and
// the line, for a syntax error).
json parse_campaign_json(const std::string& text, const std::string& path) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw std::invalid_argument(path + ": the file is empty");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    const std::size_t byte = std::min<std::size_t>(e.byte, text.size());
    const auto end = text.begin() + static_cast<std::ptrdiff_t>(byte == 0 ? 0 : byte - 1);
    const auto line = 1 + std::count(text.begin(), end, '\n');
    throw std::invalid_argument(
        fmt::format("{}:{}: not valid JSON (cut short or edited?)", path, line));
  } catch (const json::out_of_range&) {  // a number beyond a double
    throw std::invalid_argument(path +
                                ": not valid JSON: a number too large for a double "
                                "(edited?)");
  }
  if (!j.is_object()) throw std::invalid_argument(path + ": expected a JSON object");
  return j;
}

json read_campaign_json(const std::string& path) {
  if (fs::is_directory(path))
    throw std::invalid_argument(path + ": cannot read the file: it is a directory");
  return parse_campaign_json(read_text_file(path), path);
}

// A field of campaign.json, of the type the campaign wrote it with, or std::invalid_argument
// naming the file and the field.
template <typename T>
T campaign_field(const json& j, const char* field, const std::string& path) {
  const auto it = j.find(field);
  if (it == j.end())
    throw std::invalid_argument(path + fmt::format(": field '{}' is missing", field));
  try {
    if constexpr (std::is_integral_v<T>) {
      if (!it->is_number_integer()) throw std::invalid_argument("not an integer");
    }
    return it->get<T>();
  } catch (const std::exception&) {
    throw std::invalid_argument(path + fmt::format(": field '{}' is {}, not of the type a "
                                                   "campaign writes",
                                                   field, it->dump()));
  }
}

// The plan of shard `shard`/`shards` of the campaign campaign.json describes.
RowPlan plan_of(const json& identity, int shard, int shards, const std::string& path) {
  RowPlan plan;
  plan.runs = campaign_field<long>(identity, "runs", path);
  plan.shard = shard;
  plan.shards = shards;
  plan.mode = campaign_field<std::string>(identity, "mode", path);
  plan.controllers = campaign_field<std::vector<std::string>>(identity, "controllers", path);
  plan.signs = identity.contains("signs")
                   ? campaign_field<std::vector<int>>(identity, "signs", path)
                   : (plan.mode == "uniform" ? std::vector<int>{1, -1} : std::vector<int>{0});
  if (plan.runs < 1) throw std::invalid_argument(path + ": field 'runs' must be at least 1");
  return plan;
}

std::string sorted_csv(const std::vector<std::string>& columns,
                       const std::map<std::tuple<long, int, int>, std::string>& rows) {
  std::string text = csv::line(columns);
  for (const auto& [key, line] : rows) text += line;
  return text;
}

void write_outputs(const std::string& out_dir, const std::string& csv, const json& identity,
                   std::uint64_t seed, CampaignReport& report) {
  report.runs_csv = out_dir + "/runs.csv";
  report.summary_json = out_dir + "/summary.json";
  write_file_atomically(report.runs_csv, csv);
  const std::string summary = campaign_summary_json(csv, seed);
  write_file_atomically(report.summary_json, summary);
  write_file_atomically(out_dir + "/campaign.json", identity.dump(2) + "\n");
  report.table = campaign_summary_table(summary);
}

// Runs the tasks of `plan` that `kept` does not hold on `jobs_option` threads (0: every core),
// handing each finished row to `sink` (one at a time), then calling
// `progress(kept + finished, total)`; when `sink` returns false no further run starts (the runs
// under way finish). Returns the runs done.
long execute(const Campaign& c, const TaskPlan& plan,
             const std::set<std::tuple<long, int, int>>& kept, int jobs_option,
             const std::function<void(long, long)>& progress,
             const std::function<bool(const Task&, const RowFields&)>& sink) {
  std::mutex mutex;
  std::atomic<long> next{0};
  std::atomic<long> finished{0};
  std::atomic<bool> stop{false};
  const long size = plan.size();
  const auto already = static_cast<long>(kept.size());
  // A finished (or failed) run's row to the sink, then the progress.
  const auto deliver = [&](const Task& t, const RowFields& fields) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!sink(t, fields)) stop = true;
    }
    const long n = ++finished;
    if (progress) progress(n + already, size);
  };
  const auto failed_row = [](const Task& t, const Scenario& s, const std::exception& e) {
    RunResult failed;  // a failed run never stops the campaign
    failed.completed = false;
    failed.outcome = RunOutcome::diverged;
    failed.failure = std::string("run failed: ") + e.what();
    return row_fields(t, s, failed);
  };
  // The next task to run (skipping the kept ones), or none.
  const auto next_task = [&]() -> std::optional<long> {
    for (long i = next++; i < size && !stop; i = next++)
      if (kept.count(key_of(plan.at(i))) == 0) return i;
    return std::nullopt;
  };
  // Several runs at once in SIMD lanes; false when there are none here.
  const auto lane_worker = [&]() {
    return run_scenarios_in_lanes(
        c.scenario.vehicle,
        [&]() -> std::optional<LaneTask> {
          const std::optional<long> i = next_task();
          if (!i) return std::nullopt;
          return LaneTask{*i, scenario_of(c, plan.at(*i))};
        },
        [&](const LaneTask& lt, RunResult&& r) {
          const Task t = plan.at(lt.tag);
          deliver(t, row_fields(t, lt.scenario, r));
        },
        [&](const LaneTask& lt, const std::exception& e) {
          const Task t = plan.at(lt.tag);
          deliver(t, failed_row(t, lt.scenario, e));
        },
        c.run_options);
  };
  const auto worker = [&]() {
    if (c.simd && lane_worker()) return;
    for (std::optional<long> i = next_task(); i; i = next_task()) {
      const Task t = plan.at(*i);
      const Scenario s = scenario_of(c, t);
      RowFields fields;
      try {
        fields = row_fields(t, s, run_scenario(s, c.run_options));
      } catch (const std::exception& e) {
        fields = failed_row(t, s, e);
      }
      deliver(t, fields);
    }
  };
  unsigned jobs =
      jobs_option > 0 ? static_cast<unsigned>(jobs_option) : std::thread::hardware_concurrency();
  const long remaining = std::max(1L, size - already);
  jobs = std::max(1u, static_cast<unsigned>(std::min<long>(jobs, remaining)));
  std::vector<std::thread> threads;
  for (unsigned j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& th : threads) th.join();
  return finished;
}

}  // namespace

std::uint64_t campaign_run_seed(std::uint64_t campaign_seed, long run) {
  return derived_seed(derived_seed(campaign_seed, 3), static_cast<std::uint64_t>(run));
}

namespace {

using Rows = std::map<std::tuple<long, int, int>, std::string>;  // runs.csv's lines by key_of

// Refuses a folder whose campaign.json is of another campaign, unless --resume (checked by
// kept_rows) or --replace.
void check_folder_campaign(const CampaignOptions& o, const json& identity,
                           const std::string& identity_path) {
  if (o.resume || o.replace || !fs::exists(identity_path)) return;
  const json previous = read_campaign_json(identity_path);
  if (previous != identity)
    throw std::invalid_argument(identity_path + ": the folder holds another campaign (" +
                                previous.dump() +
                                "); choose another --out, --resume the "
                                "same campaign, or --replace it");
}

// --resume: the whole rows of the folder's runs.csv that belong to this campaign's shard.
Rows kept_rows(const CampaignOptions& o, const Campaign& c, const json& identity,
               const std::string& csv_path, const std::string& identity_path) {
  if (!o.resume || !fs::exists(csv_path)) return {};
  if (!fs::exists(identity_path))
    throw std::invalid_argument(o.out_dir + ": has runs.csv but no campaign.json to resume");
  const json previous = read_campaign_json(identity_path);
  if (previous != identity)
    throw std::invalid_argument(identity_path + ": another campaign (" + previous.dump() +
                                "); resume needs the same scenario, seed, runs, mode, "
                                "controllers, version and shard");
  RowPlan plan;
  plan.runs = o.runs;
  plan.shard = o.shard;
  plan.shards = o.shards;
  plan.signs = c.signs;
  for (ControllerKind k : c.controllers) plan.controllers.emplace_back(to_string(k));
  plan.mode = to_string(c.mode);
  return rows_of(read_text_file(csv_path), c.columns, csv_path, plan);
}

// The folder's runs.csv as a journal: the kept rows, then every finished run appended with one
// write(2). The folder's files are replaced only when the first new row is ready, so a campaign
// that fails before (no memory, a bad scenario at run time) leaves the folder as it was. A
// failed write (a full disk) is cut back to the rows before it, which stay whole: --resume
// continues from there.
class RowJournal {
 public:
  RowJournal(std::string csv_path, std::string identity_path, std::string identity_text,
             std::string kept_text)
      : csv_path_(std::move(csv_path)),
        identity_path_(std::move(identity_path)),
        identity_text_(std::move(identity_text)),
        kept_text_(std::move(kept_text)) {}
  RowJournal(const RowJournal&) = delete;
  RowJournal& operator=(const RowJournal&) = delete;
  ~RowJournal() {
    if (fd_ >= 0) ::close(fd_);
  }

  /// Appends a row; false (and error() says why) when it could not, and for every row after.
  bool append(const std::string& line) {
    if (!error_.empty() || !open()) return false;
    const off_t before = ::lseek(fd_, 0, SEEK_END);
    std::size_t written = 0;
    int cause = 0;
    while (written < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
      if (n <= 0) {
        cause = n < 0 ? errno : 0;
        break;
      }
      written += static_cast<std::size_t>(n);
    }
    if (written == line.size()) return true;
    if (before >= 0) static_cast<void>(::ftruncate(fd_, before));
    error_ = fmt::format(
        "{}: a row could not be written: {}; the campaign stopped there, "
        "its rows so far are whole (--resume continues)",
        csv_path_, cause == 0 ? "short write" : std::strerror(cause));
    return false;
  }
  const std::string& error() const { return error_; }

 private:
  bool open() {
    if (fd_ >= 0) return true;
    try {
      write_file_atomically(identity_path_, identity_text_);
      write_file_atomically(csv_path_, kept_text_);
    } catch (const std::exception& e) {
      error_ = e.what();
      return false;
    }
    fd_ = ::open(csv_path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) error_ = csv_path_ + ": cannot be opened for appending";
    return fd_ >= 0;
  }

  std::string csv_path_, identity_path_, identity_text_, kept_text_;
  int fd_ = -1;
  std::string error_;
};

}  // namespace

CampaignReport run_campaign(const CampaignOptions& o) {
  const Campaign c = prepare(o);
  json identity = c.identity;
  identity["shard"] = fmt::format("{}/{}", o.shard, o.shards);
  // One writer per folder, as for `remora run` and `remora paper`: a second campaign (or run)
  // into it is refused while this one holds it. Creates the folder.
  const OutputFolderLock lock(o.out_dir);
  const std::string csv_path = o.out_dir + "/runs.csv";
  const std::string identity_path = o.out_dir + "/campaign.json";
  check_folder_campaign(o, identity, identity_path);
  Rows done = kept_rows(o, c, identity, csv_path, identity_path);

  const TaskPlan plan = tasks_of(c, o.runs, o.shard, o.shards);
  std::set<std::tuple<long, int, int>> kept;
  for (const auto& row : done) kept.insert(row.first);
  CampaignReport report;
  report.tasks = plan.size();
  report.kept = static_cast<long>(done.size());
  {
    RowJournal journal(csv_path, identity_path, identity.dump(2) + "\n",
                       sorted_csv(c.columns, done));
    report.ran =
        execute(c, plan, kept, o.jobs, o.progress, [&](const Task& t, const RowFields& fields) {
          const std::string line = row_line(fields);
          if (!journal.append(line)) return false;
          done.emplace(key_of(t), line);
          return true;
        });
    if (!journal.error().empty()) throw std::runtime_error(journal.error());
  }
  write_outputs(o.out_dir, sorted_csv(c.columns, done), identity, c.seed, report);
  return report;
}

CampaignResult compute_campaign(const CampaignOptions& o) {
  if (o.shard != 1 || o.shards != 1 || o.resume)
    throw std::invalid_argument("compute_campaign: a whole campaign only (no shard, no resume)");
  const Campaign c = prepare(o);
  json identity = c.identity;
  identity["shard"] = "1/1";
  const TaskPlan plan = tasks_of(c, o.runs, 1, 1);
  std::map<std::tuple<long, int, int>, RowFields> done;
  execute(c, plan, {}, o.jobs, o.progress, [&](const Task& t, const RowFields& fields) {
    done.emplace(key_of(t), fields);
    return true;
  });
  CampaignResult result;
  result.tasks = plan.size();
  result.runs_csv = csv::line(c.columns);
  int line = 1;  // the header's
  for (const auto& entry : done) {
    result.runs_csv += row_line(entry.second);
    result.rows.push_back(campaign_row_of(c.columns, entry.second, ++line));
  }
  result.summary = summarize_campaign(result.rows, c.seed);
  result.summary_json = campaign_summary_json(result.summary);
  result.campaign_json = identity.dump(2) + "\n";
  result.table = campaign_summary_table(result.summary);
  return result;
}

namespace {

// The shards of one campaign, folder by folder: their common campaign.json (less the shard), the
// shards seen, runs.csv's columns and every row once.
class ShardMerge {
 public:
  explicit ShardMerge(std::string first_dir) : first_dir_(std::move(first_dir)) {}

  /// Adds a shard's folder: its campaign.json must be the first folder's but for the shard, its
  /// shard new, its runs.csv complete, and its runs in no other shard.
  void add(const std::string& dir) {
    const std::string id_path = dir + "/campaign.json";
    if (!fs::exists(id_path))
      throw std::invalid_argument(dir + ": no campaign.json (not a campaign folder)");
    json id = read_campaign_json(id_path);
    const std::string shard_text = campaign_field<std::string>(id, "shard", id_path);
    const std::optional<Shard> shard = parse_shard(shard_text);
    if (!shard)
      throw std::invalid_argument(id_path + ": field 'shard' is not K/N with 1 <= K <= N: '" +
                                  shard_text + "'");
    id.erase("shard");
    check_same_campaign(dir, id, shard->n);
    if (!seen_.insert(shard->k).second)
      throw std::invalid_argument(dir + ": shard " + shard_text + " is given twice");
    add_rows(dir, id_path, *shard, shard_text);
  }

  /// Throws unless every shard 1..N and every row of the campaign are there.
  void check_complete() const {
    for (int k = 1; k <= shards_; ++k)
      if (!seen_.count(k))
        throw std::invalid_argument(
            fmt::format("campaign-merge: shard {}/{} is missing", k, shards_));
    const RowPlan whole = plan_of(identity_, 1, 1, first_dir_ + "/campaign.json");
    const std::size_t expected =
        static_cast<std::size_t>(whole.runs) * whole.signs.size() * whole.controllers.size();
    if (rows_.size() != expected)
      throw std::invalid_argument(fmt::format(
          "campaign-merge: {} rows, the campaign has {}: a shard is incomplete (resume it)",
          rows_.size(), expected));
  }

  const json& identity() const { return identity_; }
  const std::vector<std::string>& columns() const { return columns_; }
  const Rows& rows() const { return rows_; }

 private:
  void check_same_campaign(const std::string& dir, const json& id, int shards) {
    if (identity_.is_null()) {
      identity_ = id;
      shards_ = shards;
    } else if (id != identity_ || shards != shards_) {
      throw std::invalid_argument(dir + ": another campaign than " + first_dir_ +
                                  " (campaign.json differs: " + id.dump() + " against " +
                                  identity_.dump() + " with " + std::to_string(shards_) +
                                  " shards); merge only the shards of one campaign");
    }
  }

  void add_rows(const std::string& dir, const std::string& id_path, const Shard& shard,
                const std::string& shard_text) {
    const std::string text = read_text_file(dir + "/runs.csv");
    if (columns_.empty()) columns_ = csv::split(text.substr(0, text.find('\n')));
    const RowPlan plan = plan_of(identity_, shard.k, shard.n, id_path);
    const Rows shard_rows = rows_of(text, columns_, dir + "/runs.csv", plan);
    // Every row of the shard's plan: runs k-1, k-1+n, ... below `runs`, each controller and sign.
    const long shard_runs = plan.runs >= shard.k ? (plan.runs - shard.k) / shard.n + 1 : 0;
    const std::size_t expected =
        static_cast<std::size_t>(shard_runs) * plan.signs.size() * plan.controllers.size();
    if (shard_rows.size() != expected)
      throw std::invalid_argument(fmt::format(
          "{}: shard {} has {} of its {} rows: it is incomplete (resume it with --shard {})", dir,
          shard_text, shard_rows.size(), expected, shard_text));
    for (const auto& row : shard_rows)
      if (!rows_.emplace(row.first, row.second).second)
        throw std::invalid_argument(dir + ": run " + std::to_string(std::get<0>(row.first)) +
                                    " is also in another shard");
  }

  std::string first_dir_;
  json identity_;
  int shards_ = 0;
  std::set<int> seen_;
  std::vector<std::string> columns_;
  Rows rows_;
};

}  // namespace

CampaignReport merge_campaigns(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw std::invalid_argument("campaign-merge: no folder given");
  for (const std::string& dir : dirs)
    if (fs::weakly_canonical(dir) == fs::weakly_canonical(out_dir))
      throw std::invalid_argument(dir + ": is also the --out folder; merge into another one");
  ShardMerge merge(dirs.front());
  for (const std::string& dir : dirs) merge.add(dir);
  merge.check_complete();
  const OutputFolderLock lock(out_dir);  // creates it; one writer at a time
  json identity = merge.identity();
  identity["shard"] = "1/1";
  CampaignReport report;
  report.tasks = static_cast<long>(merge.rows().size());
  report.kept = report.tasks;
  const std::uint64_t seed =
      campaign_field<std::uint64_t>(identity, "seed", dirs.front() + "/campaign.json");
  write_outputs(out_dir, sorted_csv(merge.columns(), merge.rows()), identity, seed, report);
  return report;
}

std::size_t check_campaign_folder_text(const std::string& campaign_json,
                                       const std::string& runs_csv, const std::string& dir) {
  const std::string id_path = dir + "/campaign.json";
  const json identity = parse_campaign_json(campaign_json, id_path);
  const std::string shard_text = campaign_field<std::string>(identity, "shard", id_path);
  const std::optional<Shard> shard = parse_shard(shard_text);
  if (!shard)
    throw std::invalid_argument(id_path + ": field 'shard' is '" + shard_text +
                                "', expected K/N with 1 <= K <= N");
  const RowPlan plan = plan_of(identity, shard->k, shard->n, id_path);
  const auto seed = campaign_field<std::uint64_t>(identity, "seed", id_path);
  if (runs_csv.empty()) return 0;  // no runs.csv yet: killed before its first row
  const std::vector<std::string> columns = csv::split(runs_csv.substr(0, runs_csv.find('\n')));
  const auto rows = rows_of(runs_csv, columns, dir + "/runs.csv", plan);
  static_cast<void>(campaign_summary_json(sorted_csv(columns, rows), seed));
  return rows.size();
}

}  // namespace remora
