// Performance indicators of a run (equations.md §7, paper Table 3, plus the spec's additions).
//
// Runtime code: links Eigen and fmt only.
#pragma once

#include <cstddef>
#include <limits>

#include <Eigen/Core>

namespace remora {

/// The indicators of one run. Norms are Euclidean (2-norms) of the whole vector unless stated.
/// Fields that need at least one sample (or two, or a non-constant |tau|) are NaN without them.
struct IndicatorSummary {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  std::size_t sample_count = 0;
  double duration = 0.0;     // [s] sum of the steps h
  double start_time = kNaN;  // [s] t of the first sample
  double end_time = kNaN;    // [s] t + h of the last sample

  double tau_norm_integral = 0.0;          // int |tau| dt [N s] (Table 3 "int |u| dt")
  double tau_norm_squared_integral = 0.0;  // int |tau|^2 dt [N^2 s]
  double sigma_norm_integral = 0.0;        // int |sigma| dt (Table 3; sigma mixes m/s and rad/s)
  double sigma_norm_rms = kNaN;            // sqrt(int |sigma|^2 dt / duration)

  /// Kurtosis of the samples |tau_k| (Table 3), from population central moments: m4 / m2^2.
  double tau_norm_kurtosis_pearson = kNaN;  // normal distribution: 3 (the paper's 3.01 ...)
  double tau_norm_kurtosis_excess = kNaN;   // pearson - 3; normal distribution: 0

  /// Chattering index: sum over k >= 1 of |tau_k - tau_k-1|_1, divided by duration [N/s].
  double tau_total_variation_rate = kNaN;

  /// [m] max over the samples of the distance to the route (LosGuidance::distance_to_route);
  /// NaN if any sample was NaN.
  double max_cross_track_error = 0.0;
  /// [m] max over the samples of the distance to the active segment's line
  /// (LosGuidance::cross_track_error): about R after every waypoint switch, so it measures the
  /// switching, not the tracking. NaN if any sample was NaN.
  double max_active_line_distance = 0.0;
};

/// Accumulates the indicators step by step, in O(1) memory and without heap allocation in add().
///
/// Integrals use the rectangle rule with each sample's own step: int f dt = sum f_k h_k, f_k the
/// value at the start t_k of the step. For tau this is exact: the plant holds tau_k over
/// [t_k, t_k + h_k). For sigma it is a first-order quadrature of the continuous signal.
///
/// Kurtosis: one-pass update of the central moments M2, M3, M4 (Welford's mean update extended
/// by Pébay 2008, "Formulas for robust, one-pass parallel computation of covariances and
/// arbitrary-order statistical moments", eq. 2.2 / Terriberry), which has no cancellation
/// between raw moments and needs no stored samples. Every sample has equal weight (the steps
/// are uniform in the scenarios).
class Indicators {
 public:
  /// @param tau_size the number of actuators (the length of every tau passed to add()), >= 1.
  /// @throws std::invalid_argument for a tau_size below 1.
  explicit Indicators(Eigen::Index tau_size);

  /// Forget every sample.
  void reset() noexcept;

  /// One control step. Non-finite tau or sigma propagate into the sums (a diverged run shows as
  /// NaN/inf).
  /// @param t the step's start [s].
  /// @param h its length [s] > 0.
  /// @param tau the thrusts [N], tau_size values (pass a plain vector: an expression would be
  ///   evaluated into a temporary).
  /// @param sigma the sliding variable (equations.md §4).
  /// @param cross_track_error the distance to the route [m] (LosGuidance::distance_to_route, or 0).
  /// @param active_line_distance the distance to the active segment's line [m]
  ///   (LosGuidance::cross_track_error, or 0).
  /// @throws std::invalid_argument on a tau of the wrong size or an h that is not finite and > 0.
  void add(double t, double h, const Eigen::Ref<const Eigen::VectorXd>& tau,
           const Eigen::Matrix<double, 6, 1>& sigma, double cross_track_error,
           double active_line_distance);
  /// The same with one distance for both (a caller without a route passes 0).
  void add(double t, double h, const Eigen::Ref<const Eigen::VectorXd>& tau,
           const Eigen::Matrix<double, 6, 1>& sigma, double cross_track_error) {
    add(t, h, tau, sigma, cross_track_error, cross_track_error);
  }

  [[nodiscard]] IndicatorSummary summary() const noexcept;

  std::size_t sample_count() const noexcept { return count_; }
  Eigen::Index tau_size() const noexcept { return previous_tau_.size(); }

 private:
  Eigen::VectorXd previous_tau_;  // allocated once, at construction
  std::size_t count_ = 0;
  double start_time_ = 0.0;
  double end_time_ = 0.0;
  double duration_ = 0.0;
  double tau_norm_integral_ = 0.0;
  double tau_norm_squared_integral_ = 0.0;
  double sigma_norm_integral_ = 0.0;
  double sigma_norm_squared_integral_ = 0.0;
  double total_variation_ = 0.0;
  double max_cross_track_error_ = 0.0;
  double max_active_line_distance_ = 0.0;
  // Central moments of |tau| (Pébay): mean and sums of squared, cubed, 4th-power deviations.
  double tau_norm_mean_ = 0.0;
  double tau_norm_m2_ = 0.0;
  double tau_norm_m3_ = 0.0;
  double tau_norm_m4_ = 0.0;
};

}  // namespace remora
