// Turning on the spot towards the goal when every moving candidate towards it is blocked
// (turn_in_place.hpp), on hand-made scans.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"
#include "ffi/repeat/turn_in_place.hpp"
#include "laser_scans.hpp"

using namespace ffi::repeat;

namespace {

// A straight wall across the whole front, `distance_m` ahead of the LiDAR.
ObstacleGrid wallAhead(double distance_m) {
  ffi::msg::LaserScan wall;
  wall.angle_min = -M_PI;
  wall.angle_increment = M_PI / 180;
  wall.range_min = 0.05;
  wall.range_max = 10;
  for (int i = 0; i < 360; ++i) {
    const double a = wall.angle_min + i * wall.angle_increment;
    wall.ranges.push_back(std::cos(a) > 0.1 ? static_cast<float>(distance_m / std::cos(a)) : std::numeric_limits<float>::infinity());
  }
  return buildObstacleGrid(wall, {});
}

}  // namespace

TEST(TurnInPlace, FacingAWallWithTheGoalToOneSideItTurnsOnTheSpotTowardsTheGoal) {
  const ObstacleGrid grid = wallAhead(0.5);  // inflated by 0.4 m: every forward candidate is blocked, the robot's place is not
  const CandidateConfig config;
  const auto candidates = sampleCandidates(config, {0.05, 0.0});
  const auto moving = chooseCandidate(candidates, grid, 50.0, 0.4, config.max_goal_deviation_deg);
  ASSERT_FALSE(moving.best.has_value());

  const auto left = turnTowardsGoal(grid, 50.0, config, {0.05, 0.0});  // creeping: within one cycle's braking
  ASSERT_TRUE(left.has_value());
  EXPECT_EQ(left->v, 0.0);
  EXPECT_DOUBLE_EQ(left->omega, config.turn_in_place_rate);
  EXPECT_EQ(left->command.v, 0.0);  // it brakes at once, never creeps on towards the wall
  EXPECT_NEAR(left->command.omega, config.max_turn_accel * config.control_period_s, 1e-12);  // from 0 within the turn acceleration
  // Its end direction is the heading after horizon_s (0.4 rad/s x 2 s = 45.8 deg), not beyond the goal.
  EXPECT_NEAR(left->end_direction_deg, 0.4 * 2.0 * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(turnTowardsGoal(grid, 20.0, config, {})->end_direction_deg, 20.0, 1e-9);
  EXPECT_TRUE(turnTowardsGoal(grid, -13.0, config, {}).has_value());  // the office corner: a wall ahead, the goal 13 deg to the side

  // Still rolling at 0.3 m/s: stop first (only the robot's own place is checked for a turn).
  EXPECT_FALSE(turnTowardsGoal(grid, 50.0, config, {0.3, 0.0}).has_value());
  const auto right = turnTowardsGoal(grid, -30.0, config, {0.0, 0.3});
  ASSERT_TRUE(right.has_value());
  EXPECT_LT(right->omega, 0.0);
  EXPECT_NEAR(right->command.omega, 0.3 - config.max_turn_accel * config.control_period_s, 1e-12);
}

TEST(TurnInPlace, AGoalNearlyAheadABlockedPlaceOrTheOptionOffMeanWaiting) {
  const ObstacleGrid grid = wallAhead(0.5);
  CandidateConfig config;
  // A person or wall straight ahead of a goal straight ahead: wait, never spin in front of it.
  EXPECT_FALSE(turnTowardsGoal(grid, 3.0, config, {}).has_value());
  EXPECT_FALSE(turnTowardsGoal(grid, -config.turn_in_place_min_goal_deg + 0.1, config, {}).has_value());
  EXPECT_FALSE(turnTowardsGoal(grid, std::nan(""), config, {}).has_value());
  // Inside radius + margin but touching nothing: turning on the spot gets it no closer.
  EXPECT_TRUE(turnTowardsGoal(wallAhead(0.42), 50.0, config, {}).has_value());
  config.turn_in_place = false;
  EXPECT_FALSE(turnTowardsGoal(grid, 50.0, config, {}).has_value());
  // The turn rate never exceeds the candidates' largest.
  config.turn_in_place = true;
  config.turn_in_place_rate = 2.0;
  EXPECT_DOUBLE_EQ(turnTowardsGoal(grid, 50.0, config, {})->omega, config.max_turn_rate);
}

// Found in the office at 1.3x the compute time: the robot overshot a corner of the 1.2 m walkway and
// stood 0.43 m from a desk corner (inside radius 0.3 + margin 0.1), its own place inflated, every candidate
// "blocked", for the rest of the run. Inside the margin a path that never gets closer to anything and
// never touches is free.
TEST(TurnInPlace, InsideTheMarginOnlyPathsThatGetNoCloserAreFree) {
  ffi::msg::LaserScan wall = ffi::test::wallOnTheLeft(0.42);  // a wall along the robot's left, 0.42 m from its centre
  const ObstacleGrid grid = buildObstacleGrid(wall, {});
  ASSERT_TRUE(grid.blocked(0.0, 0.0));
  EXPECT_NEAR(grid.distanceAt(0.0, 0.0), 0.42, 0.05);
  EXPECT_FALSE(grid.escapes(0.3, 0.1, grid.pointDistance(0.0, 0.0)));   // towards the wall
  EXPECT_TRUE(grid.escapes(0.3, 0.0, grid.pointDistance(0.0, 0.0)));    // along it
  EXPECT_TRUE(grid.escapes(0.3, -0.2, grid.pointDistance(0.0, 0.0)));   // away from it
  const CandidateConfig config;
  const auto candidates = sampleCandidates(config, {});
  const auto choice = chooseCandidate(candidates, grid, 0.0, 0.4, 180.0);
  ASSERT_TRUE(choice.best.has_value());
  EXPECT_LT(choice.free, choice.total);
  for (const Candidate& c : candidates) {
    if (c.omega > 0.5) {  // every sharp left turn heads for the wall
      EXPECT_FALSE(chooseCandidate({c}, grid, 0.0, 0.4, 180.0).best.has_value()) << c.v << " " << c.omega;
    }
  }
  EXPECT_LE(choice.best->omega, 0.0);
  // Turning on the spot there touches nothing: allowed; touching the wall (0.31 m, within a cell of the
  // 0.3 m radius; the default self filter drops nothing): nothing moves.
  EXPECT_TRUE(turnTowardsGoal(grid, 30.0, config, {}).has_value());
  for (auto& r : wall.ranges) r *= 0.31f / 0.42f;
  const ObstacleGrid touching = buildObstacleGrid(wall, ObstacleGridConfig{});
  ASSERT_GT(touching.points_kept, 0);
  EXPECT_FALSE(turnTowardsGoal(touching, 30.0, config, {}).has_value());
}

// Found by the office soak (session 19, seed 113): after a wide corner the robot stood 0.34 m from a desk
// in the 1.2 m walkway, 0.06 m inside radius + margin (0.04 m clear of it), for 100 s "blocked". The cells' distances overstate
// the true one by up to a diagonal, so escaping asked for 0.37 m and no path could start; the exact
// distance to the filtered points needs only half a voxel beyond the radius (0.325 m).
TEST(TurnInPlace, ARobotJustInsideTheMarginCanStillLeaveIt) {
  ffi::msg::LaserScan wall = ffi::test::wallOnTheLeft(0.34);  // a desk edge along the robot's left, 0.34 m from its centre
  const ObstacleGrid grid = buildObstacleGrid(wall, {});
  ASSERT_TRUE(grid.blocked(0.0, 0.0));
  EXPECT_NEAR(grid.pointDistance(0.0, 0.0), 0.34, 0.01);
  EXPECT_LT(grid.distanceAt(0.0, 0.0), 0.3 + std::sqrt(2.0) * grid.cell_m) << "not the dead band this test is about";
  EXPECT_FALSE(grid.escapes(0.3, 0.1, grid.pointDistance(0.0, 0.0)));  // towards the desk
  EXPECT_TRUE(grid.escapes(0.3, -0.2, grid.pointDistance(0.0, 0.0)));  // away from it
  const CandidateConfig config;
  const auto candidates = sampleCandidates(config, {});
  const auto choice = chooseCandidate(candidates, grid, 0.0, 0.4, 180.0);
  ASSERT_TRUE(choice.best.has_value()) << "no way out from 0.06 m inside the margin";
  EXPECT_LE(choice.best->omega, 0.0) << "the way out turned towards the desk";
  for (const auto& p : choice.best->points) EXPECT_GE(grid.pointDistance(p[0], p[1]) + 0.005, grid.pointDistance(0.0, 0.0));
  EXPECT_FALSE(ObstacleGrid{}.escapes(0.3, -0.2, 0.0)) << "a grid with no points let a path escape";
}
