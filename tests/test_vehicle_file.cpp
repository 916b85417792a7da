// Tests of the vehicle file reader: the real micro-AUV file, then one test per kind of error.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "remora/vehicle_file/vehicle_file.h"

#ifndef REMORA_SOURCE_DIR
#error "REMORA_SOURCE_DIR: the source folder, defined by tests/CMakeLists.txt"
#endif

namespace {

using remora::parameter_table;
using remora::parse_vehicle;
using remora::read_vehicle_file;
using remora::VehicleDescription;
using remora::VehicleFileError;

constexpr double kPi = 3.14159265358979323846;
const std::string kFile = "test.yaml";

// A minimal valid vehicle; the error tests mutate one line of it. Every line is distinct.
const std::string kMinimal = R"(schema: remora-vehicle/1
name: test_auv
description: minimal valid vehicle
rigid_body:
  mass: {value: 2.5, unit: kg, source: "scale"}
  inertia:
    xx: {value: 0.11, unit: kg m^2}
    yy: {value: 0.12, unit: kg m^2}
    zz: {value: 0.13, unit: kg m^2}
added_mass:
  x: {value: 1.1, unit: kg}
  y: {value: 1.2, unit: kg}
  z: {value: 1.3, unit: kg}
added_inertia:
  xx: {value: 0.021, unit: kg m^2}
  yy: {value: 0.022, unit: kg m^2}
  zz: {value: 0.023, unit: kg m^2}
hydrostatics:
  rho: {value: 1025, unit: kg/m^3}
  g: {value: 9.81, unit: m/s^2}
  volume: {value: 0.0025, unit: m^3}
  center_of_buoyancy: {value: [0, 0, -0.01], unit: m}
damping:
  linear:
    surge: {value: 0.31, unit: N s/m}
    sway: {value: 0.32, unit: N s/m}
    heave: {value: 0.33, unit: N s/m}
    roll: {value: 0.34, unit: N m s}
    pitch: {value: 0.35, unit: N m s}
    yaw: {value: 0.36, unit: N m s}
  quadratic:
    surge: {value: 4.1, unit: N s^2/m^2}
    sway: {value: 4.2, unit: N s^2/m^2}
    heave: {value: 4.3, unit: N s^2/m^2}
    roll: {value: 4.4, unit: N m s^2}
    pitch: {value: 4.5, unit: N m s^2}
    yaw: {value: 4.6, unit: N m s^2}
thrusters:
  - name: t1
    position: {value: [0.1, 0.2, 0.3], unit: m, source: "drawing"}
    direction: {value: [1, 0, 0], source: "along x"}
  - name: t2
    position: {value: [-0.1, 0, 0], unit: m}
    direction: {azimuth_deg: 90, dip_deg: 0}
)";

// The text with the only occurrence of `from` replaced by `to`.
std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
    ADD_FAILURE() << "'" << from << "' must occur exactly once in the test document";
    return text;
  }
  return text.substr(0, at) + to + text.substr(at + from.size());
}

// The 1-based line of the first occurrence of `needle`.
int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << needle << "' is not in the test document";
    return -1;
  }
  return 1 + static_cast<int>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

// The text without the line that contains `needle`.
std::string without_line(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << needle << "' is not in the test document";
    return text;
  }
  const auto begin = text.rfind('\n', at) + 1;  // npos + 1 == 0 on the first line
  const auto end = text.find('\n', at);
  return text.substr(0, begin) + text.substr(end + 1);
}

// Whether parsing `text` throws a VehicleFileError at `line` naming `field`, whose message has
// the "FILE:LINE: field 'F': " prefix and contains `reason`.
testing::AssertionResult fails_with(const std::string& text, int line, const std::string& field,
                                    const std::string& reason) {
  try {
    parse_vehicle(text, kFile);
  } catch (const VehicleFileError& e) {
    const std::string what = e.what();
    const std::string prefix = kFile + ":" + std::to_string(line) + ": " +
                               (field.empty() ? "" : "field '" + field + "': ");
    if (e.file() == kFile && e.line() == line && e.field() == field && what.rfind(prefix, 0) == 0 &&
        what.find(reason, prefix.size()) != std::string::npos)
      return testing::AssertionSuccess();
    return testing::AssertionFailure() << "got \"" << what << "\", expected prefix \"" << prefix
                                       << "\" and reason \"" << reason << "\"";
  }
  return testing::AssertionFailure() << "no VehicleFileError thrown";
}

// ---------------------------------------------------------------------------------------------
// Valid files

TEST(VehicleFile, ReadsMicroAuv) {
  const std::string path = REMORA_SOURCE_DIR "/generator/vehicles/micro_auv.yaml";
  const VehicleDescription v = read_vehicle_file(path);
  EXPECT_EQ(v.file, path);
  EXPECT_EQ(v.name, "micro_auv");
  EXPECT_EQ(v.mass.value, 2.5);
  EXPECT_EQ(v.mass.unit, "kg");
  EXPECT_EQ(v.mass.source, "Table 1: m_1");
  EXPECT_EQ(v.added_mass[2].value, 2.875);
  EXPECT_EQ(v.quadratic_damping[5].unit, "N m s^2");
  ASSERT_EQ(v.thrusters.size(), 6u);
  EXPECT_EQ(v.thrusters[0].name, "s1");
  EXPECT_EQ(v.thrusters[0].position.value, (std::array<double, 3>{0.06, 0.126, 0}));

  const double a = -40.0 * kPi / 180.0;
  const auto& s1 = v.thrusters[0].direction.value;
  EXPECT_NEAR(s1[0], std::cos(a), 1e-15);
  EXPECT_NEAR(s1[1], std::sin(a), 1e-15);
  EXPECT_NEAR(s1[2], 0.0, 1e-15);
  EXPECT_EQ(v.thrusters[0].direction.unit, "");
  EXPECT_EQ(v.thrusters[3].name, "d1");
  EXPECT_EQ(v.thrusters[3].direction.value, (std::array<double, 3>{0, 0, 1}));
  EXPECT_EQ(v.thrusters[3].direction.source, "eq. (18): vertical, body +z");

  const auto table = parameter_table(v);
  ASSERT_EQ(table.size(), 28u + 6u * 6u);
  const std::vector<std::string> fixed = {
      "m",   "J_xx", "J_yy",   "J_zz",  "m_ax",  "m_ay",  "m_az", "J_xx_a", "J_yy_a", "J_zz_a",
      "rho", "g",    "volume", "r_B_x", "r_B_y", "r_B_z", "X_u",  "Y_v",    "Z_w",    "K_p",
      "M_q", "N_r",  "X_uu",   "Y_vv",  "Z_ww",  "K_pp",  "M_qq", "N_rr"};
  for (std::size_t i = 0; i < fixed.size(); ++i) EXPECT_EQ(table[i].name, fixed[i]) << i;
  const std::vector<std::string> s1_names = {"s1_b_x", "s1_b_y", "s1_b_z",
                                             "s1_d_x", "s1_d_y", "s1_d_z"};
  for (std::size_t i = 0; i < s1_names.size(); ++i) EXPECT_EQ(table[28 + i].name, s1_names[i]);
  EXPECT_EQ(table.back().name, "d3_d_z");
  EXPECT_EQ(table[6].value, 2.875);
  EXPECT_EQ(table[6].meaning, "added mass, heave");
  EXPECT_EQ(table[6].source, "Table 1: m_az = 1.15 × m_1");
}

TEST(VehicleFile, ReadsMinimalDocument) {
  const VehicleDescription v = parse_vehicle(kMinimal, kFile);
  EXPECT_EQ(v.file, kFile);
  EXPECT_EQ(v.description, "minimal valid vehicle");
  EXPECT_EQ(v.inertia[1].value, 0.12);
  EXPECT_EQ(v.added_inertia[2].unit, "kg m^2");
  EXPECT_EQ(v.rho.value, 1025);
  EXPECT_EQ(v.center_of_buoyancy.value, (std::array<double, 3>{0, 0, -0.01}));
  EXPECT_EQ(v.linear_damping[3].value, 0.34);
  EXPECT_EQ(v.linear_damping[3].unit, "N m s");
  EXPECT_EQ(v.quadratic_damping[0].unit, "N s^2/m^2");
  EXPECT_EQ(v.inertia[0].source, "");  // optional, defaults to empty
  // Azimuth 90 degrees, dip 0: exactly body +y.
  EXPECT_EQ(v.thrusters[1].direction.value, (std::array<double, 3>{0, 1, 0}));
}

TEST(VehicleFile, DescriptionIsOptional) {
  EXPECT_EQ(parse_vehicle(without_line(kMinimal, "description:"), kFile).description, "");
}

TEST(VehicleFile, ParameterTableCarriesThrusterEntries) {
  const auto table = parameter_table(parse_vehicle(kMinimal, kFile));
  ASSERT_EQ(table.size(), 28u + 2u * 6u);
  const auto& t1_b_y = table[29];
  EXPECT_EQ(t1_b_y.name, "t1_b_y");
  EXPECT_EQ(t1_b_y.value, 0.2);
  EXPECT_EQ(t1_b_y.unit, "m");
  EXPECT_EQ(t1_b_y.source, "drawing");
  EXPECT_EQ(t1_b_y.meaning, "thruster t1 position, body y");
  const auto& t1_d_x = table[31];
  EXPECT_EQ(t1_d_x.name, "t1_d_x");
  EXPECT_EQ(t1_d_x.value, 1.0);
  EXPECT_EQ(t1_d_x.unit, "");
  EXPECT_EQ(t1_d_x.source, "along x");
  EXPECT_EQ(t1_d_x.meaning, "thruster t1 direction, body x");
  EXPECT_EQ(table[15].name, "r_B_z");
  EXPECT_EQ(table[15].value, -0.01);
}

TEST(VehicleFile, ParameterTableRejectsDuplicateNames) {
  VehicleDescription v = parse_vehicle(kMinimal, kFile);
  v.thrusters[1].name = "t1";  // built in code, bypassing the reader's check
  try {
    parameter_table(v);
    FAIL() << "no VehicleFileError thrown";
  } catch (const VehicleFileError& e) {
    EXPECT_EQ(e.field(), "thrusters[1].name");
    EXPECT_NE(std::string(e.what()).find("duplicate parameter name 't1_b_x'"), std::string::npos)
        << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Directions

std::array<double, 3> direction_of(const std::string& direction_line) {
  const std::string text =
      replaced(kMinimal, "direction: {value: [1, 0, 0], source: \"along x\"}", direction_line);
  return parse_vehicle(text, kFile).thrusters[0].direction.value;
}

TEST(VehicleFile, DirectionValueIsNormalised) {
  EXPECT_EQ(direction_of("direction: {value: [0, 0, 2]}"), (std::array<double, 3>{0, 0, 1}));
  const auto d = direction_of("direction: {value: [3, -4, 0]}");
  EXPECT_NEAR(d[0], 0.6, 1e-15);
  EXPECT_NEAR(d[1], -0.8, 1e-15);
  EXPECT_EQ(d[2], 0.0);
}

TEST(VehicleFile, DirectionFromAzimuthAndDip) {
  const double a = 30.0 * kPi / 180.0;
  const double dip = 45.0 * kPi / 180.0;
  const auto d = direction_of("direction: {azimuth_deg: 30, dip_deg: 45}");
  EXPECT_NEAR(d[0], std::cos(dip) * std::cos(a), 1e-15);
  EXPECT_NEAR(d[1], std::cos(dip) * std::sin(a), 1e-15);
  EXPECT_NEAR(d[2], std::sin(dip), 1e-15);  // positive dip points down (+z)
  EXPECT_EQ(direction_of("direction: {azimuth_deg: 0, dip_deg: 90}"),
            (std::array<double, 3>{0, 0, 1}));
  EXPECT_EQ(direction_of("direction: {azimuth_deg: -90, dip_deg: 0}"),
            (std::array<double, 3>{0, -1, 0}));
  EXPECT_EQ(direction_of("direction: {azimuth_deg: 180, dip_deg: 0, unit: \"\"}"),
            (std::array<double, 3>{-1, 0, 0}));
}

// ---------------------------------------------------------------------------------------------
// Errors, one kind per test

TEST(VehicleFileError, MessageFormat) {
  const std::string text = replaced(kMinimal, "{value: 2.5, unit: kg", "{value: -2.5, unit: kg");
  try {
    parse_vehicle(text, "micro_auv.yaml");
    FAIL() << "no VehicleFileError thrown";
  } catch (const VehicleFileError& e) {
    EXPECT_STREQ(e.what(),
                 "micro_auv.yaml:5: field 'rigid_body.mass.value': must be > 0, got -2.5");
    EXPECT_EQ(e.file(), "micro_auv.yaml");
    EXPECT_EQ(e.line(), 5);
    EXPECT_EQ(e.field(), "rigid_body.mass.value");
  }
}

TEST(VehicleFile, FixedMarksAStructuralValue) {
  const std::string text = replaced(kMinimal, "{value: 9.81,", "{value: 9.81, fixed: true,");
  const VehicleDescription v = parse_vehicle(text, kFile);
  EXPECT_TRUE(v.g.fixed);
  EXPECT_FALSE(v.rho.fixed);
  int fixed = 0;
  for (const remora::Parameter& p : parameter_table(v)) {
    if (p.fixed) {
      EXPECT_EQ(p.name, "g");
    }
    fixed += p.fixed ? 1 : 0;
  }
  EXPECT_EQ(fixed, 1);
  const std::string vector = replaced(kMinimal, "{value: [0, 0, -0.01], unit: m}",
                                      "{value: [0, 0, -0.01], unit: m, fixed: true}");
  EXPECT_TRUE(parse_vehicle(vector, kFile).center_of_buoyancy.fixed);
}

TEST(VehicleFileError, FixedMustBeTrueOrFalse) {
  const std::string text = replaced(kMinimal, "{value: 9.81,", "{value: 9.81, fixed: maybe,");
  EXPECT_TRUE(fails_with(text, line_of(text, "  g:"), "hydrostatics.g.fixed",
                         "must be true or false, got 'maybe'"));
}

TEST(VehicleFileError, MissingKeyInQuantity) {
  const std::string text = replaced(kMinimal, "{value: 2.5, unit: kg, source: \"scale\"}",
                                    "{value: 2.5, source: \"scale\"}");
  EXPECT_TRUE(fails_with(text, line_of(text, "  mass:"), "rigid_body.mass.unit", "missing"));
}

TEST(VehicleFileError, MissingQuantity) {
  // Reported at the line of the enclosing map, which starts at its first key.
  const std::string text = without_line(kMinimal, "  volume:");
  EXPECT_TRUE(fails_with(text, line_of(text, "  rho:"), "hydrostatics.volume", "missing"));
}

TEST(VehicleFileError, MissingSection) {
  std::string text = kMinimal;
  for (const char* axis : {"surge", "sway", "heave", "roll", "pitch", "yaw"})
    text = without_line(text, std::string("    ") + axis + ": {value: 4.");
  text = without_line(text, "  quadratic:");
  EXPECT_TRUE(fails_with(text, line_of(text, "  linear:"), "damping.quadratic", "missing"));
}

TEST(VehicleFileError, StringForNumber) {
  const std::string text = replaced(kMinimal, "{value: 9.81,", "{value: heavy,");
  EXPECT_TRUE(fails_with(text, line_of(text, "  g:"), "hydrostatics.g.value",
                         "expected a number, got 'heavy'"));
}

TEST(VehicleFileError, QuotedNumberIsAString) {
  const std::string text = replaced(kMinimal, "{value: 9.81,", "{value: \"9.81\",");
  EXPECT_TRUE(fails_with(text, line_of(text, "  g:"), "hydrostatics.g.value", "expected a number"));
}

TEST(VehicleFileError, ScalarForMap) {
  const std::string text = replaced(kMinimal, "  g: {value: 9.81, unit: m/s^2}", "  g: 9.81");
  EXPECT_TRUE(fails_with(text, line_of(text, "  g:"), "hydrostatics.g", "expected a map"));
}

TEST(VehicleFileError, WrongVectorLength) {
  const std::string text = replaced(kMinimal, "[0, 0, -0.01]", "[0, -0.01]");
  EXPECT_TRUE(fails_with(text, line_of(text, "center_of_buoyancy:"),
                         "hydrostatics.center_of_buoyancy.value",
                         "expected a sequence of 3 numbers [x, y, z], got 2 elements"));
}

TEST(VehicleFileError, NegativeMass) {
  const std::string text = replaced(kMinimal, "{value: 2.5, unit: kg", "{value: -2.5, unit: kg");
  EXPECT_TRUE(
      fails_with(text, line_of(text, "  mass:"), "rigid_body.mass.value", "must be > 0, got -2.5"));
}

TEST(VehicleFileError, ZeroInertia) {
  const std::string text = replaced(kMinimal, "{value: 0.12,", "{value: 0,");
  EXPECT_TRUE(fails_with(text, line_of(text, "    yy: {value: 0,"), "rigid_body.inertia.yy.value",
                         "must be > 0, got 0"));
}

TEST(VehicleFileError, NegativeAddedMass) {
  const std::string text = replaced(kMinimal, "{value: 1.2,", "{value: -1.2,");
  EXPECT_TRUE(fails_with(text, line_of(text, "  y: {value:"), "added_mass.y.value",
                         "must be >= 0, got -1.2"));
}

TEST(VehicleFileError, NegativeVolume) {
  const std::string text = replaced(kMinimal, "{value: 0.0025,", "{value: -0.0025,");
  EXPECT_TRUE(fails_with(text, line_of(text, "  volume:"), "hydrostatics.volume.value",
                         "must be > 0, got -0.0025"));
}

TEST(VehicleFileError, ZeroRho) {
  const std::string text = replaced(kMinimal, "{value: 1025,", "{value: 0,");
  EXPECT_TRUE(
      fails_with(text, line_of(text, "  rho:"), "hydrostatics.rho.value", "must be > 0, got 0"));
}

TEST(VehicleFileError, NegativeDamping) {
  const std::string text = replaced(kMinimal, "{value: 4.6,", "{value: -4.6,");
  EXPECT_TRUE(fails_with(text, line_of(text, "    yaw: {value: -4.6"),
                         "damping.quadratic.yaw.value", "must be >= 0, got -4.6"));
}

TEST(VehicleFileError, NonFiniteValue) {
  const std::string text = replaced(kMinimal, "{value: 0.33,", "{value: .inf,");
  EXPECT_TRUE(fails_with(text, line_of(text, "    heave: {value: .inf"),
                         "damping.linear.heave.value", "must be finite"));
}

TEST(VehicleFileError, ZeroDirection) {
  const std::string text =
      replaced(kMinimal, "{value: [1, 0, 0], source", "{value: [0, 0, 0], source");
  EXPECT_TRUE(fails_with(text, line_of(text, "direction: {value: [0, 0, 0]"),
                         "thrusters[0].direction", "zero vector"));
}

TEST(VehicleFileError, NonFiniteDirection) {
  for (const std::string bad : {".nan", ".inf", "-.inf"}) {
    const std::string text =
        replaced(kMinimal, "{value: [1, 0, 0], source", "{value: [1, " + bad + ", 0], source");
    EXPECT_TRUE(fails_with(text, line_of(text, "direction: {value: [1, " + bad),
                           "thrusters[0].direction.value[1]", "must be finite"))
        << bad;
  }
}

TEST(VehicleFileError, BothDirectionForms) {
  const std::string text = replaced(kMinimal, "{azimuth_deg: 90, dip_deg: 0}",
                                    "{value: [0, 1, 0], azimuth_deg: 90, dip_deg: 0}");
  EXPECT_TRUE(
      fails_with(text, line_of(text, "azimuth_deg: 90"), "thrusters[1].direction", "not both"));
}

TEST(VehicleFileError, NoDirectionForm) {
  const std::string text = replaced(kMinimal, "{azimuth_deg: 90, dip_deg: 0}", "{source: \"?\"}");
  EXPECT_TRUE(
      fails_with(text, line_of(text, "direction: {source"), "thrusters[1].direction", "missing"));
}

TEST(VehicleFileError, DirectionWithUnit) {
  const std::string text =
      replaced(kMinimal, "{value: [1, 0, 0], source", "{value: [1, 0, 0], unit: m, source");
  EXPECT_TRUE(fails_with(text, line_of(text, "unit: m, source: \"along"),
                         "thrusters[0].direction.unit", "no unit"));
}

TEST(VehicleFileError, DuplicateThrusterName) {
  const std::string text = replaced(kMinimal, "  - name: t2", "  - name: t1");
  EXPECT_TRUE(fails_with(text, line_of(kMinimal, "  - name: t2"), "thrusters[1].name",
                         "duplicate thruster name 't1'"));
}

TEST(VehicleFileError, ThrusterNameNotAnIdentifier) {
  const std::string text = replaced(kMinimal, "  - name: t2", "  - name: 2nd-stern");
  EXPECT_TRUE(fails_with(text, line_of(text, "  - name: 2nd"), "thrusters[1].name",
                         "must be a C identifier"));
}

TEST(VehicleFileError, ThrusterNameEndsWithUnderscore) {
  const std::string text = replaced(kMinimal, "  - name: t2", "  - name: t2_");
  EXPECT_TRUE(fails_with(text, line_of(text, "  - name: t2_"), "thrusters[1].name",
                         "must not end with '_'"));
}

TEST(VehicleFileError, VehicleNameIsKeyword) {
  const std::string text = replaced(kMinimal, "name: test_auv", "name: class");
  EXPECT_TRUE(fails_with(text, 2, "name", "'class' is a C++ keyword"));
}

TEST(VehicleFileError, VehicleNameIsReserved) {
  const std::string text = replaced(kMinimal, "name: test_auv", "name: test__auv");
  EXPECT_TRUE(fails_with(text, 2, "name", "reserved"));
}

TEST(VehicleFileError, UnknownTopLevelKey) {
  const std::string text = kMinimal + "colour: yellow\n";
  EXPECT_TRUE(fails_with(text, line_of(text, "colour:"), "colour", "unknown key"));
}

TEST(VehicleFileError, UnknownKeyInQuantity) {
  const std::string text =
      replaced(kMinimal, "{value: 0.0025, unit: m^3}", "{value: 0.0025, unit: m^3, sauce: dry}");
  EXPECT_TRUE(fails_with(text, line_of(text, "  volume:"), "hydrostatics.volume.sauce",
                         "unknown key; expected one of: value, unit, source"));
}

TEST(VehicleFileError, UnknownKeyInThruster) {
  const std::string direction = "    direction: {azimuth_deg: 90, dip_deg: 0}\n";
  const std::string text = replaced(kMinimal, direction, direction + "    max_thrust: 10\n");
  EXPECT_TRUE(
      fails_with(text, line_of(text, "max_thrust"), "thrusters[1].max_thrust", "unknown key"));
}

TEST(VehicleFileError, DuplicateKey) {
  const std::string text =
      replaced(kMinimal, "  g: {value: 9.81, unit: m/s^2}\n",
               "  g: {value: 9.81, unit: m/s^2}\n  g: {value: 1, unit: m/s^2}\n");
  EXPECT_TRUE(
      fails_with(text, line_of(text, "  g: {value: 1,"), "hydrostatics.g", "duplicate key"));
}

TEST(VehicleFileError, WrongUnit) {
  const std::string text = replaced(kMinimal, "{value: 2.5, unit: kg,", "{value: 2500, unit: g,");
  EXPECT_TRUE(fails_with(text, line_of(text, "  mass:"), "rigid_body.mass.unit",
                         "unit must be 'kg', got 'g'"));
}

TEST(VehicleFileError, WrongMomentUnit) {
  const std::string text =
      replaced(kMinimal, "roll: {value: 0.34, unit: N m s}", "roll: {value: 0.34, unit: N s/m}");
  EXPECT_TRUE(fails_with(text, line_of(text, "roll: {value: 0.34"), "damping.linear.roll.unit",
                         "unit must be 'N m s'"));
}

TEST(VehicleFileError, WrongSchema) {
  const std::string text =
      replaced(kMinimal, "schema: remora-vehicle/1", "schema: remora-vehicle/2");
  EXPECT_TRUE(fails_with(text, 1, "schema", "must be 'remora-vehicle/1', got 'remora-vehicle/2'"));
}

TEST(VehicleFileError, WrongSchemaIsReportedBeforeUnknownKeys) {
  const std::string text =
      replaced(kMinimal, "schema: remora-vehicle/1", "schema: remora-vehicle/2\nmotors: 4");
  EXPECT_TRUE(fails_with(text, 1, "schema", "must be 'remora-vehicle/1'"));
}

TEST(VehicleFileError, DocumentNotAMap) {
  EXPECT_TRUE(fails_with("# a list\n- 1\n- 2\n", 2, "", "expected a map, got a sequence"));
}

TEST(VehicleFileError, YamlSyntaxError) {
  const std::string text =
      replaced(kMinimal, "{value: 1025, unit: kg/m^3}", "{value: 1025, unit: kg/m^3}}");
  EXPECT_TRUE(fails_with(text, line_of(text, "  rho:"), "", "YAML syntax error"));
}

TEST(VehicleFileError, EmptyThrusterList) {
  const std::string text = kMinimal.substr(0, kMinimal.find("thrusters:")) + "thrusters: []\n";
  EXPECT_TRUE(fails_with(text, line_of(text, "thrusters:"), "thrusters", "at least one thruster"));
}

TEST(VehicleFileError, EmptyDocument) {
  EXPECT_TRUE(fails_with("# nothing here\n", 1, "", "empty"));
}

TEST(VehicleFileError, UnreadableFile) {
  const std::string path = REMORA_SOURCE_DIR "/tests/vehicles/no_such_vehicle.yaml";
  try {
    read_vehicle_file(path);
    FAIL() << "no VehicleFileError thrown";
  } catch (const VehicleFileError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.field(), "");
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path + ": cannot open the file", 0), 0u) << what;
  }
}

// ---------------------------------------------------------------------------------------------
// Thruster limits: optional per-thruster fields, not model parameters.

// kMinimal with these lines added to thruster t2 (after its direction).
std::string with_t2_limits(const std::string& lines) {
  const std::string direction = "    direction: {azimuth_deg: 90, dip_deg: 0}\n";
  return replaced(kMinimal, direction, direction + lines);
}

TEST(VehicleFile, ThrusterLimitsAreOptionalAndRead) {
  const VehicleDescription plain = parse_vehicle(kMinimal, kFile);
  EXPECT_FALSE(plain.thrusters[0].limits.has_value());
  EXPECT_FALSE(plain.thrusters[1].limits.has_value());
  // The seed vehicle keeps ideal thrusters, as in the paper.
  const std::string seed = REMORA_SOURCE_DIR "/generator/vehicles/micro_auv.yaml";
  for (const auto& t : read_vehicle_file(seed).thrusters)
    EXPECT_FALSE(t.limits.has_value()) << t.name;

  const VehicleDescription v = parse_vehicle(
      with_t2_limits("    max_forward: {value: 5.1, unit: N, source: \"datasheet\"}\n"
                     "    max_reverse: {value: 4.2, unit: N}\n"
                     "    dead_zone: {value: 0.05, unit: N}\n"
                     "    time_constant: {value: 0.08, unit: s, source: \"step test\"}\n"),
      kFile);
  EXPECT_FALSE(v.thrusters[0].limits.has_value());
  ASSERT_TRUE(v.thrusters[1].limits.has_value());
  const auto& l = v.thrusters[1].limits.value();
  ASSERT_TRUE(l.max_forward && l.max_reverse && l.dead_zone && l.time_constant);
  EXPECT_EQ(l.max_forward.value().value, 5.1);
  EXPECT_EQ(l.max_forward.value().unit, "N");
  EXPECT_EQ(l.max_forward.value().source, "datasheet");
  EXPECT_EQ(l.max_reverse.value().value, 4.2);
  EXPECT_EQ(l.dead_zone.value().value, 0.05);
  EXPECT_EQ(l.time_constant.value().value, 0.08);
  EXPECT_EQ(l.time_constant.value().unit, "s");
  EXPECT_EQ(l.time_constant.value().source, "step test");

  // Any subset; the others stay absent (ideal in that respect). Zero dead zone and lag are valid.
  const VehicleDescription some = parse_vehicle(
      with_t2_limits("    max_reverse: {value: 3, unit: N}\n    dead_zone: {value: 0, unit: N}\n"
                     "    time_constant: {value: 0, unit: s}\n"),
      kFile);
  ASSERT_TRUE(some.thrusters[1].limits.has_value());
  EXPECT_FALSE(some.thrusters[1].limits.value().max_forward.has_value());
  EXPECT_EQ(some.thrusters[1].limits.value().max_reverse.value().value, 3.0);
}

TEST(VehicleFile, ThrusterLimitsAreNotModelParameters) {
  // The generated model does not change: the parameter table is the same with and without them.
  const auto plain = parameter_table(parse_vehicle(kMinimal, kFile));
  const auto limited =
      parameter_table(parse_vehicle(with_t2_limits("    max_forward: {value: 5, unit: N}\n"
                                                   "    max_reverse: {value: 4, unit: N}\n"
                                                   "    dead_zone: {value: 0.1, unit: N}\n"
                                                   "    time_constant: {value: 0.05, unit: s}\n"),
                                    kFile));
  ASSERT_EQ(plain.size(), limited.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(plain[i].name, limited[i].name);
    EXPECT_EQ(plain[i].value, limited[i].value);
    EXPECT_EQ(plain[i].unit, limited[i].unit);
  }
}

TEST(VehicleFileError, ThrusterLimitOutOfRange) {
  std::string text = with_t2_limits("    max_forward: {value: 0, unit: N}\n");
  EXPECT_TRUE(fails_with(text, line_of(text, "max_forward"), "thrusters[1].max_forward.value",
                         "must be > 0"));
  text = with_t2_limits("    max_reverse: {value: -4, unit: N}\n");
  EXPECT_TRUE(fails_with(text, line_of(text, "max_reverse"), "thrusters[1].max_reverse.value",
                         "must be > 0"));
  text = with_t2_limits("    dead_zone: {value: -0.1, unit: N}\n");
  EXPECT_TRUE(
      fails_with(text, line_of(text, "dead_zone"), "thrusters[1].dead_zone.value", "must be >= 0"));
  text = with_t2_limits("    time_constant: {value: -0.05, unit: s}\n");
  EXPECT_TRUE(fails_with(text, line_of(text, "time_constant"), "thrusters[1].time_constant.value",
                         "must be >= 0"));
  text = with_t2_limits("    time_constant: {value: .inf, unit: s}\n");
  EXPECT_TRUE(fails_with(text, line_of(text, "time_constant"), "thrusters[1].time_constant.value",
                         "must be finite"));
}

TEST(VehicleFileError, ThrusterDeadZoneNotBelowTheMaximum) {
  std::string text = with_t2_limits(
      "    max_forward: {value: 5, unit: N}\n    max_reverse: {value: 0.5, unit: N}\n"
      "    dead_zone: {value: 0.5, unit: N}\n");
  EXPECT_TRUE(fails_with(text, line_of(text, "dead_zone"), "thrusters[1].dead_zone.value",
                         "must be below max_reverse (0.5 N), got 0.5"));
  text =
      with_t2_limits("    dead_zone: {value: 6, unit: N}\n    max_forward: {value: 5, unit: N}\n");
  EXPECT_TRUE(fails_with(text, line_of(text, "dead_zone"), "thrusters[1].dead_zone.value",
                         "must be below max_forward (5 N)"));
}

TEST(VehicleFileError, ThrusterLimitWrongUnit) {
  std::string text = with_t2_limits("    max_forward: {value: 5, unit: kgf}\n");
  EXPECT_TRUE(fails_with(text, line_of(text, "max_forward"), "thrusters[1].max_forward.unit",
                         "unit must be 'N', got 'kgf'"));
  text = with_t2_limits("    time_constant: {value: 50, unit: ms}\n");
  EXPECT_TRUE(fails_with(text, line_of(text, "time_constant"), "thrusters[1].time_constant.unit",
                         "unit must be 's', got 'ms'"));
  text = with_t2_limits("    dead_zone: {value: 0.1}\n");
  EXPECT_TRUE(
      fails_with(text, line_of(text, "dead_zone"), "thrusters[1].dead_zone.unit", "missing"));
}

TEST(VehicleFileError, ThrusterLimitNotAQuantityOrUnknown) {
  std::string text = with_t2_limits("    max_forward: 5\n");
  EXPECT_TRUE(
      fails_with(text, line_of(text, "max_forward"), "thrusters[1].max_forward", "expected a map"));
  text = with_t2_limits("    max_forward: {value: 5, unit: N, peak: 7}\n");
  EXPECT_TRUE(fails_with(text, line_of(text, "max_forward"), "thrusters[1].max_forward.peak",
                         "unknown key; expected one of: value, unit, source"));
  text = with_t2_limits("    max_backward: {value: 5, unit: N}\n");
  EXPECT_TRUE(fails_with(text, line_of(text, "max_backward"), "thrusters[1].max_backward",
                         "unknown key; expected one of: name, position, direction, max_forward, "
                         "max_reverse, dead_zone, time_constant"));
}

}  // namespace
