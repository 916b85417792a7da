// `remora dynamics` and `remora model`: the generated model of a built-in vehicle, evaluated.
//
// `remora dynamics` reads JSON lines {"q":[6],"qdot":[6],"tau":[m],"vc":[3]} (vc optional, zero
// if absent); each output line echoes the inputs and adds M (6x6, a list of rows), H, S (6xm) and
// qddot. A malformed line gets {"line":N,"error":"..."} on standard output and a message on
// standard error; the other lines are unaffected.
#pragma once

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <iosfwd>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>

#include "remora/app/json.h"
#include "remora/app/vehicle_params.h"
#include "remora/control/kinematics.h"

namespace remora {

/// Runs `evaluate` on each non-blank line of `in` parsed as JSON and writes its result as one
/// line of `out`; a line that fails (bad JSON, even with invalid UTF-8; bad fields; a non-finite
/// result) gets {"line":N,"error":"..."} on `out` and a message on `err`, and the next line is
/// read. Returns the number of lines that failed. Throws std::runtime_error when `out` cannot be
/// written (e.g. a full disk): the caller exits non-zero.
int evaluate_json_lines(const std::function<nlohmann::json(const nlohmann::json&)>& evaluate,
                        std::istream& in, std::ostream& out, std::ostream& err);

/// The array `key` of a JSON line as a vector of N finite numbers (zero when absent and not
/// required). Throws std::invalid_argument naming the field.
template <int N>
Eigen::Matrix<double, N, 1> read_json_vector(const nlohmann::json& line, const char* key,
                                             bool required) {
  Eigen::Matrix<double, N, 1> v = Eigen::Matrix<double, N, 1>::Zero();
  if (!line.contains(key)) {
    if (required) throw std::invalid_argument(std::string("missing field '") + key + "'");
    return v;
  }
  const nlohmann::json& a = line.at(key);
  if (!a.is_array() || a.size() != static_cast<std::size_t>(N))
    throw std::invalid_argument(std::string("field '") + key + "' must be an array of " +
                                std::to_string(N) + " numbers");
  for (int i = 0; i < N; ++i) {
    const std::string field = std::string("field '") + key + "[" + std::to_string(i) + "]'";
    if (!a[static_cast<std::size_t>(i)].is_number())
      throw std::invalid_argument(field + " is not a number");
    v(i) = a[static_cast<std::size_t>(i)].get<double>();
    if (!std::isfinite(v(i))) throw std::invalid_argument(field + " is not finite");
  }
  return v;
}

/// The rule for a model's answer, in `remora dynamics` and the Python module alike: finite
/// inputs can still overflow (qdot = 1e200 squares to infinity), and a non-finite result is not
/// an answer. Throws std::invalid_argument, `where` first ("row 3: "), naming the result.
inline void require_finite_result(const char* what, bool finite, const std::string& where = {}) {
  if (!finite)
    throw std::invalid_argument(where + "the result " + what +
                                " is not finite: the inputs are too large for the model");
}

/// One `remora dynamics` line evaluated with Model's generated dynamics and forward dynamics.
template <class Model>
nlohmann::json evaluate_dynamics(const typename Model::Params& p, const nlohmann::json& line) {
  if (!line.is_object()) throw std::invalid_argument("a line must be a JSON object");
  for (const auto& item : line.items())
    if (item.key() != "q" && item.key() != "qdot" && item.key() != "tau" && item.key() != "vc")
      throw std::invalid_argument("unknown field '" + item.key() + "' (expected q, qdot, tau, vc)");
  const Vector6 q = read_json_vector<6>(line, "q", true);
  const Vector6 qdot = read_json_vector<6>(line, "qdot", true);
  const typename Model::ThrustVector tau =
      read_json_vector<Model::num_thrusters>(line, "tau", true);
  const Eigen::Vector3d vc = read_json_vector<3>(line, "vc", false);
  if (std::abs(std::cos(q(4))) < 1e-9)  // equations.md §1: W is singular at theta = ±pi/2
    throw std::invalid_argument(
        "theta = q[4] is at ±pi/2, where the Euler-angle rates are singular");
  Matrix6 M;
  Vector6 H, qddot;
  typename Model::InputMatrix S;
  const typename Model::PreparedParams prepared(p);
  Model::dynamics(prepared, q, qdot, vc, &M, &H, &S);
  Model::forward_dynamics(prepared, q, qdot, vc, tau, &qddot);
  require_finite_result("M", M.allFinite());
  require_finite_result("H", H.allFinite());
  require_finite_result("S", S.allFinite());
  require_finite_result("qddot", qddot.allFinite());
  nlohmann::json out;
  out["q"] = json_list(q);
  out["qdot"] = json_list(qdot);
  out["tau"] = json_list(tau);
  out["vc"] = json_list(vc);
  out["M"] = json_rows(M);
  out["H"] = json_list(H);
  out["S"] = json_rows(S);
  out["qddot"] = json_list(qddot);
  return out;
}

/// `remora dynamics` for Model, with `vehicle_file`'s values when it is not empty.
template <class Model>
int evaluate_dynamics_lines(const std::string& vehicle_file, std::istream& in, std::ostream& out,
                            std::ostream& err) {
  const typename Model::Params params = params_from_vehicle_file<Model>(vehicle_file);
  return evaluate_json_lines(
      [&](const nlohmann::json& line) { return evaluate_dynamics<Model>(params, line); }, in, out,
      err);
}

/// `remora model` for Model: its functions' op counts and one evaluation, with `vehicle_file`'s
/// values when it is not empty.
template <class Model>
void describe_model(const std::string& vehicle_file, std::ostream& out) {
  const typename Model::Params p = params_from_vehicle_file<Model>(vehicle_file);
  fmt::print(out, "Generated model '{}': {} thrusters ({}), {} runtime parameters\n", Model::name,
             Model::num_thrusters, fmt::join(Model::thruster_names, " "), Model::num_params);
  fmt::print(out, "  {:<18} {:>10} {:>16} {:>12}\n", "function", "ops", "ops before CSE",
             "temporaries");
  for (const auto& f : Model::function_costs)
    fmt::print(out, "  {:<18} {:>10} {:>16} {:>12}\n", f.name, f.ops, f.ops_before_cse,
               f.temporaries);
  Vector6 q, qdot, qddot, H;
  q << 0, 0, 0, 0.1, 0.2, 0.3;
  qdot << 0.5, 0.1, 0, 0, 0, 0.1;
  const Eigen::Vector3d v_c_w(0.2, 0.2, 0);
  const typename Model::ThrustVector tau = Model::ThrustVector::Constant(1.0);
  Matrix6 M;
  typename Model::InputMatrix S;
  Model::dynamics(p, q, qdot, v_c_w, &M, &H, &S);
  Model::forward_dynamics(p, q, qdot, v_c_w, tau, &qddot);
  const Eigen::IOFormat row(6, 0, " ", "\n", "    [", "]");
  fmt::print(out,
             "\nOne evaluation (SI units):\n  q     = [{}]\n  qdot  = [{}]\n  v_c_w = [{}]\n"
             "  tau   = [{}]\n",
             fmt::join(q.data(), q.data() + 6, " "), fmt::join(qdot.data(), qdot.data() + 6, " "),
             fmt::join(v_c_w.data(), v_c_w.data() + 3, " "),
             fmt::join(tau.data(), tau.data() + tau.size(), " "));
  out << "  M =\n"
      << M.format(row) << "\n  H =\n"
      << H.transpose().format(row) << "\n  qddot = M^-1 (S tau - H) =\n"
      << qddot.transpose().format(row) << "\n";
}

}  // namespace remora
