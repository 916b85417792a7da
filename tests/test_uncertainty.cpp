// Parametric uncertainty (equations.md §6): reproducible draws, the sign and uniform factors,
// thruster directions untouched, zeros kept, disabled = nominal, validation.
#include "remora/control/uncertainty.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "micro_auv/model.hpp"
#include "tilted_auv/model.hpp"

namespace remora {
namespace {

using MicroParams = micro_auv::Model::Params;
using TiltedParams = tilted_auv::Model::Params;

std::vector<double> factors_of(const std::vector<ParameterDraw>& draw) {
  std::vector<double> out;
  out.reserve(draw.size());
  for (const ParameterDraw& d : draw) out.push_back(d.factor);
  return out;
}

std::string message_of(const UncertaintyParams& params) {
  try {
    (void)perturb_parameters(MicroParams{}, params);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

TEST(Uncertainty, SameSeedSameDrawDifferentSeedDifferent) {
  for (const auto kind :
       {UncertaintyParams::Mode::per_parameter, UncertaintyParams::Mode::uniform_range}) {
    UncertaintyParams u;
    u.mode = kind;
    u.seed = 2024;
    const auto a = perturb_parameters(MicroParams{}, u);
    const auto b = perturb_parameters(MicroParams{}, u);
    ASSERT_EQ(a.draw.size(), static_cast<std::size_t>(micro_auv::kNumParams));
    for (std::size_t i = 0; i < a.draw.size(); ++i) {
      EXPECT_EQ(a.draw[i].name, b.draw[i].name);
      EXPECT_EQ(a.draw[i].factor, b.draw[i].factor) << a.draw[i].name;
      EXPECT_EQ(a.draw[i].perturbed, b.draw[i].perturbed) << a.draw[i].name;
    }
    u.seed = 2025;
    const auto c = perturb_parameters(MicroParams{}, u);
    std::size_t differing = 0, perturbable = 0;
    for (std::size_t i = 0; i < a.draw.size(); ++i) {
      if (is_thruster_direction_component(a.draw[i].name)) continue;
      ++perturbable;
      differing += a.draw[i].factor != c.draw[i].factor;
    }
    EXPECT_EQ(perturbable, static_cast<std::size_t>(micro_auv::kNumParams - 18));
    // Sign draws match by chance with probability 1/2 each: 46 parameters, so at least 10
    // differ except with probability ~1e-6 (and the seeds are fixed, so this is deterministic).
    if (kind == UncertaintyParams::Mode::per_parameter) {
      EXPECT_GE(differing, 10u);
    } else {
      EXPECT_EQ(differing, perturbable);
    }
  }
}

// A parameter's factor depends only on the seed and its index: the two vehicles share their
// first 28 (fixed) parameters, so they get the same factors for them.
TEST(Uncertainty, FactorDependsOnlyOnSeedAndIndex) {
  UncertaintyParams u;
  u.seed = 99;
  const auto micro = perturb_parameters(MicroParams{}, u);
  const auto tilted = perturb_parameters(TiltedParams{}, u);
  for (std::size_t i = 0; i < 28; ++i) {
    ASSERT_EQ(micro.draw[i].name, tilted.draw[i].name);
    EXPECT_EQ(micro.draw[i].factor, tilted.draw[i].factor) << micro.draw[i].name;
  }
  EXPECT_EQ(factors_of(micro.draw).size(), static_cast<std::size_t>(micro_auv::kNumParams));
  EXPECT_EQ(factors_of(tilted.draw).size(), static_cast<std::size_t>(tilted_auv::kNumParams));
}

TEST(Uncertainty, SignDrawGivesExactlyOneMinusOrPlusRelative) {
  UncertaintyParams u;  // relative 0.15, sign
  int up = 0, down = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    u.seed = seed;
    const auto result = perturb_parameters(MicroParams{}, u);
    for (const ParameterDraw& d : result.draw) {
      if (is_thruster_direction_component(d.name)) continue;
      ASSERT_TRUE(d.factor == 1.0 + 0.15 || d.factor == 1.0 - 0.15)
          << d.name << " factor " << d.factor;
      EXPECT_DOUBLE_EQ(d.factor, d.factor > 1.0 ? 1.15 : 0.85);
      EXPECT_EQ(d.perturbed, d.nominal * d.factor) << d.name;
      (d.factor > 1.0 ? up : down) += 1;
    }
  }
  // Both signs occur, in about equal numbers (920 draws: std 15).
  EXPECT_GT(up, 380);
  EXPECT_GT(down, 380);
}

TEST(Uncertainty, UniformDrawStaysWithinRelativeBand) {
  UncertaintyParams u;
  u.mode = UncertaintyParams::Mode::uniform_range;
  double lowest = 2.0, highest = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    u.seed = seed;
    for (const ParameterDraw& d : perturb_parameters(MicroParams{}, u).draw) {
      if (is_thruster_direction_component(d.name)) continue;
      ASSERT_GE(d.factor, 0.85) << d.name;
      ASSERT_LE(d.factor, 1.15) << d.name;
      EXPECT_EQ(d.perturbed, d.nominal * d.factor) << d.name;
      lowest = std::min(lowest, d.factor);
      highest = std::max(highest, d.factor);
    }
  }
  // It is a spread, not the sign draw: 920 draws fill the band.
  EXPECT_LT(lowest, 0.86);
  EXPECT_GT(highest, 1.14);
  u.relative = 0.05;
  for (const ParameterDraw& d : perturb_parameters(MicroParams{}, u).draw) {
    EXPECT_GE(d.factor, 0.95) << d.name;
    EXPECT_LE(d.factor, 1.05) << d.name;
  }
}

TEST(Uncertainty, ThrusterAnglesArePerturbedAsAnglesAndVerticalThrustersKeepTheirDirection) {
  UncertaintyParams u;
  u.seed = 5;
  const MicroParams nominal;
  const auto result = perturb_parameters(nominal, u);
  // The horizontal thrusters s1, s2, s3 (Table 1's alpha_i): azimuth times its factor, |d| and
  // d_z kept; the factor is the one drawn in the <thruster>_d_x slot.
  ASSERT_EQ(result.angles.size(), 3u);
  const std::array<std::array<double, 2>, 3> nominal_d = {{{nominal.s1_d_x, nominal.s1_d_y},
                                                           {nominal.s2_d_x, nominal.s2_d_y},
                                                           {nominal.s3_d_x, nominal.s3_d_y}}};
  const std::array<std::array<double, 3>, 3> perturbed_d = {
      {{result.params.s1_d_x, result.params.s1_d_y, result.params.s1_d_z},
       {result.params.s2_d_x, result.params.s2_d_y, result.params.s2_d_z},
       {result.params.s3_d_x, result.params.s3_d_y, result.params.s3_d_z}}};
  const std::vector<double> factors = draw_factors(u, result.draw.size());
  for (std::size_t t = 0; t < 3; ++t) {
    const AngleDraw& a = result.angles[t];
    const std::array<const char*, 3> names = {"s1", "s2", "s3"};
    EXPECT_EQ(a.thruster, names[t]);
    EXPECT_NEAR(a.nominal, std::atan2(nominal_d[t][1], nominal_d[t][0]), 1e-15);
    EXPECT_TRUE(a.factor == 0.85 || a.factor == 1.15) << a.factor;
    EXPECT_DOUBLE_EQ(a.perturbed, a.nominal * a.factor);
    EXPECT_NEAR(std::atan2(perturbed_d[t][1], perturbed_d[t][0]), a.perturbed, 1e-12);
    EXPECT_NEAR(std::hypot(perturbed_d[t][0], perturbed_d[t][1]), 1.0, 1e-15) << "|d| kept";
    EXPECT_EQ(perturbed_d[t][2], 0.0) << "d_z kept";
    std::size_t slot = 0;
    while (result.draw[slot].name != a.thruster + "_d_x") ++slot;
    EXPECT_EQ(a.factor, factors[slot]) << "drawn in the _d_x slot";
    EXPECT_EQ(result.draw[slot].how, Perturbation::azimuth);
  }
  // The vertical thrusters have no azimuth: untouched.
  for (const ParameterDraw& d : result.draw) {
    if (!is_thruster_direction_component(d.name) || d.name[0] != 'd') continue;
    EXPECT_EQ(d.how, Perturbation::fixed) << d.name;
    EXPECT_EQ(d.perturbed, d.nominal) << d.name;
    EXPECT_EQ(d.factor, 1.0) << d.name;
  }
  EXPECT_EQ(result.params.d3_d_z, nominal.d3_d_z);
  // ... while the positions are perturbed.
  EXPECT_NE(result.params.s1_b_x, nominal.s1_b_x);
  EXPECT_NE(result.params.s3_b_x, nominal.s3_b_x);

  EXPECT_TRUE(is_thruster_direction_component("vert_aft_d_z"));
  EXPECT_FALSE(is_thruster_direction_component("vert_aft_b_z"));
  EXPECT_FALSE(is_thruster_direction_component("_d_x"));  // no thruster name
  EXPECT_FALSE(is_thruster_direction_component("Y_v"));
}

TEST(Uncertainty, UniformModeScalesEveryParameterAndAngleByOneSign) {
  for (const int sign : {1, -1}) {
    UncertaintyParams u;
    u.mode = UncertaintyParams::Mode::uniform;
    u.sign = sign;
    u.seed = 7;
    const auto result = perturb_parameters(MicroParams{}, u);
    EXPECT_EQ(result.sign, sign);
    for (const ParameterDraw& d : result.draw) {
      if (d.how == Perturbation::fixed) continue;
      EXPECT_DOUBLE_EQ(d.factor, 1.0 + 0.15 * sign) << d.name;
    }
    for (const AngleDraw& a : result.angles) EXPECT_DOUBLE_EQ(a.factor, 1.0 + 0.15 * sign);
  }
  // Without a given sign, the seed draws it, and both occur.
  UncertaintyParams u;
  u.mode = UncertaintyParams::Mode::uniform;
  std::set<int> signs;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    u.seed = seed;
    signs.insert(perturb_parameters(MicroParams{}, u).sign);
  }
  EXPECT_EQ(signs, (std::set<int>{-1, 1}));
}

TEST(Uncertainty, ZeroParametersStayZeroAndParamsHoldTheDraw) {
  UncertaintyParams u;
  u.seed = 3;
  const MicroParams nominal;
  const auto result = perturb_parameters(nominal, u);
  int zeros = 0;
  std::size_t i = 0;
  MicroParams copy = result.params;
  copy.for_each([&](std::string_view name, double& value) {
    const ParameterDraw& d = result.draw[i++];
    ASSERT_EQ(d.name, name);
    EXPECT_EQ(value, d.perturbed) << name;  // the Params hold what the draw reports
    if (d.nominal == 0.0 && d.how != Perturbation::azimuth) {  // an angle moves a 0 component
      ++zeros;
      EXPECT_EQ(value, 0.0) << name;
    }
  });
  EXPECT_GE(zeros, 10);  // r_B (3), Y_v, K_p, M_q, N_r, positions' z ...
  EXPECT_EQ(result.params.r_B_x, 0.0);
  EXPECT_EQ(result.params.Y_v, 0.0);
  // A non-zero parameter moved by exactly the reported factor.
  EXPECT_EQ(result.params.m, nominal.m * result.draw[0].factor);
  EXPECT_NE(result.params.m, nominal.m);
}

TEST(Uncertainty, DisabledGivesTheNominalParameters) {
  UncertaintyParams u;
  u.enabled = false;
  u.seed = 77;
  const MicroParams nominal;
  const auto result = perturb_parameters(nominal, u);
  for (const ParameterDraw& d : result.draw) {
    EXPECT_EQ(d.factor, 1.0) << d.name;
    EXPECT_EQ(d.perturbed, d.nominal) << d.name;
  }
  EXPECT_EQ(result.params.m, nominal.m);
  EXPECT_EQ(result.params.X_uu, nominal.X_uu);
  EXPECT_EQ(result.params.d3_b_x, nominal.d3_b_x);
  // relative = 0 too.
  u.enabled = true;
  u.relative = 0.0;
  for (const ParameterDraw& d : perturb_parameters(nominal, u).draw) EXPECT_EQ(d.factor, 1.0);
}

TEST(Uncertainty, InvalidParamsThrowNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  UncertaintyParams u;
  u.relative = nan;
  EXPECT_EQ(message_of(u), "uncertainty: relative must be finite and in [0, 1), got nan");
  u.relative = -0.1;
  EXPECT_NE(message_of(u).find("relative must be finite and in [0, 1), got -0.1"),
            std::string::npos);
  u.relative = 1.0;
  EXPECT_NE(message_of(u).find("got 1"), std::string::npos);
  u.relative = std::numeric_limits<double>::infinity();
  EXPECT_NE(message_of(u).find("relative"), std::string::npos);
  u.relative = 0.15;
  EXPECT_EQ(message_of(u), "<no exception>");
}

}  // namespace
}  // namespace remora
