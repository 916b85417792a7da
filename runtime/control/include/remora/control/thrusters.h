// Thrusters as they are: what a commanded thrust becomes before it reaches the plant.
// Per thruster, in this order:
//   1. dead zone:  |tau_cmd| < dead_zone            -> 0 (no thrust), else tau_cmd unchanged;
//   2. saturation: clip to [-max_reverse, max_forward] (forward and reverse differ);
//   3. first-order response tau_applied' = (tau_target - tau_applied) / T, discretised exactly
//      over the control step h with the target held (zero-order hold):
//        tau_applied(t + h) = tau_applied(t) + alpha (tau_target - tau_applied(t)),
//        alpha = 1 - exp(-h / T)  (alpha = 1, i.e. tau_applied = tau_target, when T = 0);
//   4. a failed thruster gives 0 from the step it fails on (its response state is reset to 0).
// The value returned for a step is tau_applied at the END of that step, and the plant holds it
// over the step: with T = 0 it is the (dead-zoned, clipped) command itself, bit for bit, so an
// ideal bank reproduces the ideal loop exactly. Because tau_applied moves towards a target that
// is inside the limits, from a start inside them (0), it never leaves them.
//
// "Saturated" means: at the last update a working thruster's command was clipped by max_forward
// or max_reverse (the dead zone and the lag are not saturation). The controller's anti-windup
// uses it (controller.h, set_actuators_saturated).
//
// Runtime code: Eigen only. update() allocates nothing.
#pragma once

#include <array>
#include <bitset>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace remora {

/// One thruster's limits. The defaults are an ideal thruster (the paper's).
struct ThrusterLimits {
  static constexpr double kUnlimited = std::numeric_limits<double>::infinity();
  double max_forward = kUnlimited;  // [N] > 0 (may be +inf): largest thrust along +direction
  double max_reverse = kUnlimited;  // [N] > 0 (may be +inf): largest magnitude along -direction
  double dead_zone = 0.0;           // [N] >= 0, below both maxima: |tau| < it gives 0
  double time_constant = 0.0;       // [s] >= 0, finite: first-order response; 0 = instantaneous

  /// No limit, no dead zone, no lag.
  [[nodiscard]] bool ideal() const noexcept {
    return max_forward == kUnlimited && max_reverse == kUnlimited && dead_zone == 0.0 &&
           time_constant == 0.0;
  }
};

/// Checks one thruster's limits.
/// @param limits the thruster's saturation, dead zone and lag.
/// @param who the thruster as the message names it (e.g. "thruster 's1'").
/// @throws std::invalid_argument naming `who` and the field when a value is out of range:
///   max_forward, max_reverse not > 0 (NaN included), dead_zone not finite and >= 0 or not below
///   both maxima, time_constant not finite and >= 0.
inline void validate(const ThrusterLimits& limits, const std::string& who) {
  const auto fail = [&](const char* field, double value, const char* rule) {
    throw std::invalid_argument(who + ": " + field + " must be " + rule + ", got " +
                                std::to_string(value));
  };
  if (!(limits.max_forward > 0.0)) fail("max_forward", limits.max_forward, "> 0");
  if (!(limits.max_reverse > 0.0)) fail("max_reverse", limits.max_reverse, "> 0");
  if (!(std::isfinite(limits.dead_zone) && limits.dead_zone >= 0.0))
    fail("dead_zone", limits.dead_zone, "finite and >= 0");
  if (!(limits.dead_zone < limits.max_forward && limits.dead_zone < limits.max_reverse))
    fail("dead_zone", limits.dead_zone, "below max_forward and max_reverse");
  if (!(std::isfinite(limits.time_constant) && limits.time_constant >= 0.0))
    fail("time_constant", limits.time_constant, "finite and >= 0");
}

/// Dead zone then saturation of one command.
/// @param limits the thruster's limits.
/// @param command the commanded thrust [N].
/// @param clipped set to whether the saturation acted.
/// @return the thrust after the dead zone and the saturation [N].
[[nodiscard]] inline double shape_thrust(const ThrusterLimits& limits, double command,
                                         bool& clipped) noexcept {
  clipped = false;
  if (std::abs(command) < limits.dead_zone) return 0.0;
  if (command > limits.max_forward) {
    clipped = true;
    return limits.max_forward;
  }
  if (command < -limits.max_reverse) {
    clipped = true;
    return -limits.max_reverse;
  }
  return command;
}

/// The N thrusters of a vehicle (tau ordered as the vehicle file's list).
template <int N>
class ThrusterBank {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Mask = std::bitset<static_cast<std::size_t>(N)>;
  using Limits = std::array<ThrusterLimits, static_cast<std::size_t>(N)>;

  /// Ideal thrusters.
  ThrusterBank() { reset(); }

  /// @param limits each thruster's limits, in kThrusterNames order.
  /// @throws std::invalid_argument for an invalid entry (see validate), naming its index.
  explicit ThrusterBank(const Limits& limits) : limits_(limits) {
    for (std::size_t i = 0; i < limits_.size(); ++i)
      validate(limits_[i], "thruster " + std::to_string(i));
    reset();
  }

  /// Applied thrust back to 0, no thruster failed, not saturated.
  void reset() noexcept {
    applied_.setZero();
    failed_.reset();
    saturated_.reset();
  }

  /// Fails (or restores) a thruster: from the next update it gives 0.
  /// @param i the thruster's index in [0, N).
  /// @param failed true to fail it, false to restore it.
  /// @throws std::out_of_range for a bad index.
  void set_failed(int i, bool failed = true) {
    if (i < 0 || i >= N) throw std::out_of_range("thruster index " + std::to_string(i));
    failed_.set(static_cast<std::size_t>(i), failed);
    if (failed) applied_(i) = 0.0;
  }

  /// One control step of h [s] > 0 with the commanded thrust [N]; returns the thrust the plant
  /// gets over this step (see the file comment). A non-finite command passes through to the
  /// plant, which reports it. No heap allocation.
  /// @param commanded the controller's thrust [N].
  /// @param h the step [s] > 0.
  /// @return the applied thrust [N] (valid until the next update or reset).
  const Vector& update(const Vector& commanded, double h) noexcept {
    saturated_.reset();
    for (int i = 0; i < N; ++i) {
      const auto index = static_cast<std::size_t>(i);
      if (failed_[index]) {
        applied_(i) = 0.0;
        continue;
      }
      const ThrusterLimits& l = limits_[index];
      bool clipped = false;
      const double target = shape_thrust(l, commanded(i), clipped);
      saturated_.set(index, clipped);
      if (l.time_constant > 0.0) {
        const double alpha = -std::expm1(-h / l.time_constant);  // 1 - exp(-h/T), accurately
        applied_(i) += alpha * (target - applied_(i));
      } else {
        applied_(i) = target;
      }
    }
    return applied_;
  }

  /// The thrust of the last update [N].
  const Vector& applied() const noexcept { return applied_; }
  /// Whether a working thruster's command was clipped at the last update.
  bool saturated() const noexcept { return saturated_.any(); }
  const Mask& saturated_mask() const noexcept { return saturated_; }
  const Mask& failed() const noexcept { return failed_; }
  const Limits& limits() const noexcept { return limits_; }
  /// True when every thruster is ideal (then update() returns the command unchanged).
  bool ideal() const noexcept {
    for (const ThrusterLimits& l : limits_)
      if (!l.ideal()) return false;
    return true;
  }

 private:
  Limits limits_{};
  Vector applied_ = Vector::Zero();
  Mask failed_;
  Mask saturated_;
};

}  // namespace remora
