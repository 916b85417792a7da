// Scenarios as data (equations.md §6): a YAML file (schema "remora-scenario/1") names the vehicle,
// the duration and step, the controller and its gains, the current, the parametric uncertainty, the
// seed, and either a constant body-velocity command or a LOS route. A user copies one of
// runtime/app/scenarios/*.yaml and changes it without recompiling.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "remora/control/controller.h"
#include "remora/control/current.h"
#include "remora/control/guidance.h"
#include "remora/control/plant.h"
#include "remora/control/thrusters.h"
#include "remora/control/uncertainty.h"
#include "remora/vehicle_file/yaml_reader.h"

namespace remora {

/// A bad scenario file: "FILE:LINE: field 'a.b': what is wrong".
class ScenarioFileError : public InputFileError {
 public:
  using InputFileError::InputFileError;
};

enum class ControllerKind { asmc, smc, pd };

/// The three controllers of the paper, in its order (Table 3).
inline constexpr std::array<ControllerKind, 3> kControllerKinds = {
    ControllerKind::asmc, ControllerKind::smc, ControllerKind::pd};

/// "asmc", "smc", "pd": the scenario files' and the command line's names.
const char* to_string(ControllerKind kind);
/// "ASMC", "SMC", "CTC-PD": the paper's names, for tables and figures.
const char* display_name(ControllerKind kind);
/// Throws std::invalid_argument for anything but "asmc", "smc", "pd".
ControllerKind controller_kind_from_string(const std::string& name);

// DampingFeedforward (remora/control/damping_feedforward.h): what eq. (43) feeds forward of
// the damping, the scenario's `controller.damping_feedforward`.

struct Route {
  LosGuidanceParams los;
  std::vector<Waypoint> waypoints;  // at least 2
};

/// `thrusters.limits`: values for EVERY thruster of the vehicle; each given field
/// replaces that field of the vehicle file's limits (absent fields keep them; ideal by default).
struct ThrusterLimitsOverride {
  std::optional<double> max_forward;    // [N] > 0
  std::optional<double> max_reverse;    // [N] > 0
  std::optional<double> dead_zone;      // [N] >= 0
  std::optional<double> time_constant;  // [s] >= 0
  bool any() const { return max_forward || max_reverse || dead_zone || time_constant; }
  /// `base` with the given fields replaced.
  ThrusterLimits applied_to(ThrusterLimits base) const {
    if (max_forward) base.max_forward = *max_forward;
    if (max_reverse) base.max_reverse = *max_reverse;
    if (dead_zone) base.dead_zone = *dead_zone;
    if (time_constant) base.time_constant = *time_constant;
    return base;
  }
};

/// One entry of `thrusters.failures`: from `time` on, the thruster gives no thrust and the
/// controller reallocates without it. The thruster is named or indexed (0-based, tau order);
/// it is resolved against the vehicle when the run starts (an unknown one is a
/// ScenarioFileError at `line`).
struct ThrusterFailure {
  std::string thruster;  // the name as written; empty when given by index
  int index = -1;        // >= 0 when given by index
  double time = 0.0;     // [s] >= 0
  int line = 0;          // of the entry in the scenario file, for messages
  std::string field;     // e.g. "thrusters.failures[0].thruster"
};

struct ScenarioThrusters {
  ThrusterLimitsOverride limits;
  std::vector<ThrusterFailure> failures;
  /// The ASMC anti-windup of controller.h (K stops growing while a thruster is clipped); on by
  /// default, `anti_windup: false` to see what it prevents.
  bool anti_windup = true;
};

/// The largest number of control steps (duration / step) a scenario may ask for unless it sets
/// `max_steps`: 10^9 (at the paper's 1 kHz, about 11.6 days of simulated time; at ~1 µs per step,
/// tens of minutes of computing). A bound on every run's time and CSV size.
inline constexpr double kDefaultMaxSteps = 1e9;
/// The largest `max_steps` a scenario may set (exact in a double and in a 64-bit integer).
inline constexpr double kLargestMaxSteps = 1e15;

struct Scenario {
  std::string file;  // where it was read from (empty when built in code)
  std::string name;
  std::string description;
  std::string vehicle = "micro_auv";  // a vehicle built into remora
  std::string vehicle_file;           // optional: that vehicle's values from another file
  double duration = 10.0;             // [s] > 0
  double step = 1e-3;                 // [s] > 0, plant and controller (equations.md §6: 1 kHz)
  double pitch_margin = 0.05;         // [rad], see PlantSettings
  int plant_substeps = 1;             // minimum substeps per step, see PlantSettings
  Integrator plant_integrator = Integrator::exponential;  // see PlantSettings
  double sample_period = 0.01;          // [s] CSV rows; indicators use every step; <= duration
  double max_steps = kDefaultMaxSteps;  // duration / step must not exceed it (integer)
  ControllerKind controller = ControllerKind::asmc;
  SlidingModeGains gains_asmc = SlidingModeGains::asmc();
  SlidingModeGains gains_smc = SlidingModeGains::smc();
  SlidingModeGains gains_pd = SlidingModeGains::pd();
  DampingFeedforward damping_feedforward = DampingFeedforward::nominal;  // controller.*
  double damping_saturation_margin = kDefaultDampingSaturationMargin;    // controller.*: delta
  CurrentFeedforward current_feedforward = CurrentFeedforward::none;     // controller.*
  CurrentParams current;
  UncertaintyParams uncertainty;
  std::uint64_t seed = 1;            // current and uncertainty streams are derived from it
  std::optional<Vector6> command_b;  // constant V_d = [u v w p q r] (S1, S2)
  std::optional<Route> route;        // LOS path following (S3)
  Vector6 q0 = Vector6::Zero();
  Vector6 qdot0 = Vector6::Zero();
  ScenarioThrusters thrusters;  // limits, failures, anti-windup (all optional)

  const SlidingModeGains& gains() const;
  /// Sets the seed and the current's and the uncertainty draw's streams derived from it.
  void set_seed(std::uint64_t new_seed);
};

/// Reads and validates a scenario file; throws ScenarioFileError "FILE:LINE: field 'a.b': ...":
/// besides each field's type and range, the ratios of the run (duration / step at most
/// max_steps, sample_period and every failure time at most the duration), pitch_margin < pi/2,
/// the initial pitch inside the plant's domain (|theta| < pi/2 - pitch_margin), a known vehicle,
/// and a `vehicle_file` (resolved against the scenario file's folder when relative) that fits the
/// vehicle and whose thrusters span the six wrench axes (errors in it name it and its line).
/// The file must be a regular file of at most kMaxInputFileBytes with one YAML document.
Scenario read_scenario_file(const std::string& path);
/// The text of the scenario file at `path`, with read_scenario_file's checks of the file itself
/// (a regular file, at most kMaxInputFileBytes): what every reader of a scenario file reads.
std::string read_scenario_text(const std::string& path);
/// Same, from YAML text; `file` names it in messages and is the folder `vehicle_file` is
/// resolved against.
Scenario parse_scenario(const std::string& yaml_text, const std::string& file);

/// Stages of parse_scenario, each reading its fields of the scenario document `root` (a map) into
/// `s` and throwing ScenarioFileError as parse_scenario does; parse_scenario runs them in this
/// order, after the schema, the name and the vehicle, and the controller, current and uncertainty
/// between read_plant and read_seed.
namespace scenario_file {
using Reader = yaml::YamlReader<ScenarioFileError>;
/// max_steps, duration and step: both positive, the step within the duration, and duration / step
/// at most max_steps (the duration blamed when it is too long even at 1 ms).
void read_time_grid(const Reader& r, const yaml::Field& root, Scenario& s);
/// plant_substeps (an integer in [1, 1000], 1 with fixed_rk4), plant_integrator and pitch_margin
/// (in (0, pi/2)).
void read_plant(const Reader& r, const yaml::Field& root, Scenario& s);
/// The seed: an integer in [0, 2^64 - 1] (the field only; parse_scenario then calls set_seed).
std::uint64_t read_seed(const Reader& r, const yaml::Field& root);
/// Exactly one of `command` (a body velocity) and `route` (LOS waypoints).
void read_motion(const Reader& r, const yaml::Field& root, Scenario& s);
/// initial_state's q and qdot, its pitch within pitch_margin of the plant's domain (read after
/// read_plant).
void read_initial_state(const Reader& r, const yaml::Field& root, Scenario& s);
}  // namespace scenario_file

/// A seed given as text (`--seed N`, Python's `seed=`): a decimal integer in [0, 2^64 - 1], or
/// std::invalid_argument naming `what`; never wrapped around, clamped or read as a float.
std::uint64_t parse_seed(const std::string& text, const std::string& what = "--seed");

/// What a command line's SCENARIO names: the file `name_or_path` when it exists; else, when it
/// has no folder part, the built-in scenario of that name in `built_in_dir` ("S3" or "S3.yaml"
/// for built_in_dir/S3.yaml), with `*built_in` set true; else `name_or_path` unchanged (reading
/// it then fails naming it). A bare name that is neither throws ScenarioFileError naming it and
/// listing the built-in scenarios.
std::string find_scenario_file(const std::string& name_or_path, const std::string& built_in_dir,
                               bool* built_in = nullptr);

/// Independent seeds for the current and the uncertainty draw, derived from the scenario seed
/// (splitmix64), so that the same seed gives the same current for every controller.
std::uint64_t derived_seed(std::uint64_t seed, std::uint64_t stream);

}  // namespace remora
