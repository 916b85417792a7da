// The vehicle description file (YAML, schema "remora-vehicle/1"): reading and validation.
//
// This library is shared by the generator (which turns the parameters into symbols) and by the
// runtime (which reads a file's values into a generated Params struct). It links yaml-cpp only:
// neither GiNaC nor Eigen.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "remora/vehicle_file/yaml_reader.h"

namespace remora {

/// A bad vehicle file. what() reads "FILE:LINE: field 'a.b.c': what is wrong".
class VehicleFileError : public InputFileError {
 public:
  VehicleFileError(const std::string& file, int line, const std::string& field,
                   const std::string& message);
};

/// One scalar value of the file with its unit and provenance.
struct Quantity {
  double value = 0.0;
  std::string unit;    // canonical unit string, checked against the field's expected unit
  std::string source;  // where the value comes from, e.g. "Table 1: 0.36 × m_1"
  bool fixed = false;  // `fixed: true`: folded into the generated code, not a runtime parameter
};

/// A 3-vector value of the file (body frame).
struct Vector3Quantity {
  std::array<double, 3> value{};
  std::string unit;
  std::string source;
  bool fixed = false;  // as Quantity::fixed, for all three components
};

/// The optional actuator fields of a thruster (thrusters as they are). They are NOT
/// parameters of the generated model — they do not enter M, H or S, and parameter_table() does
/// not list them; the runtime's thruster model (remora/control/thrusters.h) applies them to the
/// commanded thrust. A field left out is ideal: no saturation that way, no dead zone, no lag.
struct ThrusterLimitQuantities {
  std::optional<Quantity> max_forward;    // [N] > 0: largest thrust along +direction
  std::optional<Quantity> max_reverse;    // [N] > 0: largest thrust magnitude along -direction
  std::optional<Quantity> dead_zone;      // [N] >= 0: a command with |tau| below it gives none
  std::optional<Quantity> time_constant;  // [s] >= 0: first-order response of the thrust
};

/// A thruster: pushes with thrust tau_i [N] along `direction` (unit vector, body frame) at
/// `position` (body frame, relative to the centre of mass).
struct Thruster {
  std::string name;           // C identifier, unique in the file
  Vector3Quantity position;   // [m]
  Vector3Quantity direction;  // unit vector (normalised when read); unit is empty
  /// Present when the file gives any of max_forward, max_reverse, dead_zone, time_constant;
  /// absent: an ideal thruster (the paper's, and the seed vehicle's).
  std::optional<ThrusterLimitQuantities> limits;
  int line = 0;  // of its `name:` in the file, for messages (0: not read from a file)
};

/// Per-axis values in the order surge, sway, heave, roll, pitch, yaw.
using AxisQuantities = std::array<Quantity, 6>;

struct VehicleDescription {
  std::string file;   // the path it was read from
  std::string name;   // C identifier: namespace of the generated code
  int name_line = 0;  // of its `name:` in the file, for messages (0: not read from a file)
  std::string description;

  Quantity mass;                          // m [kg]
  std::array<Quantity, 3> inertia;        // J_xx, J_yy, J_zz [kg m^2]
  std::array<Quantity, 3> added_mass;     // m_ax, m_ay, m_az [kg]
  std::array<Quantity, 3> added_inertia;  // J_xx^a, J_yy^a, J_zz^a [kg m^2]
  Quantity rho;                           // water density [kg/m^3]
  Quantity g;                             // gravity [m/s^2]
  Quantity volume;                        // displaced volume [m^3]
  Vector3Quantity center_of_buoyancy;     // r_B, relative to the CM, body frame [m]
  AxisQuantities linear_damping;          // X_u .. N_r   [N s/m] x3, [N m s] x3
  AxisQuantities quadratic_damping;       // X_uu .. N_rr [N s^2/m^2] x3, [N m s^2] x3
  std::vector<Thruster> thrusters;        // tau is ordered as this list
  int thrusters_line = 0;                 // of the `thrusters:` list, for messages
};

/// One named runtime parameter of the generated model, flattened from the description.
/// The magnitudes a `fixed: true` value may have (besides 0): folded into the generated code as
/// exact constants, which the generator combines before they become doubles, values outside
/// would underflow or overflow there (a fixed 1e-310 would give inf * 0).
inline constexpr double kMinFixedMagnitude = 1e-100;
inline constexpr double kMaxFixedMagnitude = 1e100;

struct Parameter {
  std::string name;  // C identifier, e.g. "m", "X_uu", "r_B_x", "s1_b_x", "s1_d_x"
  double value = 0.0;
  std::string unit;
  std::string source;
  std::string meaning;  // one line, e.g. "added mass, surge"
  bool fixed = false;   // structural: remora-gen folds the value into the code (zeros vanish)
};

/// Reads and validates a vehicle file. Throws VehicleFileError naming the file, the line and the
/// field on: unreadable file, YAML syntax error, missing field, unknown key, wrong type, wrong unit,
/// non-finite value, negative mass/inertia/added mass/volume/rho/g/damping, zero or non-finite
/// thruster direction, no thruster, thruster name that is not a C identifier or is duplicated,
/// thruster max_forward or max_reverse not > 0, dead_zone or time_constant < 0, a dead zone not
/// below the thruster's maximum thrust.
VehicleDescription read_vehicle_file(const std::string& path);

/// Same, from YAML text; `file` is used in messages only.
VehicleDescription parse_vehicle(const std::string& yaml_text, const std::string& file);

/// The flat, ordered list of runtime parameters. This order and these names define the generated
/// Params struct; the runtime uses the same function to fill Params from another file.
std::vector<Parameter> parameter_table(const VehicleDescription& vehicle);

/// Why `value` cannot be the runtime parameter `name` (a parameter_table() name), by the bounds
/// read_vehicle_file applies to its field: not finite; m, J_xx, J_yy, J_zz, rho, g, volume not
/// > 0; added mass, added inertia and damping not >= 0. Empty when it can (every other
/// parameter may be any finite number). The Python module checks a Params with it.
std::string parameter_value_problem(const std::string& name, double value);

}  // namespace remora
