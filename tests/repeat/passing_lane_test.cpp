// Passing a standing obstacle beside the route (passing_lane.hpp) against hand computation: the taught
// path laid in the odometry frame from the tracked place and the heading error, lanes beside it checked
// in the real grid (PCL filters, inflation by robot radius + margin) of hand-made scans of a corridor
// with a person standing beside the path, and a pass from its start to its end.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/passing_lane.hpp"
#include "ffi/repeat/repeat_config.hpp"
#include "laser_scans.hpp"
#include "pose_only_keyframes.hpp"

using namespace ffi::repeat;
using ffi::msg::Pose2D;
using ffi::test::makeScan;
using ffi::test::PoseOnlyKeyframes;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;

// Keyframes every 0.5 m along the taught x axis, 0 to `length_m`, heading 0, one segment.
PoseOnlyKeyframes straightRoute(double length_m = 12.0) {
  std::vector<TaughtPose> p;
  for (int i = 0; i * 0.5 <= length_m + 1e-9; ++i) p.push_back({1, 0.5 * i, 0.0, 0.0});
  return PoseOnlyKeyframes(p);
}

struct Circle {
  double x, y, r;
};

// What the LiDAR at odometry pose `robot` sees of a corridor along the odometry x axis (walls y = left_y
// and y = right_y) and circles (odometry frame).
ffi::msg::LaserScan corridorScan(const Pose2D& robot, double left_y, double right_y, const std::vector<Circle>& circles) {
  return makeScan([&](double a) {
    const double heading = robot.theta + a, dx = std::cos(heading), dy = std::sin(heading);
    double best = kInf;
    if (dy > 1e-6) best = std::min(best, (left_y - robot.y) / dy);
    if (dy < -1e-6) best = std::min(best, (right_y - robot.y) / dy);
    for (const Circle& c : circles) {
      const double ox = c.x - robot.x, oy = c.y - robot.y, b = ox * dx + oy * dy, disc = b * b - (ox * ox + oy * oy - c.r * c.r);
      if (disc >= 0.0 && b - std::sqrt(disc) > 0.0) best = std::min(best, b - std::sqrt(disc));
    }
    return best;
  });
}

ObstacleGrid gridAt(const Pose2D& robot, const std::vector<Circle>& circles, double left_y = 1.2, double right_y = -1.2) {
  return buildObstacleGrid(corridorScan(robot, left_y, right_y, circles), ObstacleGridConfig{});
}

PassingInputs inputsAt(const PoseOnlyKeyframes& route, const Pose2D& odometry, double position, const PassingConfig& c = {}) {
  PassingInputs in;
  in.odometry = odometry;
  in.may_start = true;
  in.fresh_path = taughtPathInOdometry(route, position, 0.0, odometry, c.max_distance_m + c.lookahead_m + c.aim_m);
  return in;
}

const Circle kPersonBeside{2.5, -0.65, 0.3};

// The defaults without the start's wait (confirm_s), for the geometry; the wait has its own test.
PassingConfig instant() {
  PassingConfig c;
  c.enabled = true;  // opt-in
  c.confirm_s = 0.0;
  return c;
}  // 0.35 m from the path to their surface, 0.05 m inside radius + margin

}  // namespace

TEST(PassingLane, TheTaughtPathIsLaidFromTheTrackedPlaceAndTheHeadingErrorInTheOdometryFrame) {
  const auto route = straightRoute();
  // The robot's odometry frame is the teach's turned by 90 degrees and shifted; it stands at keyframe 2
  // (taught x = 1) turned 10 degrees to the right of the taught heading (the route lies 10 degrees left).
  const Pose2D odometry{10.0, 5.0, M_PI / 2};
  const TaughtPath path = taughtPathInOdometry(route, 2.0, 10.0 * kDeg, odometry, 1.2);
  ASSERT_EQ(path.size(), 4u);  // along 0, 0.5, 1.0, 1.5: up to the first vertex at least 1.2 m on
  EXPECT_NEAR(path[0].x, 10.0, 1e-12);
  EXPECT_NEAR(path[0].y, 5.0, 1e-12);
  // 0.5 m on, 10 degrees left of the robot's heading (+y in odometry): (10 - 0.5 sin 10, 5 + 0.5 cos 10).
  EXPECT_NEAR(path[1].x, 10.0 - 0.5 * std::sin(10.0 * kDeg), 1e-12);
  EXPECT_NEAR(path[1].y, 5.0 + 0.5 * std::cos(10.0 * kDeg), 1e-12);
  EXPECT_NEAR(path[3].along_m, 1.5, 1e-12);
  // Between keyframes: from the interpolated pose. A segment boundary ends the path; a turn on the spot
  // (keyframes at one place) adds no vertex.
  EXPECT_NEAR(taughtPathInOdometry(route, 2.5, 0.0, {0, 0, 0}, 1.0)[1].x, 0.25, 1e-12);
  const PoseOnlyKeyframes two_segments({{1, 0, 0, 0}, {1, 0.5, 0, 0}, {1, 0.5, 0, 0.5}, {1, 0.5, 0, 1.0}, {1, 1.0, 0, 1.0}, {2, 5, 5, 0}});
  const TaughtPath p2 = taughtPathInOdometry(two_segments, 0.0, 0.0, {0, 0, 0}, 10.0);
  ASSERT_EQ(p2.size(), 3u);
  EXPECT_NEAR(p2[2].along_m, 1.0, 1e-12);
  EXPECT_TRUE(taughtPathInOdometry(route, std::nan(""), 0.0, {0, 0, 0}, 1.0).empty());
}

TEST(PassingLane, APlaceOnThePathHasItsAlongDistanceAndItsSideAndAPathPointItsOffset) {
  const TaughtPath path{{0, 0, 0}, {2, 0, 2}, {2, 2, 4}};
  const PathPlace a = placeOnPath(path, {1.0, 0.3, 0.0});
  EXPECT_NEAR(a.along_m, 1.0, 1e-12);
  EXPECT_NEAR(a.lateral_m, 0.3, 1e-12);  // left of a path along +x
  const PathPlace b = placeOnPath(path, {2.2, 1.0, 0.0});
  EXPECT_NEAR(b.along_m, 3.0, 1e-12);
  EXPECT_NEAR(b.lateral_m, -0.2, 1e-12);  // right of a path along +y
  const auto p = pathPoint(path, 3.0, 0.5);
  EXPECT_NEAR(p[0], 1.5, 1e-12);
  EXPECT_NEAR(p[1], 1.0, 1e-12);
  const auto start = pathPoint(path, -1.0, 0.0);  // before the start: the start
  EXPECT_NEAR(start[0], 0.0, 1e-12);
}

// The corridor of the session-37 finding: walls 1.2 m to each side, a person 0.65 m to the right of the
// path 2.5 m ahead. The path is blocked (their surface is 0.35 m from it, the grid's inflation 0.4 m);
// the nearest free lane is a little to the left (about 0.05 m plus a cell of the grid), the lane driven
// 0.2 m further out (clearance_m), well within the lanes free to 0.8 m (wall 1.2 m less 0.4 m) and
// max_offset_m (0.5 m). Then the pass, as the robot drives it: abreast of them in the lane the path is
// still blocked beside it; once past them it steers back (lane 0), and back within done_lateral_m it ends.
TEST(PassingPlanner, PassesAPersonStandingBesideThePathInALaneThatKeepsClearAndReturnsOntoThePath) {
  const auto route = straightRoute();
  const PassingConfig config = instant();
  PassingPlanner planner(config);
  const Pose2D start{0.0, 0.0, 0.0};
  const PassingPlan p0 = planner.update(inputsAt(route, start, 0.0), gridAt(start, {kPersonBeside}));
  ASSERT_TRUE(p0.active);
  EXPECT_TRUE(p0.started);
  ASSERT_TRUE(p0.blocked_ahead_m);
  EXPECT_GT(*p0.blocked_ahead_m, 1.6);  // their inflated disc reaches the path from about x = 1.9
  EXPECT_LT(*p0.blocked_ahead_m, 2.6);
  EXPECT_GE(p0.lane_m, 0.05 + config.clearance_m - 1e-9);
  EXPECT_LE(p0.lane_m, 0.15 + config.clearance_m + 1e-9);
  EXPECT_NEAR(p0.goal_deg, std::atan2(p0.lane_m, config.aim_m) / kDeg, 1e-9);  // at the lane 1.5 m ahead
  EXPECT_NEAR(p0.lateral_m, 0.0, 1e-12);

  // Abreast of them, 0.3 m to the left: the path beside the robot is still blocked, the lane held.
  const Pose2D abreast{2.5, 0.3, 0.0};
  PassingInputs in = inputsAt(route, abreast, 5.0);
  in.may_start = false;  // a pass under way goes on without a fresh start
  const PassingPlan p1 = planner.update(in, gridAt(abreast, {kPersonBeside}));
  ASSERT_TRUE(p1.active);
  EXPECT_GT(p1.lane_m, 0.0);
  EXPECT_NEAR(p1.lateral_m, 0.3, 1e-9);
  // Past them (1 m behind): the path ahead is free, the lane is the path, the goal turns back right:
  // atan2(-0.3, 1.5).
  const Pose2D past{3.5, 0.3, 0.0};
  in.odometry = past;
  const PassingPlan p2 = planner.update(in, gridAt(past, {kPersonBeside}));
  ASSERT_TRUE(p2.active);
  EXPECT_EQ(p2.lane_m, 0.0);
  EXPECT_NEAR(p2.goal_deg, std::atan2(-0.3, config.aim_m) / kDeg, 1e-9);
  // Back within done_lateral_m (0.1 m) with the path free: over.
  const Pose2D back{4.5, 0.05, 0.0};
  in.odometry = back;
  const PassingPlan p3 = planner.update(in, gridAt(back, {kPersonBeside}));
  EXPECT_FALSE(p3.active);
  EXPECT_TRUE(p3.ended);
  EXPECT_FALSE(planner.active());
}

TEST(PassingPlanner, DoesNotStartOnAFreePathNorWithoutALaneNorWhileSomethingMovesNorWhenOff) {
  const auto route = straightRoute();
  const Pose2D start{0.0, 0.0, 0.0};
  {
    PassingPlanner planner(instant());
    const PassingPlan p = planner.update(inputsAt(route, start, 0.0), gridAt(start, {}));
    EXPECT_FALSE(p.active);
    EXPECT_FALSE(p.blocked_ahead_m);
  }
  {  // A person in the middle of the path: a lane needs 0.7 m and more (radius + inflation), beyond max_offset_m.
    PassingPlanner planner(instant());
    const PassingPlan p = planner.update(inputsAt(route, start, 0.0), gridAt(start, {{2.5, 0.0, 0.3}}));
    EXPECT_FALSE(p.active);
    ASSERT_TRUE(p.blocked_ahead_m);  // blocked, and said so, but no way past: the candidates wait
  }
  {  // A 1.2 m walkway (walls 0.6 m to each side: lanes up to 0.2 m free) and a person 0.45 m to the right
     // of the path (a lane needs 0.25 m to the left): no way past.
    PassingPlanner planner(instant());
    const PassingPlan p = planner.update(inputsAt(route, start, 0.0), gridAt(start, {{2.5, -0.45, 0.3}}, 0.6, -0.6));
    EXPECT_FALSE(p.active);
    EXPECT_TRUE(p.blocked_ahead_m);
  }
  {  // Something in the grid moves (or tracking is not confident): the planner may not start.
    PassingPlanner planner(instant());
    PassingInputs in = inputsAt(route, start, 0.0);
    in.may_start = false;
    EXPECT_FALSE(planner.update(in, gridAt(start, {kPersonBeside})).active);
  }
  {  // No taught path this cycle (no heading error measured): nothing.
    PassingPlanner planner(instant());
    PassingInputs in = inputsAt(route, start, 0.0);
    in.fresh_path.reset();
    EXPECT_FALSE(planner.update(in, gridAt(start, {kPersonBeside})).active);
  }
  {
    PassingConfig off = instant();
    off.enabled = false;
    PassingPlanner planner(off);
    EXPECT_FALSE(planner.update(inputsAt(route, start, 0.0), gridAt(start, {kPersonBeside})).active);
  }
}

TEST(PassingPlanner, ALostTrackerADetourOrMissingOdometryEndsAPassUnderWay) {
  const auto route = straightRoute();
  const Pose2D start{0.0, 0.0, 0.0};
  for (const bool suspend : {true, false}) {
    PassingPlanner planner(instant());
    ASSERT_TRUE(planner.update(inputsAt(route, start, 0.0), gridAt(start, {kPersonBeside})).active);
    PassingInputs in = inputsAt(route, start, 0.0);
    if (suspend) {
      in.suspend = true;
    } else {
      in.odometry.reset();
    }
    const PassingPlan p = planner.update(in, gridAt(start, {kPersonBeside}));
    EXPECT_FALSE(p.active);
    EXPECT_TRUE(p.ended);
  }
}

// Between two people (0.65 m to the right and 0.95 m to the left of the path, both 2.5 m ahead) the free
// lanes run from about 0.1 m to 0.25 m left (the left one's surface 0.65 m away, less 0.4 m): the lane
// is their middle, not 0.2 m beyond the nearest (which would be off their free range).
TEST(PassingPlanner, TakesTheMiddleOfANarrowGap) {
  const auto route = straightRoute();
  PassingPlanner planner(instant());
  const Pose2D start{0.0, 0.0, 0.0};
  const PassingPlan p = planner.update(inputsAt(route, start, 0.0), gridAt(start, {kPersonBeside, {2.5, 0.95, 0.3}}));
  ASSERT_TRUE(p.active);
  EXPECT_GT(p.lane_m, 0.05);
  EXPECT_LT(p.lane_m, 0.25);
}

// The side chosen first is kept: when the person on the right has gone and another stands 0.55 m to the
// left (shutting every lane on that side, while the right lanes from about 0.1 m are free), the planner
// holds its lane rather than swing the robot across the path (the candidates, which alone decide what is
// free, stop it if the way is shut).
TEST(PassingPlanner, HoldsItsSideWhenItsLanesShut) {
  const auto route = straightRoute();
  PassingPlanner planner(instant());
  const Pose2D start{0.0, 0.0, 0.0};
  const PassingPlan p0 = planner.update(inputsAt(route, start, 0.0), gridAt(start, {kPersonBeside}));
  ASSERT_TRUE(p0.active);
  ASSERT_GT(p0.lane_m, 0.0);
  PassingInputs in = inputsAt(route, start, 0.0);
  in.may_start = false;
  const PassingPlan p1 = planner.update(in, gridAt(start, {{2.5, 0.55, 0.3}}));
  ASSERT_TRUE(p1.active);
  EXPECT_EQ(p1.lane_m, p0.lane_m);
  PassingPlanner fresh(instant());  // a planner starting now would go right
  const PassingPlan p2 = fresh.update(inputsAt(route, start, 0.0), gridAt(start, {{2.5, 0.55, 0.3}}));
  ASSERT_TRUE(p2.active);
  EXPECT_LT(p2.lane_m, 0.0);
}

// Hysteresis: the person steps away (the path reads free) while the robot is still short of where the
// path was blocked: it keeps to its lane until it has passed that point, then returns.
TEST(PassingPlanner, ReturnsOnlyPastWhereThePathWasBlocked) {
  const auto route = straightRoute();
  PassingPlanner planner(instant());
  const Pose2D start{0.0, 0.0, 0.0};
  const PassingPlan p0 = planner.update(inputsAt(route, start, 0.0), gridAt(start, {kPersonBeside}));
  ASSERT_TRUE(p0.active);
  PassingInputs in = inputsAt(route, start, 0.0);
  in.may_start = false;
  in.odometry = Pose2D{1.0, 0.05, 0.0};
  const PassingPlan p1 = planner.update(in, gridAt(*in.odometry, {}));
  ASSERT_TRUE(p1.active) << "the pass ended beside the place the path was blocked";
  EXPECT_EQ(p1.lane_m, p0.lane_m);
  in.odometry = Pose2D{3.3, 0.25, 0.0};  // past their inflated disc (to x = 2.5 + 0.7 and a cell)
  const PassingPlan p2 = planner.update(in, gridAt(*in.odometry, {}));
  ASSERT_TRUE(p2.active);
  EXPECT_EQ(p2.lane_m, 0.0);
}

// A pass that has gone max_distance_m along the path ends, and no new one is laid from the robot's
// offset place until it has travelled lookahead_m on (offsets would otherwise add up pass after pass).
TEST(PassingPlanner, ALongPassEndsAndIsNotLaidAgainAtOnce) {
  const auto route = straightRoute(30.0);
  PassingConfig config = instant();
  config.max_distance_m = 2.0;
  PassingPlanner planner(config);
  const Pose2D start{0.0, 0.0, 0.0};
  // A row of people 0.6 m to the right all along: the path stays blocked, also laid 5 cm to the left.
  std::vector<Circle> row;
  for (int i = 1; i <= 12; ++i) row.push_back({0.7 * i, -0.6, 0.3});
  ASSERT_TRUE(planner.update(inputsAt(route, start, 0.0, config), gridAt(start, row)).active);
  PassingInputs in = inputsAt(route, start, 0.0, config);
  const Pose2D on{2.5, 0.05, 0.0};
  in.odometry = on;
  const PassingPlan p = planner.update(in, gridAt(on, row));
  EXPECT_FALSE(p.active);
  EXPECT_TRUE(p.ended);
  in = inputsAt(route, on, 5.0, config);
  EXPECT_FALSE(planner.update(in, gridAt(on, row)).active) << "laid again at once from the offset place";
  const Pose2D later{2.5 + config.lookahead_m + 0.1, 0.05, 0.0};
  in = inputsAt(route, later, (2.5 + config.lookahead_m + 0.1) / 0.5, config);
  EXPECT_TRUE(planner.update(in, gridAt(later, row)).active);
}

// A route that comes back past itself 0.6 m to the side (an out-and-back): a robot passing in a lane
// 0.35 m towards the other leg is still projected on its own leg.
TEST(PassingLane, AProjectionWithinAWindowStaysOnItsOwnLegOfTheRoute) {
  const TaughtPath path{{0, 0, 0}, {5, 0, 5}, {5, 0.6, 5.6}, {0, 0.6, 10.6}};
  const Pose2D robot{2.0, 0.35, 0.0};
  EXPECT_NEAR(placeOnPath(path, robot).along_m, 8.6, 1e-9);  // nearest over the whole path: the other leg
  const PathPlace own = placeOnPath(path, robot, 1.0, 3.0);
  EXPECT_NEAR(own.along_m, 2.0, 1e-9);
  EXPECT_NEAR(own.lateral_m, 0.35, 1e-9);
  const auto beyond = pathPoint(TaughtPath{{0, 0, 0}, {1, 0, 1}}, 1.5, 0.2);  // on along the last edge
  EXPECT_NEAR(beyond[0], 1.5, 1e-12);
  EXPECT_NEAR(beyond[1], 0.2, 1e-12);
}

// A pass starts only when its conditions held on every cycle for confirm_s (1 s): someone who has just
// begun to walk into the path is not yet tracked as moving, and a cycle in which something moves (or the
// path reads free, or no lane is free) starts the wait again.
TEST(PassingPlanner, StartsOnlyWhenThePathStayedBlockedForConfirmSeconds) {
  const auto route = straightRoute();
  PassingConfig config;  // confirm_s 1 s
  config.enabled = true;
  PassingPlanner planner(config);
  const Pose2D start{0.0, 0.0, 0.0};
  const auto grid = gridAt(start, {kPersonBeside});
  PassingInputs in = inputsAt(route, start, 0.0);
  auto at = [&](double t, bool may_start) {
    in.t_s = t;
    in.may_start = may_start;
    return planner.update(in, grid);
  };
  EXPECT_FALSE(at(0.0, true).active);
  EXPECT_FALSE(at(0.6, true).active);
  EXPECT_FALSE(at(0.7, false).active);  // something moved: the wait starts again
  EXPECT_FALSE(at(0.8, true).active);
  EXPECT_FALSE(at(1.7, true).active);
  const PassingPlan p = at(1.8, true);
  EXPECT_TRUE(p.active);
  EXPECT_TRUE(p.started);
}

// With no free lane on its side for give_up_s (2 s) the pass ends, and a new one, laid from where the
// robot is, may take the other side.
TEST(PassingPlanner, GivesUpASideThatStaysShut) {
  const auto route = straightRoute();
  PassingPlanner planner(instant());
  const Pose2D start{0.0, 0.0, 0.0};
  ASSERT_GT(planner.update(inputsAt(route, start, 0.0), gridAt(start, {kPersonBeside})).lane_m, 0.0);
  const auto shut = gridAt(start, {{2.5, 0.55, 0.3}});  // the left lanes shut, the right ones free
  PassingInputs in = inputsAt(route, start, 0.0);
  in.may_start = false;
  in.t_s = 0.1;
  EXPECT_TRUE(planner.update(in, shut).active);
  in.t_s = 2.0;
  EXPECT_TRUE(planner.update(in, shut).active);
  in.t_s = 2.2;
  const PassingPlan ended = planner.update(in, shut);
  EXPECT_FALSE(ended.active);
  EXPECT_TRUE(ended.ended);
  in.may_start = true;
  in.t_s = 2.3;
  const PassingPlan again = planner.update(in, shut);
  ASSERT_TRUE(again.active);
  EXPECT_LT(again.lane_m, 0.0);
}

TEST(PassingConfig, RulesBetweenValuesAreRefusedByName) {
  RepeatConfig c;
  c.passing.offset_step_m = 0.6;
  EXPECT_THROW(validate(c), ffi::config::ConfigError);
  c = RepeatConfig{};
  c.passing.done_lateral_m = c.passing.max_offset_m;
  try {
    validate(c);
    FAIL() << "a pass that ends before it begins was accepted";
  } catch (const ffi::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("repeat.passing.done_lateral_m"), std::string::npos) << e.what();
  }
  c = RepeatConfig{};
  c.passing.max_speed = 0.05;  // below the slowest candidate set
  EXPECT_THROW(validate(c), ffi::config::ConfigError);
  c = RepeatConfig{};
  c.passing.lookahead_m = std::nan("");
  EXPECT_THROW(validate(c), ffi::config::ConfigError);
  c = RepeatConfig{};
  c.passing.lookahead_m = 5.0;  // beyond the 8 m grid's half
  EXPECT_THROW(validate(c), ffi::config::ConfigError);
  c.grid.size_m = 10.0;
  EXPECT_NO_THROW(validate(c));
}
