// Shared helpers for the tests of the generated dynamics model (tests/test_generated_*.cpp,
// test_lagrange_from_energies.cpp, test_physics_identities.cpp, test_hand_cases.cpp,
// test_runtime_params.cpp, test_no_allocation.cpp).
//
// - CompareMatrices: after Drake's CompareMatrices, reports the worst entry and fails on NaN.
// - Named tolerances, each with its reason (Drake's kEpsilon style).
// - RandomStateGenerator: seeded (std::mt19937_64) states inside the model's domain.
// - ToOracleVehicle: a generated Params -> oracle::Vehicle, by field name through for_each and the
//   vehicle's kThrusterNames, so that one converter serves every generated vehicle.
// - Vehicle traits (MicroAuv, TiltedAuv, BlueRov2Heavy) for typed tests over the generated
//   vehicles.
//
// This header may include generated headers; tests/oracle/ never does.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "bluerov2_heavy/model.hpp"
#include "micro_auv/model.hpp"
#include "micro_auv_expanded/model.hpp"
#include "oracle/newton_euler.h"
#include "tilted_auv/model.hpp"

namespace remora::test {

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// ---------------------------------------------------------------------------------------------
// Tolerances (each with its reason).

/// Generated (Lagrange, CSE'd symbolic code) vs the Newton–Euler oracle: two different
/// algorithms in double, ~1e-15 observed; 1e-9 relative is the brief's comfortable bound.
constexpr double kOracleTolerance = 1e-9;
/// Absolute floor added to every relative bound [units of the compared quantity]: keeps an
/// all-but-zero expected value (e.g. S entries of a vertical thruster at q = 0) from demanding
/// an error below the roundoff of the neighbouring O(1) terms.
constexpr double kAbsoluteFloor = 1e-12;
/// Two generated routes to the same quantity (mass_matrix vs dynamics' M): same expressions,
/// possibly a different CSE grouping, so a few ulps of the O(1) entries at most.
constexpr double kSameCodeTolerance = 1e-15;
/// Hand-computed closed forms (a handful of products and one division): a few ulps, with margin.
constexpr double kClosedFormTolerance = 1e-12;
/// Rank test of S: a singular value below this fraction of the largest counts as rank loss.
constexpr double kRankThreshold = 1e-3;

/// Random-state domain (brief): |theta| < 1.2 keeps W(theta) well away from its singularity
/// at ±pi/2 (1/cos(1.2) ≈ 2.8); the other angles anywhere in ±pi.
constexpr double kMaxAbsTheta = 1.2;
constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxAbsPosition = 5.0;     // [m]: H does not depend on it, V does linearly
constexpr double kMaxAbsLinearRate = 1.5;   // [m/s]
constexpr double kMaxAbsAngularRate = 2.0;  // [rad/s]
constexpr double kMaxAbsThrust = 10.0;      // [N]
constexpr double kMaxAbsCurrent = 1.0;      // [m/s], per world axis

/// Fixed seed: every run draws the same states, so a failure is reproducible by its index.
constexpr std::uint64_t kSeed = 20190611;

// ---------------------------------------------------------------------------------------------
// Matrix comparison.

/// Outcome of a comparison, kept so that tests can print the worst error they measured.
struct ComparisonStats {
  double max_abs_error = 0.0;  ///< max_ij |a_ij - e_ij|
  double norm_expected = 0.0;  ///< ||e||_F
  /// max_ij |a_ij - e_ij| / (||e||_F + abs_floor): the quantity bounded by rel_tolerance.
  double normalized_error = 0.0;
};

/// Passes when max_ij |a_ij - e_ij| <= rel_tolerance * ||expected||_F + abs_floor, i.e. relative
/// to the matrix norm plus a small absolute floor. On failure reports the worst entry: (row, col),
/// both values, its absolute and entry-relative error, and the bound. Fails on any non-finite
/// entry. `stats`, when not null, receives the measured errors (also on success).
template <typename DerivedA, typename DerivedB>
::testing::AssertionResult CompareMatrices(const Eigen::MatrixBase<DerivedA>& actual,
                                           const Eigen::MatrixBase<DerivedB>& expected,
                                           double rel_tolerance, double abs_floor = kAbsoluteFloor,
                                           ComparisonStats* stats = nullptr) {
  if (actual.rows() != expected.rows() || actual.cols() != expected.cols()) {
    return ::testing::AssertionFailure()
           << "size mismatch: " << actual.rows() << "x" << actual.cols() << " vs "
           << expected.rows() << "x" << expected.cols();
  }
  for (Eigen::Index i = 0; i < expected.rows(); ++i) {
    for (Eigen::Index j = 0; j < expected.cols(); ++j) {
      if (!std::isfinite(static_cast<double>(actual(i, j))) ||
          !std::isfinite(static_cast<double>(expected(i, j)))) {
        return ::testing::AssertionFailure()
               << "non-finite entry (" << i << "," << j << "): actual " << actual(i, j)
               << ", expected " << expected(i, j);
      }
    }
  }
  double worst = 0.0;
  Eigen::Index wi = 0, wj = 0;
  for (Eigen::Index i = 0; i < expected.rows(); ++i) {
    for (Eigen::Index j = 0; j < expected.cols(); ++j) {
      const double err = std::abs(static_cast<double>(actual(i, j) - expected(i, j)));
      if (err > worst) {
        worst = err;
        wi = i;
        wj = j;
      }
    }
  }
  const double norm = expected.template cast<double>().norm();
  const double bound = rel_tolerance * norm + abs_floor;
  if (stats != nullptr) {
    stats->max_abs_error = worst;
    stats->norm_expected = norm;
    stats->normalized_error = worst / (norm + abs_floor);
  }
  if (worst <= bound) return ::testing::AssertionSuccess();
  const double a = actual(wi, wj), e = expected(wi, wj);
  std::ostringstream os;
  os << std::setprecision(17) << "worst entry (" << wi << "," << wj << "): actual " << a
     << ", expected " << e << ", |error| " << std::setprecision(3) << worst
     << ", entry-relative error "
     << (e != 0.0 ? worst / std::abs(e) : std::numeric_limits<double>::infinity())
     << ", error / (||expected|| + floor) " << worst / (norm + abs_floor) << "; bound "
     << rel_tolerance << " * ||expected|| (" << norm << ") + " << abs_floor << " = " << bound;
  return ::testing::AssertionFailure() << os.str();
}

/// Scalar version of the same bound: |actual - expected| <= rel_tolerance * scale + abs_floor.
inline ::testing::AssertionResult CompareScalars(double actual, double expected, double scale,
                                                 double rel_tolerance,
                                                 double abs_floor = kAbsoluteFloor) {
  if (!std::isfinite(actual) || !std::isfinite(expected)) {
    return ::testing::AssertionFailure()
           << "non-finite: actual " << actual << ", expected " << expected;
  }
  const double err = std::abs(actual - expected);
  const double bound = rel_tolerance * scale + abs_floor;
  if (err <= bound) return ::testing::AssertionSuccess();
  std::ostringstream os;
  os << std::setprecision(17) << "actual " << actual << ", expected " << expected
     << std::setprecision(3) << ", |error| " << err << ", error/scale " << err / scale << "; bound "
     << rel_tolerance << " * " << scale << " + " << abs_floor << " = " << bound;
  return ::testing::AssertionFailure() << os.str();
}

/// Running maximum of a measured error, printed at the end of a test (and recorded as a
/// property in the XML output) so the report shows how far inside its bound a test passed.
class WorstError {
 public:
  explicit WorstError(std::string what) : what_(std::move(what)) {}
  void Update(double error, int sample) {
    if (error > worst_) {
      worst_ = error;
      sample_ = sample;
    }
  }
  double value() const { return worst_; }
  void Report(double bound) const {
    std::ostringstream os;
    os << std::setprecision(3) << worst_;
    // Property keys become XML attribute names: keep [A-Za-z0-9_] only.
    std::string key = what_;
    for (char& ch : key) {
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    }
    ::testing::Test::RecordProperty(key, os.str());
    std::cout << "[ measured ] " << what_ << ": worst " << std::setprecision(3) << worst_
              << " (sample " << sample_ << "), bound " << bound << '\n';
  }

 private:
  std::string what_;
  double worst_ = 0.0;
  int sample_ = -1;
};

// ---------------------------------------------------------------------------------------------
// Random states.

template <int NumThrusters>
struct RandomState {
  Vector6 q;                                   ///< [x y z phi theta psi], |theta| < kMaxAbsTheta
  Vector6 qdot;                                ///< [m/s, rad/s]
  Vector3 v_c_w;                               ///< world-frame current [m/s]
  Eigen::Matrix<double, NumThrusters, 1> tau;  ///< thrusts [N]
};

/// Seeded generator of states in the brief's domain: |theta| < 1.2, other angles in ±pi,
/// qdot in ±1.5 m/s and ±2 rad/s, tau in ±10 N, current in ±1 m/s per axis.
class RandomStateGenerator {
 public:
  explicit RandomStateGenerator(std::uint64_t seed = kSeed) : engine_(seed) {}

  double Uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(engine_);
  }

  Vector6 Configuration() {
    Vector6 q;
    for (int i = 0; i < 3; ++i) q(i) = Uniform(-kMaxAbsPosition, kMaxAbsPosition);
    q(3) = Uniform(-kPi, kPi);
    q(4) = Uniform(-kMaxAbsTheta, kMaxAbsTheta);
    q(5) = Uniform(-kPi, kPi);
    return q;
  }
  Vector6 Rate() {
    Vector6 qdot;
    for (int i = 0; i < 3; ++i) qdot(i) = Uniform(-kMaxAbsLinearRate, kMaxAbsLinearRate);
    for (int i = 3; i < 6; ++i) qdot(i) = Uniform(-kMaxAbsAngularRate, kMaxAbsAngularRate);
    return qdot;
  }
  Vector3 Current() {
    Vector3 v;
    for (int i = 0; i < 3; ++i) v(i) = Uniform(-kMaxAbsCurrent, kMaxAbsCurrent);
    return v;
  }
  template <int NumThrusters>
  Eigen::Matrix<double, NumThrusters, 1> Thrust() {
    Eigen::Matrix<double, NumThrusters, 1> tau;
    for (int i = 0; i < NumThrusters; ++i) tau(i) = Uniform(-kMaxAbsThrust, kMaxAbsThrust);
    return tau;
  }
  template <int NumThrusters>
  RandomState<NumThrusters> State() {
    RandomState<NumThrusters> s;
    s.q = Configuration();
    s.qdot = Rate();
    s.v_c_w = Current();
    s.tau = Thrust<NumThrusters>();
    return s;
  }

 private:
  std::mt19937_64 engine_;
};

// ---------------------------------------------------------------------------------------------
// Params <-> oracle::Vehicle, by field name.

/// Sets the field `name` of a generated Params; throws std::invalid_argument if there is none.
template <typename ParamsT>
void SetParam(ParamsT* params, std::string_view name, double value) {
  bool found = false;
  params->for_each([&](std::string_view field, auto& v) {
    if (field == name) {
      v = value;
      found = true;
    }
  });
  if (!found) throw std::invalid_argument("no Params field named '" + std::string(name) + "'");
}

/// Reads the field `name` of a generated Params; throws std::invalid_argument if there is none.
template <typename ParamsT>
double GetParam(const ParamsT& params, std::string_view name) {
  bool found = false;
  double out = 0.0;
  params.for_each([&](std::string_view field, const auto& v) {
    if (field == name) {
      out = v;
      found = true;
    }
  });
  if (!found) throw std::invalid_argument("no Params field named '" + std::string(name) + "'");
  return out;
}

/// The damping fields of equations.md §2 / eq. (19): linear X_u..N_r and quadratic X_uu..N_rr.
inline constexpr std::array<std::string_view, 12> kDampingFields = {
    "X_u", "Y_v", "Z_w", "K_p", "M_q", "N_r", "X_uu", "Y_vv", "Z_ww", "K_pp", "M_qq", "N_rr"};

/// All twelve damping fields set to zero (conservative model apart from the thrusters).
template <typename ParamsT>
ParamsT WithoutDamping(ParamsT params) {
  for (std::string_view name : kDampingFields) SetParam(&params, name, 0.0);
  return params;
}

/// Converts a generated Params into the oracle's Vehicle by field name: every field of Params
/// must be recognised and every oracle field must be set exactly once, else std::invalid_argument.
/// Thruster fields are `<thruster>_b_{x,y,z}` (position) and `<thruster>_d_{x,y,z}` (direction),
/// for the thruster names in tau order.
template <typename ParamsT, std::size_t N>
oracle::Vehicle ToOracleVehicle(const ParamsT& params,
                                const std::array<std::string_view, N>& thruster_names) {
  oracle::Vehicle v;
  v.thrusters.resize(N);
  struct Slot {
    std::string_view name;
    double* target;
  };
  std::array<Slot, 28> fixed = {{
      {"m", &v.m},
      {"J_xx", &v.inertia.x()},
      {"J_yy", &v.inertia.y()},
      {"J_zz", &v.inertia.z()},
      {"m_ax", &v.added_mass.x()},
      {"m_ay", &v.added_mass.y()},
      {"m_az", &v.added_mass.z()},
      {"J_xx_a", &v.added_inertia.x()},
      {"J_yy_a", &v.added_inertia.y()},
      {"J_zz_a", &v.added_inertia.z()},
      {"rho", &v.rho},
      {"g", &v.g},
      {"volume", &v.volume},
      {"r_B_x", &v.r_B.x()},
      {"r_B_y", &v.r_B.y()},
      {"r_B_z", &v.r_B.z()},
      {"X_u", &v.linear_damping(0)},
      {"Y_v", &v.linear_damping(1)},
      {"Z_w", &v.linear_damping(2)},
      {"K_p", &v.linear_damping(3)},
      {"M_q", &v.linear_damping(4)},
      {"N_r", &v.linear_damping(5)},
      {"X_uu", &v.quadratic_damping(0)},
      {"Y_vv", &v.quadratic_damping(1)},
      {"Z_ww", &v.quadratic_damping(2)},
      {"K_pp", &v.quadratic_damping(3)},
      {"M_qq", &v.quadratic_damping(4)},
      {"N_rr", &v.quadratic_damping(5)},
  }};
  std::array<int, 28> fixed_count{};
  std::array<int, N> thruster_count{};

  params.for_each([&](std::string_view name, const auto& value) {
    for (std::size_t k = 0; k < fixed.size(); ++k) {
      if (fixed[k].name == name) {
        *fixed[k].target = value;
        ++fixed_count[k];
        return;
      }
    }
    for (std::size_t i = 0; i < N; ++i) {
      const std::string_view t = thruster_names[i];
      // "<t>_b_x": exactly the thruster name, then "_b_" or "_d_", then one axis letter.
      if (name.size() != t.size() + 4 || name.substr(0, t.size()) != t) continue;
      const std::string_view kind = name.substr(t.size(), 3);
      const char axis = name.back();
      const int a = axis == 'x' ? 0 : axis == 'y' ? 1 : axis == 'z' ? 2 : -1;
      if (a < 0) continue;
      if (kind == "_b_") {
        v.thrusters[i].position(a) = value;
      } else if (kind == "_d_") {
        v.thrusters[i].direction(a) = value;
      } else {
        continue;
      }
      ++thruster_count[i];
      return;
    }
    throw std::invalid_argument("ToOracleVehicle: unrecognised Params field '" + std::string(name) +
                                "'");
  });
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    if (fixed_count[k] != 1) {
      throw std::invalid_argument("ToOracleVehicle: field '" + std::string(fixed[k].name) +
                                  "' set " + std::to_string(fixed_count[k]) + " times");
    }
  }
  for (std::size_t i = 0; i < N; ++i) {
    if (thruster_count[i] != 6) {
      throw std::invalid_argument("ToOracleVehicle: thruster '" + std::string(thruster_names[i]) +
                                  "' has " + std::to_string(thruster_count[i]) + " of 6 fields");
    }
  }
  return v;
}

// ---------------------------------------------------------------------------------------------
// The generated vehicles, as types for typed tests.

/// A generated vehicle's Model, with the names the typed tests read (its thrusters, its name) and
/// its oracle::Vehicle.
template <class GeneratedModel>
struct GeneratedVehicle {
  using Model = GeneratedModel;
  using Params = typename Model::Params;
  static constexpr int kNumThrusters = Model::num_thrusters;
  using ThrustVector = typename Model::ThrustVector;
  using InputMatrix = typename Model::InputMatrix;
  static constexpr const auto& kThrusterNames = Model::thruster_names;
  static constexpr const char* kName = Model::name.data();  // a literal: NUL-terminated
  static oracle::Vehicle Oracle(const Params& p) { return ToOracleVehicle(p, kThrusterNames); }
};

using MicroAuv = GeneratedVehicle<remora::micro_auv::Model>;
using TiltedAuv = GeneratedVehicle<remora::tilted_auv::Model>;
/// The seed vehicle emitted in Lagrange's expanded form (remora-gen --form expanded; the build
/// renames it micro_auv_expanded): every test of the generated model runs on both forms.
using MicroAuvExpanded = GeneratedVehicle<remora::micro_auv_expanded::Model>;
/// The BlueROV2 Heavy of generator/vehicles/bluerov2_heavy.yaml: a real vehicle, about
/// five times heavier than the seed, eight thrusters (S is 6x8, over-actuated).
using BlueRov2Heavy = GeneratedVehicle<remora::bluerov2_heavy::Model>;

using BothVehicles = ::testing::Types<MicroAuv, TiltedAuv>;
/// Every generated vehicle: the tests of the generated model run for each (the seed in both
/// forms; the BlueROV2 Heavy through the same oracle and identity tests as the seed and the test
/// vehicle).
using AllVehicles = ::testing::Types<MicroAuv, MicroAuvExpanded, TiltedAuv, BlueRov2Heavy>;

/// Names the typed-test instances after the vehicle ("micro_auv", "tilted_auv", "bluerov2_heavy").
struct VehicleName {
  template <typename T>
  static std::string GetName(int) {
    return T::kName;
  }
};

}  // namespace remora::test
