// The velocity controller of equations.md §4 (paper §3): feedback linearisation, eq. (43) with its
// typo fixed, plus the auxiliary sliding-mode law (46). One implementation serves three
// controllers: adaptive gains, eq. (47) (ASMC, Table 2), and fixed gains, eqs. (80)–(81) (SMC,
// CTC-PD).
//
// Runtime code: links the generated model, Eigen and fmt only.
#pragma once

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>

#include "remora/control/allocation.h"
#include "remora/control/damping_feedforward.h"
#include "remora/control/finite.h"
#include "remora/control/kinematics.h"
#include "remora/control/model_trig.h"

namespace remora {

/// Gains of eqs. (41), (46), (47). Every value must be finite.
struct SlidingModeGains {
  double lambda = 1.0;                // lambda [1/s] > 0: sigma = edot + lambda e (eq. 41)
  Vector6 K2 = Vector6::Ones();       // K2_i >= 0 [1/s]: linear term of eq. (46)
  bool adaptive = true;               // true: K(t) by eq. (47); false: K = K_fixed
  Vector6 K_fixed = Vector6::Zero();  // K_i >= 0, used when !adaptive
  double K_min = 0.01;                // K_min > 0: floor and initial value of K(t) (eq. 47)
  double k_alpha = 16.0;              // k_alpha > 0 [1/s]: adaptation rate (eq. 47)
  double mu = 0.01;                   // mu > 0: sliding-mode threshold on |sigma_i| (eq. 47)

  /// ASMC, Table 2: K_min = 0.01, K2 = 1, k_alpha = 16, lambda = 1, mu = 0.01.
  static SlidingModeGains asmc() { return SlidingModeGains{}; }
  /// SMC, eq. (80): fixed K = 25, K2 = 1.
  static SlidingModeGains smc() {
    SlidingModeGains gains;
    gains.adaptive = false;
    gains.K_fixed = Vector6::Constant(25.0);
    gains.K2 = Vector6::Ones();
    return gains;
  }
  /// CTC-PD, eq. (81): fixed K = 0, K2 = 30.
  static SlidingModeGains pd() {
    SlidingModeGains gains;
    gains.adaptive = false;
    gains.K_fixed = Vector6::Zero();
    gains.K2 = Vector6::Constant(30.0);
    return gains;
  }
};

/// Checks a controller's gains.
/// @param gains the gains of eqs. (41), (46), (47).
/// @throws std::invalid_argument naming the field and value, e.g.
///   "controller: gains.k_alpha must be finite and > 0, got nan".
inline void validate(const SlidingModeGains& gains) {
  const auto positive = [](const char* field, double value) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw std::invalid_argument(
          fmt::format("controller: gains.{} must be finite and > 0, got {}", field, value));
    }
  };
  const auto non_negative = [](const char* field, const Vector6& value) {
    for (int i = 0; i < 6; ++i) {
      if (!(std::isfinite(value(i)) && value(i) >= 0.0)) {
        throw std::invalid_argument(fmt::format(
            "controller: gains.{}({}) must be finite and >= 0, got {}", field, i, value(i)));
      }
    }
  };
  positive("lambda", gains.lambda);
  positive("K_min", gains.K_min);
  positive("k_alpha", gains.k_alpha);
  positive("mu", gains.mu);
  non_negative("K2", gains.K2);
  non_negative("K_fixed", gains.K_fixed);
}

/// sign(x) in {-1, 0, 1}.
[[nodiscard]] inline double sign(double x) noexcept {
  return static_cast<double>((x > 0.0) - (x < 0.0));
}

/// Auxiliary control, equations.md §4, paper eq. (46):
/// u_a,i = -K_i |sigma_i|^(1/2) sign(sigma_i) - K2_i sigma_i.
/// @param K the switching gains (eq. 47's adapted K, or the fixed ones).
/// @param K2 the linear gains.
/// @param sigma the sliding variable of eq. (41) [m/s, rad/s].
/// @return u_a [m/s², rad/s²].
[[nodiscard]] inline Vector6 auxiliary_control(const Vector6& K, const Vector6& K2,
                                               const Vector6& sigma) noexcept {
  Vector6 u_a;
  for (int i = 0; i < 6; ++i) {
    u_a(i) = -K(i) * std::sqrt(std::abs(sigma(i))) * sign(sigma(i)) - K2(i) * sigma(i);
  }
  return u_a;
}

/// One explicit-Euler step dt [s] of the adaptation law, equations.md §4, paper eq. (47):
///   Kdot_i = k_alpha sign(|sigma_i| - mu)  if K_i > K_min,
///   Kdot_i = K_min                          otherwise,
/// then K_i = max(K_i, K_min). The clamp (equations.md §4): in discrete time one decreasing step
/// removes dt k_alpha (0.016 at 1 kHz), which carries K from just above K_min to below it — even
/// below zero, a negative gain the paper forbids ("null values are prohibited") that the floor
/// branch Kdot = K_min would need seconds to undo. With the clamp K >= K_min always; at the floor
/// the law itself then alternates K_min and K_min (1 + dt) while |sigma_i| < mu.
///
/// Anti-windup, `actuators_saturated` true: Kdot_i = min(Kdot_i, 0) for every i —
/// conditional integration. While the allocation is clipped (a thruster at max_forward or
/// max_reverse), a larger K cannot produce more thrust in the clipped direction; it only winds
/// up, and the wound-up gain then overshoots and chatters when the thrusters come off their
/// limits. So K stops growing while saturated, and may still decrease (|sigma_i| < mu): the
/// adaptation keeps doing what it does in the sliding mode. Applied to all six gains, not per
/// axis: one clipped thruster distorts the whole wrench S tau (the allocation couples the axes),
/// so no axis can tell that more gain would be realised.
/// @param K the gains before the step.
/// @param sigma this step's sliding variable [m/s, rad/s].
/// @param gains k_alpha, mu and K_min of eq. (47).
/// @param dt the step [s].
/// @param actuators_saturated whether the last command was clipped (anti-windup).
/// @return the gains after the step, each >= K_min.
[[nodiscard]] inline Vector6 adaptation_step(const Vector6& K, const Vector6& sigma,
                                             const SlidingModeGains& gains, double dt,
                                             bool actuators_saturated = false) noexcept {
  Vector6 K_next;
  for (int i = 0; i < 6; ++i) {
    double K_dot =
        K(i) > gains.K_min ? gains.k_alpha * sign(std::abs(sigma(i)) - gains.mu) : gains.K_min;
    if (actuators_saturated) K_dot = std::min(K_dot, 0.0);  // anti-windup: no growth
    K_next(i) = std::max(K(i) + dt * K_dot, gains.K_min);   // equations.md §4: clamp K_i >= K_min
  }
  return K_next;
}

/// Everything one controller step computed (all at the measured state of this step).
template <class Model>
struct ControllerOutput {
  typename Model::ThrustVector tau = Model::ThrustVector::Zero();  // [N], kThrusterNames order
  Vector6 sigma = Vector6::Zero();    // sliding variable, eq. (41) [m/s, rad/s]
  Vector6 K = Vector6::Zero();        // gains used for u_a in this step (before adaptation)
  Vector6 e = Vector6::Zero();        // q - x_d, eq. (40) [m, rad]
  Vector6 qdot_d = Vector6::Zero();   // desired generalized velocity [m/s, rad/s]
  Vector6 qddot_d = Vector6::Zero();  // its time derivative, V_d held [m/s^2, rad/s^2]
  Vector6 u_a = Vector6::Zero();      // auxiliary control, eq. (46) [m/s^2, rad/s^2]
};

/// Names of the six generalized force (wrench) directions, body frame.
inline constexpr std::array<const char*, 6> kWrenchAxisNames = {"surge", "sway",  "heave",
                                                                "roll",  "pitch", "yaw"};

/// A body wrench axis the allocation cannot produce, with the norm of its projection on the
/// null space of B^T (1: entirely lost; an axis is listed when it exceeds 0.1).
struct LostAxis {
  const char* name = "";  // one of kWrenchAxisNames
  double projection = 0.0;
};

/// Which current the law's H of eq. (43) sees (docs/closed-loop.md, "Current feed-forward").
enum class CurrentFeedforward {
  none,      // the paper's: H(q, qdot), no current (the controller does not know it)
  measured,  // H(q, qdot - [v_c_w; 0]) with the current set_measured_current() gives (a DVL's)
};

/// "none" or "measured".
[[nodiscard]] constexpr const char* to_string(CurrentFeedforward c) noexcept {
  return c == CurrentFeedforward::measured ? "measured" : "none";
}

/// The allocation the controller uses (after set_failed_thrusters: the working thrusters').
struct AllocationStatus {
  int rank = 6;                // rank of B with the failed columns zeroed
  std::vector<LostAxis> lost;  // empty when rank == 6
  std::string message;         // empty when rank == 6; names the failed thrusters and axes
  bool full_rank() const noexcept { return rank == 6; }
};

/// The sliding-mode velocity controller of equations.md §4 on the NOMINAL model:
///   qdot_d  = [A^T [u_d v_d w_d]; W^{-1} [p_d q_d r_d]] at the measured attitude (exact map);
///   qddot_d = [d/dt(A^T) [u_d v_d w_d]; d/dt(W^{-1}) [p_d q_d r_d]] along the measured Euler
///             rates, V_d held (a jump of the command is a jump of qdot_d, not differentiated);
///   e = q - x_d, sigma = (qdot - qdot_d) + lambda e                     (eqs. 40–41);
///   u_a by eq. (46) with the current K;
///   tau = S^+ (M (qddot_d - lambda (qdot - qdot_d) + u_a) + H(q, qdot))  (eq. 43, typo fixed),
/// M, H nominal, measured qdot, zero current (the controller does not know it; or, with
/// CurrentFeedforward::measured, the current it is given).
///
/// Order within update(): compute this step's qdot_d, e, sigma, u_a (with the current K) and
/// tau; then adapt K (eq. 47, explicit Euler, clamped); then advance the desired trajectory
/// x_d += dt qdot_d (explicit Euler). So x_d(t_k) = x(0) + sum_{j<k} dt qdot_d(t_j).
///
/// Allocation: S(q) = J(q)^T B with B = S(q = 0) constant (J(0) = I) and J invertible; for B of
/// full row rank (CD)^+ = D^+ C^+ (C = J^T full column rank, D = B full row rank) gives
/// S^+ = B^+ J^{-T}, J^{-T} = blockdiag(A, W^{-T}). B^+ is computed once (complete orthogonal
/// decomposition); each step applies the analytic J^{-T}.
///
/// Anti-windup: set_actuators_saturated(true), or update(..., saturated = true), makes
/// the next adaptation step(s) use Kdot_i = min(Kdot_i, 0) (see adaptation_step: conditional
/// integration — a growing K cannot produce more thrust once the allocation is clipped).
///
/// Reconfiguration: set_failed_thrusters(mask) zeroes the failed columns of B and
/// recomputes B^+ (complete orthogonal decomposition, same rank threshold). While the working
/// thrusters span the six wrench axes (rank 6) B^+ is again the exact right inverse of minimum
/// norm, and the failed thrusters get zero command. When they do not, the controller does not
/// throw: it keeps the pseudo-inverse of the reduced B — the least-squares allocation of the body
/// wrench, of minimum norm — and reports the rank and the lost axes (allocation_status()). (With
/// B rank-deficient, B^+ J^{-T} is the least-squares allocation in the body frame, no longer the
/// Moore–Penrose inverse of S(q); the body wrench is what the thrusters produce, so it is the
/// one kept.) Reconfiguration allocates (the decomposition, the message): it is an event, not
/// the per-step path.
template <class Model>
class SlidingModeController {
 public:
  using Params = typename Model::Params;
  using ThrustVector = typename Model::ThrustVector;
  using InputMatrix = typename Model::InputMatrix;
  static constexpr int kNumThrusters = Model::num_thrusters;
  using AllocationPseudoInverse = Eigen::Matrix<double, kNumThrusters, 6>;
  using ThrusterMask = std::bitset<static_cast<std::size_t>(kNumThrusters)>;

  /// Rank threshold of the decomposition of B: pivots (about the singular values) below this
  /// fraction of the largest count as lost rank.
  static constexpr double kRankThreshold = kAllocationRankThreshold;

  /// A controller at t = 0.
  /// @param nominal the controller's model (eq. 43's M and H, and B = S(0)).
  /// @param gains the gains of eqs. (41), (46), (47).
  /// @param q0 the initial pose [m, rad]: x_d(0) = q0.
  /// @throws std::invalid_argument for invalid gains (see validate), a non-finite q0, or an
  ///   allocation B = S(0) without rank 6 (naming the wrench directions the thrusters cannot
  ///   produce).
  SlidingModeController(const Params& nominal, const SlidingModeGains& gains, const Vector6& q0)
      : params_(nominal), gains_(gains), damping_(body_damping(nominal)) {
    validate(gains_);
    Model::input_matrix(params_, Vector6::Zero(), &B_);  // B = S(0), since J(0) = I
    if (!B_.allFinite()) {
      throw std::invalid_argument("controller: the allocation matrix B = S(q = 0) is not finite");
    }
    const AllocationInverse<kNumThrusters> allocation = allocation_inverse(B_, kRankThreshold);
    if (allocation.rank < 6) throw std::invalid_argument(rank_message(B_, allocation.rank));
    B_pinv_ = allocation.pseudo_inverse;
    B_active_ = B_;
    reset(q0);
  }

  /// Back to t = 0: x_d = q0, K = K_min (adaptive) or K_fixed.
  /// @param q0 the pose to start from [m, rad].
  /// @throws std::invalid_argument if q0 is not finite.
  void reset(const Vector6& q0) {
    if (!q0.allFinite()) {
      throw std::invalid_argument("controller: q0 must be finite");
    }
    x_d_ = q0;
    K_ = gains_.adaptive ? Vector6::Constant(gains_.K_min) : gains_.K_fixed;
    output_ = ControllerOutput<Model>{};
    output_.K = K_;
    step_count_ = 0;
    actuators_saturated_ = false;
  }

  /// What the law feeds forward of the damping (damping_feedforward.h): nominal, the paper's,
  /// by default; passive, reference or saturated replace the nominal d_n(nu) of H in the
  /// commanded body wrench (guaranteed is a Params scaling, the caller's).
  /// @param form the damping feed-forward form.
  /// @param delta the saturated form's margin [m/s, rad/s].
  /// @throws std::invalid_argument for a delta that is negative or not finite.
  void set_damping_feedforward(DampingFeedforward form,
                               double delta = kDefaultDampingSaturationMargin) {
    if (!(delta >= 0.0) || !std::isfinite(delta))
      throw std::invalid_argument(
          "controller: the damping saturation margin must be finite and "
          ">= 0");
    damping_form_ = form;
    damping_margin_delta_ = delta;
  }
  [[nodiscard]] DampingFeedforward damping_feedforward() const noexcept { return damping_form_; }

  /// Which current eq. (43)'s H sees: none (the paper's, by default) or measured, the last
  /// set_measured_current(). With measured, the damping forms' measured body velocity nu is the
  /// one relative to the water, J (qdot - [v_c_w; 0]), as in H.
  void set_current_feedforward(CurrentFeedforward form) noexcept { current_form_ = form; }
  [[nodiscard]] CurrentFeedforward current_feedforward() const noexcept { return current_form_; }
  /// The current the next update()s feed forward under CurrentFeedforward::measured (zero until
  /// set; ignored under none).
  /// @param v_c_w the measured water current, world frame [m/s].
  /// @throws std::invalid_argument for a non-finite current.
  void set_measured_current(const Eigen::Vector3d& v_c_w) {
    if (!v_c_w.allFinite())
      throw std::invalid_argument("controller: the measured current must be finite");
    measured_current_ = v_c_w;
  }

  /// Anti-windup input: whether the actuators are saturated (the last command was clipped). The
  /// next update()s adapt K with Kdot_i = min(Kdot_i, 0) while it is true. reset() clears it;
  /// set_failed_thrusters() does not.
  void set_actuators_saturated(bool saturated) noexcept { actuators_saturated_ = saturated; }
  bool actuators_saturated() const noexcept { return actuators_saturated_; }

  /// Reconfiguration: the thrusters set in `failed` give no thrust; zeroes their columns of B and
  /// recomputes B^+ (complete orthogonal decomposition, threshold kRankThreshold). An empty mask
  /// restores the full allocation. Never throws for a rank loss: returns (and keeps, see
  /// allocation_status()) the rank and the wrench axes the working thrusters cannot produce.
  /// Allocates (decomposition, message); not for the per-step path.
  /// @param failed the thrusters that give no thrust (kThrusterNames order).
  /// @param thruster_names optional, kThrusterNames order: name the failed thrusters in the
  ///   message (otherwise their indices).
  /// @return the allocation now in use: its rank, the lost axes and a message when rank < 6.
  const AllocationStatus& set_failed_thrusters(
      const ThrusterMask& failed, const std::vector<std::string>& thruster_names = {}) {
    failed_ = failed;
    B_active_ = B_;
    for (int j = 0; j < kNumThrusters; ++j)
      if (failed_[static_cast<std::size_t>(j)]) B_active_.col(j).setZero();
    const AllocationInverse<kNumThrusters> allocation =
        allocation_inverse(B_active_, kRankThreshold);
    const auto rank = static_cast<int>(allocation.rank);
    B_pinv_ = allocation.pseudo_inverse;
    status_ = AllocationStatus{};
    status_.rank = rank;
    if (rank < 6) {
      status_.lost = lost_axes(B_active_, rank);
      std::string names;
      const bool named = thruster_names.size() == static_cast<std::size_t>(kNumThrusters);
      for (int j = 0; j < kNumThrusters; ++j) {
        const auto index = static_cast<std::size_t>(j);
        if (!failed_[index]) continue;
        names += (names.empty() ? "" : ", ") +
                 (named ? "'" + thruster_names[index] + "'" : std::to_string(j));
      }
      status_.message = fmt::format(
          "controller: with thruster(s) {} failed, the allocation of '{}' has rank {} (< 6): the "
          "remaining thrusters cannot produce {} (projection of each body wrench axis on the null "
          "space of B^T); the allocation is the least-squares one of the remaining thrusters",
          names, Model::name, rank, format_lost(status_.lost));
    }
    return status_;
  }
  const ThrusterMask& failed_thrusters() const noexcept { return failed_; }
  /// The allocation in use: rank 6 until a reconfiguration loses rank.
  const AllocationStatus& allocation_status() const noexcept { return status_; }
  /// B with the failed thrusters' columns zeroed (= allocation() when none failed).
  const InputMatrix& active_allocation() const noexcept { return B_active_; }

  /// One control step at the measured q [m, rad], qdot [m/s, rad/s], with the commanded body
  /// velocity V_d = [u v w p q r] [m/s, rad/s] (eq. 37), held over the step of dt [s] > 0.
  /// No heap allocation (except when throwing).
  /// @param q the measured pose [m, rad].
  /// @param qdot the measured rates [m/s, rad/s].
  /// @param V_d the commanded body velocity [m/s, rad/s].
  /// @param dt the step [s].
  /// @param actuators_saturated the anti-windup input (set_actuators_saturated).
  /// @return tau [N] and the internals (valid until the next update or reset).
  /// @throws std::invalid_argument for non-finite input, dt not finite and > 0, or
  ///   |theta| >= pi/2.
  [[nodiscard]] const ControllerOutput<Model>& update(const Vector6& q, const Vector6& qdot,
                                                      const Vector6& V_d, double dt,
                                                      bool actuators_saturated) {
    set_actuators_saturated(actuators_saturated);
    return update(q, qdot, V_d, dt);
  }

  /// The same, with the anti-windup input as last set (set_actuators_saturated; false after
  /// construction and reset()).
  [[nodiscard]] const ControllerOutput<Model>& update(const Vector6& q, const Vector6& qdot,
                                                      const Vector6& V_d, double dt) {
    return update(q, qdot, V_d, dt, attitude_frame(q));  // one sincos per angle for the step
  }

  /// The same, with frame = attitude_frame(q) from a caller that has it already (a plant's
  /// Plant::frame() at the q it measures): A, W, W^-1 and the sines and cosines the step reads.
  /// Not checked against q.
  [[nodiscard]] const ControllerOutput<Model>& update(const Vector6& q, const Vector6& qdot,
                                                      const Vector6& V_d, double dt,
                                                      const AttitudeFrame& frame) {
    check_input(q, qdot, V_d, dt);
    const Eigen::Matrix3d& A = frame.A;
    const Eigen::Matrix3d& W_inv = frame.W_inv;
    const Eigen::Vector3d euler_rates = qdot.tail<3>();
    const Eigen::Vector3d v_d_b = V_d.head<3>();
    const Eigen::Vector3d omega_d_b = V_d.tail<3>();

    ControllerOutput<Model>& out = output_;
    // equations.md §4, paper eqs. (38)–(39) with the exact angular map.
    out.qdot_d.template head<3>() = A.transpose() * v_d_b;
    out.qdot_d.template tail<3>() = W_inv * omega_d_b;
    // d/dt qdot_d with V_d held, along the measured rates.
    out.qddot_d.template head<3>() = rotation_body_to_world_derivative(frame, euler_rates) * v_d_b;
    out.qddot_d.template tail<3>() =
        angular_rate_map_inverse_derivative(frame, qdot(4), qdot(5)) * omega_d_b;

    out.e = q - x_d_;  // paper eq. (40)
    const Vector6 e_dot = qdot - out.qdot_d;
    out.sigma = e_dot + gains_.lambda * out.e;  // paper eq. (41)
    out.K = K_;
    out.u_a = auxiliary_control(K_, gains_.K2, out.sigma);  // equations.md §4, paper eq. (46)

    // equations.md §4, paper eq. (43) with the typo fixed: Q = M a + H, nominal M, H, measured
    // qdot, no current (or the measured one), a = qddot_d - lambda e_dot + u_a; the generated
    // inverse dynamics, without S.
    const Vector6 a = out.qddot_d - gains_.lambda * e_dot + out.u_a;
    const Eigen::Vector3d v_c_w =
        current_form_ == CurrentFeedforward::measured ? measured_current_ : Eigen::Vector3d::Zero();
    Vector6 Q;
    inverse_dynamics_in_frame<Model>(params_, q, frame, qdot, v_c_w, a, &Q);
    // S^+ Q = B^+ J^{-T} Q, J^{-T} = blockdiag(A, W^{-T}).
    Vector6 wrench_b;
    wrench_b.head<3>() = A * Q.head<3>();
    wrench_b.tail<3>() = W_inv.transpose() * Q.tail<3>();
    if (damping_form_ != DampingFeedforward::nominal &&
        damping_form_ != DampingFeedforward::guaranteed) {
      Vector6 qdot_r = qdot;  // what H's damping sees
      qdot_r.head<3>() -= v_c_w;
      wrench_b += body_damping_correction(damping_form_, damping_, frame.to_body(qdot_r),
                                          frame.to_body(out.sigma), V_d, damping_margin_delta_);
    }
    out.tau = B_pinv_ * wrench_b;

    // equations.md §4, paper eq. (47): after u_a, with this step's sigma; fixed gains never change.
    if (gains_.adaptive) K_ = adaptation_step(K_, out.sigma, gains_, dt, actuators_saturated_);
    x_d_ += dt * out.qdot_d;  // x_d(t + dt) = x_d(t) + dt qdot_d(t)
    ++step_count_;
    return out;
  }

  /// S(q)^+ = B^+ J(q)^{-T} [1/N units of tau per generalized force], the structured
  /// pseudo-inverse update() applies (exposed for tests). Singular at theta = ±pi/2.
  [[nodiscard]] AllocationPseudoInverse input_matrix_pseudo_inverse(const Vector6& q) const {
    return B_pinv_ * jacobian_inverse_transpose(q);
  }

  const SlidingModeGains& gains() const noexcept { return gains_; }
  /// The gains the next update() will use.
  const Vector6& K() const noexcept { return K_; }
  /// The desired pose x_d at the next update() [m, rad].
  const Vector6& desired_pose() const noexcept { return x_d_; }
  /// B = S(q = 0), body allocation (force rows, then moment rows) [-, m].
  const InputMatrix& allocation() const noexcept { return B_; }
  /// B^+, computed at construction and at each set_failed_thrusters().
  const AllocationPseudoInverse& allocation_pseudo_inverse() const noexcept { return B_pinv_; }
  const Params& params() const noexcept { return params_.params(); }
  const ControllerOutput<Model>& output() const noexcept { return output_; }
  long long step_count() const noexcept { return step_count_; }

 private:
  static void check_input(const Vector6& q, const Vector6& qdot, const Vector6& V_d, double dt) {
    if (!(std::isfinite(dt) && dt > 0.0)) {
      throw std::invalid_argument(fmt::format("controller: dt must be finite and > 0, got {}", dt));
    }
    if (!(all_finite(q) && all_finite(qdot) && all_finite(V_d))) {
      throw std::invalid_argument("controller: q, qdot and V_d must be finite");
    }
    if (!(std::abs(q(4)) < kHalfPi)) {
      throw std::invalid_argument(
          fmt::format("controller: theta = {} rad is at or beyond the Euler singularity", q(4)));
    }
  }

  // The wrench directions in the null space of B^T: e_i with a projection on it > 0.1.
  static std::vector<LostAxis> lost_axes(const InputMatrix& B, Eigen::Index rank) {
    const Matrix6 U = allocation_left_singular_vectors(B);  // columns rank.. span null(B^T)
    std::vector<LostAxis> lost;
    for (int i = 0; i < 6; ++i) {
      const double projection = U.row(i).tail(6 - rank).norm();
      if (projection > 0.1)
        lost.push_back({kWrenchAxisNames[static_cast<std::size_t>(i)], projection});
    }
    return lost;
  }

  static std::string format_lost(const std::vector<LostAxis>& lost) {
    std::string text;
    for (const LostAxis& a : lost)
      text += fmt::format("{}{} ({:.2f})", text.empty() ? "" : ", ", a.name, a.projection);
    return text;
  }

  // Names the wrench directions in the null space of B^T: e_i with a projection on it > 0.1.
  static std::string rank_message(const InputMatrix& B, Eigen::Index rank) {
    return fmt::format(
        "controller: the allocation matrix B = S(q = 0) of '{}' has rank {} (< 6): the "
        "thrusters cannot produce {} (projection of each body wrench axis on the null space of "
        "B^T)",
        Model::name, rank, format_lost(lost_axes(B, rank)));
  }

  typename Model::PreparedParams params_;  // nominal, with what derives from them alone
  SlidingModeGains gains_;
  BodyDamping damping_;  // the nominal body damping, for the damping feed-forward forms
  DampingFeedforward damping_form_ = DampingFeedforward::nominal;
  double damping_margin_delta_ = kDefaultDampingSaturationMargin;
  CurrentFeedforward current_form_ = CurrentFeedforward::none;
  Eigen::Vector3d measured_current_ = Eigen::Vector3d::Zero();
  InputMatrix B_;
  InputMatrix B_active_;  // B with the failed columns zeroed
  AllocationPseudoInverse B_pinv_;
  ThrusterMask failed_;
  AllocationStatus status_;
  bool actuators_saturated_ = false;
  Vector6 x_d_ = Vector6::Zero();
  Vector6 K_ = Vector6::Zero();
  ControllerOutput<Model> output_;
  long long step_count_ = 0;
};

}  // namespace remora
