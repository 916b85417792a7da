// Every physical value is a runtime parameter of the generated model (Params), so one generated
// model serves a perturbed plant and a nominal controller (equations.md §6). This test checks that
//   - changing a Params field changes M, H, qddot, S exactly as the oracle with the same change
//     says (kOracleTolerance), and changes them at all (> kMinChange relative);
//   - fields that cannot influence an output leave it bitwise unchanged;
//   - Params defaults equal the vehicle file's values, field by field by name.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "test_support.h"
#include "remora/vehicle_file/vehicle_file.h"

namespace remora::test {
namespace {

constexpr int kSamples = 100;
// A parameter change of O(1) relative must move the outputs by far more than roundoff: 1e-3
// relative proves the field is wired in (doubling m moves M by ~30 %, H by O(1)).
constexpr double kMinChange = 1e-3;

template <typename Vehicle>
class RuntimeParams : public ::testing::Test {};
TYPED_TEST_SUITE(RuntimeParams, BothVehicles, VehicleName);

TYPED_TEST(RuntimeParams, DoublingMassChangesMHQddotAsTheOracleSays) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename V::Params nominal{};
  typename V::Params heavy = nominal;
  SetParam(&heavy, "m", 2.0 * GetParam(nominal, "m"));
  const oracle::Vehicle heavy_oracle = V::Oracle(heavy);
  ASSERT_EQ(heavy_oracle.m, 2.0 * nominal.m);
  RandomStateGenerator rng;
  double min_change_M = 1e300, min_change_H = 1e300, min_change_qddot = 1e300;
  for (int k = 0; k < kSamples; ++k) {
    const auto s = rng.template State<V::kNumThrusters>();
    SCOPED_TRACE(::testing::Message() << V::kName << " sample " << k);
    Matrix6 M, M0;
    Vector6 H, H0, qddot, qddot0;
    Model::dynamics(heavy, s.q, s.qdot, s.v_c_w, &M, &H, nullptr);
    Model::forward_dynamics(heavy, s.q, s.qdot, s.v_c_w, s.tau, &qddot);
    Model::dynamics(nominal, s.q, s.qdot, s.v_c_w, &M0, &H0, nullptr);
    Model::forward_dynamics(nominal, s.q, s.qdot, s.v_c_w, s.tau, &qddot0);

    const oracle::Generalized expected =
        oracle::generalized_dynamics(heavy_oracle, s.q, s.qdot, s.v_c_w);
    EXPECT_TRUE(CompareMatrices(M, expected.M, kOracleTolerance)) << "M";
    EXPECT_TRUE(CompareMatrices(H, expected.H, kOracleTolerance)) << "H";
    EXPECT_TRUE(CompareMatrices(
        qddot, oracle::forward_dynamics(heavy_oracle, s.q, s.qdot, s.v_c_w, Eigen::VectorXd(s.tau)),
        kOracleTolerance))
        << "qddot";

    const double change_M = (M - M0).norm() / M0.norm();
    const double change_H = (H - H0).norm() / H0.norm();
    // m acts on the translational accelerations only: at the CM origin M is block diagonal,
    // and m cancels from the rotational equations (Munk moment nu1 x (m + M_A) nu1 =
    // nu1 x M_A nu1). The angular accelerations, of O(1e3) rad/s^2 at these rates, would hide
    // the change in the norm of the whole vector, so the blocks are checked separately.
    const double change_qddot =
        (qddot - qddot0).template head<3>().norm() / qddot0.template head<3>().norm();
    EXPECT_GT(change_M, kMinChange);
    EXPECT_GT(change_H, kMinChange);
    EXPECT_GT(change_qddot, kMinChange) << "translational qddot";
    EXPECT_TRUE(
        CompareMatrices(qddot.template tail<3>(), qddot0.template tail<3>(), kOracleTolerance))
        << "m changed the rotational accelerations";
    min_change_M = std::min(min_change_M, change_M);
    min_change_H = std::min(min_change_H, change_H);
    min_change_qddot = std::min(min_change_qddot, change_qddot);
  }
  std::cout << "[ measured ] " << V::kName << ": smallest relative change from doubling m: M "
            << min_change_M << ", H " << min_change_H << ", translational qddot "
            << min_change_qddot << std::endl;
}

/// Moves thruster `index` (by name) and turns it to a new unit direction.
template <typename ParamsT>
void MoveThruster(ParamsT* p, std::string_view thruster, const Vector3& position,
                  const Vector3& direction) {
  const std::string t(thruster);
  const char* const axes[3] = {"_x", "_y", "_z"};
  for (int a = 0; a < 3; ++a) {
    SetParam(p, t + "_b" + axes[a], position(a));
    SetParam(p, t + "_d" + axes[a], direction(a));
  }
}

TYPED_TEST(RuntimeParams, ThrusterGeometryChangesSAsTheOracleSays) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename V::Params nominal{};
  // Thruster 0 moved and re-aimed; thruster 2 only moved. Others untouched.
  constexpr int kAimed = 0, kMoved = 2;
  typename V::Params changed = nominal;
  const oracle::Vehicle nominal_oracle = V::Oracle(nominal);
  MoveThruster(&changed, V::kThrusterNames[kAimed],
               nominal_oracle.thrusters[kAimed].position + Vector3(-0.02, 0.03, 0.015),
               Vector3(0.6, -0.48, 0.64));  // unit: 0.36 + 0.2304 + 0.4096 = 1
  MoveThruster(&changed, V::kThrusterNames[kMoved],
               nominal_oracle.thrusters[kMoved].position + Vector3(-0.07, 0.0, 0.02),
               nominal_oracle.thrusters[kMoved].direction);
  const oracle::Vehicle changed_oracle = V::Oracle(changed);

  RandomStateGenerator rng;
  for (int k = 0; k < kSamples; ++k) {
    const auto s = rng.template State<V::kNumThrusters>();
    SCOPED_TRACE(::testing::Message() << V::kName << " sample " << k);
    typename V::InputMatrix S, S0;
    Model::input_matrix(changed, s.q, &S);
    Model::input_matrix(nominal, s.q, &S0);
    const Eigen::MatrixXd S_expected =
        oracle::jacobian(s.q).transpose() * oracle::allocation_matrix(changed_oracle);
    EXPECT_TRUE(CompareMatrices(S, S_expected, kOracleTolerance));
    for (int j = 0; j < V::kNumThrusters; ++j) {
      const double change = (S.col(j) - S0.col(j)).norm() / S0.col(j).norm();
      if (j == kAimed || j == kMoved) {
        EXPECT_GT(change, kMinChange) << "column " << j << " did not change";
      } else {
        EXPECT_TRUE(CompareMatrices(S.col(j), S0.col(j), 0.0, 0.0))
            << "column " << j << " of an untouched thruster changed";
      }
    }
    // Thruster geometry does not enter M or H.
    Matrix6 M, M0;
    Vector6 H, H0;
    Model::dynamics(changed, s.q, s.qdot, s.v_c_w, &M, &H, nullptr);
    Model::dynamics(nominal, s.q, s.qdot, s.v_c_w, &M0, &H0, nullptr);
    EXPECT_TRUE(CompareMatrices(M, M0, 0.0, 0.0));
    EXPECT_TRUE(CompareMatrices(H, H0, 0.0, 0.0));
  }
}

// The expected name -> value map, built from the VehicleDescription's fields by hand (not through
// remora::parameter_table, which the generator itself uses to emit the defaults).
std::map<std::string, double> ExpectedParams(const VehicleDescription& d) {
  std::map<std::string, double> out;
  out["m"] = d.mass.value;
  const char* const inertia[3] = {"J_xx", "J_yy", "J_zz"};
  const char* const added_mass[3] = {"m_ax", "m_ay", "m_az"};
  const char* const added_inertia[3] = {"J_xx_a", "J_yy_a", "J_zz_a"};
  const char* const axes[3] = {"_x", "_y", "_z"};
  for (int i = 0; i < 3; ++i) {
    out[inertia[i]] = d.inertia[static_cast<std::size_t>(i)].value;
    out[added_mass[i]] = d.added_mass[static_cast<std::size_t>(i)].value;
    out[added_inertia[i]] = d.added_inertia[static_cast<std::size_t>(i)].value;
    out[std::string("r_B") + axes[i]] = d.center_of_buoyancy.value[static_cast<std::size_t>(i)];
  }
  out["rho"] = d.rho.value;
  out["g"] = d.g.value;
  out["volume"] = d.volume.value;
  const char* const linear[6] = {"X_u", "Y_v", "Z_w", "K_p", "M_q", "N_r"};
  const char* const quadratic[6] = {"X_uu", "Y_vv", "Z_ww", "K_pp", "M_qq", "N_rr"};
  for (std::size_t i = 0; i < 6; ++i) {
    out[linear[i]] = d.linear_damping[i].value;
    out[quadratic[i]] = d.quadratic_damping[i].value;
  }
  for (const Thruster& t : d.thrusters) {
    for (std::size_t i = 0; i < 3; ++i) {
      out[t.name + "_b" + axes[i]] = t.position.value[i];
      out[t.name + "_d" + axes[i]] = t.direction.value[i];
    }
  }
  return out;
}

template <typename V>
void CheckDefaultsEqualFile(const std::string& path) {
  const VehicleDescription d = read_vehicle_file(path);
  const std::map<std::string, double> expected = ExpectedParams(d);
  ASSERT_EQ(d.thrusters.size(), static_cast<std::size_t>(V::kNumThrusters));
  for (std::size_t i = 0; i < d.thrusters.size(); ++i) {
    EXPECT_EQ(d.thrusters[i].name, V::kThrusterNames[i]) << "tau order";
  }
  const typename V::Params p{};
  std::map<std::string, int> seen;
  int fields = 0;
  p.for_each([&](std::string_view name, const double& value) {
    ++fields;
    ++seen[std::string(name)];
    const auto it = expected.find(std::string(name));
    if (it == expected.end()) {
      ADD_FAILURE() << "Params field '" << name << "' has no counterpart in " << path;
      return;
    }
    // Defaults are printed with 17 significant digits: they round-trip exactly.
    EXPECT_EQ(value, it->second) << "field '" << name << "'";
  });
  EXPECT_EQ(fields, static_cast<int>(expected.size())) << "field count";
  for (const auto& [name, value] : expected) {
    EXPECT_EQ(seen[name], 1) << "file value '" << name << "' = " << value
                             << " appears this many times in Params";
  }
  std::cout << "[ measured ] " << V::kName << ": " << fields << " Params defaults equal " << path
            << std::endl;
}

TEST(RuntimeParamsDefaults, SeedParamsEqualVehicleFile) {
  CheckDefaultsEqualFile<MicroAuv>(REMORA_SOURCE_DIR "/generator/vehicles/micro_auv.yaml");
}

TEST(RuntimeParamsDefaults, TiltedAuvParamsEqualVehicleFile) {
  CheckDefaultsEqualFile<TiltedAuv>(REMORA_SOURCE_DIR "/tests/vehicles/tilted_auv.yaml");
}

}  // namespace
}  // namespace remora::test
