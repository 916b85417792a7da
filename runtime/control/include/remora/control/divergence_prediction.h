// Whether a parameter draw makes the closed loop of eqs. (43)–(47) escape in finite time: a
// verdict before the run, from the draw's finite-escape rays, and an early warning during it,
// from the state's projection on those rays.
//
// The law. Eq. (43) commands the body wrench w = J^{-T}(M_c(q) a + H_c(q, qdot)) with the
// controller's (nominal) model, a = qddot_d − λ ė + u_a (eqs. 41, 46), through the controller's
// allocation: tau = B_c⁺ w. The plant, M_p qddot + H_p = J^T B_p tau, receives G w with
// G = B_p B_c⁺. At q = 0 (J = I) the closed loop is
//     qddot = P a + f(qdot),   P = M_p^{-1} G M_c,   f(qdot) = M_p^{-1} (G H_c − H_p)(qdot),
// with a = −(λ + K2) ė − K |σ|^{1/2} sign σ + (terms in e and the command). H is, in qdot, a
// constant (weight and buoyancy), a linear part (linear damping) and a part positively
// homogeneous of degree 2: Coriolis and added-mass terms C(ν)ν, quadratic damping D|ν|ν and the
// J̇ q̇ terms of the generalized mass. At high speed only that part of f counts: f₂(r s) = r² f₂(s)
// for r > 0, |s| = 1.
//
// Rays. A direction s with f₂(s) = μ s, μ > 0 (equivalently F(s) = μ M_p s with
// F = G H_c,2 − H_p,2) is a ray of finite escape: along it ṙ = μ r² − c r − K r^{1/2}, with
// c = sᵀ P diag(λ + K2) s the linear restoring rate of eq. (46) and K = sᵀ diag(K) s its
// super-twisting-like term, so a state with r = sᵀ qdot above the escape speed r* (the positive
// root of μ r² = c r + K r^{1/2}) reaches infinity in a time ~ 1/(μ r). The rays are the fixed
// points of the flow ṡ = f₂(s) − (sᵀ f₂(s)) s on the unit sphere; they are found by following that
// flow from the coordinate axes and a fixed set of other directions, then Newton's method. A
// start that sits on a fixed point by symmetry keeps it, so a ray found need not attract its
// neighbours. The diagonal special case s = e_i is damping_margin.h's criterion
// G_ii D_c,i > D_p,i.
//
// The frozen loop. Whether the run is kicked into a ray is decided by the closed loop above
// with q held at 0 and every axis free: ν̇ = f(ν, v_c) + P a, from rest, towards the commanded
// body velocity V_d, in the mean of the scenario's current (which only the plant sees, eq. 29;
// its Gauss–Markov mean of eqs. 30–31 from the switch-on time). It keeps the coupling between the
// axes (Coriolis terms, the off-diagonal G, the weight and buoyancy mismatch through G) and
// leaves out the kinematics, the current's fluctuation and later changes of the command.
//
// Verdict. `diverges`: the frozen loop escapes (|ν_i| passes `escape_limit` within `horizon`).
// `marginal`: it does not, but the draw has a ray about the roll or pitch axis (largest
// component of s) with μ above `growth_tolerance`: such a ray has an escape speed of
// 0.01–0.5 rad/s, so whether a route's turn or dive, or the current's fluctuation, kicks the run
// into it decides, which the frozen loop does not see. `survives`: neither.
//
// Early warning. Per step, for every ray, at the state's projection x = sᵀ ν (ν the body
// velocity): the balance of its growth against the restoring terms,
//     b = μ x² / (c x + K x^{1/2})        (b > 1: beyond the escape speed r*),
// and the push index φ = d / d*: d the push along the ray that the one-dimensional model
// ẋ = d + μ x|x| − c x − K |x|^{1/2} sign x needs to explain the measured ẋ (a backward
// difference, first-order filtered), d* = max_x (c x + K x^{1/2} − μ x²) the largest push under
// which that model still has a rest point (φ > 1: a saddle-node, the run is carried to r* even
// below it). The warning fires the first step max(b, φ) over the rays reaches a threshold (or,
// optionally, at the first step of a draw whose verdict is `diverges`).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "remora/control/allocation.h"
#include "remora/control/controller.h"
#include "remora/control/kinematics.h"
#include "remora/control/model_trig.h"

namespace remora {

enum class DivergenceVerdict { diverges, survives, marginal };

/// "diverges", "survives", "marginal".
[[nodiscard]] constexpr const char* to_string(DivergenceVerdict v) noexcept {
  switch (v) {
    case DivergenceVerdict::diverges: return "diverges";
    case DivergenceVerdict::survives: return "survives";
    case DivergenceVerdict::marginal: break;
  }
  return "marginal";
}

/// A direction of finite escape of the high-speed closed loop (see the top of this file).
struct EscapeRay {
  Vector6 direction = Vector6::Zero();  // s, |s| = 1, in qdot at q = 0 (= ν there)
  double growth = 0.0;                  // μ [1/m or 1/rad]: f₂(s) = μ s
  double restoring = 0.0;               // c = sᵀ P diag(λ + K2) s [1/s]
  double switching = 0.0;               // K = sᵀ diag(K) s at the start of the run
  double escape_speed = 0.0;            // r* [m/s or rad/s]
  double fold_push = 0.0;               // d*: the largest push with a rest point (see the top)
  int axis = -1;                        // argmax |s_i|, 0..5 (kWrenchAxisNames)
  /// Whether the ray is about the roll or pitch axis (entered only when the run is kicked).
  [[nodiscard]] bool attitude() const noexcept { return axis == 3 || axis == 4; }
};

struct DivergenceThresholds {
  /// Rays with μ at or below this do not count [1/m, 1/rad].
  double growth_tolerance = 1e-3;
};

/// The frozen loop's run (see the top of this file).
struct FrozenLoopSettings {
  double horizon = 3.0;                               // [s] after the current's switch-on
  double step = 1e-3;                                 // [s], explicit Euler
  double escape_limit = 50.0;                         // [m/s or rad/s] on max_i |ν_i|
  Eigen::Vector3d current = Eigen::Vector3d::Zero();  // mean current, world frame [m/s]
  double current_rate = 1.0;                          // μ_c of eq. (30) [1/s]
  double current_on = 0.0;                            // switch-on time [s]
};

struct FrozenLoop {
  bool escapes = false;
  double escape_time = std::numeric_limits<double>::infinity();  // [s]
  int axis = -1;      // argmax |ν_i| at the escape, else at the last step
  double peak = 0.0;  // max over the run of max_i |ν_i| while it did not escape
};

struct DivergencePrediction {
  DivergenceVerdict verdict = DivergenceVerdict::survives;
  std::vector<EscapeRay> rays;                    // μ > growth_tolerance, by decreasing μ
  Matrix6 allocation_gain = Matrix6::Identity();  // G = B_p B_c⁺
  FrozenLoop frozen;
  /// The largest μ of a ray about another axis and of one about roll or pitch (0: none).
  double translation_yaw_growth = 0.0, attitude_growth = 0.0;
  /// `diverges`: the frozen loop's escape axis; `marginal`: the axis of the fastest roll or
  /// pitch ray; `survives`: -1.
  int worst_axis = -1;
};

namespace detail {

/// The positive root of μ r² = c r + K r^{1/2} (Newton on x = r^{1/2}: μ x³ − c x − K = 0).
[[nodiscard]] inline double escape_speed(double mu, double c, double K) noexcept {
  if (!(mu > 0.0)) return std::numeric_limits<double>::infinity();
  double x = std::sqrt(std::max(c, 0.0) / mu) + std::cbrt(std::max(K, 0.0) / mu) + 1e-12;
  for (int i = 0; i < 60; ++i) {
    const double g = mu * x * x * x - c * x - K;
    const double dg = 3.0 * mu * x * x - c;
    if (!(dg > 0.0)) break;
    const double step = g / dg;
    x -= step;
    if (std::abs(step) <= 1e-14 * x) break;
  }
  return x * x;
}

/// max over r > 0 of c r + K r^{1/2} − μ r² (Newton on x = r^{1/2}: 2 c x + K − 4 μ x³ = 0):
/// under a constant push d along a ray, ẋ = d + μ x² − c x − K x^{1/2} has a rest point iff
/// d ≤ d* (a saddle-node beyond it).
[[nodiscard]] inline double fold_push(double mu, double c, double K) noexcept {
  if (!(mu > 0.0)) return std::numeric_limits<double>::infinity();
  double x =
      std::sqrt(std::max(c, 0.0) / (2.0 * mu)) + std::cbrt(std::max(K, 0.0) / (4.0 * mu)) + 1e-12;
  for (int i = 0; i < 60; ++i) {
    const double g = 2.0 * c * x + K - 4.0 * mu * x * x * x;
    const double dg = 2.0 * c - 12.0 * mu * x * x;
    if (!(dg < 0.0)) break;
    const double step = g / dg;
    x -= step;
    if (std::abs(step) <= 1e-14 * x) break;
  }
  return c * x * x + K * x - mu * x * x * x * x;
}

}  // namespace detail

/// The closed-loop field of a draw at q = 0: the mismatch acceleration
/// f(qdot) = M_p^{-1}(G H_c − H_p)(qdot), its degree-2 part f₂ and the restoring matrix P.
template <class Model>
class MismatchField {
 public:
  MismatchField(const typename Model::Params& controller_params,
                const typename Model::Params& plant)
      : controller_(controller_params), plant_(plant) {
    typename Model::InputMatrix B_c, B_p;
    const Vector6 q0 = Vector6::Zero();
    Model::input_matrix(controller_, q0, &B_c);  // S(0) = B: J(0) = I
    Model::input_matrix(plant_, q0, &B_p);
    G_ = B_p * allocation_inverse(B_c, kAllocationRankThreshold).pseudo_inverse;
    Matrix6 M_c, M_p;
    Model::mass_matrix(controller_, q0, &M_c);
    Model::mass_matrix(plant_, q0, &M_p);
    M_p_inverse_ = M_p.inverse();
    P_ = M_p_inverse_ * G_ * M_c;
    f0_ = (*this)(Vector6::Zero());
  }

  /// f(qdot) [m/s², rad/s²] in a current v_c (world frame = body frame at q = 0) [m/s], which
  /// only the plant sees (eq. 29; the controller's H has none).
  [[nodiscard]] Vector6 operator()(const Vector6& qdot,
                                   const Eigen::Vector3d& v_c = Eigen::Vector3d::Zero()) const {
    Vector6 H_c, H_p;
    const Vector6 q0 = Vector6::Zero();
    bias_vector_in_frame<Model>(controller_, q0, rest_, qdot, Eigen::Vector3d::Zero(), &H_c);
    bias_vector_in_frame<Model>(plant_, q0, rest_, qdot, v_c, &H_p);
    return M_p_inverse_ * (G_ * H_c - H_p);
  }
  /// f₂(s), from qdot = 0, s and 2s (f(r s) = f₀ + r f₁(s) + r² f₂(s) for r > 0).
  [[nodiscard]] Vector6 quadratic(const Vector6& s) const {
    return 0.5 * ((*this)(2.0 * s) - 2.0 * (*this)(s) + f0_);
  }
  [[nodiscard]] const Matrix6& allocation_gain() const noexcept { return G_; }
  [[nodiscard]] const Matrix6& restoring_map() const noexcept { return P_; }

 private:
  typename Model::PreparedParams controller_, plant_;
  AttitudeFrame rest_ = attitude_frame(Vector6::Zero());  // q = 0: J = I
  Matrix6 G_ = Matrix6::Identity(), P_ = Matrix6::Identity(), M_p_inverse_ = Matrix6::Identity();
  Vector6 f0_ = Vector6::Zero();
};

/// The stable rays of f₂ with μ > growth_tolerance: the flow ṡ = f₂(s) − (sᵀ f₂(s)) s on the unit
/// sphere followed from ±e_i and ±(e_i ± e_j)/√2 until near a fixed point, then Newton's method
/// on f₂(s) = μ s, |s| = 1; duplicates merged.
/// @param f the draw's mismatch field at q = 0.
/// @param growth_tolerance rays with μ at or below it do not count [1/m, 1/rad].
/// @return the rays, by decreasing μ (restoring, switching, escape_speed and fold_push unset).
template <class Model>
[[nodiscard]] std::vector<EscapeRay> escape_rays(const MismatchField<Model>& f,
                                                 double growth_tolerance) {
  std::vector<Vector6> starts;
  starts.reserve(72);
  for (int i = 0; i < 6; ++i)
    for (double sign : {1.0, -1.0}) starts.emplace_back(sign * Vector6::Unit(i));
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j)
      for (double si : {1.0, -1.0})
        for (double sj : {1.0, -1.0})
          starts.emplace_back((si * Vector6::Unit(i) + sj * Vector6::Unit(j)) / std::sqrt(2.0));
  std::vector<EscapeRay> rays;
  const auto known = [&](const Vector6& s, double tolerance) {
    for (const EscapeRay& r : rays)
      if (r.direction.dot(s) > 1.0 - tolerance) return true;
    return false;
  };
  for (Vector6 s : starts) {
    // The flow, to 1e-4 of the scale of f₂.
    bool near = false;
    for (int it = 0; it < 400 && !near; ++it) {
      const Vector6 v = f.quadratic(s);
      const Vector6 tangent = v - s.dot(v) * s;
      const double scale = v.norm();
      if (!(scale > 0.0)) break;
      near = tangent.norm() <= 1e-4 * scale;
      if (!near) s = (s + (0.2 / scale) * tangent).normalized();
    }
    if (!near || known(s, 1e-6)) continue;
    // Newton on f₂(s) − μ s = 0, |s|² = 1 (the Jacobian of f₂ by forward differences).
    double mu = s.dot(f.quadratic(s));
    bool converged = false;
    for (int it = 0; it < 8 && !converged; ++it) {
      const Vector6 v = f.quadratic(s);
      Eigen::Matrix<double, 7, 1> residual;
      residual.head<6>() = v - mu * s;
      residual(6) = 0.5 * (s.squaredNorm() - 1.0);
      converged = residual.head<6>().norm() <= 1e-10 * v.norm();
      if (converged) break;
      Eigen::Matrix<double, 7, 7> jacobian = Eigen::Matrix<double, 7, 7>::Zero();
      constexpr double h = 1e-7;
      for (int j = 0; j < 6; ++j)
        jacobian.block<6, 1>(0, j) = (f.quadratic(s + h * Vector6::Unit(j)) - v) / h;
      jacobian.topLeftCorner<6, 6>() -= mu * Matrix6::Identity();
      jacobian.block<6, 1>(0, 6) = -s;
      jacobian.block<1, 6>(6, 0) = s.transpose();
      const Eigen::Matrix<double, 7, 1> step = jacobian.partialPivLu().solve(residual);
      if (!step.allFinite()) break;
      s -= step.head<6>();
      mu -= step(6);
      s.normalize();
    }
    if (!converged || !(mu > growth_tolerance) || known(s, 1e-6)) continue;
    EscapeRay ray;
    ray.direction = s;
    ray.growth = mu;
    s.cwiseAbs().maxCoeff(&ray.axis);
    rays.push_back(ray);
  }
  std::sort(rays.begin(), rays.end(),
            [](const EscapeRay& a, const EscapeRay& b) { return a.growth > b.growth; });
  return rays;
}

/// The frozen loop of a draw (see the top of this file).
/// @param f the draw's mismatch field at q = 0.
/// @param commanded_velocity the body velocity V_d the loop is driven towards [m/s, rad/s].
/// @param gains the law's gains (eqs. 41, 46, 47).
/// @param settings horizon, step, escape limit and the mean current.
/// @return whether, when and along which axis the loop escaped, else its peak speed.
template <class Model>
[[nodiscard]] FrozenLoop frozen_loop(const MismatchField<Model>& f,
                                     const Vector6& commanded_velocity,
                                     const SlidingModeGains& gains,
                                     const FrozenLoopSettings& settings = {}) {
  Vector6 nu = Vector6::Zero(), e = Vector6::Zero();
  Vector6 K = gains.adaptive ? Vector6::Constant(gains.K_min) : gains.K_fixed;
  FrozenLoop out;
  const long steps =
      static_cast<long>(std::llround((settings.horizon + settings.current_on) / settings.step));
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * settings.step - settings.current_on;
    const Eigen::Vector3d v_c =
        t > 0.0 ? Eigen::Vector3d((1.0 - std::exp(-settings.current_rate * t)) * settings.current)
                : Eigen::Vector3d::Zero();
    const Vector6 e_dot = nu - commanded_velocity;
    const Vector6 sigma = e_dot + gains.lambda * e;                                   // eq. (41)
    const Vector6 a = -gains.lambda * e_dot + auxiliary_control(K, gains.K2, sigma);  // (46)
    const Vector6 nu_dot = f(nu, v_c) + f.restoring_map() * a;
    if (gains.adaptive) K = adaptation_step(K, sigma, gains, settings.step);  // eq. (47)
    nu += settings.step * nu_dot;
    e += settings.step * e_dot;
    const double size = nu.cwiseAbs().maxCoeff(&out.axis);
    if (!(size < settings.escape_limit)) {
      out.escapes = true;
      out.escape_time = static_cast<double>(k + 1) * settings.step;
      return out;
    }
    out.peak = std::max(out.peak, size);
  }
  return out;
}

/// The verdict of a draw from its field `f` and the rays escape_rays(f, growth_tolerance) found
/// on it (they depend on the two models alone, not on the gains: a caller that runs one draw
/// under several laws finds them once, EscapeRayMemo).
/// @param f the draw's mismatch field at q = 0.
/// @param rays escape_rays(f, growth_tolerance).
/// @param gains the law's gains (eqs. 41, 46, 47).
/// @param commanded_velocity the body velocity V_d the run starts with [m/s, rad/s].
/// @param settings the frozen loop's (the scenario's mean current).
/// @return the verdict, the rays with their restoring terms and escape speeds, the frozen loop.
template <class Model>
[[nodiscard]] DivergencePrediction predict_divergence(const MismatchField<Model>& f,
                                                      std::vector<EscapeRay> rays,
                                                      const SlidingModeGains& gains,
                                                      const Vector6& commanded_velocity,
                                                      const FrozenLoopSettings& settings = {}) {
  DivergencePrediction p;
  p.allocation_gain = f.allocation_gain();
  p.rays = std::move(rays);
  const Vector6 K = gains.adaptive ? Vector6::Constant(gains.K_min) : gains.K_fixed;
  const Vector6 linear = Vector6::Constant(gains.lambda) + gains.K2;
  for (EscapeRay& r : p.rays) {
    const Vector6& s = r.direction;
    r.restoring = s.dot(f.restoring_map() * linear.cwiseProduct(s));
    r.switching = s.dot(K.cwiseProduct(s));
    r.escape_speed = detail::escape_speed(r.growth, r.restoring, r.switching);
    r.fold_push = detail::fold_push(r.growth, r.restoring, r.switching);
    if (r.attitude()) {
      if (r.growth > p.attitude_growth && p.worst_axis < 0) p.worst_axis = r.axis;
      p.attitude_growth = std::max(p.attitude_growth, r.growth);
    } else {
      p.translation_yaw_growth = std::max(p.translation_yaw_growth, r.growth);
    }
  }
  p.frozen = frozen_loop(f, commanded_velocity, gains, settings);
  if (p.frozen.escapes) {
    p.verdict = DivergenceVerdict::diverges;
    p.worst_axis = p.frozen.axis;
  } else {
    p.verdict = p.attitude_growth > 0.0 ? DivergenceVerdict::marginal : DivergenceVerdict::survives;
  }
  return p;
}

/// The verdict of a draw (see the top of this file).
/// @param controller_params the model the law feeds forward (eq. 43).
/// @param plant the draw's parameters.
/// @param gains the law's gains (eqs. 41, 46, 47).
/// @param commanded_velocity the body velocity V_d the run starts with [m/s, rad/s].
/// @param settings the frozen loop's (the scenario's mean current).
/// @param thresholds the growth below which a ray does not count.
/// @return the verdict, the rays with their restoring terms and escape speeds, the frozen loop.
template <class Model>
[[nodiscard]] DivergencePrediction predict_divergence(
    const typename Model::Params& controller_params, const typename Model::Params& plant,
    const SlidingModeGains& gains, const Vector6& commanded_velocity,
    const FrozenLoopSettings& settings = {}, const DivergenceThresholds& thresholds = {}) {
  const MismatchField<Model> f(controller_params, plant);
  return predict_divergence(f, escape_rays(f, thresholds.growth_tolerance), gains,
                            commanded_velocity, settings);
}

/// The rays of the last few draws' fields, by the two models' parameters (bit for bit): the
/// same rays escape_rays finds, without the search when a draw comes again under another law.
/// Not thread-safe: one per thread. Params that are not trivially copyable are never matched.
template <class Model>
class EscapeRayMemo {
 public:
  using Params = typename Model::Params;

  /// escape_rays(f, growth_tolerance), found again only for a draw not among the last four.
  /// @param controller_params the model the law feeds forward.
  /// @param plant the draw's parameters.
  /// @param f the field of (controller_params, plant).
  /// @param growth_tolerance as escape_rays takes it.
  /// @return the rays (valid until the memo finds a fifth draw's).
  [[nodiscard]] const std::vector<EscapeRay>& rays(const Params& controller_params,
                                                   const Params& plant,
                                                   const MismatchField<Model>& f,
                                                   double growth_tolerance) {
    for (const Entry& e : entries_)
      if (e.growth_tolerance == growth_tolerance && same(e.controller, controller_params) &&
          same(e.plant, plant))
        return e.rays;
    Entry& e = entries_[next_];
    next_ = (next_ + 1) % entries_.size();
    e = Entry{controller_params, plant, growth_tolerance, escape_rays(f, growth_tolerance)};
    return e.rays;
  }

 private:
  struct Entry {
    Params controller{}, plant{};
    double growth_tolerance = std::numeric_limits<double>::quiet_NaN();  // NaN: empty
    std::vector<EscapeRay> rays;
  };
  // Bit for bit, for Params that are plain bytes (a generated model's); others never match.
  static bool same(const Params& a, const Params& b) noexcept {
    if constexpr (std::is_trivially_copyable_v<Params>) {
      std::array<unsigned char, sizeof(Params)> x{}, y{};
      std::memcpy(x.data(), &a, sizeof(Params));
      std::memcpy(y.data(), &b, sizeof(Params));
      return x == y;
    } else {
      return false;
    }
  }
  std::array<Entry, 4> entries_{};
  std::size_t next_ = 0;
};

/// The early warning of a run (see the top of this file), updated once per step.
class DivergenceWarning {
 public:
  /// @param prediction the run's prediction (its rays, its verdict).
  /// @param threshold the index max(b, φ) at which the warning fires.
  /// @param push_time_constant the first-order filter of the push estimate [s].
  /// @param fire_on_verdict fire at the first update when the prediction's verdict is
  ///   `diverges` (the state then decides only the other draws).
  DivergenceWarning(const DivergencePrediction& prediction, double threshold,
                    double push_time_constant = 5e-3, bool fire_on_verdict = false)
      : rays_(prediction.rays),
        threshold_(threshold),
        tau_(push_time_constant),
        previous_(rays_.size(), 0.0),
        push_(rays_.size(), 0.0),
        fire_at_once_(fire_on_verdict && prediction.verdict == DivergenceVerdict::diverges) {}

  /// The state after a step.
  /// @param t the time [s].
  /// @param q the pose [m, rad].
  /// @param qdot the rates [m/s, rad/s].
  /// @return the time the warning fired [s], if it has.
  std::optional<double> update(double t, const Vector6& q, const Vector6& qdot) {
    return update_body(t, body_velocity(q, qdot));
  }

  /// The same from the body velocity, for a caller that has it (a plant's
  /// frame().to_body(qdot): the same value, without the sines and cosines of q again).
  /// @param t the time [s].
  /// @param nu the body velocity J(q) qdot [m/s, rad/s].
  /// @return the time the warning fired [s], if it has.
  std::optional<double> update_body(double t, const Vector6& nu) {
    const double dt = t - previous_time_;
    const bool rate = previous_time_ > -std::numeric_limits<double>::infinity() && dt > 0.0;
    balance_ = push_index_ = 0.0;
    ray_ = -1;
    for (std::size_t i = 0; i < rays_.size(); ++i) {
      const EscapeRay& r = rays_[i];
      const double x = r.direction.dot(nu);
      const double magnitude = std::abs(x);
      const double restoring = r.restoring * x + r.switching * std::sqrt(magnitude) * sign(x);
      if (rate) {
        const double d = (x - previous_[i]) / dt - (r.growth * x * magnitude - restoring);
        push_[i] += dt / (tau_ + dt) * (d - push_[i]);
      }
      previous_[i] = x;
      const double b = x > 0.0 ? r.growth * x * x / (restoring + 1e-300) : 0.0;
      const double phi = r.fold_push > 0.0 ? push_[i] / r.fold_push : 0.0;
      if (b > balance_) balance_ = b;
      if (phi > push_index_) push_index_ = phi;
      if (std::max(b, phi) >= index() && std::max(b, phi) > 0.0) ray_ = static_cast<int>(i);
    }
    previous_time_ = t;
    if (!fired_ && (fire_at_once_ || index() >= threshold_)) fired_ = t;
    return fired_;
  }

  [[nodiscard]] std::optional<double> fired() const noexcept { return fired_; }
  /// Of the last update, over the rays: the largest balance b, the largest push index φ, the
  /// warning's index max(b, φ), and the index in the prediction of the ray that gave it.
  [[nodiscard]] double balance() const noexcept { return balance_; }
  [[nodiscard]] double push() const noexcept { return push_index_; }
  [[nodiscard]] double index() const noexcept { return std::max(balance_, push_index_); }
  [[nodiscard]] int ray() const noexcept { return ray_; }

 private:
  std::vector<EscapeRay> rays_;
  double threshold_, tau_;
  std::vector<double> previous_, push_;  // per ray: x of the last update, filtered push
  double previous_time_ = -std::numeric_limits<double>::infinity();
  double balance_ = 0.0, push_index_ = 0.0;
  int ray_ = -1;
  bool fire_at_once_ = false;
  std::optional<double> fired_;
};

}  // namespace remora
