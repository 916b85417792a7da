// The simulated vehicle (equations.md §3, §6): the generated equations of motion
// M(q) qddot + H(q, qdot - [v_c_w; 0]) = S(q) tau integrated over fixed steps, with the plant's
// own (possibly perturbed) parameters: classical fourth-order Runge–Kutta, or (the default) an
// exponential fourth-order Runge–Kutta that integrates the stiff per-axis damping exactly, or
// one classical RK4 step per step whatever the stiffness (fixed_rk4, a fixed-step solver's
// reading). The current enters as eq. (29) writes it, or through the damping only.
//
// Runtime code: links the generated model, Eigen and fmt only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <fmt/format.h>

#include "remora/control/current.h"
#include "remora/control/damping_feedforward.h"
#include "remora/control/exponential_rk4.h"
#include "remora/control/finite.h"
#include "remora/control/kinematics.h"
#include "remora/control/model_trig.h"

namespace remora {

/// How the plant integrates a substep (docs/closed-loop.md, "Substeps and accuracy").
enum class Integrator {
  // Classical RK4 on (q, qdot). Its stability needs |lambda h_sub| < 2.785 on the stiff damping.
  rk4,
  // Exponential RK4 (Cox & Matthews' ETDRK4) in the body velocities z = J(q0)(qdot - [v_c; 0])
  // of the substep's start: z' = -Lambda z + N(q, z), Lambda = diag(lambda_i) the per-axis
  // damping rates there (the stiff part, integrated exactly through phi functions), N the rest
  // (integrated by the four stages). With Lambda = 0 it is classical RK4.
  exponential,
  // One classical RK4 step per control step, whatever the stiffness: no substeps and no
  // too-stiff stop (what a fixed-step ode4 at the control rate, as Simulink's, does). Not
  // accurate for a stiff vehicle: beyond |lambda h| = 2.785 it is not even stable, and what it
  // then does to a fast mode is the solver's, not the vehicle's.
  fixed_rk4,
};

/// "rk4", "exponential" or "fixed_rk4".
inline const char* to_string(Integrator integrator) noexcept {
  switch (integrator) {
    case Integrator::rk4: return "rk4";
    case Integrator::fixed_rk4: return "fixed_rk4";
    case Integrator::exponential: break;
  }
  return "exponential";
}

struct PlantSettings {
  double step = 1e-3;          // h [s], finite and > 0 (equations.md §6: 1 kHz)
  double pitch_margin = 0.05;  // [rad] in (0, pi/2): |theta| must stay below pi/2 - margin
  Integrator integrator = Integrator::exponential;
  // Substeps per step (thrust and current held over the whole step): at least `substeps`, and
  // more when the damping makes the state stiff. The seed vehicle's yaw is: linearised,
  // d(r)/dt = -2 N_rr |r| r / (J_zz + J_zz^a) has the eigenvalue -9679 |r| 1/s (RK4 is stable
  // only for |lambda h| < 2.785, i.e. |r| < 0.288 rad/s at h = 1 ms). Each step uses
  // n = max(substeps, min(max_substeps, ceil(h lambda_max / stiffness_bound))) substeps,
  // lambda_max the largest per-axis damping rate (2 X_uu |u_r| + X_u) / (m + m_ax), ... at the
  // step's start.
  // stiffness_bound = 0 takes the integrator's default (default_stiffness_bound).
  int substeps = 1;
  double stiffness_bound = 0.0;
  // The most substeps a step takes; a damping rate over max_substeps / h (1e6 1/s at the
  // defaults) stops the run (PlantDiverged): too stiff.
  int max_substeps = 1000;
  // How the current enters the equations of motion (current.h): relative, eq. (29) as written,
  // or damping_only.
  CurrentCoupling current_coupling = CurrentCoupling::relative;
};

/// The |lambda h_sub| bound an integrator uses by default: 1 for RK4 (its error on the stiff
/// mode grows with |lambda h|; 2.78 would keep it stable only), 4 for the exponential RK4, whose
/// stiff part is exact and whose remainder stays mild up to there (both measured against RK4 at
/// 1/64 of the step: tests/accuracy/substep_accuracy.cpp). fixed_rk4 uses none.
/// @param integrator the plant's integrator.
/// @return the bound on |lambda h_sub| per substep (dimensionless).
inline double default_stiffness_bound(Integrator integrator) noexcept {
  return integrator == Integrator::exponential ? 4.0 : 1.0;
}

/// The bound a plant with these settings uses.
inline double effective_stiffness_bound(const PlantSettings& settings) noexcept {
  return settings.stiffness_bound != 0.0 ? settings.stiffness_bound
                                         : default_stiffness_bound(settings.integrator);
}

/// Checks a plant's settings.
/// @param settings the settings a Plant would be built with.
/// @throws std::invalid_argument naming the field and value when step is not finite and > 0,
///   pitch_margin is not finite and in (0, pi/2), substeps < 1 (or, for fixed_rk4, not 1), the
///   integrator or the current coupling unknown, stiffness_bound outside [0, the integrator's
///   limit] or max_substeps < substeps.
inline void validate(const PlantSettings& settings) {
  if (!(std::isfinite(settings.step) && settings.step > 0.0)) {
    throw std::invalid_argument(
        fmt::format("plant: settings.step must be finite and > 0, got {}", settings.step));
  }
  if (!(std::isfinite(settings.pitch_margin) && settings.pitch_margin > 0.0 &&
        settings.pitch_margin < kHalfPi)) {
    throw std::invalid_argument(
        fmt::format("plant: settings.pitch_margin must be finite and in (0, pi/2), got {}",
                    settings.pitch_margin));
  }
  if (settings.substeps < 1) {
    throw std::invalid_argument(
        fmt::format("plant: settings.substeps must be >= 1, got {}", settings.substeps));
  }
  if (settings.integrator != Integrator::rk4 && settings.integrator != Integrator::exponential &&
      settings.integrator != Integrator::fixed_rk4) {
    throw std::invalid_argument(
        fmt::format("plant: settings.integrator must be rk4, "
                    "exponential or fixed_rk4, got {}",
                    static_cast<int>(settings.integrator)));
  }
  if (settings.integrator == Integrator::fixed_rk4 && settings.substeps != 1) {
    throw std::invalid_argument(fmt::format(
        "plant: settings.substeps must be 1 for the fixed_rk4 integrator (one RK4 step per "
        "step), got {}",
        settings.substeps));
  }
  if (settings.current_coupling != CurrentCoupling::relative &&
      settings.current_coupling != CurrentCoupling::damping_only) {
    throw std::invalid_argument(
        fmt::format("plant: settings.current_coupling must be relative or damping_only, got {}",
                    static_cast<int>(settings.current_coupling)));
  }
  // 0: the integrator's default. RK4 is stable only below 2.785; the exponential RK4 is stable
  // for any bound, and 1000 keeps the too-stiff check meaningful.
  const double limit = settings.integrator == Integrator::exponential ? 1000.0 : 2.78;
  if (!(settings.stiffness_bound >= 0.0 && settings.stiffness_bound <= limit)) {
    throw std::invalid_argument(fmt::format(
        "plant: settings.stiffness_bound must be in [0, {}] for the {} integrator (0: its "
        "default), got {}",
        limit, to_string(settings.integrator), settings.stiffness_bound));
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

// phi_0..phi_3 at x <= 0 (exponential_rk4.h): the Taylor forms for |x| < 1, else the closed
// forms from std::exp.
using PhiFunctions = Phi<double>;
inline PhiFunctions phi_functions(double x) noexcept {
  return std::abs(x) < 1.0 ? phi_taylor(x) : phi_closed(std::exp(x), x);
}
}  // namespace detail

/// The coefficients of one exponential RK4 substep of length h from the per-axis damping rates
/// at its start (Plant::exponential_rk4): e^x, e^{x/2}, h/2 phi1(x/2), h f1, h f2, h f3 at
/// x = -lambda_i h, and 1, 1, h/2, h/6, h/6, h/6 with lambda_i = 0 for an axis whose lambda h
/// is below 0.05 (classical RK4 for it: its RK4 error, of order (lambda h)^5 / 120 < 3e-9
/// relative per step, is below the rest's; it needs no phi functions).
inline ExponentialCoefficients<double> exponential_coefficients(const Vector6& rates,
                                                                double h) noexcept {
  constexpr double kExactFrom = 0.05;
  ExponentialCoefficients<double> c;
  c.h = h;
  c.lambda = rates;
  c.e = Vector6::Ones();
  c.e_half = Vector6::Ones();
  c.q_half = Vector6::Constant(0.5 * h);
  c.f1 = Vector6::Constant(h / 6.0);
  c.f2 = c.f1;
  c.f3 = c.f1;
  for (int i = 0; i < 6; ++i) {
    if (!(c.lambda(i) * h >= kExactFrom)) {
      c.lambda(i) = 0.0;
      continue;
    }
    const detail::PhiFunctions full = detail::phi_functions(-c.lambda(i) * h);
    const detail::PhiFunctions half = detail::phi_functions(-0.5 * c.lambda(i) * h);
    c.e(i) = full.exp;
    c.e_half(i) = half.exp;
    c.q_half(i) = 0.5 * h * half.phi1;
    c.f1(i) = h * (full.phi1 - 3.0 * full.phi2 + 4.0 * full.phi3);
    c.f2(i) = h * (full.phi2 - 2.0 * full.phi3);
    c.f3(i) = h * (4.0 * full.phi3 - full.phi2);
  }
  return c;
}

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
    too_stiff,   // the damping rate exceeded max_substeps / step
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

/// A vehicle integrated on (q, qdot), qddot from Model::forward_dynamics, by the settings'
/// integrator: the exponential RK4 (default) or classical RK4 (equations.md §6 names RK4; the
/// exponential one integrates the same equations, with the stiff damping exact and a smaller
/// error against a tight reference, docs/closed-loop.md). The thrust and the current are held over
/// the step (zero-order hold, as a sampled controller applies them). The current enters only
/// through qdot_r inside the generated code (equations.md §3, paper eq. (29)). Holds its own Params
/// (the controller holds its own, nominal ones), its time and state.
template <class Model>
class Plant {
 public:
  using Params = typename Model::Params;
  using ThrustVector = typename Model::ThrustVector;

  /// A substep's start: J(q0), the relative body velocity nu_r = J(q0)(qdot - [v_c_w; 0]) and
  /// its per-axis damping rates.
  struct SubstepStart {
    AttitudeFrame frame;
    Vector6 nu_r, rates;
  };

  /// A plant at time 0 in `initial`.
  /// @param params the plant's own vehicle parameters (a draw's, or the nominal ones).
  /// @param settings step, integrator, substeps, pitch margin and current coupling.
  /// @param initial the state at time 0.
  /// @throws std::invalid_argument for invalid settings (see validate) or an invalid initial
  ///   state (see reset).
  explicit Plant(const Params& params, const PlantSettings& settings = {},
                 const PlantState& initial = {})
      : params_(params), prepared_(params), damping_(body_damping(params)), settings_(settings) {
    validate(settings_);
    bound_ = effective_stiffness_bound(settings_);
    reset(initial);
  }

  /// Time back to 0 at `state`.
  /// @param state the new state (q [m, rad], qdot [m/s, rad/s]).
  /// @throws std::invalid_argument if the state is not finite or its |theta| is not below
  ///   pi/2 - pitch_margin.
  void reset(const PlantState& state) {
    if (!(state.q.allFinite() && state.qdot.allFinite())) {
      throw std::invalid_argument(
          fmt::format("plant: initial state must be finite, got q = {}, "
                      "qdot = {}",
                      detail::format_vector(state.q), detail::format_vector(state.qdot)));
    }
    if (!(std::abs(state.q(4)) < kHalfPi - settings_.pitch_margin)) {
      throw std::invalid_argument(
          fmt::format("plant: initial theta = {} rad is within {} rad of the Euler singularity",
                      state.q(4), settings_.pitch_margin));
    }
    state_ = state;
    frame_ = attitude_frame(state_.q);
    step_count_ = 0;
    substep_count_ = 0;
    peak_stiffness_ = 0.0;
  }

  /// Advances one step h with thrust tau [N] (Model::num_thrusters, kThrusterNames order) and
  /// world current v_c_w [m/s] held over it; returns the new state, after n equal substeps of
  /// length h_s = step / n (see PlantSettings) of the settings' integrator (see rk4 and
  /// exponential_rk4 below; fixed_rk4: one RK4 step of length h, n = 1, never too stiff).
  /// The divergence checks run once, at the end of the step.
  /// No heap allocation (except when throwing).
  /// @param tau the thrust of each thruster [N], held over the step.
  /// @param v_c_w the water current in the world frame [m/s], held over the step.
  /// @return the state at the step's end (the same object as state()).
  /// @throws PlantDiverged (kind too_stiff) before the step when its damping rate needs more
  ///   than max_substeps substeps; (non_finite) when the new state is not finite, e.g. after a
  ///   NaN thrust; (singular) when its |theta| exceeds pi/2 - pitch_margin. The plant then keeps
  ///   the state it reached (reset() to go on).
  [[nodiscard]] const PlantState& step(const ThrustVector& tau, const Eigen::Vector3d& v_c_w) {
    if (settings_.integrator == Integrator::fixed_rk4) {
      const double lambda =
          axis_damping_rates(frame_.to_body(relative_rates(state_.qdot, v_c_w))).maxCoeff();
      peak_stiffness_ = std::max(peak_stiffness_, settings_.step * lambda);
      substeps_ = 1;
      rk4(tau, v_c_w, settings_.step);
    } else {
      substep(tau, v_c_w);
    }
    return end_step(tau, v_c_w);
  }

  // ---- A step in parts, for a caller that runs the substeps itself (SIMD lanes,
  // remora/simd/plant_lanes.h): begin_step, then for each of its substeps substep_start_of, the
  // coefficients and stages (exponential_rk4_stages on any scalar) and end_substep, or
  // run_substep; then end_step. step() is the same parts run here.

  /// Whether the parts apply: the exponential integrator with the relative coupling (the other
  /// settings step only through step()).
  bool steps_in_parts() const noexcept {
    return settings_.integrator == Integrator::exponential &&
           settings_.current_coupling == CurrentCoupling::relative;
  }

  /// The start of a step under current v_c_w: its stiffness, its substeps (returned), the first
  /// substep's start. Throws PlantDiverged (too_stiff) as step() does, the state unchanged.
  int begin_step(const Eigen::Vector3d& v_c_w) {
    start_ = substep_start(v_c_w, frame_);
    substeps_ = substeps_for(start_.rates.maxCoeff());
    return substeps_;
  }

  /// Substep i's start: i = 0 begin_step's, after that at the state end_substep left (its
  /// coefficients are exponential_coefficients(rates, substep_length())).
  SubstepStart substep_start_of(int i, const Eigen::Vector3d& v_c_w) const {
    return i == 0 ? start_ : substep_start(v_c_w, attitude_frame(state_.q));
  }
  /// The length of each substep of the step begun [s]: h / begin_step's substeps.
  double substep_length() const noexcept { return settings_.step / substeps_; }

  /// The state a substep reached.
  void end_substep(const SubstepEnd<double>& end) noexcept {
    state_.q = end.q;
    state_.qdot = end.qdot;
  }

  /// Exponential RK4 substep i run here, in doubles (what step() runs): its start, its
  /// coefficients, the stages, the state reached.
  void run_substep(int i, const ThrustVector& tau, const Eigen::Vector3d& v_c_w) {
    if (i == 0)
      exponential_rk4(tau, v_c_w, substep_length(), start_);  // no copy of the step's start
    else
      exponential_rk4(tau, v_c_w, substep_length(), substep_start_of(i, v_c_w));
  }

  /// The end of a step after its substeps: the counters, the next frame, the divergence checks
  /// (PlantDiverged, non_finite or singular, as step() throws them).
  const PlantState& end_step(const ThrustVector& tau, const Eigen::Vector3d& v_c_w) {
    ++step_count_;
    substep_count_ += substeps_;
    frame_ = attitude_frame(state_.q);  // the next step's start, the next controller update's

    if (!(all_finite(state_.q) && all_finite(state_.qdot))) {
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
  /// attitude_frame(state().q): A, W, W^-1 and the sines and cosines of the current attitude,
  /// computed once per step (the next step starts from it; a controller can take it).
  const AttitudeFrame& frame() const noexcept { return frame_; }
  /// [s] number of steps since reset() times h (no accumulated round-off).
  double time() const noexcept { return static_cast<double>(step_count_) * settings_.step; }
  std::int64_t step_count() const noexcept { return step_count_; }
  /// Substeps the last step used.
  int last_substeps() const noexcept { return substeps_; }
  /// Substeps since reset() (4 Model::forward_dynamics calls each, either integrator).
  std::int64_t substep_count() const noexcept { return substep_count_; }
  /// The largest h lambda_max at a step's start since reset() (lambda_max the largest per-axis
  /// damping rate, damping_rate()): classical RK4 is stable on the stiff damping only while
  /// h lambda < 2.785, and accurate well below it (what fixed_rk4 cannot keep).
  double peak_stiffness() const noexcept { return peak_stiffness_; }

  /// The largest per-axis damping rate [1/s] at the current state: for each body axis,
  /// d(drag)/d(nu_r) over the body inertia of that axis (Fossen's diagonal damping, M_b diagonal
  /// for this family). Bounds the eigenvalues that make RK4 need substeps.
  /// @param v_c_w the water current in the world frame [m/s].
  /// @return the largest per-axis damping rate [1/s] (0 for a non-finite state).
  double damping_rate(const Eigen::Vector3d& v_c_w) const noexcept {
    return axis_damping_rates(body_velocity(state_.q, relative_rates(state_.qdot, v_c_w)))
        .maxCoeff();
  }
  const Params& params() const noexcept { return params_; }
  const PlantSettings& settings() const noexcept { return settings_; }

 private:
  // qdot_r = qdot - [v_c_w; 0]: the rates relative to the water (equations.md §3).
  static Vector6 relative_rates(const Vector6& qdot, const Eigen::Vector3d& v_c_w) noexcept {
    Vector6 qdot_r = qdot;
    qdot_r.head<3>() -= v_c_w;
    return qdot_r;
  }

  // At the current state: J(q0), the relative body velocity nu_r = J(q0)(qdot - [v_c_w; 0]) and
  // its damping rates. The substep rule and the exponential RK4 start from them.
  SubstepStart substep_start(const Eigen::Vector3d& v_c_w,
                             const AttitudeFrame& frame) const noexcept {
    SubstepStart s;
    s.frame = frame;  // attitude_frame(state_.q)
    s.nu_r = s.frame.to_body(relative_rates(state_.qdot, v_c_w));
    s.rates = axis_damping_rates(s.nu_r);
    return s;
  }

  // The per-axis damping rates lambda_i = (2 quadratic_i |nu_r,i| + linear_i) / inertia_i [1/s]
  // at the relative body velocity nu_r: the diagonal of -M_b^-1 d(drag)/d(nu_r) when M_b is
  // diagonal (this family). Non-finite rates (a non-finite state) read as 0.
  Vector6 axis_damping_rates(const Vector6& nu_r) const noexcept {
    const Params& p = params_;
    const double linear[6] = {p.X_u, p.Y_v, p.Z_w, p.K_p, p.M_q, p.N_r};
    const double quadratic[6] = {p.X_uu, p.Y_vv, p.Z_ww, p.K_pp, p.M_qq, p.N_rr};
    const double inertia[6] = {p.m + p.m_ax,      p.m + p.m_ay,      p.m + p.m_az,
                               p.J_xx + p.J_xx_a, p.J_yy + p.J_yy_a, p.J_zz + p.J_zz_a};
    Vector6 rate;
    for (int i = 0; i < 6; ++i) {
      const double r = (2.0 * quadratic[i] * std::abs(nu_r(i)) + linear[i]) / inertia[i];
      rate(i) = std::isfinite(r) ? r : 0.0;
    }
    return rate;
  }

  // The n substeps of a step of the rk4 or exponential integrator (see PlantSettings): throws
  // PlantDiverged (too_stiff) when the state needs more than max_substeps.
  void substep(const ThrustVector& tau, const Eigen::Vector3d& v_c_w) {
    const int n = begin_step(v_c_w);
    if (settings_.integrator == Integrator::rk4) {
      const double h = substep_length();
      for (int i = 0; i < n; ++i) rk4(tau, v_c_w, h);
    } else {
      for (int i = 0; i < n; ++i) run_substep(i, tau, v_c_w);
    }
  }

  // The substeps of a step whose largest damping rate at its start is lambda (see
  // PlantSettings), after noting its stiffness; throws PlantDiverged (too_stiff) when the state
  // needs more than max_substeps.
  int substeps_for(double lambda) {
    peak_stiffness_ = std::max(peak_stiffness_, settings_.step * lambda);
    // Too stiff: h lambda > max_substeps, i.e. more than max_substeps substeps at |lambda h_sub|
    // <= 1, whatever the integrator (the verdict does not move with the bound).
    if (!(settings_.step * lambda <= settings_.max_substeps)) {
      const Vector6 nu = body_velocity(state_.q, state_.qdot);
      Eigen::Index axis = 0;
      nu.tail<3>().cwiseAbs().maxCoeff(&axis);
      constexpr const char* kRate[3] = {"roll rate p", "pitch rate q", "yaw rate r"};
      throw PlantDiverged(
          time(), state_,
          fmt::format("the state is too stiff to integrate ({} = {:.4g} rad/s, "
                      "damping rate {:.4g} 1/s is over max_substeps / h = "
                      "{:.4g} 1/s)",
                      kRate[axis], nu(3 + axis), lambda, settings_.max_substeps / settings_.step),
          PlantDiverged::Kind::too_stiff);
    }
    const double wanted = std::ceil(settings_.step * lambda / bound_);
    return std::max(settings_.substeps,
                    static_cast<int>(std::min<double>(wanted, settings_.max_substeps)));
  }

  // qddot at (q, qdot) under thrust tau and current v_c_w, coupled as the settings say:
  //   relative      M qddot + H(q, qdot_r) = S tau (eq. 29): the generated forward dynamics;
  //   damping_only  M qddot + H(q, qdot) + J^T (d(J qdot_r) - d(J qdot)) = S tau, d the plant's
  //                 body damping (linear + quadratic |nu| per axis): the generated forward
  //                 dynamics without current, plus M^-1 J^T (d(nu) - d(nu_r)).
  // frame_of_q: attitude_frame(q) when the caller has it (else null).
  void acceleration(const Vector6& q, const AttitudeFrame* frame_of_q, const Vector6& qdot,
                    const Eigen::Vector3d& v_c_w, const ThrustVector& tau, Vector6* qddot) const {
    if (settings_.current_coupling == CurrentCoupling::relative) {
      if (frame_of_q != nullptr)
        forward_dynamics_in_frame<Model>(prepared_, q, *frame_of_q, qdot, v_c_w, tau, qddot);
      else
        Model::forward_dynamics(prepared_, q, qdot, v_c_w, tau, qddot);
      return;
    }
    const AttitudeFrame frame = frame_of_q != nullptr ? *frame_of_q : attitude_frame(q);
    forward_dynamics_in_frame<Model>(prepared_, q, frame, qdot, Eigen::Vector3d::Zero(), tau,
                                     qddot);
    const Vector6 wrench_b = damping_.force(frame.to_body(qdot)) -
                             damping_.force(frame.to_body(relative_rates(qdot, v_c_w)));
    Vector6 generalized;  // J^T wrench_b, J = blockdiag(A, W)
    generalized.head<3>() = frame.A.transpose() * wrench_b.head<3>();
    generalized.tail<3>() = frame.W.transpose() * wrench_b.tail<3>();
    Matrix6 M;
    mass_matrix_in_frame<Model>(prepared_, q, frame, &M);
    *qddot += M.ldlt().solve(generalized);
  }

  // One classical RK4 step of length h on (q, qdot), qddot from the generated forward dynamics:
  // k1 = f(x), k2 = f(x + h/2 k1), k3 = f(x + h/2 k2), k4 = f(x + h k3),
  // x += h/6 (k1 + 2 k2 + 2 k3 + k4), with x = (q, qdot) and f = (qdot, qddot).
  void rk4(const ThrustVector& tau, const Eigen::Vector3d& v_c_w, double h) {
    const Vector6 q0 = state_.q;
    const Vector6 v0 = state_.qdot;
    Vector6 a1, a2, a3, a4;  // qddot at the four stages
    acceleration(q0, nullptr, v0, v_c_w, tau, &a1);
    const Vector6 q2 = q0 + 0.5 * h * v0;
    const Vector6 v2 = v0 + 0.5 * h * a1;
    acceleration(q2, nullptr, v2, v_c_w, tau, &a2);
    const Vector6 q3 = q0 + 0.5 * h * v2;
    const Vector6 v3 = v0 + 0.5 * h * a2;
    acceleration(q3, nullptr, v3, v_c_w, tau, &a3);
    const Vector6 q4 = q0 + h * v3;
    const Vector6 v4 = v0 + h * a3;
    acceleration(q4, nullptr, v4, v_c_w, tau, &a4);
    state_.q = q0 + (h / 6.0) * (v0 + 2.0 * v2 + 2.0 * v3 + v4);
    state_.qdot = v0 + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  }

  // One exponential RK4 step of length h (Cox & Matthews 2002, "ETDRK4"). In the body
  // velocities z = J0 (qdot - c) of the frame J0 = J(q0) frozen at the step's start
  // (c = [v_c_w; 0]; z(0) is nu_r), z' = J0 qddot = -Lambda z + N_z with Lambda = diag(lambda_i)
  // the damping rates at z(0), and q' = J0^-1 z + c = N_q (rate 0). Per component of rate
  // -lambda and x = -lambda h, with N at the stage states u, a, b, c:
  //   a = e^{x/2} u + h/2 phi1(x/2) N(u)
  //   b = e^{x/2} u + h/2 phi1(x/2) N(a)
  //   c = e^{x/2} a + h/2 phi1(x/2) (2 N(b) - N(u))
  //   u+ = e^x u + h [f1 N(u) + 2 f2 (N(a) + N(b)) + f3 N(c)],
  //   f1 = phi1 - 3 phi2 + 4 phi3, f2 = phi2 - 2 phi3, f3 = -phi2 + 4 phi3 at x.
  // At lambda = 0 (every q component) this is classical RK4. Four forward_dynamics calls.
  // `start` holds J(q0), z(0) = nu_r and the damping rates there; exponential_coefficients
  // gives the per-axis coefficients, exponential_rk4_stages (exponential_rk4.h) the stages.
  void exponential_rk4(const ThrustVector& tau, const Eigen::Vector3d& v_c_w, double h,
                       const SubstepStart& start) {
    const SubstepEnd<double> end = exponential_rk4_stages(
        exponential_coefficients(start.rates, h), start.frame, state_.q, state_.qdot, start.nu_r,
        v_c_w, [&](const Vector6& q, bool first, const Vector6& qdot, Vector6* qddot) {
          acceleration(q, first ? &start.frame : nullptr, qdot, v_c_w, tau, qddot);
        });
    state_.q = end.q;
    state_.qdot = end.qdot;
  }

  Params params_;
  typename Model::PreparedParams prepared_;  // params_ and what derives from them alone
  BodyDamping damping_;                      // params_' body damping (damping_only coupling)
  PlantSettings settings_;
  PlantState state_;
  AttitudeFrame frame_;  // attitude_frame(state_.q)
  std::int64_t step_count_ = 0;
  std::int64_t substep_count_ = 0;
  int substeps_ = 1;
  SubstepStart start_;           // begin_step's
  double peak_stiffness_ = 0.0;  // see peak_stiffness()
  double bound_ = 1.0;           // effective_stiffness_bound(settings_)
};

}  // namespace remora
