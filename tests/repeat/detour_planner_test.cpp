// The bounded detour: when it starts (blocked long enough, tracking confident), the corridor it keeps
// to, the bias back to the route, when it ends; and a passage too narrow to go round.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ffi/repeat/detour_motion.hpp"
#include "ffi/repeat/detour_planner.hpp"
#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/safety_supervisor.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"
#include "laser_scans.hpp"

using namespace ffi::repeat;

namespace {

DetourInputs blocked(double t, ffi::msg::Pose2D pose = {}) {
  DetourInputs in;
  in.t_s = t;
  in.odometry = pose;
  in.confident = true;
  in.blocked_towards_route = true;
  return in;
}

DetourConfig enabled() {
  DetourConfig c;
  c.enabled = true;
  return c;
}

}  // namespace

TEST(DetourPlanner, StartsOnlyAfterWaitingWithConfidentTrackingAndWidensTheDeviation) {
  const DetourConfig c = enabled();  // wait 5 s, 70 degrees
  DetourPlanner planner(c, 25.0);
  auto unsure = blocked(0.0);
  unsure.confident = false;  // and never confident before (nor within confident_within_m: next test)
  EXPECT_FALSE(planner.update(unsure).active);
  unsure.t_s = 4.9;
  EXPECT_FALSE(planner.update(unsure).active);
  unsure.t_s = 5.1;
  EXPECT_FALSE(planner.update(unsure).active) << "no detour while tracking is unsure";
  const auto plan = planner.update(blocked(5.2));
  EXPECT_TRUE(plan.active);
  EXPECT_TRUE(plan.started);
  EXPECT_DOUBLE_EQ(plan.max_deviation_deg, 70.0);
  EXPECT_DOUBLE_EQ(plan.lateral_m, 0.0);
  // A way that clears before wait_s starts no detour, and the wait begins again.
  DetourPlanner patient(c, 25.0);
  patient.update(blocked(0.0));
  DetourInputs clear;
  clear.t_s = 3.0;
  clear.free_towards_route = true;
  EXPECT_FALSE(patient.update(clear).active);
  EXPECT_FALSE(patient.update(blocked(6.0)).active);
  EXPECT_TRUE(patient.update(blocked(11.1)).active);
  // Disabled: never.
  DetourConfig off;
  off.enabled = false;
  DetourPlanner never(off, 25.0);
  never.update(blocked(0.0));
  EXPECT_FALSE(never.update(blocked(100.0)).active);
}

// Found by the campus path 2 soak (session 20, seed 101, detour on): a cart parked on the path; the
// robot stopped 0.28 m behind it, the cart filled the camera's view and the keyframes matched with 20 to
// 35 inliers (under min_inliers 40), so the detour waited 65 s for one confident frame. Confident 1.3 m
// of odometry before the stop is confident enough to know where along the route the robot is.
TEST(DetourPlanner, AnObstacleFillingTheViewStillLetsItStartIfTrackingWasConfidentJustBefore) {
  const DetourConfig c = enabled();  // wait 5 s, confident within 2 m
  const auto unsure = [](double t, double x) {
    auto in = blocked(t, {x, 0.0, 0.0});
    in.confident = false;
    return in;
  };
  DetourPlanner planner(c, 25.0);
  auto moving = unsure(0.0, 0.0);
  moving.confident = true;
  moving.blocked_towards_route = false;
  planner.update(moving);  // confident at x = 0, driving
  EXPECT_FALSE(planner.update(unsure(1.0, 1.3)).active);  // stopped 1.3 m on, blocked, unsure
  const auto plan = planner.update(unsure(6.1, 1.3));
  EXPECT_TRUE(plan.active);
  EXPECT_TRUE(plan.started);
  // Lost is not unsure: no start.
  DetourPlanner lost_planner(c, 25.0);
  lost_planner.update(moving);
  auto lost = unsure(1.0, 1.3);
  lost.lost = true;
  lost_planner.update(lost);
  lost.t_s = 6.1;
  EXPECT_FALSE(lost_planner.update(lost).active);
  EXPECT_TRUE(lost_planner.update(unsure(6.2, 1.3)).active) << "found again (searching), still within 2 m";
  // Too far since the last confident frame (odometry alone over 2.5 m): no start.
  DetourPlanner far_planner(c, 25.0);
  far_planner.update(moving);
  far_planner.update(unsure(1.0, 2.5));
  EXPECT_FALSE(far_planner.update(unsure(6.1, 2.5)).active);
  // confident_within_m 0: only a confident frame starts it, as before.
  DetourConfig strict = c;
  strict.confident_within_m = 0.0;
  DetourPlanner strict_planner(strict, 25.0);
  strict_planner.update(moving);
  strict_planner.update(unsure(1.0, 1.3));
  EXPECT_FALSE(strict_planner.update(unsure(6.1, 1.3)).active);
  EXPECT_TRUE(strict_planner.update(blocked(6.2, {1.3, 0.0, 0.0})).active);
}

// Going round, the camera looks past the route and the tracker may be lost: while the odometry bridge
// carries the robot (at most bridge.max_distance_m from the last confident match) the detour goes on by
// odometry; past the bridge it is suspended (the safety rules stop the robot) and resumes when found.
// Lost and bridged never starts one.
TEST(DetourPlanner, ALostTrackerSuspendsTheDetourOnlyWhenNoBridgeCarriesTheRobot) {
  const DetourConfig c = enabled();
  DetourPlanner planner(c, 25.0);
  planner.update(blocked(0.0));
  ASSERT_TRUE(planner.update(blocked(5.5)).active);
  auto lost = blocked(7.0, {0.8, 0.6, 0.5});
  lost.confident = false;
  lost.lost = true;
  lost.bridged = true;
  const auto carried = planner.update(lost);
  EXPECT_TRUE(carried.active);
  EXPECT_NEAR(carried.lateral_m, 0.6, 1e-12);
  lost.bridged = false;  // the bridge's distance used up
  EXPECT_FALSE(planner.update(lost).active);
  EXPECT_TRUE(planner.active()) << "suspended, not ended";
  lost.lost = false;  // found again
  EXPECT_TRUE(planner.update(lost).active);

  DetourPlanner never(c, 25.0);
  auto bridged_lost = blocked(0.0);
  bridged_lost.confident = false;
  bridged_lost.lost = true;
  bridged_lost.bridged = true;
  never.update(bridged_lost);
  bridged_lost.t_s = 6.0;
  EXPECT_FALSE(never.update(bridged_lost).active);
  EXPECT_FALSE(never.active());
}

TEST(DetourPlanner, MeasuresTheOffsetBiasesBackAndKeepsToTheCorridor) {
  const DetourConfig c = enabled();
  DetourPlanner planner(c, 25.0);
  planner.update(blocked(0.0, {2.0, 1.0, M_PI / 2}));  // the route runs along +y here
  ASSERT_TRUE(planner.update(blocked(6.0, {2.0, 1.0, M_PI / 2})).active);
  // 0.5 m to the right of the route (x grew by 0.5 while facing +y), turned 0.3 rad to the right.
  auto in = blocked(7.0, {2.5, 2.0, M_PI / 2 - 0.3});
  const auto plan = planner.update(in);
  EXPECT_NEAR(plan.lateral_m, -0.5, 1e-12);
  EXPECT_NEAR(plan.heading_offset_rad, -0.3, 1e-12);
  // The route's direction in the robot frame: 0.3 rad to the left of the heading.
  EXPECT_NEAR(plan.route_direction_deg, 0.3 * 180.0 / M_PI, 1e-9);
  // The window is around the route's direction, not the goal: ending 60 deg right of the heading is
  // 77 deg from the route (refused), 60 deg left is 43 deg from it (allowed).
  EXPECT_FALSE(planner.allows(plan, 1.0, 0.0, -60.0));
  EXPECT_TRUE(planner.allows(plan, 1.0, 0.0, 60.0));
  // 1.4 m to the right: a candidate ending 0.5 m further right leaves the 1.5 m corridor, one going left is fine.
  const auto far = planner.update(blocked(8.0, {3.4, 2.0, M_PI / 2}));
  EXPECT_NEAR(far.lateral_m, -1.4, 1e-12);
  EXPECT_FALSE(planner.withinCorridor(far, 1.0, -0.5));
  EXPECT_TRUE(planner.withinCorridor(far, 1.0, 0.5));
  EXPECT_TRUE(planner.withinCorridor(far, 1.0, -0.05));
  // A lost tracker suspends the detour (the robot stops); found again, it goes on where it was.
  auto lost = blocked(9.0, {3.4, 2.0, M_PI / 2});
  lost.lost = true;
  lost.confident = false;
  EXPECT_FALSE(planner.update(lost).active);
  EXPECT_TRUE(planner.active());
  auto found = blocked(10.0, {3.4, 2.0, M_PI / 2});
  found.confident = false;  // not yet confident again: a detour under way goes on
  const auto again = planner.update(found);
  EXPECT_TRUE(again.active);
  EXPECT_NEAR(again.lateral_m, -1.4, 1e-12);
}

TEST(DetourPlanner, EndsWhenBackOnTheRouteWithTheWayFree) {
  const DetourConfig c = enabled();
  DetourPlanner planner(c, 25.0);
  planner.update(blocked(0.0));
  ASSERT_TRUE(planner.update(blocked(5.5)).active);
  DetourInputs free_way;
  free_way.confident = true;
  free_way.free_towards_route = true;
  free_way.t_s = 6.0;
  free_way.odometry = ffi::msg::Pose2D{0.3, 0.05, 0.0};  // not round yet: the way ahead looks free for a moment
  EXPECT_TRUE(planner.update(free_way).active) << "ended before going round";
  free_way.t_s = 9.0;
  free_way.odometry = ffi::msg::Pose2D{1.5, 0.8, 0.0};  // beside the obstacle
  EXPECT_TRUE(planner.update(free_way).active);
  free_way.t_s = 12.0;
  free_way.odometry = ffi::msg::Pose2D{1.0, 0.1, 0.0};  // back on the line, but in front of it (backed off)
  EXPECT_TRUE(planner.update(free_way).active) << "ended in front of the obstacle: the route ahead is not clear";
  free_way.t_s = 14.0;
  free_way.route_clear = true;
  free_way.odometry = ffi::msg::Pose2D{3.5, 0.1, 0.0};  // past it, back on the line, the route clear ahead
  const auto plan = planner.update(free_way);
  EXPECT_TRUE(plan.ended);
  EXPECT_FALSE(plan.active);
  EXPECT_FALSE(planner.active());
}

TEST(DetourPlanner, APassageTooNarrowToGoRoundStopsWithItsOwnReason) {
  // Come up to a box 0.45 m ahead filling the way, walls 0.45 m to each side: nothing fits round it.
  const auto range = [](double a) {
    const double c = std::cos(a), s = std::sin(a);
    double r = std::numeric_limits<double>::infinity();
    if (c > 0 && std::abs(0.45 * s / c) <= 0.45) r = std::min(r, 0.45 / c);  // the box front
    if (std::abs(s) > 1e-6) r = std::min(r, 0.45 / std::abs(s));            // the walls
    return r > 20 ? std::numeric_limits<double>::infinity() : r;
  };
  const auto scan = ffi::test::makeScan(range);
  ObstacleGridConfig gc;
  gc.robot_radius_m = 0.2;  // a small robot: it fits between the walls, not round the box
  const ObstacleGrid grid = buildObstacleGrid(scan, gc);
  const auto candidates = sampleCandidates({}, {0.1, 0.0});
  DetourPlanner planner(enabled(), 25.0);
  planner.update(blocked(0.0));
  const auto plan = planner.update(blocked(6.0));
  ASSERT_TRUE(plan.active);
  const CandidateConfig cc;
  const DetourConfig dc = enabled();
  // No lane round it that can be reached (the free lines beyond the walls cannot): no motion at all,
  // not even backing off.
  const auto detour = chooseDetourMotion(candidates, grid, planner, plan, 0.2, cc, dc, {});
  EXPECT_FALSE(detour.lane_m.has_value()) << *detour.lane_m;
  EXPECT_EQ(detour.motion, DetourMotion::None) << toString(detour.motion);
  const auto& choice = detour.choice;
  SafetyInputs in;
  in.scan_age_s = 0.0;
  in.free_candidates = choice.free;
  in.usable_candidates = choice.usable;
  in.have_candidate = choice.best.has_value();
  in.detouring = plan.active;
  const auto decision = superviseCycle(in, {});
  EXPECT_FALSE(decision.drive);
  EXPECT_TRUE(decision.reason == StopReason::NoPassage || decision.reason == StopReason::Blocked) << toString(decision.reason);
  EXPECT_FALSE(decision.detail.empty());
}

// Found in the box detour run: the robot stopped 0.6 m from the box, where nothing within the window of
// the route's direction gets round it; what it may do instead, in order.
TEST(DetourMotion, TooCloseToGoRoundItBacksOffAndNeverDrivesIntoTheBox) {
  // A box 0.7 m wide whose front is 0.6 m ahead of the robot's centre.
  const auto boxAhead = [](double a) {
    const double c = std::cos(a), s = std::sin(a);
    if (c <= 0) return std::numeric_limits<double>::infinity();
    const double r = 0.6 / c;
    return std::abs(r * s) <= 0.35 ? r : std::numeric_limits<double>::infinity();
  };
  ObstacleGridConfig gc;
  gc.robot_radius_m = 0.35;
  const ObstacleGrid grid = buildObstacleGrid(ffi::test::makeScan(boxAhead), gc);
  ASSERT_FALSE(grid.blocked(0.0, 0.0));
  CandidateConfig cc;
  cc.min_lookahead_m = 0.8;
  const auto candidates = sampleCandidates(cc, {});
  const DetourConfig dc = enabled();  // window 70 deg, back off at most 1 m
  DetourPlanner planner(dc, 25.0);
  planner.update(blocked(0.0));
  DetourPlan plan = planner.update(blocked(6.0));
  ASSERT_TRUE(plan.active);
  const auto motion = chooseDetourMotion(candidates, grid, planner, plan, 0.2, cc, dc, {});
  ASSERT_TRUE(motion.choice.best.has_value());
  EXPECT_NE(motion.motion, DetourMotion::Candidate) << "a moving candidate was free 0.25 m from the box";
  EXPECT_LE(motion.choice.best->command.v, 0.0);  // nothing carries it forward into the box
  EXPECT_EQ(motion.motion, DetourMotion::BackOff);
  EXPECT_LT(motion.choice.best->command.v, 0.0);
  EXPECT_GE(motion.choice.best->command.v, -cc.max_accel * cc.control_period_s - 1e-12);  // one cycle of braking
  EXPECT_DOUBLE_EQ(motion.choice.best->command.omega, 0.0);
  for (const auto& p : motion.choice.best->points) EXPECT_LT(p[0], 0.0);  // it checked the way behind
  // A wall behind as well: no back-off; max_backoff_m behind where it began: no more either.
  const auto boxed = [&](double a) { return std::cos(a) < -0.5 ? 0.4 / std::abs(std::cos(a)) : boxAhead(a); };
  const ObstacleGrid cornered = buildObstacleGrid(ffi::test::makeScan(boxed), gc);
  EXPECT_NE(chooseDetourMotion(candidates, cornered, planner, plan, 0.2, cc, dc, {}).motion, DetourMotion::BackOff);
  DetourPlan far_back = plan;
  far_back.forward_m = -dc.max_backoff_m;
  EXPECT_NE(chooseDetourMotion(candidates, grid, planner, far_back, 0.2, cc, dc, {}).motion, DetourMotion::BackOff);
  // Turned 60 deg off the route (not facing along it): it does not back off (that would move it
  // sideways); with nothing free it stays.
  DetourPlan turned = plan;
  turned.heading_offset_rad = -60.0 * M_PI / 180.0;
  turned.route_direction_deg = 60.0;
  EXPECT_NE(chooseDetourMotion(candidates, grid, planner, turned, 0.2, cc, dc, {}).motion, DetourMotion::BackOff);
  // Backed off to 1.6 m from the box: it goes round, moving, towards the first free lane beside it.
  const auto further = [](double a) {
    const double c = std::cos(a), s = std::sin(a);
    if (c <= 0) return std::numeric_limits<double>::infinity();
    const double r = 1.6 / c;
    return std::abs(r * s) <= 0.35 ? r : std::numeric_limits<double>::infinity();
  };
  const auto round = chooseDetourMotion(candidates, buildObstacleGrid(ffi::test::makeScan(further), gc), planner, plan, 0.2, cc, dc, {});
  EXPECT_EQ(round.motion, DetourMotion::Candidate) << toString(round.motion);
  EXPECT_NE(round.side, 0);
  ASSERT_TRUE(round.lane_m.has_value());
  EXPECT_GE(std::abs(*round.lane_m), 0.35 + 0.35) << "the lane must clear the box by the robot's radius";
  EXPECT_LE(std::abs(*round.lane_m), dc.max_lateral_m);
  EXPECT_GT(std::abs(round.goal_deg), 20.0);
  ASSERT_TRUE(round.choice.best);
  EXPECT_GT(round.choice.best->command.v, 0.0);
  // Nothing in the way: the lane is the route itself, the goal the route's direction.
  const auto open = chooseDetourMotion(candidates, buildObstacleGrid(ffi::test::openScan(), gc), planner, plan, 0.2, cc, dc, {});
  ASSERT_TRUE(open.lane_m.has_value());
  EXPECT_DOUBLE_EQ(*open.lane_m, 0.0);
  EXPECT_NEAR(open.goal_deg, 0.0, 1e-9);
  // Past the box, 0.9 m to its left: the lane is the route, the goal points back to it (right).
  DetourPlan beside = plan;
  beside.lateral_m = 0.9;
  beside.side = 1;
  const auto back_to_route = chooseDetourMotion(candidates, buildObstacleGrid(ffi::test::openScan(), gc), planner, beside, 0.2, cc, dc, {});
  ASSERT_TRUE(back_to_route.lane_m.has_value());
  EXPECT_DOUBLE_EQ(*back_to_route.lane_m, 0.0);
  EXPECT_NEAR(back_to_route.goal_deg, -std::atan2(0.9, dc.lane_aim_m) * 180.0 / M_PI, 1e-9);
}

// Found in the box detour run: backing off one cycle freed a candidate for one cycle, and the robot went
// back and forth at the box's corner for a minute. A back-off, once begun, goes on for backoff_step_m.
TEST(DetourPlanner, ABackOffOnceBegunGoesOnForItsStep) {
  DetourPlanner planner(enabled(), 25.0);  // backoff_step_m 0.5
  planner.update(blocked(0.0));
  ASSERT_TRUE(planner.update(blocked(6.0)).active);
  EXPECT_FALSE(planner.update(blocked(6.1)).backing_off);
  planner.startBackOff(0.0);
  EXPECT_TRUE(planner.update(blocked(6.2, {-0.1, 0.0, 0.0})).backing_off);
  planner.startBackOff(-0.1);  // asked again while under way: the target stays 0.5 m behind where it began
  EXPECT_TRUE(planner.update(blocked(6.3, {-0.45, 0.0, 0.0})).backing_off);
  EXPECT_FALSE(planner.update(blocked(6.4, {-0.51, 0.0, 0.0})).backing_off);
  planner.startBackOff(-0.51);
  planner.stopBackOff();
  EXPECT_FALSE(planner.update(blocked(6.5, {-0.51, 0.0, 0.0})).backing_off);
}
