// The repeat runtime's odometry motion model (odometry_travel.hpp) against hand computation: a move is
// projected on the taught edge, ds = (d . e) / (e . e) with d, e = (forward, left, 0.5 m/rad * turn).

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "pose_only_keyframes.hpp"
#include "ffi/repeat/guidance.hpp"
#include "ffi/repeat/odometry_travel.hpp"

using namespace ffi::repeat;

namespace {

using ffi::test::PoseOnlyKeyframes;

}  // namespace

TEST(OdometryTravel, BodyMotionIsTheMoveInTheEarlierPosesFrame) {
  // Facing +y (theta = 90 deg), moving +y by 0.3 m is 0.3 m forward; moving -x is to the left.
  const BodyMotion a = bodyMotion(1.0, 2.0, M_PI / 2, 1.0, 2.3, M_PI / 2 + 0.1);
  EXPECT_NEAR(a.forward_m, 0.3, 1e-12);
  EXPECT_NEAR(a.left_m, 0.0, 1e-12);
  EXPECT_NEAR(a.turn_rad, 0.1, 1e-12);
  const BodyMotion b = bodyMotion(1.0, 2.0, M_PI / 2, 0.8, 2.0, M_PI / 2);
  EXPECT_NEAR(b.forward_m, 0.0, 1e-12);
  EXPECT_NEAR(b.left_m, 0.2, 1e-12);
  // The turn is wrapped: from 179 deg to -179 deg is +2 deg.
  EXPECT_NEAR(bodyMotion(0, 0, M_PI - 0.01745, 0, 0, -M_PI + 0.01745).turn_rad, 0.0349, 1e-4);
}

TEST(OdometryTravel, ProgressIsTheMoveProjectedOnTheTaughtEdge) {
  // Edge 0 -> 1: 0.2 m straight; edge 1 -> 2: a turn on the spot of 0.4 rad (0.2 m equivalent);
  // keyframe 3 is in another segment (a junction).
  const PoseOnlyKeyframes route({{1, 0.0, 0.0, 0.0}, {1, 0.2, 0.0, 0.0}, {1, 0.2, 0.0, 0.4}, {2, 5.0, 5.0, 1.0}});
  // Driving the straight edge: ds = 0.1 * 0.2 / 0.04 = 0.5.
  EXPECT_NEAR(routeProgress(route, 0, {0.1, 0.0, 0.0}), 0.5, 1e-12);
  // Backwards counts negative; sideways counts nothing.
  EXPECT_NEAR(routeProgress(route, 0, {-0.05, 0.0, 0.0}), -0.25, 1e-12);
  EXPECT_NEAR(routeProgress(route, 0, {0.0, 0.1, 0.0}), 0.0, 1e-12);
  // Steering back and forth on the straight edge moves nothing along it (the old model counted
  // 0.5 m per radian of |turn|: 0.2 rad left and right was 0.2 m, a whole keyframe).
  EXPECT_NEAR(routeProgress(route, 0, {0.0, 0.0, 0.2}) + routeProgress(route, 0, {0.0, 0.0, -0.2}), 0.0, 1e-12);
  // On the taught turn, turning its way counts: 0.2 rad of 0.4 is half the edge; the other way is negative.
  EXPECT_NEAR(routeProgress(route, 1, {0.0, 0.0, 0.2}), 0.5, 1e-12);
  EXPECT_NEAR(routeProgress(route, 1, {0.0, 0.0, -0.1}), -0.25, 1e-12);
  // Across the junction and from the last keyframe: kJunctionSpacingM straight ahead.
  EXPECT_NEAR(routeProgress(route, 2, {0.15, 0.0, 0.0}), 0.15 / kJunctionSpacingM, 1e-12);
  EXPECT_NEAR(routeProgress(route, 3, {0.15, 0.0, 0.0}), 0.15 / kJunctionSpacingM, 1e-12);
  // A degenerate edge (two keyframes at one pose) counts as kMinSpacingM straight ahead, never 0 / 0.
  const PoseOnlyKeyframes same({{1, 1.0, 1.0, 0.0}, {1, 1.0, 1.0, 0.0}});
  EXPECT_NEAR(routeProgress(same, 0, {0.01, 0.0, 0.0}), 0.01 / kMinSpacingM, 1e-12);
  EXPECT_TRUE(std::isfinite(routeProgress(same, 0, {0.0, 0.0, 1.0})));
}

TEST(OdometryTravel, KeyframesAFewCentimetresApartAreMeasuredOnALongerChord) {
  // A slow corner taught with a keyframe at every frame: 0.02 m forward and 0.02 rad left per keyframe,
  // |e| = sqrt(0.02^2 + (0.5 * 0.02)^2) = 0.0224 m < kMinSpacingM. The chord to keyframe 3 (the first
  // kMinSpacingM away) spans 3 keyframes; driving one keyframe's worth of the corner counts one keyframe.
  std::vector<TaughtPose> poses;
  double x = 0.0, y = 0.0, theta = 0.0;
  for (int i = 0; i < 8; ++i) {
    poses.push_back({1, x, y, theta});
    x += 0.02 * std::cos(theta), y += 0.02 * std::sin(theta), theta += 0.02;
  }
  const PoseOnlyKeyframes corner(poses);
  const BodyMotion one = bodyMotion(poses[0].x, poses[0].y, poses[0].theta, poses[1].x, poses[1].y, poses[1].theta);
  EXPECT_NEAR(routeProgress(corner, 0, one), 1.0, 0.02);
  // The whole chord, 3 keyframes, by hand: n (d . E) / (E . E) with d = E.
  const BodyMotion chord = bodyMotion(poses[0].x, poses[0].y, poses[0].theta, poses[3].x, poses[3].y, poses[3].theta);
  EXPECT_NEAR(routeProgress(corner, 0, chord), 3.0, 1e-9);
  // Before, the short edge counted as kMinSpacingM straight: 0.02 / 0.05 = 0.4 keyframes per keyframe.
  EXPECT_GT(routeProgress(corner, 0, one), 0.9);
  // Steering back and forth still moves nothing; a turn against the corner counts backwards.
  EXPECT_NEAR(routeProgress(corner, 0, {0.0, 0.0, 0.1}) + routeProgress(corner, 0, {0.0, 0.0, -0.1}), 0.0, 1e-12);
  EXPECT_LT(routeProgress(corner, 0, {0.0, 0.0, -0.1}), 0.0);
  // The chord stops at the segment's end: the last keyframes count kMinSpacingM per keyframe straight.
  EXPECT_NEAR(routeProgress(corner, 6, {0.01, 0.0, 0.0}), 0.01 / kMinSpacingM, 1e-12);
}

// The taught speed (guidance.hpp) against hand computation: keyframes 0.25 m apart, 0.5 s apart
// (0.5 m/s), then 0.25 m apart 1 s apart (0.25 m/s); a window of 2 keyframes each side.
TEST(TaughtSpeed, IsTheOdometryDistanceOverTheCaptureTimeSpanAroundTheKeyframe) {
  std::vector<TaughtPose> poses;
  std::int64_t t = 1'000'000'000;
  for (int i = 0; i < 10; ++i) {
    poses.push_back({1, 0.25 * i, 0.0, 0.0, t});
    t += i < 5 ? 500'000'000 : 1'000'000'000;
  }
  const PoseOnlyKeyframes route(poses);
  EXPECT_NEAR(*taughtSpeed(route, 2), 1.0 / 2.0, 1e-12);  // keyframes 0..4: 1 m in 2 s
  EXPECT_NEAR(*taughtSpeed(route, 8), 0.75 / 3.0, 1e-12);  // 6..9: 0.75 m in 3 s (the window ends at the last keyframe)
  EXPECT_NEAR(*taughtSpeed(route, 0), 0.5 / 1.0, 1e-12);   // 0..2
  // Another segment (another session) does not count; no capture times: no speed.
  poses[3].segment_id = 2;
  poses[4].segment_id = 2;
  EXPECT_NEAR(*taughtSpeed(PoseOnlyKeyframes(poses), 1), 0.5 / 1.0, 1e-12);  // 0..2 only
  for (auto& p : poses) p.stamp_ns = 0;
  EXPECT_FALSE(taughtSpeed(PoseOnlyKeyframes(poses), 5));
}

// The goal was measured in an image latency_s old; the robot has turned by turn_rate x latency_s since.
TEST(LatencyCompensatedGoal, IsTheGoalLessTheTurnMadeSinceTheImage) {
  // 30 degrees left, turning left at 0.5 rad/s for 0.2 s: 0.1 rad = 5.73 degrees of it already done.
  EXPECT_NEAR(latencyCompensatedGoalDeg(30.0, 0.5, 0.2), 30.0 - 0.1 * 180.0 / M_PI, 1e-9);
  // Turning right while the goal is left: the goal has moved further left.
  EXPECT_NEAR(latencyCompensatedGoalDeg(30.0, -0.5, 0.2), 30.0 + 0.1 * 180.0 / M_PI, 1e-9);
  EXPECT_DOUBLE_EQ(latencyCompensatedGoalDeg(-12.0, 0.0, 0.3), -12.0);  // not turning
  EXPECT_DOUBLE_EQ(latencyCompensatedGoalDeg(-12.0, 0.8, -1.0), -12.0); // a stamp from the future is no latency
}

namespace {

// A corridor of keyframes 0.2 m apart along +x (0..5, 1 m), a turn on the spot of 90 degrees left in
// three keyframes (6..8 at x = 1.0: +30, +60, +90 deg), then on along +y (9, 10); 0.5 m/s taught.
PoseOnlyKeyframes cornerRoute() {
  std::vector<TaughtPose> poses;
  std::int64_t t = 1'000'000'000;
  for (int i = 0; i <= 5; ++i, t += 400'000'000) poses.push_back({1, 0.2 * i, 0.0, 0.0, t});
  for (int k = 1; k <= 3; ++k, t += 400'000'000) poses.push_back({1, 1.0, 0.0, k * M_PI / 6, t});
  for (int k = 1; k <= 2; ++k, t += 400'000'000) poses.push_back({1, 1.0, 0.2 * k, M_PI / 2, t});
  return PoseOnlyKeyframes(poses);
}

TrackingResult straightAheadAt(std::size_t keyframe) {
  TrackingResult tracking;
  tracking.tracked = keyframe;
  tracking.position = tracking.cell_position = static_cast<double>(keyframe);
  tracking.flows = {0.0, 0.0};  // p(straight) = 1: the flow says nothing about turning
  return tracking;
}

}  // namespace

// The taught route's turn ahead and the distance to a corner, by hand on cornerRoute().
TEST(TaughtRouteAhead, SignedTurnAndDistanceToTheCorner) {
  const PoseOnlyKeyframes route = cornerRoute();
  // From keyframe 4 (x = 0.8): 0.2 m to keyframe 5, then the turn on the spot adds no distance, so all of
  // it is within 0.3 m: +90 deg; keyframe 9 is 0.4 m away, beyond.
  EXPECT_NEAR(upcomingSignedTurnDeg(route, 4, 0.3), 90.0, 1e-9);
  // From keyframe 2 (x = 0.4) within 0.3 m only keyframe 3: no turn.
  EXPECT_NEAR(upcomingSignedTurnDeg(route, 2, 0.3), 0.0, 1e-9);
  // Within the turn, from keyframe 6 (+30 deg): the rest of it, +60.
  EXPECT_NEAR(upcomingSignedTurnDeg(route, 6, 0.3), 60.0, 1e-9);
  EXPECT_NEAR(upcomingSignedTurnDeg(route, 10, 0.3), 0.0, 1e-9);  // the last keyframe
  // The first keyframe turned by more than 25 deg from keyframe 2 is keyframe 6, 0.6 m of odometry away.
  ASSERT_TRUE(distanceToCorner(route, 2, 0.8, 25.0));
  EXPECT_NEAR(*distanceToCorner(route, 2, 0.8, 25.0), 0.6, 1e-9);
  EXPECT_FALSE(distanceToCorner(route, 2, 0.5, 25.0));  // not within 0.5 m
  EXPECT_FALSE(distanceToCorner(route, 8, 0.8, 25.0));  // after the corner, straight on
  // A U-turn on the spot in four steps of 45.025 deg: +180.1, its own way, not wrapped to -179.9.
  std::vector<TaughtPose> u{{1, 0.0, 0.0, 0.0}};
  for (int k = 1; k <= 4; ++k) u.push_back({1, 0.0, 0.0, k * 45.025 * M_PI / 180.0});
  EXPECT_NEAR(upcomingSignedTurnDeg(PoseOnlyKeyframes(u), 0, 0.3), 180.1, 1e-9);
  for (auto& p : u) p.theta = -p.theta;
  EXPECT_NEAR(upcomingSignedTurnDeg(PoseOnlyKeyframes(u), 0, 0.3), -180.1, 1e-9);
}

// From a position between keyframes only what lies ahead of it counts, by hand on cornerRoute().
TEST(TaughtRouteAhead, TheTurnAheadOfAPositionBetweenKeyframes) {
  const PoseOnlyKeyframes route = cornerRoute();
  EXPECT_NEAR(signedTurnAheadDeg(route, 4.0, 0.3), upcomingSignedTurnDeg(route, 4, 0.3), 1e-12);
  // 3.6: x = 0.72, 0.08 m to keyframe 4 and 0.2 m more to the corner: 0.28 m, all of the turn.
  EXPECT_NEAR(signedTurnAheadDeg(route, 3.6, 0.3), 90.0, 1e-9);
  // 3.4: x = 0.68, 0.32 m to the corner: none of it (the tracked keyframe 4 would give all 90).
  EXPECT_NEAR(signedTurnAheadDeg(route, 3.4, 0.3), 0.0, 1e-9);
  // Halfway through the turn's second step (keyframe 6 at +30, 7 at +60): 15 of it, then 30 more.
  EXPECT_NEAR(signedTurnAheadDeg(route, 6.5, 0.3), 45.0, 1e-9);
  EXPECT_NEAR(signedTurnAheadDeg(route, 99.0, 0.3), 0.0, 1e-9);  // past the end: the last keyframe
  EXPECT_NEAR(signedTurnAheadDeg(route, -3.0, 0.3), 0.0, 1e-9);  // before the start: keyframe 0
  EXPECT_EQ(signedTurnAheadDeg(route, std::nan(""), 0.3), 0.0);
  // An arc taught with a keyframe every 0.1 m and 10 degrees: over 0.25 m, two edges and half the third,
  // 25 degrees (whole edges alone: 20, a curvature a fifth low); from 0.5, half an edge less at the start.
  std::vector<TaughtPose> arc;
  for (int i = 0; i <= 8; ++i) {
    const double th = i * 10.0 * M_PI / 180.0;
    arc.push_back({1, arc.empty() ? 0.0 : arc.back().x + 0.1 * std::cos(th - 0.0873), arc.empty() ? 0.0 : arc.back().y + 0.1 * std::sin(th - 0.0873), th});
  }
  const PoseOnlyKeyframes arc_route(arc);
  const double edge = std::hypot(arc[1].x - arc[0].x, arc[1].y - arc[0].y);
  EXPECT_NEAR(edge, 0.1, 1e-9);
  EXPECT_NEAR(signedTurnAheadDeg(arc_route, 0.0, 0.25), 25.0, 1e-9);
  EXPECT_NEAR(signedTurnAheadDeg(arc_route, 0.5, 0.25), 25.0, 1e-9);
  EXPECT_NEAR(signedTurnAheadDeg(arc_route, 0.5, 0.05), 5.0, 1e-9);
}

// The taught heading change between two places, by hand on cornerRoute() (keyframes 5 to 8 turn on the
// spot by 30 degrees each): half of 5 -> 6 and all of 6 -> 7, 45; backwards the same, negative.
TEST(TaughtRouteAhead, TheTurnBetweenTwoPlacesCountsThePartsOfEdgesBetweenThem) {
  const PoseOnlyKeyframes route = cornerRoute();
  EXPECT_NEAR(taughtTurnBetweenDeg(route, 5.5, 7.0), 45.0, 1e-9);
  EXPECT_NEAR(taughtTurnBetweenDeg(route, 7.0, 5.5), -45.0, 1e-9);
  EXPECT_NEAR(taughtTurnBetweenDeg(route, 4.0, 5.25), 7.5, 1e-9);   // the straight adds nothing
  EXPECT_NEAR(taughtTurnBetweenDeg(route, 1.0, 4.6), 0.0, 1e-12);
  EXPECT_NEAR(taughtTurnBetweenDeg(route, 6.2, 6.2), 0.0, 1e-12);
  EXPECT_NEAR(taughtTurnBetweenDeg(route, 7.5, 99.0), 15.0, 1e-9);  // clamped to the last keyframe
  EXPECT_EQ(taughtTurnBetweenDeg(route, std::nan(""), 6.0), 0.0);
}

// The feed-forward is the taught turn ahead of the cell position, not of the tracked keyframe: on a
// straight taught with a keyframe every 2 m, K_l+1 begins to win 1 m before it, and a feed-forward from
// it started the corner 1 m early (campus path 2, 2026-12-23).
TEST(TaughtRouteAhead, TheFeedForwardStartsFromTheCellPositionNotTheTrackedKeyframe) {
  const PoseOnlyKeyframes route = cornerRoute();
  CandidateConfig c;  // turn_feedforward on, look-ahead 0.3 m
  TrackingResult tracking = straightAheadAt(4);
  tracking.cell_position = 3.4;  // nearer keyframe 4 than 3, but 0.32 m before the corner
  EXPECT_NEAR(guide(tracking, 640, route, MotionProbabilityConfig{}, c).feedforward_deg, 0.0, 1e-9);
  tracking.cell_position = 3.6;
  EXPECT_NEAR(guide(tracking, 640, route, MotionProbabilityConfig{}, c).feedforward_deg, 90.0, 1e-9);
}

// guide(): the taught turn ahead is added to the goal (turn_feedforward), and with corner_decel the
// slow-down before a corner is a braking profile, sqrt(slow^2 + 2 a d), not slow_speed all the way.
TEST(TaughtRouteAhead, FeedForwardAndBrakingProfileInTheGuidance) {
  const PoseOnlyKeyframes route = cornerRoute();
  const MotionProbabilityConfig probability;
  CandidateConfig c;  // slow_speed 0.1; corner_lookahead_m 0.8
  c.follow_taught_speed = false;  // fast = speed = 0.4 m/s
  // The paper's guidance: no feed-forward; 0.6 m before the corner, slow_speed.
  c.turn_feedforward = false;
  c.corner_decel = 0.0;
  GuidanceResult g = guide(straightAheadAt(2), 640, route, probability, c);
  EXPECT_DOUBLE_EQ(g.goal_deg, 0.0);
  EXPECT_DOUBLE_EQ(g.wanted_speed, 0.1);
  // Braking at 0.3 m/s^2: sqrt(0.01 + 2 * 0.3 * 0.6) = 0.6083, above the fast 0.4: 0.4.
  c.corner_decel = 0.3;
  g = guide(straightAheadAt(2), 640, route, probability, c);
  EXPECT_NEAR(g.wanted_speed, 0.4, 1e-9);
  // From keyframe 4, 0.2 m before it: sqrt(0.01 + 0.12) = 0.3606.
  g = guide(straightAheadAt(4), 640, route, probability, c);
  EXPECT_NEAR(g.wanted_speed, std::sqrt(0.13), 1e-9);
  // At the route's end (keyframe 9, 0.2 m from the last): the same profile.
  g = guide(straightAheadAt(9), 640, route, probability, c);
  EXPECT_NEAR(g.wanted_speed, std::sqrt(0.13), 1e-9);
  // Feed-forward: from keyframe 4 the whole turn (+90) is within 0.3 m; from 6, the remaining +60.
  c.turn_feedforward = true;
  g = guide(straightAheadAt(4), 640, route, probability, c);
  EXPECT_NEAR(g.feedforward_deg, 90.0, 1e-9);
  EXPECT_NEAR(g.goal_deg, 90.0, 1e-9);
  g = guide(straightAheadAt(6), 640, route, probability, c);
  EXPECT_NEAR(g.goal_deg, 60.0, 1e-9);
  // The flow's own goal is added: a flow of -60 px (right: about -44.5 deg) on top of +90 is about +45.5.
  TrackingResult right = straightAheadAt(4);
  right.flows = {-60.0, -60.0};
  const double flow_goal = goalDirectionDeg(motionProbability(right.flows, 640, probability), probability);
  EXPECT_LT(flow_goal, -44.0);
  EXPECT_NEAR(guide(right, 640, route, probability, c).goal_deg, 90.0 + flow_goal, 1e-9);
  // The sum is clamped to 90 deg: a flow of +60 px (left) on top of +90 is 90.
  TrackingResult left = straightAheadAt(4);
  left.flows = {60.0, 60.0};
  EXPECT_DOUBLE_EQ(guide(left, 640, route, probability, c).goal_deg, 90.0);
}

// The braking profile looks ahead as far as braking from the fast speed takes: at 1.0 m/s and
// 0.3 m/s^2, (1 - 0.01) / 0.6 = 1.65 m, so a corner 1.2 m ahead already caps the speed at
// sqrt(0.01 + 0.6 * 1.2) = 0.854 m/s (the 0.8 m look-ahead alone would not see it).
TEST(TaughtRouteAhead, TheBrakingProfileStartsFarEnoughAheadForTheFastSpeed) {
  std::vector<TaughtPose> poses;
  for (int i = 0; i <= 12; ++i) poses.push_back({1, 0.1 * i, 0.0, 0.0});
  poses.push_back({1, 1.2, 0.0, M_PI / 2});  // keyframe 13: a turn on the spot 1.2 m from keyframe 0
  for (int k = 1; k <= 20; ++k) poses.push_back({1, 1.2, 0.1 * k, M_PI / 2});
  const PoseOnlyKeyframes route(poses);
  CandidateConfig c;
  c.follow_taught_speed = false;
  c.speed = 1.0;
  c.corner_decel = 0.3;
  const GuidanceResult g = guide(straightAheadAt(0), 640, route, MotionProbabilityConfig{}, c);
  EXPECT_NEAR(g.wanted_speed, std::sqrt(0.01 + 0.6 * 1.2), 1e-9);
}

// guide(): the wanted speed is slow + (fast - slow) min(1, p(straight) / full_speed_p_straight). With
// both flows f, p(straight) = exp(-f^2 / (2 * 20^2)) at 640 px; the default threshold exp(-1/2) is
// p(straight) at f = sigma = 20 px. A straight 4 m long: no corner and no end within the look-ahead.
TEST(TaughtRouteAhead, TheSpeedIsFullWhileTheFlowsAreWithinOneSigmaOfStraightAhead) {
  std::vector<TaughtPose> poses;
  for (int i = 0; i <= 40; ++i) poses.push_back({1, 0.1 * i, 0.0, 0.0});
  const PoseOnlyKeyframes route(poses);
  const MotionProbabilityConfig probability;
  CandidateConfig c;  // slow_speed 0.1
  c.follow_taught_speed = false;  // fast = speed = 0.4 m/s
  const auto wanted = [&](double f) {
    TrackingResult t = straightAheadAt(0);
    t.flows = {f, f};
    return guide(t, 640, route, probability, c).wanted_speed;
  };
  EXPECT_NEAR(wanted(0.0), 0.4, 1e-9);
  EXPECT_NEAR(wanted(10.0), 0.4, 1e-9);    // p = exp(-1/8) = 0.8825, above the threshold
  EXPECT_NEAR(wanted(-19.9), 0.4, 1e-9);   // p just above exp(-1/2)
  // f = 30 px: p = exp(-1.125) = 0.32465, confidence 0.32465 / 0.60653 = 0.53526: 0.1 + 0.3 * 0.53526.
  EXPECT_NEAR(wanted(30.0), 0.1 + 0.3 * std::exp(-1.125) / std::exp(-0.5), 1e-9);
  EXPECT_NEAR(wanted(-30.0), 0.1 + 0.3 * std::exp(-1.125) / std::exp(-0.5), 1e-9);
  // 1: linear in p(straight), as before (f = 10 px: 0.1 + 0.3 * 0.8825 = 0.3648).
  c.full_speed_p_straight = 1.0;
  EXPECT_NEAR(wanted(10.0), 0.1 + 0.3 * std::exp(-0.125), 1e-9);
  // A NaN flow makes a NaN speed, for the loop's guard to stop on (min(1, NaN) would have been full speed).
  EXPECT_FALSE(std::isfinite(wanted(std::nan(""))));
  // No valid decision (no flows): slow_speed.
  TrackingResult none = straightAheadAt(0);
  none.flows = {std::nullopt, std::nullopt};
  EXPECT_NEAR(guide(none, 640, route, probability, c).wanted_speed, 0.1, 1e-9);
}

// guide(): where the teach turned on the spot (taught speed below half slow_speed, a taught turn ahead),
// the repeat is told to turn on the spot too (turn_on_spot), towards the taught turn ahead.
TEST(TaughtRouteAhead, ATurnTaughtOnTheSpotIsRepeatedOnTheSpot) {
  // Keyframes 0..2 straight along x (0.2 m, 0.4 s apart: 0.5 m/s), 3..12 a turn on the spot at x = 0.4
  // in steps of 10 degrees 0.2 s apart (0 m/s), then 13..15 along y.
  std::vector<TaughtPose> poses;
  std::int64_t t = 1'000'000'000;
  for (int i = 0; i <= 2; ++i, t += 400'000'000) poses.push_back({1, 0.2 * i, 0.0, 0.0, t});
  for (int k = 1; k <= 10; ++k, t += 200'000'000) poses.push_back({1, 0.4, 0.0, k * M_PI / 18, t});
  for (int k = 1; k <= 3; ++k, t += 400'000'000) poses.push_back({1, 0.4, 0.2 * k, 10 * M_PI / 18, t});
  const PoseOnlyKeyframes route(poses);
  const MotionProbabilityConfig probability;
  CandidateConfig c;  // slow_speed 0.1, turn_in_place on, turn_feedforward on (look-ahead 0.3 m)
  // Keyframe 5 (30 degrees into the turn): keyframes 3..7 around it lie at one place, 0 m/s; the turn
  // ahead within 0.3 m is the rest of it, 100 - 30 = 70 degrees (the keyframes along y add none).
  GuidanceResult g = guide(straightAheadAt(5), 640, route, probability, c);
  ASSERT_TRUE(g.taught_speed);
  EXPECT_NEAR(*g.taught_speed, 0.0, 1e-12);
  EXPECT_TRUE(g.turn_on_spot);
  EXPECT_NEAR(g.feedforward_deg, 70.0, 1e-9);
  // On the straight before it (0.5 m/s) and after the turn (nothing left to turn): drive.
  EXPECT_FALSE(guide(straightAheadAt(0), 640, route, probability, c).turn_on_spot);
  EXPECT_FALSE(guide(straightAheadAt(14), 640, route, probability, c).turn_on_spot);
  // turn_in_place off: never.
  c.turn_in_place = false;
  EXPECT_FALSE(guide(straightAheadAt(5), 640, route, probability, c).turn_on_spot);
  // Without the feed-forward, the taught turn is still the target of the turn on the spot.
  c.turn_in_place = true;
  c.turn_feedforward = false;
  g = guide(straightAheadAt(5), 640, route, probability, c);
  EXPECT_TRUE(g.turn_on_spot);
  EXPECT_NEAR(g.feedforward_deg, 70.0, 1e-9);
}
