// remora._remora: the Python module's compiled part (pybind11). Every built-in vehicle's
// generated model, evaluated over a leading batch axis in C++, and the closed-loop runner.
// The Python package (remora/__init__.py) wraps it: argument conversion, Params, run().
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "remora/app/campaign.h"
#include "remora/app/dynamics_command.h"
#include "remora/app/enum_names.h"
#include "remora/app/integer_text.h"
#include "remora/app/mat_file.h"
#include "remora/app/runner.h"
#include "remora/app/scenario.h"
#include "remora/app/time_series.h"
#include "remora/app/vehicle_registry.h"
#include "remora/vehicle_file/vehicle_file.h"
#include "remora_python_vehicles.h"  // REMORA_PYTHON_VEHICLES(X) and their model.hpp, from CMake

namespace py = pybind11;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The rows of a 2-D float64 array of `width` columns, checked (the Python side has converted and
// checked already; this is the last line of defence against a crash).
const double* rows_of(const Array& a, const char* name, py::ssize_t width, py::ssize_t n) {
  if (a.ndim() != 2 || a.shape(1) != width || a.shape(0) != n)
    throw std::invalid_argument(std::string(name) + ": expected shape (" + std::to_string(n) +
                                ", " + std::to_string(width) + ")");
  return a.data();
}

// "row k: " in a batch's message; none for a batch of one (a single state from Python).
std::string row_label(py::ssize_t k, py::ssize_t n) {
  return n == 1 ? std::string() : "row " + std::to_string(k) + ": ";
}

template <class Model>
typename Model::Params params_from(const Array& values) {
  if (values.ndim() != 1 || values.shape(0) != Model::num_params)
    throw std::invalid_argument("params: expected " + std::to_string(Model::num_params) +
                                " values");
  typename Model::Params p;
  const double* v = values.data();
  int i = 0;
  // The vehicle file's bounds (a zero mass would give NaN and inf, not an answer).
  p.for_each([&](std::string_view name, double& value) {
    value = v[i++];
    const std::string problem = remora::parameter_value_problem(std::string(name), value);
    if (!problem.empty())
      throw std::invalid_argument("params['" + std::string(name) + "']: " + problem);
  });
  for (const std::string_view thruster : Model::thruster_names) {
    double norm = 0.0;
    p.for_each([&](std::string_view name, double value) {
      const std::string prefix = std::string(thruster) + "_d_";
      if (name.size() == prefix.size() + 1 && name.substr(0, prefix.size()) == prefix)
        norm += value * value;
    });
    if (!(norm > 0.0))
      throw std::invalid_argument("params: thruster " + std::string(thruster) + "'s direction (" +
                                  std::string(thruster) +
                                  "_d_x, _d_y, _d_z) "
                                  "is zero");
  }
  return p;
}

template <class Model>
py::tuple dynamics_batch(const Array& params, const Array& q, const Array& qdot, const Array& vc) {
  constexpr int m = Model::num_thrusters;
  const typename Model::PreparedParams p(params_from<Model>(params));  // prepared once
  const py::ssize_t n = q.ndim() == 2 ? q.shape(0) : 0;
  const double* q_ = rows_of(q, "q", 6, n);
  const double* qdot_ = rows_of(qdot, "qdot", 6, n);
  const double* vc_ = rows_of(vc, "vc", 3, n);
  Array M({n, py::ssize_t{6}, py::ssize_t{6}}), H({n, py::ssize_t{6}}),
      S({n, py::ssize_t{6}, py::ssize_t{m}});
  double* M_ = M.mutable_data();
  double* H_ = H.mutable_data();
  double* S_ = S.mutable_data();
  {
    py::gil_scoped_release release;
    using RowMajor6 = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
    using RowMajorS = Eigen::Matrix<double, 6, m, m == 1 ? Eigen::ColMajor : Eigen::RowMajor>;
    Eigen::Matrix<double, 6, 6> Mk;
    Eigen::Matrix<double, 6, 1> Hk;
    typename Model::InputMatrix Sk;
    for (py::ssize_t k = 0; k < n; ++k) {
      const Eigen::Map<const Eigen::Matrix<double, 6, 1>> qk(q_ + 6 * k), qdotk(qdot_ + 6 * k);
      const Eigen::Map<const Eigen::Vector3d> vck(vc_ + 3 * k);
      Model::dynamics(p, qk, qdotk, vck, &Mk, &Hk, &Sk);
      remora::require_finite_result("M", Mk.allFinite(), row_label(k, n));
      remora::require_finite_result("H", Hk.allFinite(), row_label(k, n));
      remora::require_finite_result("S", Sk.allFinite(), row_label(k, n));
      Eigen::Map<RowMajor6>(M_ + 36 * k) = Mk;
      Eigen::Map<Eigen::Matrix<double, 6, 1>>(H_ + 6 * k) = Hk;
      Eigen::Map<RowMajorS>(S_ + 6 * k * m) = Sk;
    }
  }
  return py::make_tuple(M, H, S);
}

template <class Model>
Array forward_dynamics_batch(const Array& params, const Array& q, const Array& qdot,
                             const Array& vc, const Array& tau) {
  constexpr int m = Model::num_thrusters;
  const typename Model::PreparedParams p(params_from<Model>(params));  // prepared once
  const py::ssize_t n = q.ndim() == 2 ? q.shape(0) : 0;
  const double* q_ = rows_of(q, "q", 6, n);
  const double* qdot_ = rows_of(qdot, "qdot", 6, n);
  const double* vc_ = rows_of(vc, "vc", 3, n);
  const double* tau_ = rows_of(tau, "tau", m, n);
  for (py::ssize_t k = 0; k < n; ++k)
    if (std::abs(std::cos(q_[6 * k + 4])) < 1e-9)  // as `remora dynamics`
      throw std::invalid_argument("q[" + std::to_string(k) +
                                  ", 4] (theta) is at ±pi/2, where the Euler-angle rates are "
                                  "singular");
  Array qddot({n, py::ssize_t{6}});
  double* out = qddot.mutable_data();
  {
    py::gil_scoped_release release;
    Eigen::Matrix<double, 6, 1> a;
    for (py::ssize_t k = 0; k < n; ++k) {
      const Eigen::Map<const Eigen::Matrix<double, 6, 1>> qk(q_ + 6 * k), qdotk(qdot_ + 6 * k);
      const Eigen::Map<const Eigen::Vector3d> vck(vc_ + 3 * k);
      const Eigen::Map<const typename Model::ThrustVector> tauk(tau_ + m * k);
      Model::forward_dynamics(p, qk, qdotk, vck, tauk, &a);
      remora::require_finite_result("qddot", a.allFinite(), row_label(k, n));
      Eigen::Map<Eigen::Matrix<double, 6, 1>>(out + 6 * k) = a;
    }
  }
  return qddot;
}

template <class Model>
void bind_model(py::dict& models, py::module_& m) {
  py::dict d;
  d["name"] = std::string(Model::name);
  std::vector<std::string> names, units, thrusters;
  for (auto s : Model::param_names) names.emplace_back(s);
  for (auto s : Model::param_units) units.emplace_back(s);
  for (auto s : Model::thruster_names) thrusters.emplace_back(s);
  std::vector<double> defaults;
  typename Model::Params p;
  p.for_each([&](std::string_view, double value) { defaults.push_back(value); });
  d["param_names"] = names;
  d["param_units"] = units;
  d["param_defaults"] = defaults;
  d["thruster_names"] = thrusters;
  py::list costs;
  for (const auto& c : Model::function_costs) {
    py::dict cost;
    cost["name"] = std::string(c.name);
    cost["ops"] = c.ops;
    cost["ops_before_cse"] = c.ops_before_cse;
    cost["temporaries"] = c.temporaries;
    costs.append(cost);
  }
  d["function_costs"] = costs;
  d["dynamics"] = py::cpp_function(&dynamics_batch<Model>);
  d["forward_dynamics"] = py::cpp_function(&forward_dynamics_batch<Model>);
  models[py::str(std::string(Model::name))] = d;
  static_cast<void>(m);
}

// Replaces in `base` every key of `overrides`, mappings merged key by key.
void merge(YAML::Node base, const YAML::Node& overrides) {
  for (const auto& item : overrides) {
    const std::string key = item.first.as<std::string>();
    if (item.second.IsMap() && base[key] && base[key].IsMap())
      merge(base[key], item.second);
    else
      base[key] = item.second;
  }
}

// The scenario from a file (`is_file`) or a YAML/JSON text, with `overrides_json` (a JSON
// object, "{}" for none) merged into its top level. A file is read and checked as the CLI reads
// it (read_scenario_text: a regular file of bounded size; parse_scenario) before any override.
remora::Scenario load_scenario(const std::string& source, bool is_file,
                               const std::string& overrides_json, const std::string& label) {
  const std::string text = is_file ? remora::read_scenario_text(source) : source;
  const std::string name = is_file ? source : label;
  const YAML::Node overrides = YAML::Load(overrides_json);
  if (overrides.size() == 0) return remora::parse_scenario(text, name);
  // A file must be a scenario on its own, as `remora run FILE --flags` requires.
  if (is_file) static_cast<void>(remora::parse_scenario(text, name));
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return remora::parse_scenario(text, name);  // reports the syntax error with its line
  }
  if (!root.IsMap()) return remora::parse_scenario(text, name);  // its own message
  merge(root, overrides);
  // An override of the reading replaces it whole, as `remora run --uncertainty` does: a new
  // mode other than uniform drops the file's sign unless the override gives one.
  const YAML::Node u = overrides["uncertainty"];
  if (u && u.IsMap() && u["mode"] && !u["sign"] && root["uncertainty"].IsMap() &&
      u["mode"].as<std::string>() != "uniform")
    root["uncertainty"].remove("sign");
  YAML::Emitter out;
  out << root;
  // Line numbers are of the merged document, so the message names it as such.
  return remora::parse_scenario(out.c_str(), name + " (with overrides)");
}

py::dict run(const std::string& source, bool is_file, const std::string& overrides_json,
             const std::string& controller, const std::string& seed, const std::string& out_dir,
             bool mat) {
  remora::Scenario s = load_scenario(source, is_file, overrides_json, "scenario");
  if (!controller.empty()) s.controller = remora::controller_kind_from_string(controller);
  if (!seed.empty()) s.set_seed(remora::parse_seed(seed, "seed"));  // the CLI's rule
  const remora::OutputFolderLock lock(out_dir);  // one writer per folder, as `remora run`
  remora::RunOptions options;
  options.out_dir = out_dir;
  options.mat = mat;  // committed with the CSV and JSON, or not at all
  remora::RunResult r;
  {
    py::gil_scoped_release release;
    r = remora::run_scenario(s, options);
  }
  py::dict d;
  d["csv"] = r.csv_path;
  d["json"] = r.json_path;
  d["mat"] = r.mat_path;
  d["completed"] = r.completed;
  d["failure"] = r.failure;
  return d;
}

// `remora campaign` (campaign.h): std::invalid_argument (bad input) reaches Python as ValueError.
// The integers come as text and are read by the CLI's parser and bounds (integer_text.h).
py::dict campaign(const std::string& scenario_file, const std::string& runs,
                  const std::vector<std::string>& controllers, const std::string& mode,
                  const std::string& seed, const std::string& jobs, const std::string& shard,
                  bool resume, const std::string& out_dir, bool simd) {
  remora::CampaignOptions o;
  o.scenario_file = scenario_file;
  o.simd = simd;
  o.runs = remora::parse_integer<long>(runs, "runs", 1, remora::kMaxCampaignRuns);
  o.controllers.clear();
  for (const std::string& c : controllers)
    o.controllers.push_back(remora::controller_kind_from_string(c));
  if (!mode.empty()) {
    o.mode = remora::from_name(mode, remora::kUncertaintyModes);
    if (!o.mode)
      throw std::invalid_argument("uncertainty: expected " +
                                  remora::names_or(remora::kUncertaintyModes) + ", got '" + mode +
                                  "'");
  }
  if (!seed.empty()) o.seed = remora::parse_seed(seed, "seed");                    // the CLI's rule
  o.jobs = remora::parse_integer<int>(jobs, "jobs", 0, remora::kMaxCampaignJobs);  // 0: all
  const std::optional<remora::Shard> slice = remora::parse_shard(shard);
  if (!slice)
    throw std::invalid_argument("shard: expected (K, N) with 1 <= K <= N <= " +
                                std::to_string(std::numeric_limits<int>::max()) + ", got (" +
                                shard.substr(0, shard.find('/')) + ", " +
                                shard.substr(shard.find('/') + 1) + ")");
  o.shard = slice->k;
  o.shards = slice->n;
  o.resume = resume;
  o.out_dir = out_dir;
  remora::CampaignReport r;
  {
    py::gil_scoped_release release;
    r = remora::run_campaign(o);
  }
  py::dict d;
  d["runs_csv"] = r.runs_csv;
  d["summary_json"] = r.summary_json;
  d["table"] = r.table;
  return d;
}

py::tuple read_csv(const std::string& path) {
  remora::TimeSeriesTable t = remora::read_time_series_csv(path);
  const auto rows = static_cast<py::ssize_t>(t.rows());
  const auto cols = static_cast<py::ssize_t>(t.columns.size());
  Array values({rows, cols});
  std::copy(t.values.begin(), t.values.end(), values.mutable_data());
  return py::make_tuple(t.columns, values);
}

}  // namespace

PYBIND11_MODULE(_remora, m) {
  m.doc() = "Remora's compiled core: generated vehicle models and the closed-loop runner";
  // Bad input files are the caller's fault: ValueError, with the file, line and field.
  py::register_exception<remora::InputFileError>(m, "InputFileError", PyExc_ValueError);
  // pybind11 takes a void(*)(std::exception_ptr): the parameter is by value.
  py::register_exception_translator(
      [](std::exception_ptr e) {  // NOLINT(performance-unnecessary-value-param)
        try {
          if (e) std::rethrow_exception(e);
        } catch (const YAML::Exception& x) {
          PyErr_SetString(PyExc_ValueError, (std::string("scenario: ") + x.what()).c_str());
        }
      });
  py::dict models;
#define REMORA_BIND(MODEL) bind_model<MODEL>(models, m);
  REMORA_PYTHON_VEHICLES(REMORA_BIND)
#undef REMORA_BIND
  m.attr("models") = models;
  m.def("run", &run, py::arg("source"), py::arg("is_file"), py::arg("overrides_json"),
        py::arg("controller"), py::arg("seed"), py::arg("out_dir"), py::arg("mat"));
  m.def("read_csv", &read_csv, py::arg("path"));
  m.def("campaign", &campaign, py::arg("scenario_file"), py::arg("runs"), py::arg("controllers"),
        py::arg("mode"), py::arg("seed"), py::arg("jobs"), py::arg("shard"), py::arg("resume"),
        py::arg("out_dir"), py::arg("simd") = true);
  m.def(
      "find_scenario_file",
      [](const std::string& name_or_path, const std::string& built_in_dir) {
        return remora::find_scenario_file(name_or_path, built_in_dir);
      },
      py::arg("name_or_path"), py::arg("built_in_dir"));
  m.def("parameter_problem", &remora::parameter_value_problem, py::arg("name"), py::arg("value"));
  m.def("column_unit", &remora::time_series_column_unit, py::arg("column"));
  m.def("built_in_vehicle_names", &remora::built_in_vehicle_names);
  m.attr("source_scenarios_dir") = REMORA_SOURCE_SCENARIOS_DIR;
  m.attr("version") = REMORA_VERSION;
}
