// The closed loop of one scenario (equations.md §6): plant (perturbed Params), current,
// controller (nominal Params), guidance, indicators; optionally a CSV time series and a JSON
// summary.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <functional>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "remora/control/controller.h"
#include "remora/control/damping_margin.h"
#include "remora/control/divergence_prediction.h"
#include "remora/control/current.h"
#include "remora/control/guidance.h"
#include "remora/control/kinematics.h"
#include "remora/control/metrics.h"
#include "remora/control/plant.h"
#include "remora/app/scenario.h"
#include "remora/control/thrusters.h"
#include "remora/app/time_series.h"
#include "remora/app/vehicle_params.h"
#include "remora/control/uncertainty.h"

namespace remora {

struct RunOptions {
  /// Empty: write no files. Else DIR/<name>_<controller>.csv and .json, as one
  /// OutputTransaction: into `output` when given (the caller adds files, e.g. figures, and
  /// commits), else one of the run's own, committed when the run ends.
  std::string out_dir;
  /// The files' name without extension; empty: <name>_<controller> (the scenario's).
  std::string file_stem;
  OutputTransaction* output = nullptr;
  /// Also DIR/<stem>.mat (MATLAB, stage_run_mat_file), in the same transaction as the CSV and
  /// JSON: all three are committed, or none.
  bool mat = false;
  /// Called about every 1 % of the run with the fraction done (progress display); may be empty.
  std::function<void(double)> progress;
  /// Tools only (the substep accuracy check): changes the plant's settings the scenario gives,
  /// and sees the plant's state after every step (time [s], state). Both may be empty.
  std::function<void(PlantSettings&)> adjust_plant;
  std::function<void(double, const PlantState&)> observe_plant;
  /// Stop the run at the step its early warning fires (divergence_prediction.h): the outcome is
  /// then RunOutcome::warned, the end time the warning's (`--stop-on-warning`).
  bool stop_on_warning = false;
};

/// A thruster failure that happened during a run, with the allocation after it.
struct ThrusterFailureEvent {
  double time = 0.0;  // [s], the step it took effect on
  int thruster = -1;  // index in tau order
  std::string name;
  int allocation_rank = 6;          // of the working thrusters' B after the reconfiguration
  std::vector<LostAxis> lost_dofs;  // the body wrench axes they cannot produce (empty: none)
  std::string message;              // the controller's, when rank < 6
};

/// How a run ended.
enum class RunOutcome {
  completed,  // the whole duration
  diverged,   // a non-finite state
  singular,   // theta at the Euler singularity
  too_stiff,  // the yaw (or roll, pitch) rate made the plant too stiff to integrate
  warned,     // stopped at its early warning (RunOptions::stop_on_warning)
};
/// "completed", "diverged", "singular", "too_stiff", "warned".
const char* to_string(RunOutcome outcome);

struct RunResult {
  std::string scenario, controller, vehicle;
  std::uint64_t seed = 0;
  bool completed = true;  // false: the plant diverged, see failure
  RunOutcome outcome = RunOutcome::completed;
  std::string failure;
  double end_time = 0.0;          // [s]
  std::int64_t rk4_substeps = 0;  // of the plant over the run, either integrator (4
                                  // forward_dynamics calls each)
  /// Plant::peak_stiffness(): the largest h lambda_max at a step's start over the run.
  double peak_stiffness = 0.0;
  /// What the run's JSON warns of (`warnings`): settings that make it inaccurate.
  std::vector<std::string> warnings;
  IndicatorSummary indicators;
  Vector6 final_q = Vector6::Zero(), final_qdot = Vector6::Zero();
  Vector6 final_error = Vector6::Zero();  // e = q - x_d at the end
  Vector6 final_sigma = Vector6::Zero(), final_K = Vector6::Zero();
  double final_position_error = 0.0;  // |e_xyz| [m]
  double max_position_error = 0.0;    // max over the run of |e_xyz| [m]
  double K11_peak = 0.0, K11_peak_time = 0.0;
  double sigma_settle_time = 0.0;  // after it, max_i |sigma_i| stays below 10 mu [s]
  bool route_finished = false;
  double distance_to_last_waypoint = 0.0;  // [m], route scenarios
  std::vector<ParameterDraw> draw;
  std::vector<AngleDraw> angles;  // the thruster azimuths the draw perturbed
  int uniform_sign = 0;           // s of the uniform reading (0: another mode)
  /// The damping margin of the draw under this controller (damping_margin.h), before the run.
  DampingMargin margin;
  /// The divergence prediction of the draw under this controller (divergence_prediction.h),
  /// before the run, and the time its early warning fired during it (none: it did not).
  DivergencePrediction prediction;
  std::optional<double> early_warning;
  /// The perturbation the sliding variable sees, Δ = σ̇ − u_a (eq. 45, σ̇ by a forward
  /// difference over the step): max over the run of max_i |Δ_i| and when [m/s², rad/s²].
  double delta_max = 0.0, delta_max_time = 0.0;
  std::vector<std::string> thruster_names;
  std::string csv_path, json_path;
  std::string mat_path;  // RunOptions::mat: the .mat file, else empty
  // thrusters as they are.
  std::vector<ThrusterLimits> thruster_limits;  // per thruster, as the run applied them
  bool anti_windup = true;
  Vector6 K_peak = Vector6::Zero();  // max over the run of each K_i (the gains used)
  /// |S(q) (tau_applied - tau_commanded)| [N and N m mixed, generalized forces], S the
  /// controller's (nominal) full input matrix: the wrench the allocation asked for and did not
  /// get. Max over the steps (and when), and its integral over the run.
  double allocation_error_max = 0.0, allocation_error_max_time = 0.0;
  double allocation_error_integral = 0.0;
  double saturated_time = 0.0;  // [s] with at least one working thruster clipped
  std::vector<ThrusterFailureEvent> failures;
  AllocationStatus final_allocation;  // rank and lost axes at the end
};

/// What one sampled step of a run records in the time series. `Thrusts` is the vehicle's thrust
/// vector type (fixed-size in the loop).
template <class Thrusts>
struct TimeSeriesSample {
  double t = 0.0;                                       // [s]
  Vector6 q = Vector6::Zero(), qdot = Vector6::Zero();  // equations.md §1
  Vector6 nu = Vector6::Zero();                         // body velocity [m/s, rad/s]
  Thrusts tau_commanded, tau_applied;                   // [N]: the controller's, what the plant got
  Vector6 sigma = Vector6::Zero(), K = Vector6::Zero();  // eq. (44), eq. (47)
  Eigen::Vector3d v_c = Eigen::Vector3d::Zero();         // current, world frame [m/s]
  Vector6 V_d = Vector6::Zero();                         // desired body velocity, eq. (37)
  double waypoint = -1;                                  // LOS active waypoint (-1: no route)
  double allocation_rank = 6;                            // of the working thrusters' B
  double allocation_error = 0.0;                         // |S(q)(tau_applied - tau_commanded)|
};

/// How a group of columns is named: listed names, a prefix numbered from 1, or a prefix followed
/// by each thruster's name.
struct ColumnNames {
  std::initializer_list<const char*> listed;
  const char* numbered = nullptr;
  const char* per_thruster = nullptr;
};

/// The time series' columns, in order: calls visit(names, value) for each group, value a double
/// or a vector. The one table behind both the CSV header (time_series_columns) and its rows.
template <class Thrusts, class Visit>
void visit_time_series_columns(const TimeSeriesSample<Thrusts>& s, Visit&& visit) {
  visit(ColumnNames{{"t"}}, s.t);
  visit(ColumnNames{{"x", "y", "z", "phi", "theta", "psi"}}, s.q);
  visit(ColumnNames{{"x_dot", "y_dot", "z_dot", "phi_dot", "theta_dot", "psi_dot"}}, s.qdot);
  visit(ColumnNames{{"u", "v", "w", "p", "q", "r"}}, s.nu);
  visit(ColumnNames{{}, nullptr, "tau_"}, s.tau_commanded);
  visit(ColumnNames{{}, "sigma_"}, s.sigma);
  visit(ColumnNames{{}, "K_"}, s.K);
  visit(ColumnNames{{"vc_x", "vc_y", "vc_z"}}, s.v_c);
  visit(ColumnNames{{"u_d", "v_d", "w_d", "p_d", "q_d", "r_d"}}, s.V_d);
  visit(ColumnNames{{"waypoint"}}, s.waypoint);
  visit(ColumnNames{{}, nullptr, "tau_applied_"}, s.tau_applied);
  visit(ColumnNames{{"allocation_rank"}}, s.allocation_rank);
  visit(ColumnNames{{"allocation_error"}}, s.allocation_error);
}

/// The number of values of a column group's value.
inline Eigen::Index column_count(double) { return 1; }
template <class Derived>
Eigen::Index column_count(const Eigen::MatrixBase<Derived>& v) {
  return v.size();
}

/// CSV column names for a vehicle's thrusters (visit_time_series_columns): t, q, qdot, nu,
/// tau_<name> (commanded), sigma, K, current, desired velocity, waypoint, tau_applied_<name>,
/// allocation_rank, allocation_error.
std::vector<std::string> time_series_columns(const std::vector<std::string>& thruster_names);

/// One row of values in the order of time_series_columns; `row` holds at least that many.
/// Returns the number written.
template <class Thrusts>
std::size_t time_series_row(const TimeSeriesSample<Thrusts>& s, double* row) {
  std::size_t c = 0;
  visit_time_series_columns(s, [&](const ColumnNames&, const auto& value) {
    if constexpr (std::is_arithmetic_v<std::decay_t<decltype(value)>>) {
      row[c++] = value;
    } else {
      for (Eigen::Index i = 0; i < value.size(); ++i) row[c++] = value(i);
    }
  });
  return c;
}

/// The thruster names of a generated Model, in tau order.
template <class Model>
std::vector<std::string> thruster_names_of() {
  return std::vector<std::string>(Model::thruster_names.begin(), Model::thruster_names.end());
}

/// Runs a scenario on the built-in vehicle it names (vehicle_registry.h). Throws
/// std::invalid_argument for an unknown vehicle; the plant's divergence is reported in the result,
/// not thrown.
RunResult run_scenario(const Scenario& scenario, const RunOptions& options);

/// The JSON summary of a run.
std::string summary_json(const RunResult& result, const Scenario& scenario);

/// The limits each thruster gets in a run: the vehicle file's (`vehicle_limits`, one per
/// thruster, or empty: ideal) with every field the scenario's `thrusters.limits` gives replaced
/// for every thruster. Throws std::invalid_argument naming the scenario file and the thruster
/// when the result is invalid (e.g. a scenario dead zone above a vehicle file's maximum).
template <int N>
std::array<ThrusterLimits, N> resolve_thruster_limits(
    const Scenario& s, const std::vector<ThrusterLimits>& vehicle_limits,
    const std::vector<std::string>& thruster_names) {
  if (!vehicle_limits.empty() && vehicle_limits.size() != static_cast<std::size_t>(N))
    throw std::invalid_argument("run: " + std::to_string(vehicle_limits.size()) +
                                " thruster limits for " + std::to_string(N) + " thrusters");
  std::array<ThrusterLimits, N> limits{};
  for (std::size_t i = 0; i < limits.size(); ++i) {
    if (!vehicle_limits.empty()) limits[i] = vehicle_limits[i];
    limits[i] = s.thrusters.limits.applied_to(limits[i]);
    const std::string name = i < thruster_names.size() ? thruster_names[i] : std::to_string(i);
    validate(limits[i], (s.file.empty() ? "scenario" : s.file) +
                            ": thrusters.limits with the "
                            "vehicle's: thruster '" +
                            name + "'");
  }
  return limits;
}

/// The scenario's thruster failures as (step index, thruster index), by step. Throws
/// ScenarioFileError at the entry's line for an unknown name, an index out of range, or a
/// thruster failed twice.
inline std::vector<std::pair<long, int>> resolve_thruster_failures(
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

/// The closed loop for one generated Model; `nominal` is the controller's model;
/// `vehicle_limits` the vehicle file's thruster limits (empty: ideal thrusters), see
/// resolve_thruster_limits.
///
/// Per step k (t = k h): apply the scenario's failures due (ThrusterBank::set_failed, then
/// SlidingModeController::set_failed_thrusters: reconfiguration, recorded in
/// RunResult::failures); guidance; controller (tau commanded; its adaptation uses the anti-windup
/// flag of step k - 1); ThrusterBank::update (dead zone, saturation, lag, failed at 0) gives tau
/// applied, which the plant integrates; allocation error; the anti-windup flag for step k + 1
/// (scenario thrusters.anti_windup). With ideal thrusters and no failure, tau applied is tau
/// commanded bit for bit and the loop is the ideal one. The indicators are of tau commanded (the
/// controller's signal; the applied thrust is in the CSV).
/// Stages DIR/<base>.mat in `output` from the CSV and the JSON the run staged there as
/// <base>.csv and <base>.json (the struct named <base>); returns the .mat's final path. Defined
/// with the .mat writer (mat_file.cpp). Throws std::runtime_error naming the file.
std::string stage_run_mat_file(OutputTransaction& output, const std::string& base);

/// The early warning's threshold on max(b, phi) (divergence_prediction.h), with a `diverges`
/// verdict firing at the first step: 10^2.4, chosen on the even runs of 1000 per_parameter draws
/// of S1b, S2 and S3 for the three controllers (docs/campaign.md, "A predictor and an early
/// warning").
inline constexpr double kEarlyWarningThreshold = 251.18864315095801;

/// The body velocity a run starts with: the scenario's command, or the guidance's first.
Vector6 initial_command(const Scenario& s);
/// The frozen loop of the divergence prediction in the scenario's mean current (eqs. 30–31).
FrozenLoopSettings frozen_loop_settings(const Scenario& s);

/// The JSON warning of a fixed_rk4 run whose largest h lambda_max was `peak_stiffness`.
std::string fixed_rk4_warning(double peak_stiffness);

template <class Model>
RunResult run_closed_loop(const Scenario& s, const typename Model::Params& nominal,
                          const std::vector<std::string>& thruster_names, const RunOptions& options,
                          const std::vector<ThrusterLimits>& vehicle_limits = {}) {
  constexpr int kThrusters = Model::num_thrusters;
  RunResult result;
  result.scenario = s.name;
  result.controller = to_string(s.controller);
  result.vehicle = std::string(Model::name);
  result.seed = s.seed;
  result.thruster_names = thruster_names;

  const auto perturbed = perturb_parameters(nominal, s.uncertainty);  // equations.md §6
  result.draw = perturbed.draw;
  result.angles = perturbed.angles;
  result.uniform_sign = perturbed.sign;
  // What eq. (43) cancels: the nominal damping, or the part the plant is guaranteed to have.
  const typename Model::Params controller_params =
      s.damping_feedforward == DampingFeedforward::guaranteed
          ? with_damping_scaled(nominal, guaranteed_damping_fraction(s.uncertainty.relative))
          : nominal;
  // The margin weighs the quadratic damping the law feeds forward at the measured velocity; the
  // passive, reference and saturated forms feed none forward (damping_feedforward.h).
  const bool quadratic_feedforward = s.damping_feedforward == DampingFeedforward::nominal ||
                                     s.damping_feedforward == DampingFeedforward::guaranteed;
  const typename Model::Params fed_forward =
      quadratic_feedforward ? controller_params : with_damping_scaled(controller_params, 0.0);
  result.margin = damping_margin<Model>(fed_forward, perturbed.params);
  const MismatchField<Model> field(fed_forward, perturbed.params);
  thread_local EscapeRayMemo<Model> memo;  // a campaign's draw comes once per controller
  result.prediction = predict_divergence<Model>(
      field,
      memo.rays(fed_forward, perturbed.params, field, DivergenceThresholds{}.growth_tolerance),
      s.gains(), initial_command(s), frozen_loop_settings(s));
  DivergenceWarning warning(result.prediction, kEarlyWarningThreshold, 5e-3,
                            /*fire_on_verdict=*/true);
  PlantSettings settings;
  settings.step = s.step;
  settings.pitch_margin = s.pitch_margin;
  settings.substeps = s.plant_substeps;
  settings.integrator = s.plant_integrator;
  settings.current_coupling = s.current.coupling;
  if (options.adjust_plant) options.adjust_plant(settings);
  Plant<Model> plant(perturbed.params, settings, PlantState{s.q0, s.qdot0});
  SlidingModeController<Model> controller(controller_params, s.gains(), s.q0);
  controller.set_damping_feedforward(s.damping_feedforward, s.damping_saturation_margin);
  controller.set_current_feedforward(s.current_feedforward);
  const auto limits = resolve_thruster_limits<kThrusters>(s, vehicle_limits, thruster_names);
  ThrusterBank<kThrusters> thrusters(limits);
  result.thruster_limits.assign(limits.begin(), limits.end());
  result.anti_windup = s.thrusters.anti_windup;
  const auto failure_steps =
      resolve_thruster_failures(s, kThrusters, thruster_names, result.vehicle);
  std::size_t next_failure = 0;
  const typename Model::InputMatrix& B = controller.allocation();  // full, nominal
  GaussMarkovCurrent current(s.current);
  std::optional<LosGuidance> guidance;
  if (s.route) guidance.emplace(s.route->los, s.route->waypoints);
  Indicators indicators(Model::num_thrusters);

  std::optional<TimeSeriesWriter> csv;
  std::optional<OutputTransaction> own_output;
  OutputTransaction* output = options.output;
  if (!options.out_dir.empty() && output == nullptr) output = &own_output.emplace(options.out_dir);
  const std::string base =
      options.file_stem.empty() ? s.name + "_" + result.controller : options.file_stem;
  const std::string stem = options.out_dir.empty() ? std::string() : options.out_dir + "/" + base;
  // The CSV's columns, and a row buffer of their width, only when a time series is written.
  const std::vector<std::string> columns =
      stem.empty() ? std::vector<std::string>() : time_series_columns(thruster_names);
  if (!stem.empty()) csv.emplace(stem + ".csv", columns, output->add(base + ".csv"));
  std::vector<double> row(columns.size());  // allocated once

  const double h = s.step;
  // read_scenario_file checks these ratios with the file's lines; a Scenario built in code is
  // checked here, before any integer conversion can overflow.
  if (!(std::isfinite(h) && h > 0 && s.duration / h <= std::min(s.max_steps, kLargestMaxSteps)))
    throw std::invalid_argument("run: duration / step = " + std::to_string(s.duration / h) +
                                " steps is not in [0, max_steps = " + std::to_string(s.max_steps) +
                                "]");
  const long steps = static_cast<long>(std::llround(s.duration / h));
  const double sample_ratio = std::min(s.sample_period / h, static_cast<double>(steps) + 1.0);
  if (!(sample_ratio > 0))
    throw std::invalid_argument("run: sample_period must be > 0, got " +
                                std::to_string(s.sample_period));
  const long sample_every = std::max(1L, static_cast<long>(std::llround(sample_ratio)));
  const long progress_every = std::max(1L, steps / 100);
  const double settle_threshold = 10.0 * s.gains().mu;
  TimeSeriesSample<typename Model::ThrustVector> sample;
  Vector6 previous_sigma = Vector6::Zero(), previous_u_a = Vector6::Zero();
  long k = 0, last_sampled = -1;
  // A CSV row of `sample`; its body velocity is computed here, from its q and qdot, only for the
  // rows written.
  const auto write_sample = [&] {
    sample.nu.template head<3>() = rotation_world_to_body(sample.q(3), sample.q(4), sample.q(5)) *
                                   sample.qdot.template head<3>();
    sample.nu.template tail<3>() =
        angular_rate_map(sample.q(4), sample.q(5)) * sample.qdot.template tail<3>();
    csv->row(row.data(), time_series_row(sample, row.data()));
  };
  try {
    for (; k < steps; ++k) {
      const double t = static_cast<double>(k) * h;
      if (next_failure < failure_steps.size() && failure_steps[next_failure].first <= k) {
        const std::size_t first = next_failure;  // all failures due at this step, at once
        for (; next_failure < failure_steps.size() && failure_steps[next_failure].first <= k;
             ++next_failure)
          thrusters.set_failed(failure_steps[next_failure].second);
        const AllocationStatus& status =
            controller.set_failed_thrusters(thrusters.failed(), thruster_names);
        for (std::size_t f = first; f < next_failure; ++f) {
          const int i = failure_steps[f].second;
          result.failures.push_back(
              ThrusterFailureEvent{t, i, thruster_names.at(static_cast<std::size_t>(i)),
                                   status.rank, status.lost, status.message});
        }
      }
      const PlantState& x = plant.state();
      const AttitudeFrame& frame = plant.frame();  // A and W at x.q, computed by the plant
      const Eigen::Matrix3d& A = frame.A;
      Vector6 V_d = s.command_b.value_or(Vector6::Zero());
      int waypoint = -1;
      double cross_track = 0.0, active_line = 0.0;
      if (guidance) {
        const LosCommand cmd = guidance->update(x.q.template head<3>(), A);
        V_d = cmd.velocity_b;
        waypoint = cmd.active_waypoint;
        cross_track = guidance->distance_to_route(x.q.template head<3>());
        active_line = guidance->cross_track_error(x.q.template head<3>());
      }
      // The current held over this step: the plant's, and the controller's measurement of it.
      const Eigen::Vector3d v_c = current.update(t, h);
      if (s.current_feedforward == CurrentFeedforward::measured)
        controller.set_measured_current(v_c);
      const ControllerOutput<Model>& u = controller.update(x.q, x.qdot, V_d, h, frame);
      if (k > 0) {  // eq. (45): Δ = σ̇ − u_a over the previous step
        const double delta = ((u.sigma - previous_sigma) / h - previous_u_a).cwiseAbs().maxCoeff();
        if (!(delta <= result.delta_max)) {
          result.delta_max = delta;
          result.delta_max_time = t - h;
        }
      }
      previous_sigma = u.sigma;
      previous_u_a = u.u_a;
      const typename Model::ThrustVector& tau_applied = thrusters.update(u.tau, h);
      if (s.thrusters.anti_windup) controller.set_actuators_saturated(thrusters.saturated());
      if (thrusters.saturated()) result.saturated_time += h;
      // |S(q) (tau_applied - tau_cmd)|, S = J^T B: body wrench B dtau, to generalized forces.
      const Vector6 wrench_error_b = B * (tau_applied - u.tau);
      Vector6 allocation_error_q;
      allocation_error_q.template head<3>() = A.transpose() * wrench_error_b.template head<3>();
      allocation_error_q.template tail<3>() =
          frame.W.transpose() * wrench_error_b.template tail<3>();
      const double allocation_error = allocation_error_q.norm();
      result.allocation_error_integral += h * allocation_error;
      if (allocation_error > result.allocation_error_max) {
        result.allocation_error_max = allocation_error;
        result.allocation_error_max_time = t;
      }
      result.K_peak = result.K_peak.cwiseMax(u.K);
      indicators.add(t, h, u.tau, u.sigma, cross_track, active_line);
      if (u.K(0) > result.K11_peak) {
        result.K11_peak = u.K(0);
        result.K11_peak_time = t;
      }
      if (u.sigma.cwiseAbs().maxCoeff() > settle_threshold) result.sigma_settle_time = t + h;
      if (csv) {  // every step's values, written every sample_every steps and at a stop
        sample.t = t;
        sample.q = x.q;
        sample.qdot = x.qdot;
        sample.tau_commanded = u.tau;
        sample.sigma = u.sigma;
        sample.K = u.K;
        sample.v_c = v_c;
        sample.V_d = V_d;
        sample.waypoint = waypoint;
        sample.tau_applied = tau_applied;
        sample.allocation_rank = controller.allocation_status().rank;
        sample.allocation_error = allocation_error;
        if (k % sample_every == 0) {
          write_sample();
          last_sampled = k;
        }
      }
      result.final_error = u.e;
      result.max_position_error =
          std::max(result.max_position_error, u.e.template head<3>().norm());
      result.final_sigma = u.sigma;
      result.final_K = u.K;
      const PlantState& next = plant.step(tau_applied, v_c);
      if (!result.early_warning)
        result.early_warning = warning.update_body(plant.time(), plant.frame().to_body(next.qdot));
      if (options.observe_plant) options.observe_plant(plant.time(), next);
      if (options.stop_on_warning && result.early_warning) {
        if (csv && last_sampled != k) write_sample();  // the step's start, as at a divergence
        ++k;                                           // the step is done: the run ends after it
        result.completed = false;
        result.outcome = RunOutcome::warned;
        result.failure = fmt::format(
            "stopped at t = {:.6g} s: the early warning fired (divergence prediction: {})",
            plant.time(), to_string(result.prediction.verdict));
        break;
      }
      if (options.progress && k % progress_every == 0)
        options.progress(static_cast<double>(k) / static_cast<double>(steps));
    }
  } catch (const PlantDiverged& e) {
    // The CSV ends at the step the plant failed on (its state at the start of that step).
    if (csv && last_sampled != k) write_sample();
    result.completed = false;
    result.failure = e.what();
    switch (e.kind()) {
      case PlantDiverged::Kind::non_finite: result.outcome = RunOutcome::diverged; break;
      case PlantDiverged::Kind::singular: result.outcome = RunOutcome::singular; break;
      case PlantDiverged::Kind::too_stiff: result.outcome = RunOutcome::too_stiff; break;
    }
  }
  result.end_time = static_cast<double>(k) * h;
  result.rk4_substeps = plant.substep_count();
  result.peak_stiffness = plant.peak_stiffness();
  if (s.plant_integrator == Integrator::fixed_rk4)
    result.warnings.push_back(fixed_rk4_warning(result.peak_stiffness));
  result.final_allocation = controller.allocation_status();
  result.final_q = plant.state().q;
  result.final_qdot = plant.state().qdot;
  result.final_position_error = result.final_error.template head<3>().norm();
  result.indicators = indicators.summary();
  if (guidance && s.route) {
    result.route_finished = guidance->finished();
    result.distance_to_last_waypoint =
        (plant.state().q.template head<3>() - s.route->waypoints.back().position_w).norm();
  }
  if (options.progress) options.progress(1.0);
  if (csv) {
    csv->finish();
    result.csv_path = csv->path();
    result.json_path = stem + ".json";
    output->write(base + ".json", summary_json(result, s), /*marker=*/true);
    if (options.mat) result.mat_path = stage_run_mat_file(*output, base);
    if (own_output) own_output->commit();
  }
  return result;
}

/// run_closed_loop on Model with the scenario's `vehicle_file` values (vehicle_params.h) when it
/// names one, else the generated defaults; the vehicle file's thruster limits apply.
template <class Model>
RunResult run_vehicle(const Scenario& s, const RunOptions& options) {
  typename Model::Params nominal;
  std::vector<ThrusterLimits> limits;  // none: ideal thrusters
  if (!s.vehicle_file.empty()) {
    const VehicleDescription vehicle = read_vehicle_file(s.vehicle_file);
    nominal = params_from_vehicle<Model>(vehicle);
    check_thrusters_span_six_axes<Model>(vehicle, nominal);
    limits = thruster_limits_from_vehicle(vehicle);
  }
  return run_closed_loop<Model>(s, nominal, thruster_names_of<Model>(), options, limits);
}

}  // namespace remora
