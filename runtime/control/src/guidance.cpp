#include "remora/control/guidance.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <Eigen/Geometry>  // cross()
#include <fmt/format.h>

#include "remora/control/finite.h"

namespace remora {

const char* to_string(LosCase los_case) noexcept {
  switch (los_case) {
    case LosCase::no_intersection: return "no_intersection";
    case LosCase::beyond_next_waypoint: return "beyond_next_waypoint";
    case LosCase::intersection: return "intersection";
    case LosCase::hold: return "hold";
    case LosCase::degenerate_segment: return "degenerate_segment";
  }
  return "unknown";
}

LosTarget los_target(const Eigen::Vector3d& p_k_w, const Eigen::Vector3d& p_k1_w,
                     const Eigen::Vector3d& p_w, double radius) noexcept {
  const Eigen::Vector3d segment_w = p_k1_w - p_k_w;
  const double length = segment_w.norm();
  if (!(length > kMinSegmentLength)) {
    return {p_k1_w, LosCase::degenerate_segment, 0.0};
  }
  // equations.md §5, paper eq. (63): unit vector of the segment.
  const Eigen::Vector3d u_w = segment_w / length;

  // equations.md §5, paper eqs. (66)–(71): sphere |r - p| = R meets the line r = p_k+1 + gamma u.
  const Eigen::Vector3d to_next_w = p_k1_w - p_w;
  const double a = u_w.squaredNorm();  // 1 up to rounding
  const double b = 2.0 * u_w.dot(to_next_w);
  const double c = to_next_w.squaredNorm() - radius * radius;
  // equations.md §5, paper eq. (70), discriminant erratum fixed: b^2 - 4ac (the paper writes
  // delta = c).
  const double discriminant = b * b - 4.0 * a * c;
  if (discriminant < 0.0) {
    return {p_k1_w, LosCase::no_intersection, 0.0};
  }
  // Roots by the cancellation-free form q = -(b + sign(b) sqrt(D)) / 2, roots q/a and c/q.
  // q == 0 only when b == 0 and D == 0, hence c == 0: a double root at gamma = 0.
  const double q = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
  double gamma_hi = 0.0;
  double gamma_lo = 0.0;
  if (q != 0.0) {
    const double r1 = q / a;
    const double r2 = c / q;
    gamma_hi = std::max(r1, r2);
    gamma_lo = std::min(r1, r2);
  }
  // Paper §4 case list: both roots > 0 means both intersections lie beyond p_k+1.
  if (gamma_lo > 0.0) {
    return {p_k1_w, LosCase::beyond_next_waypoint, 0.0};
  }
  // Otherwise the intersection nearest p_k+1 that is not beyond it: the largest root <= 0
  // (gamma_hi if both are <= 0, else gamma_lo when the roots straddle p_k+1).
  const double gamma = gamma_hi <= 0.0 ? gamma_hi : gamma_lo;
  return {p_k1_w + gamma * u_w, LosCase::intersection, gamma};
}

namespace {

bool segment_is_degenerate(const Waypoint& from, const Waypoint& to) noexcept {
  return !((to.position_w - from.position_w).norm() > kMinSegmentLength);
}

}  // namespace

LosGuidance::LosGuidance(const LosGuidanceParams& params, std::vector<Waypoint> route)
    : params_(params), route_(std::move(route)) {
  if (!(std::isfinite(params_.radius) && params_.radius > 0.0)) {
    throw std::invalid_argument(
        fmt::format("los guidance: radius must be finite and > 0, got {}", params_.radius));
  }
  if (!(std::isfinite(params_.yaw_gain) && params_.yaw_gain >= 0.0)) {
    throw std::invalid_argument(
        fmt::format("los guidance: yaw_gain must be finite and >= 0, got {}", params_.yaw_gain));
  }
  if (route_.size() < 2) {
    throw std::invalid_argument(
        fmt::format("los guidance: route must have at least 2 waypoints, got {}", route_.size()));
  }
  for (std::size_t i = 0; i < route_.size(); ++i) {
    const Waypoint& w = route_[i];
    if (!w.position_w.allFinite()) {
      throw std::invalid_argument(
          fmt::format("los guidance: waypoint {} position_w must be finite, got ({}, {}, {})", i,
                      w.position_w.x(), w.position_w.y(), w.position_w.z()));
    }
    if (!(std::isfinite(w.speed) && w.speed >= 0.0)) {
      throw std::invalid_argument(fmt::format(
          "los guidance: waypoint {} speed must be finite and >= 0, got {}", i, w.speed));
    }
  }
}

void LosGuidance::reset() noexcept { k_ = 0; }

LosCommand LosGuidance::update(const Eigen::Vector3d& p_w, const Eigen::Matrix3d& A) noexcept {
  const std::size_t n = route_.size();
  // Switching (equations.md §5): advance while p_k+1 is inside the sphere, possibly several times;
  // zero-length segments are skipped as reached (see the class comment).
  while (k_ + 1 < n) {
    const Waypoint& next = route_[k_ + 1];
    if (segment_is_degenerate(route_[k_], next) ||
        (p_w - next.position_w).norm() <= params_.radius) {
      ++k_;
    } else {
      break;
    }
  }

  LosCommand command;
  if (k_ + 1 >= n) {  // after the last waypoint: hold (zero velocity)
    command.los_target_w = route_.back().position_w;
    command.active_waypoint = static_cast<int>(n - 1);
    command.finished = true;
    command.los_case = LosCase::hold;
    return command;
  }

  const Waypoint& from = route_[k_];
  const Waypoint& to = route_[k_ + 1];
  const LosTarget target = los_target(from.position_w, to.position_w, p_w, params_.radius);
  command.los_target_w = target.target_w;
  command.active_waypoint = static_cast<int>(k_ + 1);
  command.los_case = target.los_case;

  // equations.md §5, paper eq. (72), normalised by the actual distance rather than by R so that
  // aiming at p_k+1 (outside the sphere) is a unit vector too. The distance is >= R > 0 here; the
  // zero guard (fall back to the segment direction) is defensive only.
  const Eigen::Vector3d line_of_sight_w = target.target_w - p_w;
  const double distance = line_of_sight_w.norm();
  const Eigen::Vector3d u_los_w =
      distance > 0.0 ? Eigen::Vector3d(line_of_sight_w / distance)
                     : Eigen::Vector3d((to.position_w - from.position_w).normalized());

  // equations.md §5, paper eq. (74): V_obj = V_k+1 A u_LOS (A maps world to body).
  const Eigen::Vector3d v_obj_b = to.speed * (A * u_los_w);
  const double u_obj = v_obj_b.x();
  const double v_obj = v_obj_b.y();
  const double w_obj = v_obj_b.z();
  // equations.md §5, paper eqs. (76)–(79). With V_k+1 == 0 the horizontal objective is (±0, ±0),
  // where atan2 would return ±pi from the signs of zeros: command e_psi = 0 instead.
  const double e_psi = (u_obj == 0.0 && v_obj == 0.0) ? 0.0 : std::atan2(v_obj, u_obj);
  command.velocity_b << std::hypot(u_obj, v_obj), 0.0, w_obj, 0.0, 0.0, params_.yaw_gain * e_psi;
  return command;
}

double LosGuidance::cross_track_error(const Eigen::Vector3d& p_w) const noexcept {
  const std::size_t segment = std::min(k_, route_.size() - 2);
  const Eigen::Vector3d& p_k_w = route_[segment].position_w;
  const Eigen::Vector3d& p_k1_w = route_[segment + 1].position_w;
  const Eigen::Vector3d segment_w = p_k1_w - p_k_w;
  const double length = segment_w.norm();
  if (!(length > kMinSegmentLength)) {
    return (p_w - p_k1_w).norm();
  }
  // Distance to a line: |(p - p_k) x u|.
  return (p_w - p_k_w).cross(segment_w / length).norm();
}

double LosGuidance::distance_to_route(const Eigen::Vector3d& p_w) const noexcept {
  if (!all_finite(p_w)) return std::numeric_limits<double>::quiet_NaN();
  // The nearest squared distance, then its root: sqrt is monotone and correctly rounded, so
  // this is the least of the segments' distances, bit for bit.
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < route_.size(); ++i) {
    const Eigen::Vector3d& a = route_[i].position_w;
    const Eigen::Vector3d ab = route_[i + 1].position_w - a;
    const double length_squared = ab.squaredNorm();
    // The segment's point nearest p: a + t (b - a), t clamped to [0, 1].
    const double t =
        length_squared > 0.0 ? std::clamp((p_w - a).dot(ab) / length_squared, 0.0, 1.0) : 0.0;
    nearest = std::min(nearest, (p_w - (a + t * ab)).squaredNorm());
  }
  return std::sqrt(nearest);
}

}  // namespace remora
