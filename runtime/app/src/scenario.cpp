#include "remora/app/scenario.h"
#include "remora/app/integer_text.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "remora/app/enum_names.h"
#include "remora/app/vehicle_registry.h"
#include "remora/control/kinematics.h"
#include "remora/vehicle_file/vehicle_file.h"

namespace remora {

namespace {

std::string fmt_steps(double n) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", n);
  return text;
}

using yaml::Field;
using Reader = yaml::YamlReader<ScenarioFileError>;

constexpr const char* kSchema = "remora-scenario/1";

// The value of `Enum` the field names (its to_string), or the file's error listing them.
template <class Enum, std::size_t N>
Enum read_enum(const Reader& r, const Field& f, const std::array<Enum, N>& values) {
  const std::string name = r.string(f);
  const std::optional<Enum> value = from_name(name, values);
  if (!value) r.fail(f, "must be " + names_or(values) + ", got '" + name + "'");
  return *value;
}

double positive(const Reader& r, const Field& f) {
  const double v = r.number(f);
  if (!(v > 0)) r.fail(f, "must be > 0, got " + f.node.Scalar());
  return v;
}

double non_negative(const Reader& r, const Field& f) {
  const double v = r.number(f);
  if (!(v >= 0)) r.fail(f, "must be >= 0, got " + f.node.Scalar());
  return v;
}

bool boolean(const Reader& r, const Field& f) {
  bool value = false;
  if (!f.node.IsScalar() || !YAML::convert<bool>::decode(f.node, value))
    r.fail(f, "expected true or false, got " + yaml::describe(f.node));
  return value;
}

Vector6 vector6(const Reader& r, const Field& f) {
  const auto a = r.numbers<6>(f);
  Vector6 v;
  for (int i = 0; i < 6; ++i) v(i) = a[static_cast<std::size_t>(i)];
  return v;
}

// A gain given as one number for every axis or as 6 numbers.
Vector6 per_axis(const Reader& r, const Field& f) {
  if (f.node.IsScalar()) return Vector6::Constant(non_negative(r, f));
  Vector6 v = vector6(r, f);
  for (int i = 0; i < 6; ++i)
    if (!(v(i) >= 0)) r.fail(f, "every entry must be >= 0");
  return v;
}

void read_gains(const Reader& r, const Field& f, SlidingModeGains& g) {
  r.expect_map(f, {"lambda", "K2", "K", "K_min", "k_alpha", "mu"});
  if (auto x = r.optional_child(f, "lambda")) g.lambda = positive(r, *x);
  if (auto x = r.optional_child(f, "K2")) g.K2 = per_axis(r, *x);
  if (auto x = r.optional_child(f, "K")) {
    if (g.adaptive) r.fail(*x, "a fixed K applies to smc and pd; asmc adapts K from K_min");
    g.K_fixed = per_axis(r, *x);
  }
  if (auto x = r.optional_child(f, "K_min")) g.K_min = positive(r, *x);
  if (auto x = r.optional_child(f, "k_alpha")) g.k_alpha = positive(r, *x);
  if (auto x = r.optional_child(f, "mu")) g.mu = positive(r, *x);
}

void read_controller(const Reader& r, const Field& f, Scenario& s) {
  r.expect_map(f, {"kind", "gains", "damping_feedforward", "damping_saturation_margin",
                   "current_feedforward"});
  if (auto x = r.optional_child(f, "current_feedforward")) {
    s.current_feedforward = read_enum(r, *x, kCurrentFeedforwards);
  }
  if (auto x = r.optional_child(f, "damping_feedforward")) {
    s.damping_feedforward = read_enum(r, *x, kDampingFeedforwards);
  }
  if (auto x = r.optional_child(f, "damping_saturation_margin")) {
    s.damping_saturation_margin = r.number(*x);
    if (!(s.damping_saturation_margin >= 0.0))
      r.fail(*x, "must be >= 0 [m/s, rad/s], got " + x->node.Scalar());
  }
  const Field kind = r.child(f, "kind");
  try {
    s.controller = controller_kind_from_string(r.string(kind));
  } catch (const std::invalid_argument& e) {
    r.fail(kind, e.what());
  }
  if (auto gains = r.optional_child(f, "gains")) {
    r.expect_map(*gains, {"asmc", "smc", "pd"});
    if (auto x = r.optional_child(*gains, "asmc")) read_gains(r, *x, s.gains_asmc);
    if (auto x = r.optional_child(*gains, "smc")) read_gains(r, *x, s.gains_smc);
    if (auto x = r.optional_child(*gains, "pd")) read_gains(r, *x, s.gains_pd);
  }
}

void read_current(const Reader& r, const Field& f, CurrentParams& c) {
  r.expect_map(f, {"enabled", "mu_c", "w_mean", "w_std", "direction", "initial_speed",
                   "switch_on_time", "noise", "coupling"});
  if (auto x = r.optional_child(f, "coupling")) {
    c.coupling = read_enum(r, *x, kCurrentCouplings);
  }
  c.enabled = boolean(r, r.child(f, "enabled"));
  if (auto x = r.optional_child(f, "mu_c")) c.mu_c = positive(r, *x);
  if (auto x = r.optional_child(f, "w_mean")) c.w_mean = r.number(*x);
  if (auto x = r.optional_child(f, "w_std")) c.w_std = non_negative(r, *x);
  if (auto x = r.optional_child(f, "direction")) {
    const auto d = r.numbers<3>(*x);
    // Scaled by its largest entry first: the norm of [1e200, 1e200, 0] must not overflow.
    const Eigen::Vector3d v(d[0], d[1], d[2]);
    const double largest = v.cwiseAbs().maxCoeff();
    if (!(largest > 0) || (v / largest).norm() * largest < 1e-12)
      r.fail(*x, "must not be the zero vector");
    c.direction_w = (v / largest).normalized();
  }
  if (auto x = r.optional_child(f, "initial_speed")) c.initial_speed = r.number(*x);
  if (auto x = r.optional_child(f, "switch_on_time")) c.switch_on_time = non_negative(r, *x);
  if (auto x = r.optional_child(f, "noise")) {
    const std::string n = r.string(*x);
    if (n == "per_step_hold")
      c.noise = CurrentParams::Noise::per_step_hold;
    else if (n == "white_noise_consistent")
      c.noise = CurrentParams::Noise::white_noise_consistent;
    else
      r.fail(*x, "must be per_step_hold or white_noise_consistent, got '" + n + "'");
  }
}

void read_uncertainty(const Reader& r, const Field& f, UncertaintyParams& u) {
  r.expect_map(f, {"enabled", "relative", "mode", "sign", "draw"});
  u.enabled = boolean(r, r.child(f, "enabled"));
  if (auto x = r.optional_child(f, "relative")) {
    u.relative = non_negative(r, *x);
    if (!(u.relative < 1)) r.fail(*x, "must be < 1 (a factor must stay positive)");
  }
  const auto mode = r.optional_child(f, "mode");
  if (mode) u.mode = read_enum(r, *mode, kUncertaintyModes);
  // The former field: draw: sign (= mode: per_parameter) or uniform (= mode: uniform_range).
  if (auto x = r.optional_child(f, "draw")) {
    if (mode) r.fail(*x, "give mode or draw, not both (draw is the former name)");
    const std::string d = r.string(*x);
    if (d == "sign")
      u.mode = UncertaintyParams::Mode::per_parameter;
    else if (d == "uniform")
      u.mode = UncertaintyParams::Mode::uniform_range;
    else
      r.fail(*x, "must be sign or uniform, got '" + d + "'");
  }
  if (auto x = r.optional_child(f, "sign")) {
    const double s = r.number(*x);
    if (s != 1.0 && s != -1.0) r.fail(*x, "must be 1 or -1, got " + x->node.Scalar());
    if (u.mode != UncertaintyParams::Mode::uniform) r.fail(*x, "applies only to mode: uniform");
    u.sign = static_cast<int>(s);
  }
}

Route read_route(const Reader& r, const Field& f) {
  r.expect_map(f, {"radius", "yaw_gain", "waypoints"});
  Route route;
  if (auto x = r.optional_child(f, "radius")) route.los.radius = positive(r, *x);
  if (auto x = r.optional_child(f, "yaw_gain")) route.los.yaw_gain = positive(r, *x);
  const Field wps = r.child(f, "waypoints");
  const auto items = r.sequence(wps);
  if (items.size() < 2)
    r.fail(wps, "a route needs at least 2 waypoints [x, y, z, speed], got " +
                    std::to_string(items.size()));
  for (const Field& item : items) {
    const auto w = r.numbers<4>(item);
    if (!(w[3] >= 0)) r.fail(item, "the speed (4th number) must be >= 0");
    route.waypoints.push_back(Waypoint{Eigen::Vector3d(w[0], w[1], w[2]), w[3]});
  }
  return route;
}

// thrusters: {limits: {max_forward, max_reverse, dead_zone, time_constant},
//             failures: [{thruster: <name or index>, time: <s>}], anti_windup: <bool>}
void read_thrusters(const Reader& r, const Field& f, ScenarioThrusters& t, double duration) {
  r.expect_map(f, {"limits", "failures", "anti_windup"});
  if (auto limits = r.optional_child(f, "limits")) {
    r.expect_map(*limits, {"max_forward", "max_reverse", "dead_zone", "time_constant"});
    ThrusterLimitsOverride& l = t.limits;
    if (auto x = r.optional_child(*limits, "max_forward")) l.max_forward = positive(r, *x);
    if (auto x = r.optional_child(*limits, "max_reverse")) l.max_reverse = positive(r, *x);
    if (auto x = r.optional_child(*limits, "dead_zone")) l.dead_zone = non_negative(r, *x);
    if (auto x = r.optional_child(*limits, "time_constant")) l.time_constant = non_negative(r, *x);
    // A dead zone as wide as the thrust range leaves a thruster that can never push that way.
    const auto below = [&](const char* key, const std::optional<double>& max) {
      if (!l.dead_zone || !max || *l.dead_zone < *max) return;
      const Field dead_zone = r.child(*limits, "dead_zone");
      r.fail(dead_zone, std::string("must be below ") + key + ", got " + dead_zone.node.Scalar());
    };
    below("max_forward", l.max_forward);
    below("max_reverse", l.max_reverse);
  }
  if (auto failures = r.optional_child(f, "failures")) {
    for (const Field& item : r.sequence(*failures)) {
      r.expect_map(item, {"thruster", "time"});
      ThrusterFailure failure;
      const Field which = r.child(item, "thruster");
      failure.line = which.line;
      failure.field = which.path;
      const std::string text = r.string(which);
      double index = 0.0;
      const bool numeric = YAML::convert<double>::decode(which.node, index);
      if (numeric) {
        if (!(index >= 0 && index <= 1e6 && index == static_cast<double>(static_cast<int>(index))))
          r.fail(which, "a thruster index must be an integer >= 0, got " + text);
        failure.index = static_cast<int>(index);
      } else {
        failure.thruster = r.identifier(which);
      }
      const Field time = r.child(item, "time");
      failure.time = non_negative(r, time);
      if (failure.time > duration)
        r.fail(time, "must not exceed the duration (" + fmt_steps(duration) + " s), got " +
                         time.node.Scalar());
      t.failures.push_back(failure);
    }
  }
  if (auto x = r.optional_child(f, "anti_windup")) t.anti_windup = boolean(r, *x);
}

}  // namespace

namespace scenario_file {

void read_time_grid(const Reader& r, const Field& root, Scenario& s) {
  if (auto x = r.optional_child(root, "max_steps")) {
    s.max_steps = r.number(*x);
    if (!(s.max_steps >= 1 && s.max_steps <= kLargestMaxSteps &&
          s.max_steps == std::floor(s.max_steps)))
      r.fail(*x, "must be an integer in [1, 1e15], got " + x->node.Scalar());
  }
  const Field duration = r.child(root, "duration"), step = r.child(root, "step");
  s.duration = positive(r, duration);
  s.step = positive(r, step);
  if (s.step > s.duration) r.fail(step, "must not exceed the duration");
  // The number of steps, as a double: 1e300 / 1e-300 is infinite, not an overflowed integer.
  const double steps = s.duration / s.step;
  if (!(steps <= s.max_steps)) {
    // Blame the duration when it is too long even at the paper's 1 ms step, else the step.
    const Field& culprit = s.duration > s.max_steps * 1e-3 ? duration : step;
    r.fail(culprit, "duration / step = " + duration.node.Scalar() + " / " + step.node.Scalar() +
                        " is " + fmt_steps(steps) + " steps, more than max_steps = " +
                        fmt_steps(s.max_steps) + " (set max_steps to run longer)");
  }
}

void read_plant(const Reader& r, const Field& root, Scenario& s) {
  if (auto x = r.optional_child(root, "plant_substeps")) {
    const double n = r.number(*x);
    if (!(n >= 1 && n <= 1000 && n == static_cast<double>(static_cast<int>(n))))
      r.fail(*x, "must be an integer in [1, 1000], got " + x->node.Scalar());
    s.plant_substeps = static_cast<int>(n);
  }
  if (auto x = r.optional_child(root, "plant_integrator")) {
    s.plant_integrator = read_enum(r, *x, kIntegrators);
    if (s.plant_integrator == Integrator::fixed_rk4 && s.plant_substeps != 1)
      if (auto substeps = r.optional_child(root, "plant_substeps"))
        r.fail(*substeps,
               "must be 1 with plant_integrator: fixed_rk4 (one RK4 "
               "step per step), "
               "got " +
                   substeps->node.Scalar());
  }
  if (auto x = r.optional_child(root, "pitch_margin")) {
    s.pitch_margin = positive(r, *x);
    if (!(s.pitch_margin < kHalfPi))
      r.fail(*x,
             "must be < pi/2 (the margin from the Euler singularity at "
             "theta = ±pi/2), got " +
                 x->node.Scalar());
  }
}

std::uint64_t read_seed(const Reader& r, const Field& root) {
  const Field seed = r.child(root, "seed");
  const double seed_value = r.number(seed);
  if (!(seed_value >= 0 && seed_value < 18446744073709551616.0) ||  // in range before the cast
      seed_value != static_cast<double>(static_cast<std::uint64_t>(seed_value)))
    r.fail(seed, "must be a non-negative integer, got " + seed.node.Scalar());
  return static_cast<std::uint64_t>(seed_value);
}

void read_motion(const Reader& r, const Field& root, Scenario& s) {
  const auto command = r.optional_child(root, "command");
  const auto route = r.optional_child(root, "route");
  if (command.has_value() == route.has_value())
    r.fail(root.line, "command", "give exactly one of 'command' (a body velocity) and 'route'");
  if (command) {
    r.expect_map(*command, {"velocity"});
    s.command_b = vector6(r, r.child(*command, "velocity"));
  } else {
    s.route = read_route(r, route.value());
  }
}

void read_initial_state(const Reader& r, const Field& root, Scenario& s) {
  const auto init = r.optional_child(root, "initial_state");
  if (!init) return;
  r.expect_map(*init, {"q", "qdot"});
  if (auto x = r.optional_child(*init, "q")) {
    s.q0 = vector6(r, *x);
    // The plant's domain: W(theta) is singular at ±pi/2, and the plant stops within
    // pitch_margin of it.
    if (!(std::abs(s.q0(4)) < kHalfPi - s.pitch_margin))
      r.fail(*x,
             "theta (the 5th entry) must be within (-pi/2 + pitch_margin, pi/2 - "
             "pitch_margin) = ±" +
                 std::to_string(kHalfPi - s.pitch_margin) +
                 " rad (the Euler-angle rates are singular at ±pi/2), got " +
                 std::to_string(s.q0(4)));
  }
  if (auto x = r.optional_child(*init, "qdot")) s.qdot0 = vector6(r, *x);
}

}  // namespace scenario_file

namespace {

// The schema line and the document's fields: a map of known keys, the schema first.
void check_schema_and_fields(const Reader& r, const Field& root) {
  r.require_map(root);
  const Field schema = r.child(root, "schema");
  if (r.string(schema) != kSchema)
    r.fail(schema, std::string("must be '") + kSchema + "', got " + yaml::describe(schema.node));
  r.expect_map(root,
               {"schema",        "name",       "description",    "vehicle",          "vehicle_file",
                "duration",      "step",       "plant_substeps", "plant_integrator", "pitch_margin",
                "sample_period", "controller", "current",        "uncertainty",      "seed",
                "command",       "route",      "initial_state",  "thrusters",        "max_steps"});
}

// The built-in vehicle and, when given, the vehicle file it reads its parameters from.
void read_vehicle(const Reader& r, const Field& root, Scenario& s) {
  const Field vehicle = r.child(root, "vehicle");
  s.vehicle = r.string(vehicle);
  const BuiltInVehicle* model = nullptr;
  try {
    model = &built_in_vehicle(s.vehicle);
  } catch (const std::invalid_argument& e) {
    r.fail(vehicle, e.what());
  }
  if (auto x = r.optional_child(root, "vehicle_file"); x && !x->node.IsNull()) {
    // Relative to the scenario file's folder, as a user reads it.
    std::filesystem::path path = r.string(*x);
    if (path.empty()) r.fail(*x, "must name a vehicle file");
    if (path.is_relative()) path = std::filesystem::path(r.file()).parent_path() / path;
    s.vehicle_file = path.string();
    try {
      model->check_vehicle_file(s.vehicle_file);
    } catch (const InputFileError& e) {
      if (e.line() > 0) throw;  // names the vehicle file and its line
      r.fail(*x, e.what());     // it cannot be read: the scenario's line says which
    }
  }
}

// The output's sample period: positive and within the run.
void read_sample_period(const Reader& r, const Field& root, Scenario& s) {
  if (auto x = r.optional_child(root, "sample_period")) {
    s.sample_period = positive(r, *x);
    if (s.sample_period > s.duration)
      r.fail(*x, "must not exceed the duration, got " + x->node.Scalar());
  }
}

Scenario read_document(const Reader& r, const Field& root) {
  check_schema_and_fields(r, root);
  Scenario s;
  s.name = r.identifier(r.child(root, "name"));
  s.description = r.optional_string(root, "description");
  read_vehicle(r, root, s);
  scenario_file::read_time_grid(r, root, s);
  scenario_file::read_plant(r, root, s);
  read_sample_period(r, root, s);
  read_controller(r, r.child(root, "controller"), s);
  read_current(r, r.child(root, "current"), s.current);
  read_uncertainty(r, r.child(root, "uncertainty"), s.uncertainty);
  s.seed = scenario_file::read_seed(r, root);
  scenario_file::read_motion(r, root, s);
  scenario_file::read_initial_state(r, root, s);
  if (auto t = r.optional_child(root, "thrusters")) read_thrusters(r, *t, s.thrusters, s.duration);
  s.set_seed(s.seed);
  return s;
}

}  // namespace

const char* to_string(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::asmc: return "asmc";
    case ControllerKind::smc: return "smc";
    case ControllerKind::pd: return "pd";
  }
  return "?";
}

const char* display_name(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::asmc: return "ASMC";
    case ControllerKind::smc: return "SMC";
    case ControllerKind::pd: return "CTC-PD";
  }
  return "?";
}

ControllerKind controller_kind_from_string(const std::string& name) {
  if (const std::optional<ControllerKind> kind = from_name(name, kControllerKinds)) return *kind;
  throw std::invalid_argument("unknown controller '" + name + "': expected " +
                              names_or(kControllerKinds));
}

const SlidingModeGains& Scenario::gains() const {
  switch (controller) {
    case ControllerKind::smc: return gains_smc;
    case ControllerKind::pd: return gains_pd;
    case ControllerKind::asmc: break;
  }
  return gains_asmc;
}

std::uint64_t parse_seed(const std::string& text, const std::string& what) {
  return parse_integer<std::uint64_t>(text, what, 0, std::numeric_limits<std::uint64_t>::max());
}

void Scenario::set_seed(std::uint64_t new_seed) {
  seed = new_seed;
  current.seed = derived_seed(seed, 1);
  uncertainty.seed = derived_seed(seed, 2);
}

std::uint64_t derived_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& file) {
  const Reader r(file);
  const yaml::Documents documents = r.documents(yaml_text);
  if (documents.count > 1)
    r.fail(documents.second_line, "",
           "expected one YAML document, got " + yaml::documents_found(documents) +
               " (a second one starts here)");
  if (documents.count == 0 || !documents.first.IsDefined() || documents.first.IsNull())
    r.fail(1, "", "the file is empty");
  Scenario s = read_document(r, Field{documents.first, "", yaml::line_of(documents.first, 1)});
  s.file = file;
  return s;
}

std::string read_scenario_text(const std::string& path) {
  return read_input_file<ScenarioFileError>(path);
}

Scenario read_scenario_file(const std::string& path) {
  return parse_scenario(read_scenario_text(path), path);
}

std::string find_scenario_file(const std::string& name_or_path, const std::string& built_in_dir,
                               bool* built_in) {
  namespace fs = std::filesystem;
  if (built_in) *built_in = false;
  std::error_code ec;
  const fs::path given(name_or_path);
  if (name_or_path.empty() || fs::exists(given, ec) || given.has_parent_path()) return name_or_path;
  const std::string stem = given.extension() == ".yaml" ? given.stem().string() : name_or_path;
  const fs::path candidate = fs::path(built_in_dir) / (stem + ".yaml");
  if (fs::is_regular_file(candidate, ec)) {
    if (built_in) *built_in = true;
    return candidate.string();
  }
  std::vector<std::string> known;
  for (const auto& entry : fs::directory_iterator(built_in_dir, ec))
    if (entry.path().extension() == ".yaml") known.push_back(entry.path().stem().string());
  std::sort(known.begin(), known.end());
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  throw ScenarioFileError(name_or_path, 0, "",
                          "no such file, and no built-in scenario of that name (built in: " +
                              (list.empty() ? std::string("none found in ") + built_in_dir : list) +
                              ")");
}

}  // namespace remora
