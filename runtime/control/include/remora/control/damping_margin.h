// The damping margin of a parameter draw, computed before any simulation.
//
// Eq. (43) feeds forward the controller's model of the bias H, damping included: along axis i
// of the body frame the controller commands +D_c,i ν_i|ν_i| to cancel a quadratic damping it
// believes is D_c,i (the nominal N_rr for yaw, say). The plant receives that command through its
// own allocation: the body wrench it gets is G times the one the controller meant, with
// G = B_plant B_c⁺ (B the 6×n body input matrix S(0) of each Params, ⁺ the pseudo-inverse; G = I
// when the thrusters are as the controller believes). Near the sliding surface the remaining
// quadratic term of axis i in the plant's dynamics is
//     (G_ii D_c,i − D_plant,i) ν_i|ν_i|,
// an anti-damping that grows with ν_i² when G_ii D_c,i > D_plant,i: the perturbation Δ of
// eq. (45) is then unbounded and the premise |Δ| ≤ L₁ of eq. (49) fails — the run diverges in
// finite time once ν_i is large enough, whatever the gains (equations.md §6: "criterion G₆₆
// N_rr,nominal > N_rr,plant"). So the margin of axis i is
//     margin_i = (D_plant,i − G_ii D_c,i) / D_c,i,
// positive when the mismatch dissipates, negative when it feeds energy in; the run's margin is
// the smallest over the axes the controller compensates (D_c,i > 0).
//
// The damping coefficients are the vehicle-file schema's: X_uu, Y_vv, Z_ww, K_pp, M_qq, N_rr
// (quadratic) and X_u, Y_v, Z_w, K_p, M_q, N_r (linear), Params fields of every generated model.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <string_view>

#include <Eigen/Core>

#include "remora/control/allocation.h"
#include "remora/control/kinematics.h"

namespace remora {

inline constexpr std::array<std::string_view, 6> kQuadraticDampingNames = {"X_uu", "Y_vv", "Z_ww",
                                                                           "K_pp", "M_qq", "N_rr"};
inline constexpr std::array<std::string_view, 6> kLinearDampingNames = {"X_u", "Y_v", "Z_w",
                                                                        "K_p", "M_q", "N_r"};

/// The six quadratic damping coefficients of a Params [kg/m, kg m^2], surge to yaw.
template <class Params>
[[nodiscard]] Vector6 quadratic_damping(const Params& p) {
  Vector6 d = Vector6::Zero();
  p.for_each([&](std::string_view name, const double& value) {
    for (int i = 0; i < 6; ++i)
      if (name == kQuadraticDampingNames[static_cast<std::size_t>(i)]) d(i) = value;
  });
  return d;
}

/// `p` with every damping coefficient, linear and quadratic, multiplied by `fraction`.
template <class Params>
[[nodiscard]] Params with_damping_scaled(Params p, double fraction) {
  p.for_each([&](std::string_view name, double& value) {
    for (std::size_t i = 0; i < 6; ++i)
      if (name == kQuadraticDampingNames[i] || name == kLinearDampingNames[i]) value *= fraction;
  });
  return p;
}

/// The fraction of the nominal damping a plant is guaranteed to dissipate through any
/// allocation mismatch when every parameter may be off by ±relative: the plant's damping is at
/// least (1 − r) D_nominal and the allocation gain G_ii at most about (1 + r) (moment arms and
/// directions scaled by 1 ± r), so compensating (1 − r)/(1 + r) of it keeps G_ii D_c ≤ D_plant.
/// @param relative the uncertainty's relative size r in [0, 1).
/// @return (1 − r)/(1 + r).
[[nodiscard]] inline double guaranteed_damping_fraction(double relative) noexcept {
  return (1.0 - relative) / (1.0 + relative);
}

struct DampingMargin {
  Vector6 margin = Vector6::Constant(std::numeric_limits<double>::quiet_NaN());  // per axis
  Vector6 allocation_gain = Vector6::Ones();                                     // G_ii
  double min = std::numeric_limits<double>::infinity();  // over the compensated axes
  int worst_axis = -1;  // 0..5 (surge..yaw, kWrenchAxisNames), -1: no axis compensated
  /// Whether the margin's sign says the run will diverge (a mismatch that feeds energy in).
  [[nodiscard]] bool predicts_divergence() const noexcept { return min < 0.0; }
};

/// The margin of a plant under a controller (see the top of this file). Model is a generated
/// model (its input_matrix gives B = S(0)).
/// @param controller_params the model the law feeds forward (eq. 43).
/// @param plant the plant's parameters (a draw's).
/// @return the margin per axis, the allocation gains G_ii, the smallest margin and its axis.
template <class Model>
[[nodiscard]] DampingMargin damping_margin(const typename Model::Params& controller_params,
                                           const typename Model::Params& plant) {
  typename Model::InputMatrix B_c, B_p;
  const Vector6 q0 = Vector6::Zero();
  Model::input_matrix(controller_params, q0, &B_c);  // S(0) = B: J(0) = I
  Model::input_matrix(plant, q0, &B_p);
  const Eigen::Matrix<double, Model::num_thrusters, 6> B_c_pinv =
      allocation_inverse(B_c).pseudo_inverse;
  const Matrix6 G = B_p * B_c_pinv;
  const Vector6 D_c = quadratic_damping(controller_params);
  const Vector6 D_p = quadratic_damping(plant);
  DampingMargin m;
  for (int i = 0; i < 6; ++i) {
    m.allocation_gain(i) = G(i, i);
    if (!(D_c(i) > 0.0)) continue;
    m.margin(i) = (D_p(i) - G(i, i) * D_c(i)) / D_c(i);
    if (m.margin(i) < m.min) {
      m.min = m.margin(i);
      m.worst_axis = i;
    }
  }
  return m;
}

}  // namespace remora
