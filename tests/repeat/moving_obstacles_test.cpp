// Moving obstacles (runtime/repeat/moving_obstacles.hpp, moving_evasion.hpp): people tracked from scan to
// scan through the real grid filters, predicted at constant velocity, candidates checked against where
// they will be, and moving out of a person's way when braking would leave the robot in it.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ffi/repeat/moving_evasion.hpp"
#include "ffi/repeat/moving_obstacles.hpp"
#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/repeat_config.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"
#include "laser_scans.hpp"

using namespace ffi::repeat;
using ffi::test::makeScan;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Circle {
  double x, y, r;
};

// A scan from the robot's centre (robot frame) of circles and, optionally, a wall x = wall_x behind.
ffi::msg::LaserScan sceneScan(const std::vector<Circle>& circles, double wall_x = 0.0) {
  return makeScan([&](double a) {
    double best = kInf;
    for (const Circle& c : circles) {
      const double b = c.x * std::cos(a) + c.y * std::sin(a), q = c.x * c.x + c.y * c.y - c.r * c.r, disc = b * b - q;
      if (disc >= 0.0 && b - std::sqrt(disc) > 0.0) best = std::min(best, b - std::sqrt(disc));
    }
    if (wall_x < 0.0 && std::cos(a) < -1e-6) best = std::min(best, wall_x / std::cos(a));
    return best;
  });
}

}  // namespace

// A person in front of a wall is an object; the wall (wider than max_object_radius_m), a stretch of it
// seen between two pillars (cut off by nearer things on both sides) and a box pressed against it (no
// range step to the wall beside it) are not.
TEST(MovingObstacleSegments, OnlyThingsStandingInFrontOfTheirSurroundingsAreObjects) {
  const ScanMount mount;
  const auto person = foregroundObjects(sceneScan({{2.0, 0.0, 0.25}}, -3.0), mount, 0.2, 0.8);
  ASSERT_EQ(person.size(), 1u);
  EXPECT_NEAR(person[0].x, 2.0 - 0.25 * 0.7, 0.1);  // the seen arc's centre lies short of the person's
  EXPECT_NEAR(person[0].y, 0.0, 0.02);
  EXPECT_NEAR(person[0].radius_m, 0.24, 0.04);
  // Their near face (1.75 m) is the arc's centre (about pi r / 4 short of theirs: beams evenly spaced in
  // bearing) less near_m, about r (1 - pi / 4) = 0.05 m; the radius (0.26) would put it 0.21 m nearer.
  EXPECT_NEAR(person[0].near_m, 0.25 * (1.0 - M_PI / 4.0), 0.01);
  EXPECT_NEAR(std::hypot(person[0].x, person[0].y) - person[0].near_m, 1.75, 0.01);
  // Two pillars 1 m behind the robot hide all but a 0.35 m stretch of the wall 3 m behind: not an object.
  const auto stretch = foregroundObjects(sceneScan({{-1.0, 0.3, 0.12}, {-1.0, -0.3, 0.12}}, -3.0), mount, 0.2, 0.8);
  for (const auto& o : stretch) EXPECT_GT(o.x, -2.0) << "the wall's stretch between the pillars was taken for an object";
  EXPECT_EQ(stretch.size(), 2u);  // the pillars themselves, in front of the wall
  EXPECT_TRUE(foregroundObjects(sceneScan({{-2.85, 0.0, 0.2}}, -3.0), mount, 0.2, 0.8).empty()) << "a box against the wall";
  // Beyond max_range_m: left out. A missing beam inside the person does not split them.
  ScanMount near = mount;
  near.max_range_m = 1.5;
  EXPECT_TRUE(foregroundObjects(sceneScan({{2.0, 0.0, 0.25}}), near, 0.2, 0.8).empty());
  auto dropout = sceneScan({{2.0, 0.0, 0.25}});
  dropout.ranges[180] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(foregroundObjects(dropout, mount, 0.2, 0.8).size(), 1u);
  // A person straddling the scan's seam (straight behind, at +-180 degrees) is one object, not two halves.
  const auto behind = foregroundObjects(sceneScan({{-2.0, 0.0, 0.25}}), mount, 0.2, 0.8);
  ASSERT_EQ(behind.size(), 1u);
  EXPECT_NEAR(behind[0].y, 0.0, 0.02);
}

// A person crossing 2 m ahead at 0.8 m/s, a pillar and a wall, seen by a standing robot: only the person is predicted, with their velocity; the wall is background.
TEST(MovingObstacleTracker, APersonCrossingIsPredictedAndStandingThingsAreNot) {
  MovingObstacleTracker tracker;
  const ffi::msg::Pose2D pose{0.0, 0.0, 0.0};
  for (int k = 0; k <= 8; ++k) {
    const double t = 0.1 * k;
    tracker.observeOdometry(t, pose);
    tracker.observeScan(t, foregroundObjects(sceneScan({{2.0, -1.5 + 0.8 * t, 0.25}, {1.0, 1.8, 0.2}}, -3.0), {}, 0.2, 0.8));
  }
  const auto moving = tracker.moving(0.8, pose);
  ASSERT_EQ(moving.size(), 1u) << "the pillar or the wall was predicted as moving";
  // The centre of the seen arc lies short of the person's (towards the robot) by up to 2r/pi.
  EXPECT_NEAR(moving[0].x, 2.0 - 0.1, 0.12);
  EXPECT_NEAR(moving[0].y, -1.5 + 0.8 * 0.8, 0.12);
  EXPECT_NEAR(moving[0].vx, 0.0, 0.1);
  EXPECT_NEAR(moving[0].vy, 0.8, 0.1);
  // Predicted half a second later, in the frame of a robot turned by 90 degrees left.
  const auto turned = tracker.moving(1.3, {0.0, 0.0, M_PI / 2});
  ASSERT_EQ(turned.size(), 1u);
  EXPECT_NEAR(turned[0].x, -1.5 + 0.8 * 1.3, 0.15);  // the person's y becomes forward
  EXPECT_NEAR(turned[0].y, -(2.0 - 0.1), 0.15);
  EXPECT_NEAR(turned[0].vx, 0.8, 0.1);
}

// The robot drives at 0.5 m/s past a pillar: in the robot frame the pillar moves, over the ground it
// does not (the odometry places each scan).
TEST(MovingObstacleTracker, AStandingPillarPassedByADrivingRobotIsNotMoving) {
  MovingObstacleTracker tracker;
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.1 * k, x = 0.5 * t;
    tracker.observeOdometry(t, {x, 0.0, 0.0});
    tracker.observeScan(t, foregroundObjects(sceneScan({{3.0 - x, 1.0, 0.25}}), {}, 0.2, 0.8));
  }
  EXPECT_EQ(tracker.tracks(), 1u);
  EXPECT_TRUE(tracker.moving(1.0, {0.5, 0.0, 0.0}).empty());
  // Without odometry near a scan's time it cannot be placed: nothing is tracked from it.
  MovingObstacleTracker blind;
  blind.observeScan(0.0, foregroundObjects(sceneScan({{3.0, 1.0, 0.25}}), {}, 0.2, 0.8));
  EXPECT_EQ(blind.tracks(), 0u);
  // Switched off: nothing.
  MovingObstacleConfig off;
  off.enabled = false;
  MovingObstacleTracker none(off);
  for (int k = 0; k <= 8; ++k) {
    none.observeOdometry(0.1 * k, {});
    none.observeScan(0.1 * k, foregroundObjects(sceneScan({{2.0, -1.5 + 0.08 * k, 0.25}}), {}, 0.2, 0.8));
  }
  EXPECT_TRUE(none.moving(0.8, {}).empty());
  EXPECT_EQ(none.tracks(), 0u);
  // Poses and objects that are not numbers are not taken in.
  MovingObstacleTracker fed;
  fed.observeOdometry(0.0, {std::nan(""), 0.0, 0.0});
  fed.observeScan(0.0, {{1.0, 1.0, 0.2, 5}});
  EXPECT_EQ(fed.tracks(), 0u) << "a scan was placed by a NaN pose";
  fed.observeOdometry(0.0, {});
  fed.observeScan(0.0, {{std::nan(""), 1.0, 0.2, 5}, {1.0, 1.0, std::nan(""), 5}});
  EXPECT_EQ(fed.tracks(), 0u) << "a NaN object was tracked";
}

// Hand computation: a person at (2, -1) walking +y at 0.8 m/s, radius 0.25; robot radius + margin
// 0.4 m and a 0.1 m prediction margin: reach 0.75 m.
TEST(MovingObstaclePrediction, APointConflictsWhereThePersonWillBeThen) {
  PredictedObstacles p;
  p.moving = {{1, 2.0, -1.0, 0.0, 0.8, 0.25, 5}};
  p.clearance_m = 0.4;
  p.prediction_margin_m = 0.1;
  p.predict_s = 2.0;
  EXPECT_TRUE(p.conflicts(2.0, 0.0, 1.25));   // the person is at (2, 0) then
  EXPECT_FALSE(p.conflicts(2.0, 0.0, 0.1));   // (2, -0.92): 0.92 m away
  EXPECT_TRUE(p.conflicts(2.0, 0.0, 0.4));    // (2, -0.68): 0.68 m
  EXPECT_FALSE(p.conflicts(2.0, 0.0, 2.5));   // beyond the prediction
  EXPECT_FALSE(p.conflicts(2.0, 2.0, 1.25));  // 2 m from them then
  // The first conflict of a path standing at (2, 0): (1 - 0.75) / 0.8 = 0.3125 s, the sample at 0.4 s.
  const std::vector<std::array<double, 2>> stand(20, {2.0, 0.0});
  ASSERT_TRUE(p.firstConflict(stand, 0.1).has_value());
  EXPECT_NEAR(*p.firstConflict(stand, 0.1), 0.4, 1e-9);
  // Someone 0.5 m ahead walking away at 0.5 m/s: inside the reach already; a point only conflicts by
  // coming closer to them than the robot is now.
  PredictedObstacles near = p;
  near.moving = {{2, 0.5, 0.0, 0.5, 0.0, 0.25, 5}};
  EXPECT_FALSE(near.conflicts(-0.1, 0.0, 0.2));  // they are at 0.6: 0.7 m, farther than 0.5
  EXPECT_TRUE(near.conflicts(0.3, 0.0, 0.2));    // 0.3 m
}

// The robot at 0.4 m/s; a person 1.2 m ahead and 1.2 m to the right walks across at 0.8 m/s. The grid
// alone (they are far from the path now) lets the fast straight candidate through, which meets them;
// with their motion predicted a candidate that does not meet them is taken.
TEST(MovingObstaclePrediction, TheRobotDoesNotDriveIntoACrossingPerson) {
  CandidateConfig cc;
  const Velocity current{0.4, 0.0};
  const auto candidates = sampleCandidates(cc, current);
  ObstacleGridConfig gc;
  ObstacleGrid grid = buildObstacleGrid(sceneScan({{1.2, -1.2, 0.25}}), gc);
  const auto blind = chooseCandidate(candidates, grid, 0.0, 0.4, cc.max_goal_deviation_deg);
  ASSERT_TRUE(blind.best.has_value());
  EXPECT_DOUBLE_EQ(blind.best->v, 0.4);
  grid.predicted.moving = {{1, 1.2, -1.2, 0.0, 0.8, 0.25, 5}};
  grid.predicted.clearance_m = gc.robot_radius_m + gc.safety_margin_m;
  ASSERT_TRUE(grid.predicted.firstConflict(blind.best->points, blind.best->step_s).has_value()) << "the geometry does not test anything";
  const auto seeing = chooseCandidate(candidates, grid, 0.0, 0.4, cc.max_goal_deviation_deg);
  if (seeing.best) {
    EXPECT_FALSE(grid.predicted.firstConflict(seeing.best->points, seeing.best->step_s).has_value());
    EXPECT_LT(seeing.best->v, 0.4);
  }
  EXPECT_LT(seeing.usable, blind.usable);
}

// Braking would leave the robot where a person walking across just behind it will pass (from (-0.6, -0.9)
// at 0.8 m/s): driving on is taken. A person walking away: braking is safe, no evasion.
TEST(MovingObstacleEvasion, DrivingOnBeatsBrakingInAPersonsPath) {
  CandidateConfig cc;
  const Velocity current{0.4, 0.0};
  const auto candidates = sampleCandidates(cc, current);
  ObstacleGridConfig gc;
  ObstacleGrid grid = buildObstacleGrid(sceneScan({{-0.6, -0.9, 0.25}}), gc);
  grid.predicted.clearance_m = gc.robot_radius_m + gc.safety_margin_m;
  grid.predicted.moving = {{1, -0.6, -0.9, 0.0, 0.8, 0.25, 5}};
  // Braking stops 0.1 m ahead; they come within 0.75 m of it at about 0.8 s.
  const auto brake = brakingPath(current, cc, 2.0);
  EXPECT_NEAR(brake.back()[0], 0.4 * 0.4 / (2 * cc.max_accel), 0.01);
  const EvasionChoice e = evadeMoving(candidates, grid, current, cc);
  ASSERT_TRUE(e.braking_conflict_s.has_value());
  EXPECT_NEAR(*e.braking_conflict_s, 0.8, 0.15);
  ASSERT_TRUE(e.best.has_value());
  EXPECT_GT(e.best->v, 0.0);
  EXPECT_FALSE(e.chosen_conflict_s.has_value());
  // Never faster than the loop's wanted speed (the safety caps): below every set, no evasion.
  EXPECT_FALSE(evadeMoving(candidates, grid, current, cc, 0.05).best.has_value());
  ASSERT_TRUE(evadeMoving(candidates, grid, current, cc, 0.25).best.has_value());
  EXPECT_LE(evadeMoving(candidates, grid, current, cc, 0.25).best->v, 0.25);
  grid.predicted.moving = {{1, -0.6, -0.9, 0.0, -0.8, 0.25, 5}};
  const EvasionChoice away = evadeMoving(candidates, grid, current, cc);
  EXPECT_FALSE(away.braking_conflict_s.has_value());
  EXPECT_FALSE(away.best.has_value());
  grid.predicted.moving.clear();
  EXPECT_FALSE(evadeMoving(candidates, grid, current, cc).best.has_value());
}

TEST(MovingObstacleConfig, BadValuesAreRefusedByKey) {
  RepeatConfig c;
  c.moving.min_observations = 1;
  EXPECT_THROW(validate(c), ffi::config::ConfigError);
  c = {};
  c.moving.predict_s = std::nan("");
  try {
    validate(c);
    FAIL() << "a NaN prediction time was accepted";
  } catch (const ffi::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("repeat.moving.predict_s"), std::string::npos) << e.what();
  }
}
