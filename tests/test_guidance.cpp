// LOS guidance (equations.md §5): each branch of the LOS construction on hand-computed geometry,
// switching, hold, degenerate segments, validation, heading sign, no allocation in update().
#include "remora/control/guidance.h"

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.h"  // replaces operator new: one per test program

namespace remora {
namespace {

// Hand-computed values are exact decimal fractions; this bounds rounding in a few operations.
constexpr double kTol = 1e-12;
constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d yaw_dcm(double psi) {
  // equations.md §1: A = R3(psi) for zero roll and pitch (world to body).
  Eigen::Matrix3d A;
  A << std::cos(psi), std::sin(psi), 0.0, -std::sin(psi), std::cos(psi), 0.0, 0.0, 0.0, 1.0;
  return A;
}

Waypoint wp(double x, double y, double z, double speed) {
  return Waypoint{Eigen::Vector3d(x, y, z), speed};
}

void expect_vec_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tol) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(actual[i], expected[i], tol) << "component " << i;
  }
}

std::string message_of(const LosGuidanceParams& params, const std::vector<Waypoint>& route) {
  try {
    LosGuidance guidance(params, route);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

// Segment (0,0,0) -> (10,0,0), R = 1 throughout: u = (1,0,0).
const Eigen::Vector3d kPk(0.0, 0.0, 0.0);
const Eigen::Vector3d kPk1(10.0, 0.0, 0.0);

// p = (5,3,0): b = 10, c = 25 + 9 - 1 = 33, D = 100 - 132 < 0.
TEST(LosTarget, NoIntersectionAimsAtNextWaypoint) {
  const LosTarget t = los_target(kPk, kPk1, Eigen::Vector3d(5.0, 3.0, 0.0), 1.0);
  EXPECT_EQ(t.los_case, LosCase::no_intersection);
  expect_vec_near(t.target_w, kPk1, 0.0);
}

// p = (13,0.6,0): b = -6, c = 9 + 0.36 - 1 = 8.36, D = 2.56, roots (6 ± 1.6)/2 = 3.8, 2.2 > 0.
TEST(LosTarget, BothRootsBeyondNextWaypointAimsAtIt) {
  const LosTarget t = los_target(kPk, kPk1, Eigen::Vector3d(13.0, 0.6, 0.0), 1.0);
  EXPECT_EQ(t.los_case, LosCase::beyond_next_waypoint);
  expect_vec_near(t.target_w, kPk1, 0.0);
}

// p = (9.5,0.6,0), inside the sphere of p_k+1: b = 1, c = 0.61 - 1 = -0.39, D = 2.56,
// roots (-1 ± 1.6)/2 = 0.3, -1.3: take -1.3, target (8.7,0,0).
TEST(LosTarget, RootsOnEachSideTakesTheOneBehind) {
  const Eigen::Vector3d p(9.5, 0.6, 0.0);
  const LosTarget t = los_target(kPk, kPk1, p, 1.0);
  EXPECT_EQ(t.los_case, LosCase::intersection);
  EXPECT_NEAR(t.gamma, -1.3, kTol);
  expect_vec_near(t.target_w, Eigen::Vector3d(8.7, 0.0, 0.0), kTol);
  EXPECT_NEAR((t.target_w - p).norm(), 1.0, kTol);
}

// p = (5,0.6,0): b = 10, c = 25.36 - 1 = 24.36, D = 2.56, roots (-10 ± 1.6)/2 = -4.2, -5.8:
// take -4.2 (nearest p_k+1), target (5.8,0,0).
TEST(LosTarget, BothRootsBehindTakesTheOneNearestNextWaypoint) {
  const Eigen::Vector3d p(5.0, 0.6, 0.0);
  const LosTarget t = los_target(kPk, kPk1, p, 1.0);
  EXPECT_EQ(t.los_case, LosCase::intersection);
  EXPECT_NEAR(t.gamma, -4.2, kTol);
  expect_vec_near(t.target_w, Eigen::Vector3d(5.8, 0.0, 0.0), kTol);
}

TEST(LosTarget, DegenerateSegmentReturnsNextWaypointWithoutNaN) {
  const LosTarget t = los_target(kPk1, kPk1, Eigen::Vector3d(5.0, 3.0, 0.0), 1.0);
  EXPECT_EQ(t.los_case, LosCase::degenerate_segment);
  EXPECT_TRUE(t.target_w.allFinite());
  expect_vec_near(t.target_w, kPk1, 0.0);
}

// Normal case through the class: p = (5,0.6,0), target (5.8,0,0), u_LOS = (0.8,-0.6,0).
// A = I, V = 0.5, K_psi = 2: V_obj = (0.4,-0.3,0), u_d = 0.5, w_d = 0,
// r_d = 2 atan2(-0.3, 0.4) = 2 * (-0.6435011087932844).
TEST(LosGuidance, NormalCaseCommand) {
  LosGuidance guidance({1.0, 2.0}, {wp(0, 0, 0, 0.5), wp(10, 0, 0, 0.5)});
  const LosCommand cmd =
      guidance.update(Eigen::Vector3d(5.0, 0.6, 0.0), Eigen::Matrix3d::Identity());
  EXPECT_EQ(cmd.los_case, LosCase::intersection);
  EXPECT_FALSE(cmd.finished);
  EXPECT_EQ(cmd.active_waypoint, 1);
  expect_vec_near(cmd.los_target_w, Eigen::Vector3d(5.8, 0.0, 0.0), kTol);
  EXPECT_NEAR(cmd.velocity_b[0], 0.5, kTol);
  EXPECT_EQ(cmd.velocity_b[1], 0.0);
  EXPECT_NEAR(cmd.velocity_b[2], 0.0, kTol);
  EXPECT_EQ(cmd.velocity_b[3], 0.0);
  EXPECT_EQ(cmd.velocity_b[4], 0.0);
  EXPECT_NEAR(cmd.velocity_b[5], 2.0 * -0.6435011087932844, kTol);
}

// Same geometry, vehicle yawed 30°: e_psi = atan2(-0.6,0.8) - pi/6; u_d still V (level LOS).
TEST(LosGuidance, NormalCaseYawedVehicle) {
  LosGuidance guidance({1.0, 2.0}, {wp(0, 0, 0, 0.5), wp(10, 0, 0, 0.5)});
  const LosCommand cmd = guidance.update(Eigen::Vector3d(5.0, 0.6, 0.0), yaw_dcm(kPi / 6.0));
  EXPECT_NEAR(cmd.velocity_b[0], 0.5, kTol);
  EXPECT_NEAR(cmd.velocity_b[2], 0.0, kTol);
  EXPECT_NEAR(cmd.velocity_b[5], 2.0 * (-0.6435011087932844 - kPi / 6.0), kTol);
}

// Vertical offset: p = (5,0,0.6) (below the path, NED), target (5.8,0,0), u_LOS = (0.8,0,-0.6):
// V = 1: u_d = 0.8, w_d = -0.6 (rise), r_d = 0.
TEST(LosGuidance, DepthOffsetCommandsRise) {
  LosGuidance guidance({1.0, 1.0}, {wp(0, 0, 0, 1.0), wp(10, 0, 0, 1.0)});
  const LosCommand cmd =
      guidance.update(Eigen::Vector3d(5.0, 0.0, 0.6), Eigen::Matrix3d::Identity());
  EXPECT_EQ(cmd.los_case, LosCase::intersection);
  EXPECT_NEAR(cmd.velocity_b[0], 0.8, kTol);
  EXPECT_NEAR(cmd.velocity_b[2], -0.6, kTol);
  EXPECT_NEAR(cmd.velocity_b[5], 0.0, kTol);
}

// Through the class, no intersection: p = (5,3,0), u_LOS = (5,-3,0)/sqrt(34), V = 1, K = 1.
TEST(LosGuidance, NoIntersectionCommand) {
  LosGuidance guidance({1.0, 1.0}, {wp(0, 0, 0, 1.0), wp(10, 0, 0, 1.0)});
  const LosCommand cmd =
      guidance.update(Eigen::Vector3d(5.0, 3.0, 0.0), Eigen::Matrix3d::Identity());
  EXPECT_EQ(cmd.los_case, LosCase::no_intersection);
  expect_vec_near(cmd.los_target_w, kPk1, 0.0);
  EXPECT_NEAR(cmd.velocity_b[0], 1.0, kTol);  // unit LOS even though the target is 5.83 m away
  EXPECT_NEAR(cmd.velocity_b[5], std::atan2(-3.0, 5.0), kTol);
}

// Past p_k+1 (but outside its sphere): aim back at it. p = (13,0.6,0): u_LOS = (-3,-0.6,0)/|.|.
TEST(LosGuidance, BeyondNextWaypointTurnsBack) {
  LosGuidance guidance({1.0, 1.0}, {wp(0, 0, 0, 1.0), wp(10, 0, 0, 1.0), wp(10, 10, 0, 1.0)});
  const LosCommand cmd =
      guidance.update(Eigen::Vector3d(13.0, 0.6, 0.0), Eigen::Matrix3d::Identity());
  EXPECT_EQ(cmd.los_case, LosCase::beyond_next_waypoint);
  EXPECT_EQ(cmd.active_waypoint, 1);
  EXPECT_NEAR(cmd.velocity_b[0], 1.0, kTol);
  EXPECT_NEAR(cmd.velocity_b[5], std::atan2(-0.6, -3.0), kTol);  // about -2.94 rad
}

// Heading (NED): path due north, vehicle facing east (psi = +pi/2) must turn left: r_d < 0.
TEST(LosGuidance, HeadingSignNed) {
  const double k_psi = 0.7;
  LosGuidance guidance({1.0, k_psi}, {wp(0, 0, 0, 1.0), wp(10, 0, 0, 1.0)});
  // p = origin: b = 20, c = 99, D = 4, roots -9, -11: target (1,0,0), straight north.
  const LosCommand east = guidance.update(Eigen::Vector3d::Zero(), yaw_dcm(kPi / 2.0));
  expect_vec_near(east.los_target_w, Eigen::Vector3d(1.0, 0.0, 0.0), kTol);
  EXPECT_NEAR(east.velocity_b[5], -k_psi * kPi / 2.0, kTol);
  EXPECT_NEAR(east.velocity_b[0], 1.0, kTol);
  // Facing west: turn right.
  const LosCommand west = guidance.update(Eigen::Vector3d::Zero(), yaw_dcm(-kPi / 2.0));
  EXPECT_NEAR(west.velocity_b[5], +k_psi * kPi / 2.0, kTol);
  // Facing the target: no turn.
  const LosCommand north = guidance.update(Eigen::Vector3d::Zero(), yaw_dcm(0.0));
  EXPECT_NEAR(north.velocity_b[5], 0.0, kTol);
}

// p = (9.5,0.2,0) is within R of (10,0,0): switch to (10,0,0) -> (10,10,0). There: b = 19.6,
// c = 0.25 + 96.04 - 1 = 95.29, D = 3, gamma = (-19.6 + sqrt 3)/2, target y = 0.2 + sqrt(3)/2.
TEST(LosGuidance, SwitchesWithinRadius) {
  LosGuidance guidance(
      {1.0, 1.0}, {wp(0, 0, 0, 1.0), wp(10, 0, 0, 1.0), wp(10, 10, 0, 1.0), wp(0, 10, 0, 1.0)});
  const LosCommand before =
      guidance.update(Eigen::Vector3d(8.9, 0.0, 0.0), Eigen::Matrix3d::Identity());
  EXPECT_EQ(before.active_waypoint, 1);  // 1.1 m away: not yet
  EXPECT_EQ(guidance.active_segment(), 0u);
  const LosCommand cmd =
      guidance.update(Eigen::Vector3d(9.5, 0.2, 0.0), Eigen::Matrix3d::Identity());
  EXPECT_EQ(cmd.active_waypoint, 2);
  EXPECT_EQ(guidance.active_segment(), 1u);
  EXPECT_EQ(cmd.los_case, LosCase::intersection);
  expect_vec_near(cmd.los_target_w, Eigen::Vector3d(10.0, 0.2 + std::sqrt(3.0) / 2.0, 0.0), kTol);
  // The index never goes back, even if the vehicle does.
  const LosCommand back =
      guidance.update(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Matrix3d::Identity());
  EXPECT_EQ(back.active_waypoint, 2);
}

// p = (1.2,0.1,0) is within R of waypoints 1, 2 and 3 at once: active waypoint becomes 4.
TEST(LosGuidance, SkipsSeveralWaypointsInOneUpdate) {
  LosGuidance guidance({1.0, 1.0}, {wp(0, 0, 0, 1.0), wp(1, 0, 0, 1.0), wp(1.5, 0, 0, 1.0),
                                    wp(1.5, 0.5, 0, 1.0), wp(10, 0, 0, 1.0)});
  const LosCommand cmd =
      guidance.update(Eigen::Vector3d(1.2, 0.1, 0.0), Eigen::Matrix3d::Identity());
  EXPECT_EQ(cmd.active_waypoint, 4);
  EXPECT_EQ(guidance.active_segment(), 3u);
  EXPECT_FALSE(cmd.finished);
}

TEST(LosGuidance, HoldsAfterTheLastWaypoint) {
  LosGuidance guidance({1.0, 1.0}, {wp(0, 0, 0, 1.0), wp(5, 0, 0, 1.0)});
  const LosCommand cmd = guidance.update(Eigen::Vector3d(4.5, 0.3, 0.0), yaw_dcm(1.0));
  EXPECT_TRUE(cmd.finished);
  EXPECT_TRUE(guidance.finished());
  EXPECT_EQ(cmd.los_case, LosCase::hold);
  EXPECT_EQ(cmd.active_waypoint, 1);
  EXPECT_TRUE(cmd.velocity_b.isZero(0.0));
  expect_vec_near(cmd.los_target_w, Eigen::Vector3d(5.0, 0.0, 0.0), 0.0);
  // Still holding when the vehicle drifts away.
  const LosCommand later = guidance.update(Eigen::Vector3d(0.0, 3.0, 0.0), yaw_dcm(1.0));
  EXPECT_TRUE(later.finished);
  EXPECT_TRUE(later.velocity_b.isZero(0.0));
  // reset() restarts the route.
  guidance.reset();
  EXPECT_EQ(guidance.active_segment(), 0u);
  const LosCommand again =
      guidance.update(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Matrix3d::Identity());
  EXPECT_FALSE(again.finished);
  EXPECT_NEAR(again.velocity_b[0], 1.0, kTol);
}

TEST(LosGuidance, ZeroLengthSegmentIsSkipped) {
  // A repeated waypoint in the middle: (0,0,0) -> (0,0,0) is skipped, the command follows
  // (0,0,0) -> (10,0,0): target (1,0,0), straight ahead.
  LosGuidance guidance({1.0, 1.0}, {wp(0, 0, 0, 1.0), wp(0, 0, 0, 1.0), wp(10, 0, 0, 1.0)});
  const LosCommand cmd =
      guidance.update(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Matrix3d::Identity());
  EXPECT_TRUE(cmd.velocity_b.allFinite());
  EXPECT_EQ(cmd.active_waypoint, 2);
  EXPECT_EQ(cmd.los_case, LosCase::intersection);
  expect_vec_near(cmd.los_target_w, Eigen::Vector3d(1.0, 0.0, 0.0), kTol);

  // A route made of one repeated point, the vehicle far away: reached by definition, hold.
  LosGuidance point({1.0, 1.0}, {wp(3, 3, 3, 1.0), wp(3, 3, 3, 1.0)});
  const LosCommand hold =
      point.update(Eigen::Vector3d(20.0, 0.0, 0.0), Eigen::Matrix3d::Identity());
  EXPECT_TRUE(hold.finished);
  EXPECT_TRUE(hold.velocity_b.isZero(0.0));
  EXPECT_DOUBLE_EQ(point.cross_track_error(Eigen::Vector3d(3.0, 7.0, 3.0)), 4.0);
}

// A zero-speed waypoint behind the vehicle: V_obj = (-0, ±0, 0) must not give r_d = ±K pi.
TEST(LosGuidance, ZeroSpeedGivesZeroCommandNotPi) {
  LosGuidance guidance({1.0, 1.0}, {wp(0, 0, 0, 0.0), wp(10, 0, 0, 0.0)});
  const LosCommand cmd = guidance.update(Eigen::Vector3d(5.0, 0.6, 0.0), yaw_dcm(kPi));
  EXPECT_TRUE(cmd.velocity_b.isZero(0.0)) << cmd.velocity_b.transpose();
}

TEST(LosGuidance, CrossTrackError) {
  LosGuidance guidance({1.0, 1.0}, {wp(0, 0, 0, 1.0), wp(10, 0, 0, 1.0), wp(10, 10, 0, 1.0)});
  EXPECT_NEAR(guidance.cross_track_error(Eigen::Vector3d(3.0, 4.0, 0.0)), 4.0, kTol);
  EXPECT_NEAR(guidance.cross_track_error(Eigen::Vector3d(3.0, 3.0, 4.0)), 5.0, kTol);
  EXPECT_NEAR(guidance.cross_track_error(Eigen::Vector3d(20.0, -1.0, 0.0)), 1.0, kTol);  // line
  (void)guidance.update(Eigen::Vector3d(9.8, 0.0, 0.0), Eigen::Matrix3d::Identity());
  EXPECT_NEAR(guidance.cross_track_error(Eigen::Vector3d(9.8, 0.0, 0.0)), 0.2, kTol);  // segment 1
  (void)guidance.update(Eigen::Vector3d(10.0, 9.5, 0.0), Eigen::Matrix3d::Identity());
  ASSERT_TRUE(guidance.finished());
  EXPECT_NEAR(guidance.cross_track_error(Eigen::Vector3d(10.5, 9.5, 0.0)), 0.5, kTol);  // last
}

// The cross-track error is the distance to the route itself: the polyline of the waypoints,
// each point's nearest segment clamped to its ends, whatever segment is active. Hand-made
// points on an L-shaped route (0,0,0) -> (10,0,0) -> (10,10,0) and a zero-length segment.
TEST(LosGuidance, DistanceToTheRouteIsToTheNearestSegmentNotToTheActiveLine) {
  LosGuidance guidance({1.0, 1.0}, {wp(0, 0, 0, 1.0), wp(10, 0, 0, 1.0), wp(10, 10, 0, 1.0)});
  const Eigen::Vector3d beside_first(3.0, 4.0, 0.0);
  EXPECT_NEAR(guidance.distance_to_route(beside_first), 4.0, kTol);
  // Beyond the first segment's end, on its line: 10 m from the route, 0 from the active line.
  const Eigen::Vector3d on_extension(20.0, 0.0, 0.0);
  EXPECT_NEAR(guidance.cross_track_error(on_extension), 0.0, kTol);
  EXPECT_NEAR(guidance.distance_to_route(on_extension), 10.0, kTol);
  // Behind the start: the distance to the first waypoint (clamped), 3-4-5.
  EXPECT_NEAR(guidance.distance_to_route(Eigen::Vector3d(-3.0, -4.0, 0.0)), 5.0, kTol);
  // Out of plane beside the second segment: nearest is segment 2, not the active segment 1.
  const Eigen::Vector3d beside_second(11.0, 6.0, 2.0);
  EXPECT_NEAR(guidance.distance_to_route(beside_second), std::sqrt(1.0 + 4.0), kTol);
  EXPECT_NEAR(guidance.cross_track_error(beside_second), std::sqrt(36.0 + 4.0), kTol);
  // Just after the switch at R = 1 from the corner: the new line is R away, the route is not.
  const Eigen::Vector3d at_switch(9.0, 0.0, 0.0);
  (void)guidance.update(at_switch, Eigen::Matrix3d::Identity());
  ASSERT_EQ(guidance.active_segment(), 1u);
  EXPECT_NEAR(guidance.cross_track_error(at_switch), 1.0, kTol);
  EXPECT_NEAR(guidance.distance_to_route(at_switch), 0.0, kTol);
  // Inside the corner, nearer the second segment than the first.
  EXPECT_NEAR(guidance.distance_to_route(Eigen::Vector3d(9.0, 3.0, 0.0)), 1.0, kTol);
  // A NaN position gives NaN (the indicator keeps it), not the distance to some segment.
  EXPECT_TRUE(std::isnan(guidance.distance_to_route(
      Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0))));

  LosGuidance point({1.0, 1.0}, {wp(3, 3, 3, 1.0), wp(3, 3, 3, 1.0)});
  EXPECT_DOUBLE_EQ(point.distance_to_route(Eigen::Vector3d(3.0, 7.0, 3.0)), 4.0);
}

TEST(LosGuidance, InvalidRoutesThrowWithIndex) {
  const LosGuidanceParams params;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(message_of(params, {}).find("at least 2 waypoints, got 0"), std::string::npos);
  EXPECT_NE(message_of(params, {wp(0, 0, 0, 1)}).find("at least 2 waypoints, got 1"),
            std::string::npos);
  const std::string nan_position =
      message_of(params, {wp(0, 0, 0, 1), wp(1, 0, 0, 1), wp(2, nan, 0, 1)});
  EXPECT_NE(nan_position.find("waypoint 2 position_w"), std::string::npos) << nan_position;
  EXPECT_NE(nan_position.find("nan"), std::string::npos) << nan_position;
  const std::string inf_position = message_of(params, {wp(0, 0, inf, 1), wp(1, 0, 0, 1)});
  EXPECT_NE(inf_position.find("waypoint 0 position_w"), std::string::npos) << inf_position;
  const std::string negative_speed = message_of(params, {wp(0, 0, 0, 1), wp(1, 0, 0, -0.5)});
  EXPECT_NE(negative_speed.find("waypoint 1 speed"), std::string::npos) << negative_speed;
  EXPECT_NE(negative_speed.find("-0.5"), std::string::npos) << negative_speed;
  const std::string nan_speed = message_of(params, {wp(0, 0, 0, nan), wp(1, 0, 0, 1)});
  EXPECT_NE(nan_speed.find("waypoint 0 speed"), std::string::npos) << nan_speed;
}

TEST(LosGuidance, InvalidParamsThrowNamingTheField) {
  const std::vector<Waypoint> route = {wp(0, 0, 0, 1), wp(1, 0, 0, 1)};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message_of({-1.0, 1.0}, route), "los guidance: radius must be finite and > 0, got -1");
  EXPECT_NE(message_of({0.0, 1.0}, route).find("radius"), std::string::npos);
  EXPECT_NE(message_of({nan, 1.0}, route).find("radius"), std::string::npos);
  const std::string yaw = message_of({1.0, -0.5}, route);
  EXPECT_NE(yaw.find("yaw_gain"), std::string::npos) << yaw;
  EXPECT_NE(yaw.find("-0.5"), std::string::npos) << yaw;
  EXPECT_NO_THROW(LosGuidance({1.0, 0.0}, route));
}

TEST(LosGuidance, UpdateDoesNotAllocate) {
  LosGuidance guidance(
      {1.0, 1.0}, {wp(0, 0, 0, 1.0), wp(10, 0, 0, 1.0), wp(10, 10, 0, 1.0), wp(0, 10, 1, 1.0)});
  // Every branch: intersection, switch, beyond, no intersection, switch, finish, hold.
  const Eigen::Vector3d points[] = {{5.0, 0.6, 0.0},   {9.5, 0.2, 0.0},  {13.0, 5.0, 0.0},
                                    {12.0, 12.0, 0.0}, {10.0, 9.5, 0.0}, {0.2, 10.0, 1.0},
                                    {0.0, 0.0, 0.0}};
  double sum = 0.0;
  const std::size_t before = g_allocation_count;
  for (const Eigen::Vector3d& p : points) {
    const LosCommand cmd = guidance.update(p, yaw_dcm(0.3));
    sum += cmd.velocity_b.sum() + guidance.cross_track_error(p);
  }
  const std::size_t after = g_allocation_count;
  EXPECT_EQ(after - before, 0u);
  // The counter does see allocations (so the check above is not vacuous).
  // (A direct call: new-expressions and std::allocator may be elided by the compiler.)
  ::operator delete(::operator new(16));
  const std::size_t probed = g_allocation_count;
  EXPECT_GT(probed, after);
  EXPECT_TRUE(guidance.finished());
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(LosCase, Names) {
  EXPECT_STREQ(to_string(LosCase::beyond_next_waypoint), "beyond_next_waypoint");
  EXPECT_STREQ(to_string(LosCase::hold), "hold");
}

}  // namespace
}  // namespace remora
