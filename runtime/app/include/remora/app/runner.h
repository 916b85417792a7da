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
#include <string_view>
#include <exception>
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

/// A scenario to run in a SIMD lane (closed_loop_lanes.h), with the caller's tag.
struct LaneTask {
  long tag = 0;
  Scenario scenario;
};
/// The next scenario to run, or none: the source is exhausted (it is not called again).
using LaneSource = std::function<std::optional<LaneTask>()>;
/// A finished run (in the order the runs finish).
using LaneSink = std::function<void(const LaneTask&, RunResult&&)>;
/// A run that threw (anything but the plant's divergence, which its result reports).
using LaneFailure = std::function<void(const LaneTask&, const std::exception&)>;

/// Runs the scenarios `next` gives, all on the built-in vehicle `vehicle`, several at once in
/// SIMD lanes (closed_loop_lanes.h run_in_lanes): each finished run to `done`, each that threw
/// to `failed`. Returns false, before calling `next`, when this build or processor has no lanes
/// for the vehicle (run the scenarios one at a time, run_scenario). Throws
/// std::invalid_argument for an unknown vehicle.
bool run_scenarios_in_lanes(std::string_view vehicle, const LaneSource& next, const LaneSink& done,
                            const LaneFailure& failed, const RunOptions& options);

/// The JSON summary of a run.
std::string summary_json(const RunResult& result, const Scenario& scenario);

/// The limits each thruster gets in a run: the vehicle file's (`vehicle_limits`, one per
/// thruster, or empty: ideal) with every field the scenario's `thrusters.limits` gives replaced
/// for every thruster. Throws std::invalid_argument naming the scenario file and the thruster
/// when the result is invalid (e.g. a scenario dead zone above a vehicle file's maximum).
template <int N>
std::array<ThrusterLimits, N> resolve_thruster_limits(
    const Scenario& s, const std::vector<ThrusterLimits>& vehicle_limits,
    const std::vector<std::string>& thruster_names);

/// The scenario's thruster failures as (step index, thruster index), by step. Throws
/// ScenarioFileError at the entry's line for an unknown name, an index out of range, or a
/// thruster failed twice.
std::vector<std::pair<long, int>> resolve_thruster_failures(
    const Scenario& s, int num_thrusters, const std::vector<std::string>& thruster_names,
    const std::string& vehicle);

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

/// The steps of a run: how many, and every how many a time-series row and a progress call come.
struct RunSchedule {
  long steps = 0;
  long sample_every = 1;
  long progress_every = 1;
};
/// The scenario's schedule: duration / step steps (rounded), a row every sample_period / step.
/// Throws std::invalid_argument when the step or sample period is not > 0 or the steps exceed
/// max_steps (read_scenario_file checks these with the file's lines; a Scenario built in code is
/// checked here, before any integer conversion can overflow).
RunSchedule run_schedule(const Scenario& s);

/// The plant's settings of a scenario (step, pitch margin, substeps, integrator, current
/// coupling), then RunOptions::adjust_plant.
PlantSettings plant_settings(const Scenario& s, const RunOptions& options);

/// How a run ends when its plant fails.
RunOutcome outcome_of(PlantDiverged::Kind kind);

/// The closed loop for one generated Model (closed_loop.h): `nominal` is the controller's
/// model, `vehicle_limits` the vehicle file's thruster limits (empty: ideal thrusters), see
/// resolve_thruster_limits. The plant's divergence is reported in the result, not thrown.
///
/// Per step k (t = k h): apply the scenario's failures due (ThrusterBank::set_failed, then
/// SlidingModeController::set_failed_thrusters: reconfiguration, recorded in
/// RunResult::failures); guidance; controller (tau commanded; its adaptation uses the anti-windup
/// flag of step k - 1); ThrusterBank::update (dead zone, saturation, lag, failed at 0) gives tau
/// applied, which the plant integrates; allocation error; the anti-windup flag for step k + 1
/// (scenario thrusters.anti_windup). With ideal thrusters and no failure, tau applied is tau
/// commanded bit for bit and the loop is the ideal one. The indicators are of tau commanded (the
/// controller's signal; the applied thrust is in the CSV).
///
/// The built-in vehicles' Models are compiled into the app library; for another Model, include
/// remora/app/closed_loop.h where it is called.
template <class Model>
RunResult run_closed_loop(const Scenario& s, const typename Model::Params& nominal,
                          const std::vector<std::string>& thruster_names, const RunOptions& options,
                          const std::vector<ThrusterLimits>& vehicle_limits = {});

/// run_closed_loop on Model with the scenario's `vehicle_file` values (vehicle_params.h) when it
/// names one, else the generated defaults; the vehicle file's thruster limits apply.
template <class Model>
RunResult run_vehicle(const Scenario& s, const RunOptions& options);

}  // namespace remora
