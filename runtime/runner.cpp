#include "runner.h"

#include <nlohmann/json.hpp>

#include "bluerov2_heavy/model.hpp"
#include "micro_auv/model.hpp"
#include "remora/vehicle_file/vehicle_file.h"
#include "vehicle_params.h"

#ifndef REMORA_VERSION
#define REMORA_VERSION "unknown"
#endif

namespace remora {

std::vector<std::string> time_series_columns(const std::vector<std::string>& thruster_names) {
  std::vector<std::string> c = {"t"};
  for (const char* n : {"x", "y", "z", "phi", "theta", "psi"}) c.push_back(n);
  for (const char* n : {"x_dot", "y_dot", "z_dot", "phi_dot", "theta_dot", "psi_dot"}) c.push_back(n);
  for (const char* n : {"u", "v", "w", "p", "q", "r"}) c.push_back(n);
  for (const auto& n : thruster_names) c.push_back("tau_" + n);
  for (int i = 1; i <= 6; ++i) c.push_back("sigma_" + std::to_string(i));
  for (int i = 1; i <= 6; ++i) c.push_back("K_" + std::to_string(i));
  for (const char* n : {"vc_x", "vc_y", "vc_z"}) c.push_back(n);
  for (const char* n : {"u_d", "v_d", "w_d", "p_d", "q_d", "r_d"}) c.push_back(n);
  c.push_back("waypoint");
  for (const auto& n : thruster_names) c.push_back("tau_applied_" + n);  // issue 5
  c.push_back("allocation_rank");
  c.push_back("allocation_error");  // last
  return c;
}

namespace {

template <class Vector>
nlohmann::json list(const Vector& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

// NaN is not JSON: write null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// issue 5: limits (null: unlimited), anti-windup, saturation, allocation error, failures.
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
                      {"max_forward", number(l.max_forward)},
                      {"max_reverse", number(l.max_reverse)},
                      {"dead_zone", l.dead_zone},
                      {"time_constant", l.time_constant}});
  }
  json failures = json::array();
  for (const ThrusterFailureEvent& f : r.failures)
    failures.push_back({{"thruster", f.name}, {"index", f.thruster}, {"time", f.time},
                        {"allocation_rank", f.allocation_rank}, {"lost_dofs", lost(f.lost_dofs)},
                        {"message", f.message}});
  return {{"ideal", ideal},
          {"limits", limits},
          {"anti_windup", r.anti_windup},
          {"saturated_time", r.saturated_time},
          {"allocation_error", {{"max", number(r.allocation_error_max)},
                                {"max_time", r.allocation_error_max_time},
                                {"integral", number(r.allocation_error_integral)}}},
          {"K_peak", list(r.K_peak)},
          {"failures", failures},
          {"final_allocation_rank", r.final_allocation.rank},
          {"lost_dofs", lost(r.final_allocation.lost)}};
}

template <class Model>
RunResult run_built_in(const Scenario& s, const RunOptions& options,
                       const std::vector<std::string>& thrusters) {
  typename Model::Params nominal;
  std::vector<ThrusterLimits> limits;  // issue 5: the file's thruster limits; none: ideal
  if (!s.vehicle_file.empty()) {
    const VehicleDescription vehicle = read_vehicle_file(s.vehicle_file);
    nominal = params_from_vehicle<Model>(vehicle);
    limits = thruster_limits_from_vehicle(vehicle);
  }
  return run_closed_loop<Model>(s, nominal, thrusters, options, limits);
}

}  // namespace

RunResult run_scenario(const Scenario& s, const RunOptions& options) {
  if (s.vehicle == micro_auv::Model::name) {
    const std::vector<std::string> names(micro_auv::kThrusterNames.begin(),
                                         micro_auv::kThrusterNames.end());
    return run_built_in<micro_auv::Model>(s, options, names);
  } else if (s.vehicle == bluerov2_heavy::Model::name) {
    const std::vector<std::string> names(bluerov2_heavy::kThrusterNames.begin(),
                                         bluerov2_heavy::kThrusterNames.end());
    return run_built_in<bluerov2_heavy::Model>(s, options, names);
  }
  throw std::invalid_argument("unknown vehicle '" + s.vehicle +
                              "': built in are micro_auv and bluerov2_heavy");
}

std::string summary_json(const RunResult& r, const Scenario& s) {
  using nlohmann::json;
  const IndicatorSummary& i = r.indicators;
  json j;
  j["scenario"] = r.scenario;
  j["scenario_file"] = s.file;
  j["controller"] = r.controller;
  j["vehicle"] = r.vehicle;
  j["seed"] = r.seed;
  j["completed"] = r.completed;
  if (!r.completed) j["failure"] = r.failure;
  j["duration"] = s.duration;
  j["step"] = s.step;
  j["end_time"] = r.end_time;
  j["indicators"] = {
      {"int_tau_norm_dt", number(i.tau_norm_integral)},
      {"int_tau_norm_squared_dt", number(i.tau_norm_squared_integral)},
      {"int_sigma_norm_dt", number(i.sigma_norm_integral)},
      {"rms_sigma_norm", number(i.sigma_norm_rms)},
      {"kurtosis_tau_norm_plain", number(i.tau_norm_kurtosis_pearson)},
      {"kurtosis_tau_norm_excess", number(i.tau_norm_kurtosis_excess)},
      {"tau_total_variation_per_second", number(i.tau_total_variation_rate)},
      {"max_cross_track_error", number(i.max_cross_track_error)},
  };
  j["final"] = {{"q", list(r.final_q)},
                {"qdot", list(r.final_qdot)},
                {"error", list(r.final_error)},
                {"position_error", r.final_position_error},
                {"sigma", list(r.final_sigma)},
                {"K", list(r.final_K)}};
  j["K11_peak"] = {{"value", r.K11_peak}, {"time", r.K11_peak_time}};
  j["sigma_settle_time"] = r.sigma_settle_time;
  if (s.route) {
    j["route"] = {{"finished", r.route_finished},
                  {"distance_to_last_waypoint", r.distance_to_last_waypoint}};
  }
  json draw = json::array();
  for (const ParameterDraw& d : r.draw)
    draw.push_back({{"name", d.name}, {"nominal", d.nominal}, {"factor", d.factor},
                    {"perturbed", d.perturbed}});
  j["parameter_draw"] = {{"enabled", s.uncertainty.enabled},
                         {"relative", s.uncertainty.relative},
                         {"draw", s.uncertainty.draw == UncertaintyParams::Draw::sign ? "sign" : "uniform"},
                         {"seed", s.uncertainty.seed},
                         {"parameters", draw}};
  j["current"] = {{"enabled", s.current.enabled}, {"seed", s.current.seed},
                  {"mu_c", s.current.mu_c}, {"w_mean", s.current.w_mean},
                  {"w_std", s.current.w_std}, {"switch_on_time", s.current.switch_on_time}};
  j["thrusters"] = r.thruster_names;
  j["actuators"] = actuators_json(r);  // issue 5
  j["csv"] = r.csv_path;
  j["versions"] = {{"remora", REMORA_VERSION},
                   {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." +
                                 std::to_string(EIGEN_MAJOR_VERSION) + "." +
                                 std::to_string(EIGEN_MINOR_VERSION)},
                   {"compiler", __VERSION__}};
  return j.dump(2) + "\n";
}

}  // namespace remora
