// What the control law feeds forward of the damping (docs/closed-loop.md, "Damping
// feed-forward"; the derivations in docs/campaign.md, "Damping feed-forwards that cannot blow
// up").
//
// Eq. (43) feeds forward the nominal H(q, qdot), whose damping part is, in the body frame,
// d_n(nu) = (D_l + D_q |nu|) nu at the measured body velocity nu = J qdot (elementwise, the
// linear and quadratic coefficients of the nominal model). When the plant's allocation amplifies
// that command (G_ii > 1) by more than its own damping exceeds the nominal one, the mismatch
// (G_ii D_q,i - D_p,i) nu_i |nu_i| grows like nu^2: a finite escape (damping_margin.h). The
// forms below replace d_n(nu) in the body wrench the controller commands by
//   nominal     d_n(nu)                                (the paper's law)
//   guaranteed  d_n(nu) of the damping scaled by (1 - r) / (1 + r) (the runner scales Params)
//   passive     D_n(nu) nu_r, nu_r = J qdot_r, qdot_r = qdot_d - lambda e = qdot - sigma
//               (Slotine and Li's reference velocity): linear in nu for a bounded nu_r
//   reference   d_n(nu_r)                              (no measured velocity at all)
//   saturated   d_n(clip(nu, |nu_d| + delta))          (per axis; nu_d the commanded velocity)
// through body_damping_correction(), the difference to add to J^{-T} H.
#pragma once

#include <Eigen/Core>

#include <string_view>

#include "remora/control/damping_margin.h"
#include "remora/control/kinematics.h"

namespace remora {

enum class DampingFeedforward { nominal, guaranteed, passive, reference, saturated };

/// Each form's name in scenario files, JSON and runs.csv.
[[nodiscard]] constexpr const char* to_string(DampingFeedforward d) noexcept {
  switch (d) {
    case DampingFeedforward::guaranteed: return "guaranteed";
    case DampingFeedforward::passive: return "passive";
    case DampingFeedforward::reference: return "reference";
    case DampingFeedforward::saturated: return "saturated";
    case DampingFeedforward::nominal: break;
  }
  return "nominal";
}

/// The default delta of the saturated form [m/s, rad/s]: the clip |nu_d| + delta leaves the
/// velocities of normal tracking alone (docs/closed-loop.md gives the measured margins).
inline constexpr double kDefaultDampingSaturationMargin = 0.25;

/// A Params' body damping, axis by axis (surge to yaw): d(nu) = (linear + quadratic |nu|) nu.
struct BodyDamping {
  Vector6 linear = Vector6::Zero();
  Vector6 quadratic = Vector6::Zero();

  /// The damping force and moment at body velocity nu [N, N m] (the sign of nu).
  [[nodiscard]] Vector6 force(const Vector6& nu) const noexcept {
    return ((linear.array() + quadratic.array() * nu.array().abs()) * nu.array()).matrix();
  }
  /// D(at) applied to `velocity`: (linear + quadratic |at|) velocity.
  [[nodiscard]] Vector6 at(const Vector6& at_velocity, const Vector6& velocity) const noexcept {
    return ((linear.array() + quadratic.array() * at_velocity.array().abs()) * velocity.array())
        .matrix();
  }
};

template <class Params>
[[nodiscard]] BodyDamping body_damping(const Params& p) {
  BodyDamping d;
  d.quadratic = quadratic_damping(p);
  p.for_each([&](std::string_view name, const double& value) {
    for (int i = 0; i < 6; ++i)
      if (name == kLinearDampingNames[static_cast<std::size_t>(i)]) d.linear(i) = value;
  });
  return d;
}

/// What to add to the body wrench J^{-T} H that eq. (43) commands: the form's damping minus the
/// nominal d_n(nu) that H holds. Zero for nominal and guaranteed (the runner scales the Params
/// of the latter).
/// @param form the damping feed-forward form.
/// @param d the nominal body damping (body_damping of the controller's Params).
/// @param nu the measured body velocity J qdot [m/s, rad/s].
/// @param sigma_body J sigma, so that nu_r = nu - sigma_body.
/// @param nu_d the commanded body velocity [m/s, rad/s].
/// @param delta the saturated form's margin [m/s, rad/s].
/// @return the body wrench to add [N, N m].
[[nodiscard]] inline Vector6 body_damping_correction(DampingFeedforward form, const BodyDamping& d,
                                                     const Vector6& nu, const Vector6& sigma_body,
                                                     const Vector6& nu_d, double delta) noexcept {
  switch (form) {
    case DampingFeedforward::passive:  // D_n(nu) nu_r - D_n(nu) nu = -D_n(nu) J sigma
      return -d.at(nu, sigma_body);
    case DampingFeedforward::reference: return d.force(nu - sigma_body) - d.force(nu);
    case DampingFeedforward::saturated: {
      const Vector6 bound = nu_d.array().abs() + delta;
      const Vector6 clipped = nu.cwiseMax(-bound).cwiseMin(bound);
      return d.force(clipped) - d.force(nu);
    }
    case DampingFeedforward::nominal:
    case DampingFeedforward::guaranteed: break;
  }
  return Vector6::Zero();
}

}  // namespace remora
