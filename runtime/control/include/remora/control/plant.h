// The simulated vehicle (spec §3, §6): the generated equations of motion
// M(q) qddot + H(q, qdot - [v_c_w; 0]) = S(q) tau integrated by classical fourth-order
// Runge–Kutta over fixed steps, with the plant's own (possibly perturbed) parameters.
//
// Runtime code: links the generated model, Eigen and fmt only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Core>
#include <fmt/format.h>

#include "remora/control/kinematics.h"

namespace remora {

struct PlantSettings {
  double step = 1e-3;          // h [s], finite and > 0 (spec §6: 1 kHz)
  double pitch_margin = 0.05;  // [rad] in (0, pi/2): |theta| must stay below pi/2 - margin
  // RK4 substeps per step (thrust and current held over the whole step): at least `substeps`,
  // and more when the damping makes the state stiff. The seed vehicle's yaw is: linearised,
  // d(r)/dt = -2 N_rr |r| r / (J_zz + J_zz^a) has the eigenvalue -9679 |r| 1/s, and RK4 is
  // stable only for |lambda h| < 2.785, i.e. |r| < 0.288 rad/s at h = 1 ms. Each step therefore
  // uses n = max(substeps, ceil(h lambda_max / stiffness_bound)) substeps, lambda_max the
  // largest per-axis damping rate (2 X_uu |u_r| + X_u) / (m + m_ax), ... at the step's start.
  int substeps = 1;
  double stiffness_bound = 1.0;  // |lambda h_sub| kept below this (0 < bound <= 2.78)
  int max_substeps = 1000;       // beyond it the run stops (PlantDiverged): too stiff
};

/// Throws std::invalid_argument naming the field and value when step is not finite and > 0 or
/// pitch_margin is not finite and in (0, pi/2).
inline void validate(const PlantSettings& settings) {
  if (!(std::isfinite(settings.step) && settings.step > 0.0)) {
    throw std::invalid_argument(
        fmt::format("plant: settings.step must be finite and > 0, got {}", settings.step));
  }
  if (!(std::isfinite(settings.pitch_margin) && settings.pitch_margin > 0.0 &&
        settings.pitch_margin < kHalfPi)) {
    throw std::invalid_argument(fmt::format(
        "plant: settings.pitch_margin must be finite and in (0, pi/2), got {}",
        settings.pitch_margin));
  }
  if (settings.substeps < 1) {
    throw std::invalid_argument(
        fmt::format("plant: settings.substeps must be >= 1, got {}", settings.substeps));
  }
  if (!(settings.stiffness_bound > 0.0 && settings.stiffness_bound <= 2.78)) {
    throw std::invalid_argument(fmt::format(
        "plant: settings.stiffness_bound must be in (0, 2.78], got {}", settings.stiffness_bound));
  }
  if (settings.max_substeps < settings.substeps) {
    throw std::invalid_argument(fmt::format(
        "plant: settings.max_substeps must be >= substeps, got {}", settings.max_substeps));
  }
}

struct PlantState {
  Vector6 q = Vector6::Zero();     // [x y z phi theta psi] [m, rad], world NED / 1-2-3 Euler
  Vector6 qdot = Vector6::Zero();  // dq/dt [m/s, rad/s]
};

namespace detail {
inline std::string format_vector(const Vector6& v) {
  return fmt::format("[{:.6g}, {:.6g}, {:.6g}, {:.6g}, {:.6g}, {:.6g}]", v(0), v(1), v(2), v(3),
                     v(4), v(5));
}
}  // namespace detail

/// The plant left its domain: a non-finite state, or theta within pitch_margin of the Euler
/// singularity ±pi/2, where W (hence the model) is singular. Carries the time [s] at the end of
/// the failed step, the state reached and the cause; what() reads
/// "plant diverged at t = 3.217 s: <cause>; q = [...], qdot = [...]".
class PlantDiverged : public std::runtime_error {
 public:
  /// What stopped the plant.
  enum class Kind {
    non_finite,  // the state or its derivative became NaN or infinite
    singular,    // theta reached the Euler singularity (within pitch_margin of ±pi/2)
    too_stiff,   // the damping rate needed more than max_substeps RK4 substeps
  };
  PlantDiverged(double time, const PlantState& state, std::string cause,
                Kind kind = Kind::non_finite)
      : std::runtime_error(fmt::format("plant diverged at t = {:.6g} s: {}; q = {}, qdot = {}",
                                       time, cause, detail::format_vector(state.q),
                                       detail::format_vector(state.qdot))),
        time_(time),
        state_(state),
        cause_(std::move(cause)),
        kind_(kind) {}

  double time() const noexcept { return time_; }
  Kind kind() const noexcept { return kind_; }
  const PlantState& state() const noexcept { return state_; }
  const std::string& cause() const noexcept { return cause_; }

 private:
  double time_;
  PlantState state_;
  std::string cause_;
  Kind kind_;
};

/// A vehicle integrated with classical RK4 (spec §6) on (q, qdot), qddot from
/// Model::forward_dynamics. The thrust and the current are held over the step (zero-order hold,
/// as a sampled controller applies them). The current enters only through qdot_r inside the
/// generated code (spec §3, paper eq. (29)). Holds its own Params (the controller holds its own,
/// nominal ones), its time and state.
template <class Model>
class Plant {
 public:
  using Params = typename Model::Params;
  using ThrustVector = typename Model::ThrustVector;

  /// Throws std::invalid_argument for invalid settings (see validate) or an invalid initial
  /// state (see reset).
  explicit Plant(const Params& params, const PlantSettings& settings = {},
                 const PlantState& initial = {})
      : params_(params), prepared_(params), settings_(settings) {
    validate(settings_);
    reset(initial);
  }

  /// Time back to 0 at `state`. Throws std::invalid_argument if the state is not finite or its
  /// |theta| is not below pi/2 - pitch_margin.
  void reset(const PlantState& state) {
    if (!(state.q.allFinite() && state.qdot.allFinite())) {
      throw std::invalid_argument(fmt::format("plant: initial state must be finite, got q = {}, "
                                              "qdot = {}",
                                              detail::format_vector(state.q),
                                              detail::format_vector(state.qdot)));
    }
    if (!(std::abs(state.q(4)) < kHalfPi - settings_.pitch_margin)) {
      throw std::invalid_argument(fmt::format(
          "plant: initial theta = {} rad is within {} rad of the Euler singularity", state.q(4),
          settings_.pitch_margin));
    }
    state_ = state;
    step_count_ = 0;
    substep_count_ = 0;
  }

  /// Advances one step h with thrust tau [N] (Model::num_thrusters, kThrusterNames order) and
  /// world current v_c_w [m/s] held over it; returns the new state. Classical RK4 over
  /// `substeps` equal substeps of length h_s = step / substeps:
  /// k1 = f(x), k2 = f(x + h_s/2 k1), k3 = f(x + h_s/2 k2), k4 = f(x + h_s k3),
  /// x += h_s/6 (k1 + 2 k2 + 2 k3 + k4), with x = (q, qdot) and f = (qdot, qddot).
  /// The divergence checks run once, at the end of the step.
  /// Throws PlantDiverged when the new state is not finite (e.g. a NaN thrust) or its |theta|
  /// exceeds pi/2 - pitch_margin; the plant then keeps the diverged state (reset() to go on).
  /// No heap allocation (except when throwing).
  [[nodiscard]] const PlantState& step(const ThrustVector& tau, const Eigen::Vector3d& v_c_w) {
    const double lambda = damping_rate(v_c_w);
    const double wanted = std::ceil(settings_.step * lambda / settings_.stiffness_bound);
    if (!(wanted <= settings_.max_substeps)) {
      const Vector6 nu = body_velocity(state_.q, state_.qdot);
      Eigen::Index axis = 0;
      nu.tail<3>().cwiseAbs().maxCoeff(&axis);
      constexpr const char* kRate[3] = {"roll rate p", "pitch rate q", "yaw rate r"};
      throw PlantDiverged(time(), state_,
                          fmt::format("the state is too stiff to integrate ({} = {:.4g} rad/s, "
                                      "damping rate {:.4g} 1/s would need more than {} RK4 "
                                      "substeps per step)",
                                      kRate[axis], nu(3 + axis), lambda, settings_.max_substeps),
                          PlantDiverged::Kind::too_stiff);
    }
    substeps_ = std::max(settings_.substeps, static_cast<int>(wanted));
    const double h = settings_.step / substeps_;
    for (int i = 0; i < substeps_; ++i) rk4(tau, v_c_w, h);
    ++step_count_;
    substep_count_ += substeps_;

    if (!(state_.q.allFinite() && state_.qdot.allFinite())) {
      std::string cause = "the state is not finite";
      if (!tau.allFinite()) cause += " (the thrust tau was not finite)";
      if (!v_c_w.allFinite()) cause += " (the current v_c_w was not finite)";
      throw PlantDiverged(time(), state_, std::move(cause));
    }
    const double theta = state_.q(4);
    if (!(std::abs(theta) < kHalfPi - settings_.pitch_margin)) {
      throw PlantDiverged(time(), state_,
                          fmt::format("theta = {:.6g} rad is within {:.6g} rad of the Euler "
                                      "singularity",
                                      theta, settings_.pitch_margin),
                          PlantDiverged::Kind::singular);
    }
    return state_;
  }

  const PlantState& state() const noexcept { return state_; }
  /// [s] number of steps since reset() times h (no accumulated round-off).
  double time() const noexcept { return static_cast<double>(step_count_) * settings_.step; }
  std::int64_t step_count() const noexcept { return step_count_; }
  /// RK4 substeps the last step used.
  int last_substeps() const noexcept { return substeps_; }
  /// RK4 substeps since reset() (4 Model::forward_dynamics calls each).
  std::int64_t substep_count() const noexcept { return substep_count_; }

  /// The largest per-axis damping rate [1/s] at the current state: for each body axis,
  /// d(drag)/d(nu_r) over the body inertia of that axis (Fossen's diagonal damping, M_b diagonal
  /// for this family). Bounds the eigenvalues that make RK4 need substeps.
  double damping_rate(const Eigen::Vector3d& v_c_w) const noexcept {
    const Params& p = params_;
    Vector6 qdot_r = state_.qdot;
    qdot_r.head<3>() -= v_c_w;
    const Vector6 nu_r = body_velocity(state_.q, qdot_r);
    const double linear[6] = {p.X_u, p.Y_v, p.Z_w, p.K_p, p.M_q, p.N_r};
    const double quadratic[6] = {p.X_uu, p.Y_vv, p.Z_ww, p.K_pp, p.M_qq, p.N_rr};
    const double inertia[6] = {p.m + p.m_ax, p.m + p.m_ay, p.m + p.m_az,
                               p.J_xx + p.J_xx_a, p.J_yy + p.J_yy_a, p.J_zz + p.J_zz_a};
    double rate = 0.0;
    for (int i = 0; i < 6; ++i)
      rate = std::max(rate, (2.0 * quadratic[i] * std::abs(nu_r(i)) + linear[i]) / inertia[i]);
    return std::isfinite(rate) ? rate : 0.0;
  }
  const Params& params() const noexcept { return params_; }
  const PlantSettings& settings() const noexcept { return settings_; }

 private:
  // One classical RK4 step of length h on (q, qdot), qddot from the generated forward dynamics.
  void rk4(const ThrustVector& tau, const Eigen::Vector3d& v_c_w, double h) {
    const Vector6 q0 = state_.q;
    const Vector6 v0 = state_.qdot;
    Vector6 a1, a2, a3, a4;  // qddot at the four stages
    Model::forward_dynamics(prepared_, q0, v0, v_c_w, tau, &a1);
    const Vector6 q2 = q0 + 0.5 * h * v0;
    const Vector6 v2 = v0 + 0.5 * h * a1;
    Model::forward_dynamics(prepared_, q2, v2, v_c_w, tau, &a2);
    const Vector6 q3 = q0 + 0.5 * h * v2;
    const Vector6 v3 = v0 + 0.5 * h * a2;
    Model::forward_dynamics(prepared_, q3, v3, v_c_w, tau, &a3);
    const Vector6 q4 = q0 + h * v3;
    const Vector6 v4 = v0 + h * a3;
    Model::forward_dynamics(prepared_, q4, v4, v_c_w, tau, &a4);
    state_.q = q0 + (h / 6.0) * (v0 + 2.0 * v2 + 2.0 * v3 + v4);
    state_.qdot = v0 + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  }

  Params params_;
  typename Model::PreparedParams prepared_;  // params_ and what derives from them alone
  PlantSettings settings_;
  PlantState state_;
  std::int64_t step_count_ = 0;
  std::int64_t substep_count_ = 0;
  int substeps_ = 1;
};

}  // namespace remora
