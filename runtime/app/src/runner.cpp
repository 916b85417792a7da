#include "remora/app/runner.h"

#include <nlohmann/json.hpp>

#include "remora/app/indicators.h"
#include "remora/app/json.h"
#include "remora/app/vehicle_registry.h"

#ifndef REMORA_VERSION
#define REMORA_VERSION "unknown"
#endif

namespace remora {

std::vector<std::string> time_series_columns(const std::vector<std::string>& thruster_names) {
  TimeSeriesSample<Eigen::VectorXd> shape;  // only the sizes matter here
  shape.tau_commanded.resize(static_cast<Eigen::Index>(thruster_names.size()));
  shape.tau_applied.resize(shape.tau_commanded.size());
  std::vector<std::string> columns;
  visit_time_series_columns(shape, [&](const ColumnNames& names, const auto& value) {
    if (names.numbered) {
      for (Eigen::Index i = 1; i <= column_count(value); ++i)
        columns.push_back(names.numbered + std::to_string(i));
    } else if (names.per_thruster) {
      for (const std::string& t : thruster_names) columns.push_back(names.per_thruster + t);
    } else {
      columns.insert(columns.end(), names.listed.begin(), names.listed.end());
    }
  });
  return columns;
}

namespace {

// The actuators of a run: limits (null: unlimited), anti-windup, saturation, allocation error,
// failures.
nlohmann::json actuators_json(const RunResult& r) {
  using nlohmann::json;
  const auto lost = [](const std::vector<LostAxis>& axes) {
    json a = json::array();
    for (const LostAxis& x : axes) a.push_back({{"axis", x.name}, {"projection", x.projection}});
    return a;
  };
  json limits = json::array();
  bool ideal = true;
  for (std::size_t i = 0; i < r.thruster_limits.size(); ++i) {
    const ThrusterLimits& l = r.thruster_limits[i];
    ideal = ideal && l.ideal();
    limits.push_back({{"thruster", i < r.thruster_names.size() ? r.thruster_names[i] : ""},
                      {"max_forward", json_number(l.max_forward)},
                      {"max_reverse", json_number(l.max_reverse)},
                      {"dead_zone", l.dead_zone},
                      {"time_constant", l.time_constant}});
  }
  json failures = json::array();
  for (const ThrusterFailureEvent& f : r.failures)
    failures.push_back({{"thruster", f.name},
                        {"index", f.thruster},
                        {"time", f.time},
                        {"allocation_rank", f.allocation_rank},
                        {"lost_dofs", lost(f.lost_dofs)},
                        {"message", f.message}});
  return {{"ideal", ideal},
          {"limits", limits},
          {"anti_windup", r.anti_windup},
          {"saturated_time", r.saturated_time},
          {"allocation_error",
           {{"max", json_number(r.allocation_error_max)},
            {"max_time", r.allocation_error_max_time},
            {"integral", json_number(r.allocation_error_integral)}}},
          {"K_peak", json_list(r.K_peak)},
          {"failures", failures},
          {"final_allocation_rank", r.final_allocation.rank},
          {"lost_dofs", lost(r.final_allocation.lost)}};
}

// What ran and how it ended: the scenario, controller, vehicle and seed, the time grid and the
// plant's integrator, and the run's end (its failure when it did not complete, its warnings).
nlohmann::json run_identity_json(const RunResult& r, const Scenario& s) {
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["scenario_file"] = s.file;
  j["controller"] = r.controller;
  j["vehicle"] = r.vehicle;
  j["seed"] = r.seed;
  j["completed"] = r.completed;
  if (!r.completed) j["failure"] = r.failure;
  j["duration"] = s.duration;
  j["step"] = s.step;
  j["plant_integrator"] = to_string(s.plant_integrator);
  j["peak_stiffness"] = json_number(r.peak_stiffness);
  j["warnings"] = r.warnings;
  j["end_time"] = r.end_time;
  return j;
}

// The indicators of the run's JSON (those with a summary field), by key.
nlohmann::json indicators_json(const RunResult& r) {
  nlohmann::json indicators = nlohmann::json::object();
  for (const Indicator* ind : kIndicators)
    if (ind->summary_field != nullptr) indicators[ind->key] = json_number(ind->of(r));
  return indicators;
}

// The state, errors, sliding variables and gains at the run's end.
nlohmann::json final_state_json(const RunResult& r) {
  return {{"q", json_list(r.final_q)},         {"qdot", json_list(r.final_qdot)},
          {"error", json_list(r.final_error)}, {"position_error", r.final_position_error},
          {"sigma", json_list(r.final_sigma)}, {"K", json_list(r.final_K)}};
}

// The parametric uncertainty's settings and its draw: each parameter and thruster angle with its
// nominal value, factor and perturbed value.
nlohmann::json parameter_draw_json(const RunResult& r, const UncertaintyParams& u) {
  using nlohmann::json;
  json draw = json::array();
  for (const ParameterDraw& d : r.draw)
    draw.push_back({{"name", d.name},
                    {"nominal", d.nominal},
                    {"factor", d.factor},
                    {"perturbed", d.perturbed},
                    {"how", to_string(d.how)}});
  json angles = json::array();
  for (const AngleDraw& a : r.angles)
    angles.push_back({{"thruster", a.thruster},
                      {"nominal_rad", a.nominal},
                      {"factor", a.factor},
                      {"perturbed_rad", a.perturbed}});
  return {{"enabled", u.enabled},
          {"relative", u.relative},
          {"mode", to_string(u.mode)},
          {"draw", u.mode == UncertaintyParams::Mode::uniform_range ? "uniform" : "sign"},
          {"sign", r.uniform_sign},
          {"seed", u.seed},
          {"parameters", draw},
          {"angles", angles}};
}

// A wrench axis by its index, "" for none (a negative index).
const char* axis_name(int axis) {
  return axis >= 0 ? kWrenchAxisNames[static_cast<std::size_t>(axis)] : "";
}

// The damping margin of the draw: the smallest, its axis, every axis's, and its prediction.
nlohmann::json damping_margin_json(const DampingMargin& m) {
  nlohmann::json per_axis = nlohmann::json::array();
  for (int a = 0; a < 6; ++a) per_axis.push_back(json_number(m.margin(a)));
  return {{"min", json_number(m.min)},
          {"worst_axis", axis_name(m.worst_axis)},
          {"per_axis", per_axis},
          {"allocation_gain", json_list(m.allocation_gain)},
          {"predicts_divergence", m.predicts_divergence()}};
}

// The divergence prediction's verdict, its growth rates and the frozen loop's escape.
nlohmann::json divergence_prediction_json(const DivergencePrediction& p) {
  return {{"verdict", to_string(p.verdict)},
          {"worst_axis", axis_name(p.worst_axis)},
          {"rays", p.rays.size()},
          {"translation_yaw_growth", json_number(p.translation_yaw_growth)},
          {"attitude_growth", json_number(p.attitude_growth)},
          {"frozen_loop_escapes", p.frozen.escapes},
          {"frozen_loop_escape_time", json_number(p.frozen.escape_time)}};
}

// The water current's settings (eq. 30).
nlohmann::json current_json(const CurrentParams& c) {
  return {{"enabled", c.enabled},
          {"seed", c.seed},
          {"coupling", to_string(c.coupling)},
          {"mu_c", c.mu_c},
          {"w_mean", c.w_mean},
          {"w_std", c.w_std},
          {"switch_on_time", c.switch_on_time}};
}

// Remora's, Eigen's and the compiler's versions.
nlohmann::json versions_json() {
  return {
      {"remora", REMORA_VERSION},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
      {"compiler", __VERSION__}};
}

}  // namespace

const char* to_string(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::completed: return "completed";
    case RunOutcome::diverged: return "diverged";
    case RunOutcome::singular: return "singular";
    case RunOutcome::too_stiff: return "too_stiff";
    case RunOutcome::warned: return "warned";
  }
  return "?";
}

Vector6 initial_command(const Scenario& s) {
  if (s.command_b) return *s.command_b;
  if (!s.route) return Vector6::Zero();
  LosGuidance guidance(s.route->los, s.route->waypoints);
  return guidance.update(s.q0.head<3>(), attitude_frame(s.q0).A).velocity_b;
}

FrozenLoopSettings frozen_loop_settings(const Scenario& s) {
  FrozenLoopSettings f;
  if (!s.current.enabled) return f;
  f.current = s.current.direction_w.normalized() * (s.current.w_mean / s.current.mu_c);
  f.current_rate = s.current.mu_c;
  f.current_on = s.current.switch_on_time;
  return f;
}

std::string fixed_rk4_warning(double peak_stiffness) {
  return fmt::format(
      "plant_integrator fixed_rk4 takes one classical RK4 step per control "
      "step, without "
      "substeps: it is not accurate for this vehicle, whose damping is stiff "
      "(the largest h "
      "lambda at a step's start was {:.3g}; RK4 is stable only below 2.785 and "
      "accurate only "
      "well below 1); use exponential or rk4 for the vehicle's own dynamics",
      peak_stiffness);
}

std::vector<std::pair<long, int>> resolve_thruster_failures(
    const Scenario& s, int num_thrusters, const std::vector<std::string>& thruster_names,
    const std::string& vehicle) {
  std::vector<std::pair<long, int>> steps;
  std::vector<bool> seen(static_cast<std::size_t>(num_thrusters), false);
  for (const ThrusterFailure& f : s.thrusters.failures) {
    int index = f.index;
    if (index < 0) {
      const auto at = std::find(thruster_names.begin(), thruster_names.end(), f.thruster);
      if (at != thruster_names.end()) index = static_cast<int>(at - thruster_names.begin());
    }
    if (index < 0 || index >= num_thrusters) {
      std::string known;
      for (std::size_t i = 0; i < thruster_names.size(); ++i)
        known += (i ? ", " : "") + std::to_string(i) + " " + thruster_names[i];
      const std::string which = f.index >= 0 ? std::to_string(f.index) : "'" + f.thruster + "'";
      throw ScenarioFileError(
          s.file, f.line, f.field,
          "vehicle '" + vehicle + "' has no thruster " + which + " (its thrusters: " + known + ")");
    }
    if (seen[static_cast<std::size_t>(index)])
      throw ScenarioFileError(
          s.file, f.line, f.field,
          "thruster '" + thruster_names[static_cast<std::size_t>(index)] + "' is failed twice");
    seen[static_cast<std::size_t>(index)] = true;
    // The first step k with k h >= time (a little slack for times on the grid); a time beyond
    // the run (read_scenario_file refuses it) never comes: no integer overflow to step 0.
    const double at = std::ceil(f.time / s.step - 1e-9);
    const long k =
        !(at < 4e18) ? std::numeric_limits<long>::max() : std::max(0L, static_cast<long>(at));
    steps.emplace_back(k, index);
  }
  std::stable_sort(steps.begin(), steps.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  return steps;
}

RunSchedule run_schedule(const Scenario& s) {
  const double h = s.step;
  if (!(std::isfinite(h) && h > 0 && s.duration / h <= std::min(s.max_steps, kLargestMaxSteps)))
    throw std::invalid_argument("run: duration / step = " + std::to_string(s.duration / h) +
                                " steps is not in [0, max_steps = " + std::to_string(s.max_steps) +
                                "]");
  RunSchedule schedule;
  schedule.steps = static_cast<long>(std::llround(s.duration / h));
  const double sample_ratio =
      std::min(s.sample_period / h, static_cast<double>(schedule.steps) + 1.0);
  if (!(sample_ratio > 0))
    throw std::invalid_argument("run: sample_period must be > 0, got " +
                                std::to_string(s.sample_period));
  schedule.sample_every = std::max(1L, static_cast<long>(std::llround(sample_ratio)));
  schedule.progress_every = std::max(1L, schedule.steps / 100);
  return schedule;
}

PlantSettings plant_settings(const Scenario& s, const RunOptions& options) {
  PlantSettings settings;
  settings.step = s.step;
  settings.pitch_margin = s.pitch_margin;
  settings.substeps = s.plant_substeps;
  settings.integrator = s.plant_integrator;
  settings.current_coupling = s.current.coupling;
  if (options.adjust_plant) options.adjust_plant(settings);
  return settings;
}

RunOutcome outcome_of(PlantDiverged::Kind kind) {
  switch (kind) {
    case PlantDiverged::Kind::non_finite: return RunOutcome::diverged;
    case PlantDiverged::Kind::singular: return RunOutcome::singular;
    case PlantDiverged::Kind::too_stiff: return RunOutcome::too_stiff;
  }
  return RunOutcome::diverged;
}

RunResult run_scenario(const Scenario& s, const RunOptions& options) {
  return built_in_vehicle(s.vehicle).run(s, options);
}

bool run_scenarios_in_lanes(std::string_view vehicle, const LaneSource& next, const LaneSink& done,
                            const LaneFailure& failed, const RunOptions& options) {
  return built_in_vehicle(vehicle).run_lanes(next, done, failed, options);
}

std::string summary_json(const RunResult& r, const Scenario& s) {
  using nlohmann::json;
  json j = run_identity_json(r, s);
  j["indicators"] = indicators_json(r);
  j["final"] = final_state_json(r);
  j["K11_peak"] = {{"value", r.K11_peak}, {"time", r.K11_peak_time}};
  j["sigma_settle_time"] = r.sigma_settle_time;
  if (s.route) {
    j["route"] = {{"finished", r.route_finished},
                  {"distance_to_last_waypoint", r.distance_to_last_waypoint}};
  }
  j["parameter_draw"] = parameter_draw_json(r, s.uncertainty);
  j["outcome"] = to_string(r.outcome);
  j["damping_feedforward"] = to_string(s.damping_feedforward);
  if (s.damping_feedforward == DampingFeedforward::saturated)
    j["damping_saturation_margin"] = s.damping_saturation_margin;
  j["damping_margin"] = damping_margin_json(r.margin);
  j["divergence_prediction"] = divergence_prediction_json(r.prediction);
  j["early_warning"] = r.early_warning ? json(*r.early_warning) : json();
  j["perturbation_delta"] = {{"max", json_number(r.delta_max)}, {"time", r.delta_max_time}};
  j["current_feedforward"] = to_string(s.current_feedforward);
  j["current"] = current_json(s.current);
  j["thrusters"] = r.thruster_names;
  j["actuators"] = actuators_json(r);
  j["csv"] = r.csv_path;
  j["versions"] = versions_json();
  return j.dump(2) + "\n";
}

}  // namespace remora
