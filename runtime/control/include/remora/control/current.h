// Water current: first-order Gauss–Markov speed along a fixed world direction (equations.md §3,
// paper §2.3, eqs. (27)–(31)).
//
// Runtime code: links Eigen and fmt only.
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace remora {

/// How the current enters the equations of motion (docs/closed-loop.md, "Current coupling").
enum class CurrentCoupling {
  /// Eq. (29) as written: every velocity-dependent term, Coriolis and centripetal (rigid body
  /// and added mass: the Munk moment) as well as damping, sees qdot_r = qdot - [v_c_w; 0].
  relative,
  /// The damping D(nu_r) nu_r sees qdot_r; the Coriolis and centripetal terms see qdot.
  damping_only,
};

/// "relative" or "damping_only".
[[nodiscard]] constexpr const char* to_string(CurrentCoupling coupling) noexcept {
  return coupling == CurrentCoupling::damping_only ? "damping_only" : "relative";
}

struct CurrentParams {
  /// How the white noise w of eq. (30) is discretised.
  enum class Noise {
    /// Spec §3: w ~ N(w_mean, w_std^2) drawn once per step and held over it (zero-order hold).
    /// The statistics of Vc then depend on the step h (see GaussMarkovCurrent).
    per_step_hold,
    /// w is continuous white noise of mean w_mean and spectral intensity w_std^2; Vc is the
    /// exactly discretised Ornstein–Uhlenbeck process, whose statistics do not depend on h.
    white_noise_consistent,
  };

  double mu_c = 1.0;    // [1/s] > 0: inverse time constant of eq. (30)
  double w_mean = 1.0;  // [m/s^2] mean of w; the mean speed is w_mean / mu_c
  double w_std = 0.5;   // >= 0: per_step_hold: std of each sample of w [m/s^2];
                        //       white_noise_consistent: sqrt of the intensity [m/s^(3/2)]
  Eigen::Vector3d direction_w = Eigen::Vector3d(1.0, 1.0, 0.0);  // world (NED), normalised
  double initial_speed = 0.0;                                    // [m/s] Vc at switch-on
  double switch_on_time = 0.0;  // [s] the current is zero before this time
  Noise noise = Noise::per_step_hold;
  std::uint64_t seed = 1;  // seeds std::mt19937_64
  bool enabled = true;     // false: v_c = 0 always, nothing is drawn
  /// How the plant's equations see it (the plant's setting; the current itself ignores it).
  CurrentCoupling coupling = CurrentCoupling::relative;
};

/// Stationary standard deviation [m/s] of Vc for step h [s] > 0 (derivation in current.cpp):
/// per_step_hold: (w_std / mu_c) sqrt(tanh(mu_c h / 2)), about w_std sqrt(h / (2 mu_c)) for small
/// h; white_noise_consistent: w_std / sqrt(2 mu_c), for every h. The stationary mean is
/// w_mean / mu_c in both cases.
/// @param params the current's parameters (mu_c, w_std, the noise's discretisation).
/// @param h the step [s] > 0.
/// @return the stationary standard deviation of Vc [m/s].
[[nodiscard]] double stationary_speed_std(const CurrentParams& params, double h) noexcept;

/// The current of equations.md §3: v_c = Vc d (world frame, zero angular part, eq. 27), with the
/// speed Vc obeying Vc_dot + mu_c Vc = w (eq. 30) and d the unit direction (so |v_c| = |Vc|,
/// equations.md §3; the paper's un-normalised [1 1 0] Vc is an erratum). Vc is a signed scalar:
/// with a large w_std it can go negative, i.e. the current reverses along d.
///
/// Stationary statistics of the per-step hold of equations.md §3 (derived in current.cpp): mean
/// w_mean / mu_c = 1 m/s and std (w_std / mu_c) sqrt(tanh(mu_c h / 2)) ≈ w_std sqrt(h / (2 mu_c))
/// = 0.0112 m/s at h = 1 ms with the defaults: practically a steady 1 m/s current. Use
/// Noise::white_noise_consistent for fluctuations that do not vanish as h -> 0 (0.354 m/s).
///
/// Switch-on: a step is "on" when its midpoint t + h/2 is at or after switch_on_time (so that
/// round-off in an accumulated t cannot shift the switch by a step). Before the first "on" step
/// update() returns zero, the state does not evolve and nothing is drawn from the generator;
/// at that step Vc starts from initial_speed. Hence the sequence after switch-on does not depend
/// on switch_on_time. The same params (seed) give the same sequence for a given standard library
/// (std::mt19937_64 is fully specified, std::normal_distribution is implementation-defined).
class GaussMarkovCurrent {
 public:
  /// A current that is off until switch_on_time, its generator seeded from params.seed.
  /// @param params eq. (30)'s mu_c, w_mean, w_std, the direction d, the switch-on time and seed.
  /// @throws std::invalid_argument naming the field and value when mu_c is not finite and > 0,
  ///   w_mean is not finite, w_std is not finite and >= 0, direction_w is not finite or is zero,
  ///   initial_speed or switch_on_time is not finite.
  explicit GaussMarkovCurrent(const CurrentParams& params);

  /// Back to the state after construction: off, Vc = 0, generator re-seeded.
  void reset();

  /// The current v_c [m/s], world frame, to hold over the step [t, t + h) (t [s], h [s] > 0),
  /// i.e. Vc(t) d; then advances Vc to t + h. Exact discretisation of eq. (30), see current.cpp.
  /// No heap allocation.
  /// @param t the step's start [s].
  /// @param h the step [s] > 0.
  /// @return v_c [m/s], world frame (zero while off).
  /// @throws std::invalid_argument if t is not finite or h not finite and > 0.
  [[nodiscard]] Eigen::Vector3d update(double t, double h);

  /// Vc [m/s] at the end of the last step (0 while off).
  double speed() const noexcept { return speed_; }
  /// Whether the current has been switched on.
  bool switched_on() const noexcept { return switched_on_; }
  /// The unit direction d, world frame.
  const Eigen::Vector3d& direction_w() const noexcept { return direction_w_; }
  const CurrentParams& params() const noexcept { return params_; }

 private:
  CurrentParams params_;
  Eigen::Vector3d direction_w_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> standard_normal_{0.0, 1.0};
  double speed_ = 0.0;
  bool switched_on_ = false;
};

}  // namespace remora
