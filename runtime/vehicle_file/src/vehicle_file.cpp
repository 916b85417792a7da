// Reading and validation of vehicle description files (schema "remora-vehicle/1").
#include "remora/vehicle_file/vehicle_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

namespace remora {

VehicleFileError::VehicleFileError(const std::string& file, int line, const std::string& field,
                                   const std::string& message)
    : InputFileError(file, line, field, message) {}

namespace {

using yaml::describe;
using yaml::Field;
using yaml::line_of;
using yaml::trim;

constexpr const char* kSchema = "remora-vehicle/1";
constexpr double kPi = 3.14159265358979323846;
constexpr double kMinDirectionNorm = 1e-12;

class Reader : public yaml::YamlReader<VehicleFileError> {
 public:
  using YamlReader::YamlReader;

  std::string unit(const Field& map, const std::string& expected) const {
    const Field field = child(map, "unit");
    std::string unit = trim(string(field));
    if (unit != expected) fail(field, "unit must be '" + expected + "', got '" + unit + "'");
    return unit;
  }

  enum class Bound { positive, non_negative };

  // `fixed: true | false` (optional, default false).
  bool fixed(const Field& map) const {
    const auto found = optional_child(map, "fixed");
    if (!found) return false;
    const std::string text = found->node.IsScalar() ? found->node.Scalar() : std::string("?");
    if (text == "true") return true;
    if (text == "false") return false;
    fail(*found, "must be true or false, got '" + text + "'");
  }

  // {value: <number>, unit: <expected_unit>, source: <string, optional>, fixed: <bool, optional>}
  Quantity quantity(const Field& field, const std::string& expected_unit, Bound bound) const {
    expect_map(field, {"value", "unit", "source", "fixed"});
    const Field value_field = child(field, "value");
    Quantity q;
    q.value = number(value_field);
    if (bound == Bound::positive && !(q.value > 0.0))
      fail(value_field, "must be > 0, got " + value_field.node.Scalar());
    if (bound == Bound::non_negative && !(q.value >= 0.0))
      fail(value_field, "must be >= 0, got " + value_field.node.Scalar());
    q.unit = unit(field, expected_unit);
    q.source = optional_string(field, "source");
    q.fixed = fixed(field);
    if (q.fixed) check_foldable(value_field, q.value);
    return q;
  }

  // A fixed value is folded into the generated code as an exact constant, and the generator's
  // algebra combines such constants (products, quotients, common factors) before they become
  // doubles: 0 or a magnitude in [kMinFixedMagnitude, kMaxFixedMagnitude] keeps every
  // combination a normal, finite double.
  void check_foldable(const Field& value_field, double value) const {
    const double magnitude = std::abs(value);
    if (value == 0.0 || (magnitude >= kMinFixedMagnitude && magnitude <= kMaxFixedMagnitude))
      return;
    std::ostringstream why;
    why << "a fixed value must be 0 or of magnitude within [" << kMinFixedMagnitude << ", "
        << kMaxFixedMagnitude << "] (it is folded into the generated code), got " << value;
    fail(value_field, why.str());
  }

  Quantity quantity(const Field& map, const std::string& key, const std::string& expected_unit,
                    Bound bound) const {
    return quantity(child(map, key), expected_unit, bound);
  }

  // {value: [x, y, z], unit: <expected_unit>, source: <string, optional>, fixed: <optional>}
  Vector3Quantity vector_quantity(const Field& field, const std::string& expected_unit) const {
    expect_map(field, {"value", "unit", "source", "fixed"});
    Vector3Quantity q;
    const Field value_field = child(field, "value");
    q.value = numbers<3>(value_field);
    q.unit = unit(field, expected_unit);
    q.source = optional_string(field, "source");
    q.fixed = fixed(field);
    if (q.fixed)
      for (const double v : q.value) check_foldable(value_field, v);
    return q;
  }
};

// Why a vehicle name would break the generated code, which opens `namespace remora::<name>` and
// includes <array>, <cmath>, <string_view> and <Eigen/Core>; empty when it would not. Refused:
// the namespaces the code names (std, Eigen, remora, and Eigen's internal, numext), the macros
// of those headers and of the compiler in GNU mode, and the macro families reserved by C and
// POSIX (E<digit or capital>..., FP_..., M_..., EIGEN_..., REMORA_...). See docs/model.md.
std::string reserved_vehicle_name_problem(const std::string& name) {
  static const std::set<std::string> reserved = {
      // namespaces the generated code names
      "std", "Eigen", "remora", "internal", "numext",
      // macros of <cmath>, <cerrno>, <cassert>, <cstddef>, <cstdio>, <climits> and GNU mode
      "NAN", "INFINITY", "HUGE_VAL", "HUGE_VALF", "HUGE_VALL", "MATH_ERRNO", "MATH_ERREXCEPT",
      "math_errhandling", "errno", "assert", "NULL", "EOF", "BUFSIZ", "offsetof", "CHAR_BIT",
      "INT_MAX", "INT_MIN", "LONG_MAX", "LONG_MIN", "UINT_MAX", "SIZE_MAX", "PTRDIFF_MAX",
      "DBL_MAX", "DBL_MIN", "DBL_EPSILON", "FLT_MAX", "FLT_MIN", "FLT_EPSILON", "linux", "unix",
      "i386", "i686", "x86_64", "amd64", "_GNU_SOURCE", "NDEBUG", "stdin", "stdout", "stderr",
      "setjmp", "va_arg", "va_start", "va_end", "va_copy", "alloca", "bool", "true", "false"};
  const auto starts = [&](const char* prefix) { return name.rfind(prefix, 0) == 0; };
  const auto upper_or_digit = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
  };
  if (reserved.count(name) != 0)
    return "'" + name +
           "' is a namespace or macro the generated code's headers use; choose "
           "another vehicle name";
  if ((name.size() > 1 && name[0] == 'E' && upper_or_digit(name[1])) || starts("FP_") ||
      starts("M_") || starts("EIGEN_") || starts("REMORA_") || starts("SIG") || starts("PRI") ||
      starts("SCN") || starts("INT") || starts("UINT") || starts("LC_"))
    if (std::all_of(name.begin(), name.end(),
                    [&](char c) { return upper_or_digit(c) || c == '_'; }) ||
        starts("M_") || starts("EIGEN_") || starts("REMORA_") || starts("FP_"))
      return "'" + name +
             "' is (or may be) a macro of the C, POSIX or Eigen headers the "
             "generated code includes; choose another vehicle name";
  return {};
}

// ---------------------------------------------------------------------------------------------
// Sections

using Bound = Reader::Bound;

// sin and cos of an angle in degrees; exact at multiples of 90 degrees.
std::pair<double, double> sin_cos_deg(double degrees) {
  const double reduced = std::fmod(degrees, 360.0);  // exact, in (-360, 360)
  if (std::fmod(reduced, 90.0) == 0.0) {
    static const double sines[4] = {0.0, 1.0, 0.0, -1.0};
    const int quadrant = (static_cast<int>(reduced / 90.0) + 4) % 4;
    return {sines[quadrant], sines[(quadrant + 1) % 4]};
  }
  const double radians = reduced * kPi / 180.0;
  return {std::sin(radians), std::cos(radians)};
}

// {value: [x, y, z], source} or {azimuth_deg, dip_deg, source}; normalised to unit length.
Vector3Quantity read_direction(const Reader& r, const Field& field) {
  r.expect_map(field, {"value", "unit", "azimuth_deg", "dip_deg", "source"});
  const auto value = r.optional_child(field, "value");
  const bool has_angles =
      r.optional_child(field, "azimuth_deg") || r.optional_child(field, "dip_deg");
  if (value && has_angles)
    r.fail(field, "give either 'value: [x, y, z]' or 'azimuth_deg' and 'dip_deg', not both");
  if (!value && !has_angles)
    r.fail(field, "missing: give 'value: [x, y, z]' or 'azimuth_deg' and 'dip_deg'");
  if (!trim(r.optional_string(field, "unit")).empty())
    r.fail(r.child(field, "unit"), "a direction has no unit; leave 'unit' out");

  Vector3Quantity direction;
  if (value) {
    direction.value = r.numbers<3>(*value);
  } else {
    // Azimuth from body +x toward +y, dip below the body xy-plane (toward +z, down).
    const auto [sin_a, cos_a] = sin_cos_deg(r.number(r.child(field, "azimuth_deg")));
    const auto [sin_d, cos_d] = sin_cos_deg(r.number(r.child(field, "dip_deg")));
    direction.value = {cos_d * cos_a, cos_d * sin_a, sin_d};
  }
  auto& v = direction.value;
  const double norm = std::hypot(v[0], v[1], v[2]);
  if (!(norm >= kMinDirectionNorm)) r.fail(field, "must not be the zero vector");
  for (double& component : v) component /= norm;
  direction.source = r.optional_string(field, "source");
  return direction;
}

// The optional actuator fields of a thruster; each {value, unit, source}.
std::optional<ThrusterLimitQuantities> read_thruster_limits(const Reader& r, const Field& field) {
  ThrusterLimitQuantities limits;
  bool any = false;
  const auto read = [&](const char* key, const char* unit, Bound bound,
                        std::optional<Quantity>& into) {
    if (auto x = r.optional_child(field, key)) {
      into = r.quantity(*x, unit, bound);
      any = true;
    }
  };
  read("max_forward", "N", Bound::positive, limits.max_forward);
  read("max_reverse", "N", Bound::positive, limits.max_reverse);
  read("dead_zone", "N", Bound::non_negative, limits.dead_zone);
  read("time_constant", "s", Bound::non_negative, limits.time_constant);
  // A dead zone as wide as the thrust range leaves a thruster that can never push that way.
  const auto below = [&](const char* key, const std::optional<Quantity>& max) {
    if (!limits.dead_zone || !max || limits.dead_zone->value < max->value) return;
    const Field dead_zone = r.child(r.child(field, "dead_zone"), "value");
    r.fail(dead_zone, "must be below " + std::string(key) + " (" +
                          r.child(r.child(field, key), "value").node.Scalar() + " N), got " +
                          dead_zone.node.Scalar());
  };
  below("max_forward", limits.max_forward);
  below("max_reverse", limits.max_reverse);
  if (!any) return std::nullopt;
  return limits;
}

Thruster read_thruster(const Reader& r, const Field& field) {
  r.expect_map(field, {"name", "position", "direction", "max_forward", "max_reverse", "dead_zone",
                       "time_constant"});
  Thruster thruster;
  const Field name = r.child(field, "name");
  thruster.name = r.identifier(name);
  thruster.line = name.line;
  // The parameter names append "_b_x" etc.; a trailing '_' would make a reserved "__".
  if (thruster.name.back() == '_') r.fail(name, "must not end with '_'");
  thruster.position = r.vector_quantity(r.child(field, "position"), "m");
  thruster.direction = read_direction(r, r.child(field, "direction"));
  thruster.limits = read_thruster_limits(r, field);
  return thruster;
}

std::vector<Thruster> read_thrusters(const Reader& r, const Field& field) {
  const std::vector<Field> items = r.sequence(field);
  if (items.empty()) r.fail(field, "must list at least one thruster");
  std::vector<Thruster> thrusters;
  for (const Field& item : items) {
    thrusters.push_back(read_thruster(r, item));
    const std::string& name = thrusters.back().name;
    for (std::size_t i = 0; i + 1 < thrusters.size(); ++i) {
      if (thrusters[i].name == name)
        r.fail(r.child(item, "name"), "duplicate thruster name '" + name + "' (also thrusters[" +
                                          std::to_string(i) + "])");
    }
  }
  return thrusters;
}

// Reads {x, y, z} or {xx, yy, zz} style per-axis maps.
std::array<Quantity, 3> read_triple(const Reader& r, const Field& field,
                                    const std::array<const char*, 3>& keys, const std::string& unit,
                                    Bound bound) {
  r.expect_map(field, {keys[0], keys[1], keys[2]});
  return {r.quantity(field, keys[0], unit, bound), r.quantity(field, keys[1], unit, bound),
          r.quantity(field, keys[2], unit, bound)};
}

// {surge, sway, heave, roll, pitch, yaw}: translational then rotational units.
AxisQuantities read_axes(const Reader& r, const Field& field, const std::string& force_unit,
                         const std::string& moment_unit) {
  static const char* const axes[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
  r.expect_map(field, {axes[0], axes[1], axes[2], axes[3], axes[4], axes[5]});
  AxisQuantities result;
  for (std::size_t i = 0; i < 6; ++i)
    result[i] = r.quantity(field, axes[i], i < 3 ? force_unit : moment_unit, Bound::non_negative);
  return result;
}

VehicleDescription read_document(const Reader& r, const Field& root) {
  // The schema first: a file of another schema is reported as such, not by its unknown keys.
  r.require_map(root);
  const Field schema = r.child(root, "schema");
  if (r.string(schema) != kSchema)
    r.fail(schema, std::string("must be '") + kSchema + "', got " + describe(schema.node));
  r.expect_map(root, {"schema", "name", "description", "rigid_body", "added_mass", "added_inertia",
                      "hydrostatics", "damping", "thrusters"});

  VehicleDescription v;
  const Field name = r.child(root, "name");
  v.name = r.identifier(name);
  v.name_line = name.line;
  if (const std::string problem = reserved_vehicle_name_problem(v.name); !problem.empty())
    r.fail(name, problem);
  v.description = r.optional_string(root, "description");

  const Field rigid_body = r.child(root, "rigid_body");
  r.expect_map(rigid_body, {"mass", "inertia"});
  v.mass = r.quantity(rigid_body, "mass", "kg", Bound::positive);
  v.inertia =
      read_triple(r, r.child(rigid_body, "inertia"), {"xx", "yy", "zz"}, "kg m^2", Bound::positive);

  v.added_mass =
      read_triple(r, r.child(root, "added_mass"), {"x", "y", "z"}, "kg", Bound::non_negative);
  v.added_inertia = read_triple(r, r.child(root, "added_inertia"), {"xx", "yy", "zz"}, "kg m^2",
                                Bound::non_negative);

  const Field hydrostatics = r.child(root, "hydrostatics");
  r.expect_map(hydrostatics, {"rho", "g", "volume", "center_of_buoyancy"});
  v.rho = r.quantity(hydrostatics, "rho", "kg/m^3", Bound::positive);
  v.g = r.quantity(hydrostatics, "g", "m/s^2", Bound::positive);
  v.volume = r.quantity(hydrostatics, "volume", "m^3", Bound::positive);
  v.center_of_buoyancy = r.vector_quantity(r.child(hydrostatics, "center_of_buoyancy"), "m");

  const Field damping = r.child(root, "damping");
  r.expect_map(damping, {"linear", "quadratic"});
  v.linear_damping = read_axes(r, r.child(damping, "linear"), "N s/m", "N m s");
  v.quadratic_damping = read_axes(r, r.child(damping, "quadratic"), "N s^2/m^2", "N m s^2");

  const Field thrusters = r.child(root, "thrusters");
  v.thrusters_line = thrusters.line;
  for (const auto& entry : root.node)  // the line of `thrusters:` itself, not of its first item
    if (entry.first.Scalar() == "thrusters")
      v.thrusters_line = line_of(entry.first, thrusters.line);
  v.thrusters = read_thrusters(r, thrusters);
  return v;
}

}  // namespace

VehicleDescription parse_vehicle(const std::string& yaml_text, const std::string& file) {
  const Reader reader(file);
  const yaml::Documents documents = reader.documents(yaml_text);
  if (documents.count == 0) reader.fail(1, "", "the file is empty");
  if (documents.count > 1)
    reader.fail(documents.second_line, "",
                "expected one YAML document, got " + yaml::documents_found(documents));

  VehicleDescription vehicle =
      read_document(reader, Field{documents.first, "", line_of(documents.first, 1)});
  vehicle.file = file;
  parameter_table(vehicle);  // checks that the parameter names are unique
  return vehicle;
}

VehicleDescription read_vehicle_file(const std::string& path) {
  return parse_vehicle(read_input_file<VehicleFileError>(path), path);
}

// ---------------------------------------------------------------------------------------------
// Parameter table

namespace {

// The damping parameters' names, axis by axis (surge, sway, heave, roll, pitch, yaw).
constexpr const char* kLinearDampingNames[6] = {"X_u", "Y_v", "Z_w", "K_p", "M_q", "N_r"};
constexpr const char* kQuadraticDampingNames[6] = {"X_uu", "Y_vv", "Z_ww", "K_pp", "M_qq", "N_rr"};

}  // namespace

std::string parameter_value_problem(const std::string& name, double value) {
  if (!std::isfinite(value)) return "is not finite";
  // The bounds read_vehicle_file applies to the fields these parameters come from.
  static const std::set<std::string> positive = {"m", "J_xx", "J_yy", "J_zz", "rho", "g", "volume"};
  static const std::set<std::string> non_negative = [] {
    std::set<std::string> names = {"m_ax", "m_ay", "m_az", "J_xx_a", "J_yy_a", "J_zz_a"};
    names.insert(std::begin(kLinearDampingNames), std::end(kLinearDampingNames));
    names.insert(std::begin(kQuadraticDampingNames), std::end(kQuadraticDampingNames));
    return names;
  }();
  std::ostringstream why;
  if (positive.count(name) != 0 && !(value > 0.0)) why << "must be > 0, got " << value;
  if (non_negative.count(name) != 0 && !(value >= 0.0)) why << "must be >= 0, got " << value;
  return why.str();
}

std::vector<Parameter> parameter_table(const VehicleDescription& vehicle) {
  std::vector<Parameter> table;
  const auto add = [&](std::string name, const Quantity& q, std::string meaning) {
    table.push_back({std::move(name), q.value, q.unit, q.source, std::move(meaning), q.fixed});
  };
  const auto add_vector = [&](const std::string& prefix, const Vector3Quantity& q,
                              const std::string& meaning) {
    static const char* const axes[3] = {"x", "y", "z"};
    for (std::size_t i = 0; i < 3; ++i)
      table.push_back({prefix + "_" + axes[i], q.value[i], q.unit, q.source,
                       meaning + ", body " + axes[i], q.fixed});
  };
  static const char* const axis_names[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

  add("m", vehicle.mass, "rigid-body mass");
  add("J_xx", vehicle.inertia[0], "rigid-body inertia about body x");
  add("J_yy", vehicle.inertia[1], "rigid-body inertia about body y");
  add("J_zz", vehicle.inertia[2], "rigid-body inertia about body z");
  add("m_ax", vehicle.added_mass[0], "added mass, surge");
  add("m_ay", vehicle.added_mass[1], "added mass, sway");
  add("m_az", vehicle.added_mass[2], "added mass, heave");
  add("J_xx_a", vehicle.added_inertia[0], "added inertia, roll");
  add("J_yy_a", vehicle.added_inertia[1], "added inertia, pitch");
  add("J_zz_a", vehicle.added_inertia[2], "added inertia, yaw");
  add("rho", vehicle.rho, "water density");
  add("g", vehicle.g, "gravitational acceleration");
  add("volume", vehicle.volume, "displaced volume");
  add_vector("r_B", vehicle.center_of_buoyancy, "centre of buoyancy relative to the CM");
  for (std::size_t i = 0; i < 6; ++i)
    add(kLinearDampingNames[i], vehicle.linear_damping[i],
        std::string("linear damping, ") + axis_names[i]);
  for (std::size_t i = 0; i < 6; ++i)
    add(kQuadraticDampingNames[i], vehicle.quadratic_damping[i],
        std::string("quadratic damping, ") + axis_names[i]);

  const std::size_t fixed_count = table.size();
  for (const Thruster& t : vehicle.thrusters) {
    add_vector(t.name + "_b", t.position, "thruster " + t.name + " position");
    add_vector(t.name + "_d", t.direction, "thruster " + t.name + " direction");
  }

  // Every name must be usable as a struct member, once.
  std::set<std::string> names;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const std::size_t thruster = i < fixed_count ? 0 : (i - fixed_count) / 6;
    const std::string field =
        i < fixed_count ? "" : "thrusters[" + std::to_string(thruster) + "].name";
    const int line = i < fixed_count ? 1 : vehicle.thrusters[thruster].line;
    const std::string problem = identifier_problem(table[i].name);
    if (!problem.empty())
      throw VehicleFileError(vehicle.file, line, field, "parameter name " + problem);
    if (!names.insert(table[i].name).second)
      throw VehicleFileError(vehicle.file, line, field,
                             "duplicate parameter name '" + table[i].name + "'");
  }
  return table;
}

}  // namespace remora
