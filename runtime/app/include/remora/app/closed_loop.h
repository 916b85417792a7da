// The closed loop of one scenario (equations.md §6) as short stages and a driver: the body of
// run_closed_loop and run_vehicle, declared in runner.h. The built-in vehicles' loops are
// compiled into the app library; include this file to run a Model of your own.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "remora/app/runner.h"

namespace remora {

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

// ----------------------------------------------------------------------------------------------
// Before the run: the draw, its models, its prediction.

/// The models of one draw: the plant's, the controller's, and the damping the law feeds forward.
template <class Model>
struct DrawModels {
  /// The plant's parameters: the nominal ones perturbed by the scenario's draw (equations.md §6).
  PerturbedParams<typename Model::Params> perturbed;
  /// What eq. (43) cancels: the nominal damping, or the part the plant is guaranteed to have.
  typename Model::Params controller;
  /// The quadratic damping the law feeds forward at the measured velocity: the controller's for
  /// the nominal and guaranteed forms, none for the passive, reference and saturated forms
  /// (damping_feedforward.h). The margin and the prediction weigh it.
  typename Model::Params fed_forward;
};

/// The draw of scenario `s` from the vehicle's `nominal` parameters, and the controller's models.
template <class Model>
DrawModels<Model> draw_models(const Scenario& s, const typename Model::Params& nominal) {
  DrawModels<Model> m{perturb_parameters(nominal, s.uncertainty), nominal, nominal};
  if (s.damping_feedforward == DampingFeedforward::guaranteed)
    m.controller =
        with_damping_scaled(nominal, guaranteed_damping_fraction(s.uncertainty.relative));
  const bool quadratic_feedforward = s.damping_feedforward == DampingFeedforward::nominal ||
                                     s.damping_feedforward == DampingFeedforward::guaranteed;
  m.fed_forward = quadratic_feedforward ? m.controller : with_damping_scaled(m.controller, 0.0);
  return m;
}

/// The draw's damping margin and divergence prediction (eqs. 30–31) under the scenario's gains,
/// before the run. The escape rays depend on the two models only: a thread keeps the last draws'
/// (EscapeRayMemo), so a campaign searches once per draw, not once per controller.
template <class Model>
void predict_draw(const Scenario& s, const DrawModels<Model>& m, RunResult& result) {
  result.margin = damping_margin<Model>(m.fed_forward, m.perturbed.params);
  const MismatchField<Model> field(m.fed_forward, m.perturbed.params);
  thread_local EscapeRayMemo<Model> memo;
  const std::vector<EscapeRay>& rays =
      memo.rays(m.fed_forward, m.perturbed.params, field, DivergenceThresholds{}.growth_tolerance);
  result.prediction = predict_divergence<Model>(field, rays, s.gains(), initial_command(s),
                                                frozen_loop_settings(s));
}

/// The result's identity and draw: scenario, controller, vehicle, seed, thrusters, factors.
template <class Model>
RunResult run_identity(const Scenario& s, const DrawModels<Model>& m,
                       const std::vector<std::string>& thruster_names) {
  RunResult result;
  result.scenario = s.name;
  result.controller = to_string(s.controller);
  result.vehicle = std::string(Model::name);
  result.seed = s.seed;
  result.thruster_names = thruster_names;
  result.draw = m.perturbed.draw;
  result.angles = m.perturbed.angles;
  result.uniform_sign = m.perturbed.sign;
  return result;
}

// ----------------------------------------------------------------------------------------------
// One step's parts.

/// The scenario's thruster failures, applied at the steps they are due.
class FailureSchedule {
 public:
  /// @param steps (step index, thruster index), by step (resolve_thruster_failures).
  explicit FailureSchedule(std::vector<std::pair<long, int>> steps) : steps_(std::move(steps)) {}

  /// Fails every thruster due at step k (time t) at once, then reconfigures the controller's
  /// allocation (SlidingModeController::set_failed_thrusters) and records each in `events`.
  template <class Bank, class Controller>
  void apply_due(long k, double t, Bank& thrusters, Controller& controller,
                 const std::vector<std::string>& names, std::vector<ThrusterFailureEvent>& events) {
    if (next_ >= steps_.size() || steps_[next_].first > k) return;
    const std::size_t first = next_;
    for (; next_ < steps_.size() && steps_[next_].first <= k; ++next_)
      thrusters.set_failed(steps_[next_].second);
    const AllocationStatus& status = controller.set_failed_thrusters(thrusters.failed(), names);
    for (std::size_t f = first; f < next_; ++f) {
      const int i = steps_[f].second;
      events.push_back(ThrusterFailureEvent{t, i, names.at(static_cast<std::size_t>(i)),
                                            status.rank, status.lost, status.message});
    }
  }

 private:
  std::vector<std::pair<long, int>> steps_;
  std::size_t next_ = 0;
};

/// What the guidance gives a step: the desired body velocity (eq. 37) and the route indicators.
struct GuidanceStep {
  Vector6 V_d = Vector6::Zero();
  int waypoint = -1;         // the LOS active waypoint (-1: no route)
  double cross_track = 0.0;  // distance to the route [m]
  double active_line = 0.0;  // cross-track error to the active segment [m]
};

/// The scenario's command, or the LOS guidance's at position `p` and world-to-body rotation A.
inline GuidanceStep guidance_step(const Scenario& s, std::optional<LosGuidance>& guidance,
                                  const Eigen::Vector3d& p, const Eigen::Matrix3d& A) {
  GuidanceStep g;
  g.V_d = s.command_b.value_or(Vector6::Zero());
  if (!guidance) return g;
  const LosCommand cmd = guidance->update(p, A);
  g.V_d = cmd.velocity_b;
  g.waypoint = cmd.active_waypoint;
  g.cross_track = guidance->distance_to_route(p);
  g.active_line = guidance->cross_track_error(p);
  return g;
}

/// The largest perturbation the sliding variable sees, Δ = σ̇ − u_a (eq. 45), σ̇ by a forward
/// difference over each step.
class PerturbationPeak {
 public:
  /// The step starting at t (length h) with the controller's σ and u_a: Δ of the step before.
  void add(double t, double h, const Vector6& sigma, const Vector6& u_a) {
    if (started_) {
      const double delta = ((sigma - previous_sigma_) / h - previous_u_a_).cwiseAbs().maxCoeff();
      if (!(delta <= max_)) {
        max_ = delta;
        max_time_ = t - h;
      }
    }
    started_ = true;
    previous_sigma_ = sigma;
    previous_u_a_ = u_a;
  }
  double max() const { return max_; }            // max over the steps of max_i |Δ_i|
  double max_time() const { return max_time_; }  // the start of the step it was reached in [s]

 private:
  bool started_ = false;
  double max_ = 0.0, max_time_ = 0.0;
  Vector6 previous_sigma_ = Vector6::Zero(), previous_u_a_ = Vector6::Zero();
};

/// |S(q) (tau_applied − tau_commanded)|, S = Jᵀ B: the body wrench B Δτ the allocation asked for
/// and did not get, as generalized forces (A and W of `frame`, B the full nominal input matrix).
template <class InputMatrix, class Thrusts>
double allocation_error(const InputMatrix& B, const AttitudeFrame& frame, const Thrusts& applied,
                        const Thrusts& commanded) {
  if (applied == commanded) return 0.0;  // every thruster gave what it was asked: B 0 = 0
  const Vector6 wrench_error_b = B * (applied - commanded);
  Vector6 error_q;
  error_q.head<3>() = frame.A.transpose() * wrench_error_b.head<3>();
  error_q.tail<3>() = frame.W.transpose() * wrench_error_b.tail<3>();
  return error_q.norm();
}

/// The result's running figures after the step starting at t (length h): the controller's output
/// u, the step's allocation error, whether a thruster was clipped, the σ settling threshold.
template <class Output>
void record_step(RunResult& r, double t, double h, const Output& u, double allocation_error,
                 bool saturated, double settle_threshold) {
  if (saturated) r.saturated_time += h;
  r.allocation_error_integral += h * allocation_error;
  if (allocation_error > r.allocation_error_max) {
    r.allocation_error_max = allocation_error;
    r.allocation_error_max_time = t;
  }
  r.K_peak = r.K_peak.cwiseMax(u.K);
  if (u.K(0) > r.K11_peak) {
    r.K11_peak = u.K(0);
    r.K11_peak_time = t;
  }
  if (u.sigma.cwiseAbs().maxCoeff() > settle_threshold) r.sigma_settle_time = t + h;
  r.final_error = u.e;
  r.max_position_error = std::max(r.max_position_error, u.e.template head<3>().norm());
  r.final_sigma = u.sigma;
  r.final_K = u.K;
}

// ----------------------------------------------------------------------------------------------
// The run's files.

/// The files of a run: DIR/<stem>.csv (the time series), .json (summary_json) and, when asked,
/// .mat, staged in one OutputTransaction (RunOptions) and committed together. Inert without
/// RunOptions::out_dir.
template <class Thrusts>
class RunFiles {
 public:
  RunFiles(const Scenario& s, const RunOptions& options, const std::string& controller,
           const std::vector<std::string>& thruster_names)
      : output_(options.output),
        base_(options.file_stem.empty() ? s.name + "_" + controller : options.file_stem) {
    if (options.out_dir.empty()) return;
    if (output_ == nullptr) output_ = &own_output_.emplace(options.out_dir);
    stem_ = options.out_dir + "/" + base_;
    const std::vector<std::string> columns = time_series_columns(thruster_names);
    row_.resize(columns.size());  // allocated once
    csv_.emplace(stem_ + ".csv", columns, output_->add(base_ + ".csv"));
  }

  /// Whether a time series is written (the loop then fills sample() every step).
  bool writing() const { return csv_.has_value(); }
  /// The values of the step being run; written by sample_step or write_stop.
  TimeSeriesSample<Thrusts>& sample() { return sample_; }
  /// Writes the sample when step k is on the sampling grid (every `sample_every` steps).
  void sample_step(long k, long sample_every) {
    if (k % sample_every != 0) return;
    write_sample();
    last_sampled_ = k;
  }
  /// At a stop in step k: the step's start, unless already written.
  void write_stop(long k) {
    if (last_sampled_ != k) write_sample();
  }
  /// Finishes the CSV, stages the JSON (and the .mat) and commits an own transaction; records the
  /// paths in `result`.
  void commit(RunResult& result, const Scenario& s, bool mat) {
    if (!csv_) return;
    csv_->finish();
    result.csv_path = csv_->path();
    result.json_path = stem_ + ".json";
    output_->write(base_ + ".json", summary_json(result, s), /*marker=*/true);
    if (mat) result.mat_path = stage_run_mat_file(*output_, base_);
    if (own_output_) own_output_->commit();
  }

 private:
  /// A CSV row of the sample; its body velocity is computed here, from its q and q̇, only for
  /// the rows written.
  void write_sample() {
    if (!csv_) return;
    TimeSeriesSample<Thrusts>& x = sample_;
    x.nu.template head<3>() =
        rotation_world_to_body(x.q(3), x.q(4), x.q(5)) * x.qdot.template head<3>();
    x.nu.template tail<3>() = angular_rate_map(x.q(4), x.q(5)) * x.qdot.template tail<3>();
    csv_->row(row_.data(), time_series_row(x, row_.data()));
  }

  std::optional<OutputTransaction> own_output_;
  OutputTransaction* output_;
  std::string base_, stem_;
  std::vector<double> row_;
  std::optional<TimeSeriesWriter> csv_;
  TimeSeriesSample<Thrusts> sample_;
  long last_sampled_ = -1;
};

// ----------------------------------------------------------------------------------------------
// The loop.

/// The closed loop of one draw: plant (perturbed), current, guidance, controller (nominal),
/// thrusters, indicators and files, stepped by run().
template <class Model>
class ClosedLoop {
 public:
  static constexpr int kThrusters = Model::num_thrusters;
  using Thrusts = typename Model::ThrustVector;

  ClosedLoop(const Scenario& s, const DrawModels<Model>& m, const DivergencePrediction& prediction,
             const std::vector<std::string>& thruster_names, const RunOptions& options,
             const std::vector<ThrusterLimits>& vehicle_limits)
      : s_(s),
        options_(options),
        names_(thruster_names),
        warning_(prediction, kEarlyWarningThreshold, 5e-3, /*fire_on_verdict=*/true),
        plant_(m.perturbed.params, plant_settings(s, options), PlantState{s.q0, s.qdot0}),
        controller_(m.controller, s.gains(), s.q0),
        limits_(resolve_thruster_limits<kThrusters>(s, vehicle_limits, thruster_names)),
        thrusters_(limits_),
        failures_(
            resolve_thruster_failures(s, kThrusters, thruster_names, std::string(Model::name))),
        current_(s.current),
        indicators_(kThrusters),
        schedule_(run_schedule(s)),
        files_(s, options, to_string(s.controller), thruster_names),
        settle_threshold_(10.0 * s.gains().mu) {
    controller_.set_damping_feedforward(s.damping_feedforward, s.damping_saturation_margin);
    controller_.set_current_feedforward(s.current_feedforward);
    if (s.route) guidance_.emplace(s.route->los, s.route->waypoints);
  }
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  /// The limits each thruster runs with (resolve_thruster_limits).
  const std::array<ThrusterLimits, kThrusters>& limits() const { return limits_; }

  /// Runs the scenario's steps into `result`: to the end, to a divergence of the plant (reported,
  /// not thrown) or to the early warning (RunOptions::stop_on_warning); then its end figures and
  /// files.
  void run(RunResult& result) {
    long k = 0;
    try {
      for (; k < schedule_.steps; ++k) {
        begin_step(k, result);
        (void)plant_.step(thrust(), current());
        if (!end_step(k, result)) {
          ++k;  // the step is done: the run ends after it
          break;
        }
      }
    } catch (const PlantDiverged& e) {
      diverged(k, e, result);
    }
    finish(k, result);
  }

  // ---- The run in parts, for a caller that steps the plants of several loops together (SIMD
  // lanes, closed_loop_lanes.h): for each step k < steps(), begin_step, the plant's step of
  // thrust() and current() (Plant::step, or its parts), end_step; diverged at a PlantDiverged;
  // finish. run() is the same parts.

  /// The number of steps of the scenario.
  long steps() const noexcept { return schedule_.steps; }
  /// The plant (its state, its parts of a step).
  Plant<Model>& plant() noexcept { return plant_; }
  /// The thrust the plant is to apply over the step begun.
  const Thrusts& thrust() const noexcept { return *tau_applied_; }
  /// The world current held over the step begun [m/s].
  const Eigen::Vector3d& current() const noexcept { return v_c_; }

  /// Step k (t = k h) up to the plant: the failures due, guidance, current, controller (its
  /// adaptation uses the anti-windup flag of step k − 1), thrusters, the flag for step k + 1,
  /// indicators, the sample.
  void begin_step(long k, RunResult& result) {
    const double h = s_.step, t = static_cast<double>(k) * h;
    failures_.apply_due(k, t, thrusters_, controller_, names_, result.failures);
    const PlantState& x = plant_.state();
    const AttitudeFrame& frame = plant_.frame();  // A and W at x.q, computed by the plant
    const GuidanceStep g = guidance_step(s_, guidance_, x.q.template head<3>(), frame.A);
    v_c_ = current_.update(t, h);  // held over the step
    if (s_.current_feedforward == CurrentFeedforward::measured)
      controller_.set_measured_current(v_c_);
    const ControllerOutput<Model>& u = controller_.update(x.q, x.qdot, g.V_d, h, frame);
    perturbation_.add(t, h, u.sigma, u.u_a);
    const Thrusts& tau_applied = thrusters_.update(u.tau, h);
    tau_applied_ = &tau_applied;
    if (s_.thrusters.anti_windup) controller_.set_actuators_saturated(thrusters_.saturated());
    const double error = allocation_error(controller_.allocation(), frame, tau_applied, u.tau);
    record_step(result, t, h, u, error, thrusters_.saturated(), settle_threshold_);
    indicators_.add(t, h, u.tau, u.sigma, g.cross_track, g.active_line);
    if (files_.writing()) sample(k, t, x, u, g, v_c_, tau_applied, error);
  }

  /// Step k after the plant's: the early warning, the observer, the progress. False: the run
  /// stops at its warning.
  bool end_step(long k, RunResult& result) {
    const PlantState& next = plant_.state();
    if (!result.early_warning)
      result.early_warning = warning_.update_body(plant_.time(), plant_.frame().to_body(next.qdot));
    if (options_.observe_plant) options_.observe_plant(plant_.time(), next);
    if (options_.stop_on_warning && result.early_warning) {
      files_.write_stop(k);
      result.completed = false;
      result.outcome = RunOutcome::warned;
      result.failure = fmt::format(
          "stopped at t = {:.6g} s: the early warning fired (divergence prediction: {})",
          plant_.time(), to_string(result.prediction.verdict));
      return false;
    }
    if (options_.progress && k % schedule_.progress_every == 0)
      options_.progress(static_cast<double>(k) / static_cast<double>(schedule_.steps));
    return true;
  }

  /// The plant diverged in step k: the CSV ends at the state it failed from.
  void diverged(long k, const PlantDiverged& e, RunResult& result) {
    files_.write_stop(k);
    result.completed = false;
    result.failure = e.what();
    result.outcome = outcome_of(e.kind());
  }

  /// The end figures after k steps, the progress at 1, the files.
  void finish(long k, RunResult& result) {
    result.end_time = static_cast<double>(k) * s_.step;
    result.rk4_substeps = plant_.substep_count();
    result.peak_stiffness = plant_.peak_stiffness();
    if (s_.plant_integrator == Integrator::fixed_rk4)
      result.warnings.push_back(fixed_rk4_warning(result.peak_stiffness));
    result.delta_max = perturbation_.max();
    result.delta_max_time = perturbation_.max_time();
    result.final_allocation = controller_.allocation_status();
    result.final_q = plant_.state().q;
    result.final_qdot = plant_.state().qdot;
    result.final_position_error = result.final_error.template head<3>().norm();
    result.indicators = indicators_.summary();
    if (guidance_ && s_.route) {
      result.route_finished = guidance_->finished();
      result.distance_to_last_waypoint =
          (plant_.state().q.template head<3>() - s_.route->waypoints.back().position_w).norm();
    }
    if (options_.progress) options_.progress(1.0);
    files_.commit(result, s_, options_.mat);
  }

 private:
  /// The time series' values of step k; written every sample_every steps and at a stop.
  void sample(long k, double t, const PlantState& x, const ControllerOutput<Model>& u,
              const GuidanceStep& g, const Eigen::Vector3d& v_c, const Thrusts& tau_applied,
              double allocation_error) {
    TimeSeriesSample<Thrusts>& row = files_.sample();
    row.t = t;
    row.q = x.q;
    row.qdot = x.qdot;
    row.tau_commanded = u.tau;
    row.sigma = u.sigma;
    row.K = u.K;
    row.v_c = v_c;
    row.V_d = g.V_d;
    row.waypoint = g.waypoint;
    row.tau_applied = tau_applied;
    row.allocation_rank = controller_.allocation_status().rank;
    row.allocation_error = allocation_error;
    files_.sample_step(k, schedule_.sample_every);
  }

  const Scenario& s_;
  const RunOptions& options_;
  const std::vector<std::string>& names_;
  DivergenceWarning warning_;
  Plant<Model> plant_;
  SlidingModeController<Model> controller_;
  std::array<ThrusterLimits, kThrusters> limits_;
  ThrusterBank<kThrusters> thrusters_;
  FailureSchedule failures_;
  GaussMarkovCurrent current_;
  std::optional<LosGuidance> guidance_;
  Indicators indicators_;
  RunSchedule schedule_;
  RunFiles<Thrusts> files_;
  PerturbationPeak perturbation_;
  double settle_threshold_;                        // σ settles below it: 10 μ
  const Thrusts* tau_applied_ = nullptr;           // the thrusters' output of the step begun
  Eigen::Vector3d v_c_ = Eigen::Vector3d::Zero();  // the current of the step begun
};

// ----------------------------------------------------------------------------------------------
// The drivers.

template <class Model>
RunResult run_closed_loop(const Scenario& s, const typename Model::Params& nominal,
                          const std::vector<std::string>& thruster_names, const RunOptions& options,
                          const std::vector<ThrusterLimits>& vehicle_limits) {
  const DrawModels<Model> models = draw_models<Model>(s, nominal);
  RunResult result = run_identity<Model>(s, models, thruster_names);
  predict_draw<Model>(s, models, result);
  ClosedLoop<Model> loop(s, models, result.prediction, thruster_names, options, vehicle_limits);
  result.thruster_limits.assign(loop.limits().begin(), loop.limits().end());
  result.anti_windup = s.thrusters.anti_windup;
  loop.run(result);
  return result;
}

/// What a scenario's vehicle file gives a run: the nominal parameters and the thrusters' limits
/// (the built-in vehicle's parameters and ideal thrusters without one).
template <class Model>
struct VehicleSetup {
  typename Model::Params nominal;
  std::vector<ThrusterLimits> limits;  // none: ideal thrusters
};

/// The scenario's vehicle: its vehicle file read and checked, or the built-in one.
template <class Model>
VehicleSetup<Model> vehicle_setup(const Scenario& s) {
  VehicleSetup<Model> v;
  if (!s.vehicle_file.empty()) {
    const VehicleDescription vehicle = read_vehicle_file(s.vehicle_file);
    v.nominal = params_from_vehicle<Model>(vehicle);
    check_thrusters_span_six_axes<Model>(vehicle, v.nominal);
    v.limits = thruster_limits_from_vehicle(vehicle);
  }
  return v;
}

template <class Model>
RunResult run_vehicle(const Scenario& s, const RunOptions& options) {
  const VehicleSetup<Model> v = vehicle_setup<Model>(s);
  return run_closed_loop<Model>(s, v.nominal, thruster_names_of<Model>(), options, v.limits);
}

}  // namespace remora
