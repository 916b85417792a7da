// Line-of-sight (LOS) path following through a list of waypoints (equations.md §5, paper §4,
// eqs. (60)–(79)).
//
// Runtime code: links Eigen and fmt only.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace remora {

/// One waypoint w_k = [x, y, z, V] (paper eq. (60)).
struct Waypoint {
  Eigen::Vector3d position_w = Eigen::Vector3d::Zero();  // p_k [m], world frame (NED)
  double speed = 0.0;  // V_pk [m/s] >= 0: commanded speed on the way to this waypoint
};

struct LosGuidanceParams {
  double radius = 1.0;    // R [m] > 0: LOS sphere radius, also the waypoint acceptance radius
  double yaw_gain = 1.0;  // K_psi [1/s] >= 0: r_d = K_psi e_psi (eq. 78); not given by the paper
};

/// Which branch of the LOS construction produced the target (equations.md §5).
enum class LosCase {
  no_intersection,       // discriminant < 0: the sphere misses the line; aim at p_k+1
  beyond_next_waypoint,  // both roots > 0: the intersections lie past p_k+1; aim at p_k+1
  intersection,          // aim at the intersection nearest p_k+1 that is not beyond it
  hold,                  // route finished: zero velocity command
  degenerate_segment,    // p_k == p_k+1 (only from los_target(); LosGuidance skips such segments)
};

/// Short lower-case name of a LosCase, for logs.
const char* to_string(LosCase los_case) noexcept;

/// The LOS target point of one segment and the branch that produced it.
struct LosTarget {
  Eigen::Vector3d target_w = Eigen::Vector3d::Zero();  // r_LOS [m], world frame
  LosCase los_case = LosCase::no_intersection;
  double gamma = 0.0;  // [m] r_LOS = p_k+1 + gamma u; 0 whenever the target is p_k+1
};

/// Segments shorter than this [m] are degenerate (zero length): no direction can be taken from
/// them, so LosGuidance treats them as already reached.
inline constexpr double kMinSegmentLength = 1e-9;

/// The LOS target for the segment p_k -> p_k+1 seen from the vehicle position p (all [m], world
/// frame) with sphere radius R [m] > 0 (equations.md §5, paper eqs. (63)–(71), discriminant erratum
/// fixed). Pure function, no allocation. A degenerate segment (shorter than kMinSegmentLength)
/// returns p_k+1 with LosCase::degenerate_segment. Non-finite input gives non-finite output.
/// @param p_k_w the segment's start, waypoint k [m], world frame.
/// @param p_k1_w its end, waypoint k+1 [m], world frame.
/// @param p_w the vehicle's position [m], world frame.
/// @param radius the LOS sphere's radius R [m] > 0.
/// @return the target point [m], world frame, and the branch of eqs. (63)–(71) that gave it.
[[nodiscard]] LosTarget los_target(const Eigen::Vector3d& p_k_w, const Eigen::Vector3d& p_k1_w,
                                   const Eigen::Vector3d& p_w, double radius) noexcept;

/// One guidance output.
struct LosCommand {
  /// V_d = [u_d, 0, w_d, 0, 0, r_d] (eq. 79): [m/s] x3, [rad/s] x3, body frame.
  Eigen::Matrix<double, 6, 1> velocity_b = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d los_target_w = Eigen::Vector3d::Zero();  // r_LOS [m], world frame
  int active_waypoint = 0;  // index of p_k+1; the last index once finished
  bool finished = false;    // the last waypoint has been reached: holding
  LosCase los_case = LosCase::no_intersection;
};

/// LOS guidance: owns the route and its active segment k (from waypoint k to waypoint k+1).
///
/// Switching (equations.md §5; not in the paper): before computing the command, while
/// |p - p_k+1| <= R, advance k, possibly over several waypoints in one update. A zero-length
/// segment (|p_k+1 - p_k| <= kMinSegmentLength) is skipped as if reached: the paper's method
/// assumes p_k already passed, and p_k+1 == p_k then is too; it also has no direction to follow.
/// Once the last waypoint is reached the route is finished for good (until reset()) and the
/// command is zero velocity (LosCase::hold), wherever the vehicle drifts afterwards.
///
/// Because the acceptance radius equals the LOS radius, p_k+1 is always outside the sphere when
/// the LOS is computed, so the "one root on each side" branch of los_target() is never taken
/// here; the normal case is two roots <= 0 (both intersections behind p_k+1).
class LosGuidance {
 public:
  /// Guidance along `route`, from its first segment.
  /// @param params the LOS radius R [m] and the yaw gain.
  /// @param route the waypoints [m], world frame, with their speeds [m/s] (eq. 60).
  /// @throws std::invalid_argument naming the field (or the waypoint index) and the value when:
  ///   radius is not finite and > 0, yaw_gain is not finite and >= 0, the route has fewer than 2
  ///   waypoints, a position is not finite, a speed is not finite and >= 0.
  LosGuidance(const LosGuidanceParams& params, std::vector<Waypoint> route);

  /// Back to the first segment.
  void reset() noexcept;

  /// One guidance step: advances the active segment, then returns V_d (eqs. 74–79). No heap
  /// allocation.
  /// @param p_w the vehicle's CM position [m], world frame (finite).
  /// @param A the world-to-body direction-cosine matrix (equations.md §1).
  /// @return the commanded body velocity V_d, the active waypoint and the LOS branch.
  [[nodiscard]] LosCommand update(const Eigen::Vector3d& p_w, const Eigen::Matrix3d& A) noexcept;

  /// Distance [m] from p_w to the line through the active segment (not clamped to the segment).
  /// Once finished, the last segment is used; a zero-length segment gives the distance to its
  /// point. Just after a waypoint switch it reads about R: the new line is R away (the
  /// indicator `max_active_line_distance`); the cross-track error is distance_to_route.
  /// @param p_w the vehicle's position [m], world frame.
  /// @return the distance [m] (NaN for a non-finite p_w).
  [[nodiscard]] double cross_track_error(const Eigen::Vector3d& p_w) const noexcept;

  /// The cross-track error [m]: the distance from p_w to the route itself, the polyline of the
  /// waypoints (each point's nearest segment, clamped to its ends). Independent of the active
  /// segment.
  /// @param p_w the vehicle's position [m], world frame.
  /// @return the distance [m] (NaN for a non-finite p_w).
  [[nodiscard]] double distance_to_route(const Eigen::Vector3d& p_w) const noexcept;

  /// k: the active segment runs from waypoint k to waypoint k+1; route().size() - 1 once finished.
  std::size_t active_segment() const noexcept { return k_; }
  bool finished() const noexcept { return k_ + 1 >= route_.size(); }
  const std::vector<Waypoint>& route() const noexcept { return route_; }
  const LosGuidanceParams& params() const noexcept { return params_; }

 private:
  LosGuidanceParams params_;
  std::vector<Waypoint> route_;
  std::size_t k_ = 0;
};

}  // namespace remora
