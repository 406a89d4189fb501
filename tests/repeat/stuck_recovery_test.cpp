// Backing off when stuck (stuck_recovery.hpp): when it starts, how far it goes, what stops it, and the
// way behind checked in the LiDAR grid; on hand-made scans and odometry.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/stuck_recovery.hpp"
#include "laser_scans.hpp"

using namespace ffi::repeat;
using ffi::msg::Pose2D;
using ffi::test::makeScan;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The office's stall: a desk corner ahead and to the left, 0.42 m from the robot's centre (inside radius
// 0.3 + margin 0.1), nothing behind.
ffi::msg::LaserScan deskCornerAhead() {
  return makeScan([](double a) {
    const double bearing = 30.0 * M_PI / 180.0;
    return std::abs(a - bearing) < 0.5 ? 0.42 / std::cos(a - bearing) : kInf;
  });
}

RecoveryInputs stuckAt(double t_s, Pose2D pose = {}) {
  RecoveryInputs in;
  in.t_s = t_s;
  in.odometry = pose;
  in.moving_candidate = false;
  in.cornered = true;
  in.way_back_free = true;
  return in;
}

}  // namespace

TEST(StuckRecovery, BacksOffOnlyAfterStuckAfterSecondsWithoutProgress) {
  StuckRecovery recovery({});
  for (double t = 0.0; t < 2.95; t += 0.1) EXPECT_FALSE(recovery.update(stuckAt(t)).backing_off) << t;
  const RecoveryPlan plan = recovery.update(stuckAt(3.0));
  EXPECT_TRUE(plan.backing_off);
  EXPECT_TRUE(plan.started);
  EXPECT_NEAR(plan.stuck_s, 3.0, 1e-9);
  // Once begun it goes on, whatever appears ahead (going forward at once meets the same corner)...
  RecoveryInputs moving = stuckAt(3.1, {-0.1, 0.0, 0.0});
  moving.moving_candidate = true;
  moving.cornered = false;
  EXPECT_TRUE(recovery.update(moving).backing_off);
  EXPECT_FALSE(recovery.cautious());
  // ...until odometry has moved backoff_m (0.3 m); then the robot is cautious for cautious_m.
  const RecoveryPlan done = recovery.update(stuckAt(6.0, {-0.3, 0.0, 0.0}));
  EXPECT_FALSE(done.backing_off);
  EXPECT_TRUE(done.ended);
  EXPECT_NEAR(done.backed_off_m, 0.3, 1e-9);
  EXPECT_TRUE(recovery.cautious());
  recovery.updateCaution(Pose2D{0.3, 0.0, 0.0});  // 0.6 m on
  EXPECT_TRUE(recovery.cautious());
  recovery.updateCaution(Pose2D{0.71, 0.0, 0.0});
  EXPECT_FALSE(recovery.cautious());
  // The clock started again where the back-off ended: not stuck at once.
  EXPECT_FALSE(recovery.update(stuckAt(7.0, {-0.3, 0.0, 0.0})).backing_off);
  EXPECT_TRUE(recovery.update(stuckAt(9.1, {-0.3, 0.0, 0.0})).backing_off);
}

TEST(StuckRecovery, ProgressATurnOnTheSpotOrAnOpenWayMeansNoBackOff) {
  {  // Creeping on: 6 cm every 2 s is progress.
    StuckRecovery recovery({});
    for (int k = 0; k <= 10; ++k) EXPECT_FALSE(recovery.update(stuckAt(2.0 * k, {0.06 * k, 0.0, 0.0})).backing_off) << k;
  }
  {  // A taught turn on the spot, 0.4 rad/s: progress.
    StuckRecovery recovery({});
    for (double t = 0.0; t < 8.0; t += 0.1) EXPECT_FALSE(recovery.update(stuckAt(t, {0.0, 0.0, 0.4 * t})).backing_off) << t;
  }
  {  // Turning back and forth by 15 deg (the stall in the walkway): no progress.
    StuckRecovery recovery({});
    bool backed = false;
    for (double t = 0.0; t < 3.5 && !backed; t += 0.1) {
      backed = recovery.update(stuckAt(t, {0.0, 0.0, 0.26 * std::sin(t * 3.0)})).backing_off;
    }
    EXPECT_TRUE(backed);
  }
  // Not cornered (a person stands ahead at a distance: candidates free, none towards the route), a
  // moving candidate, no way back, no odometry, paused or lost, or the option off: it waits.
  const auto never = [](auto change, RecoveryConfig config = {}) {
    StuckRecovery recovery(config);
    for (double t = 0.0; t < 10.0; t += 0.1) {
      RecoveryInputs in = stuckAt(t);
      change(in);
      if (recovery.update(in).backing_off) return false;
    }
    return true;
  };
  EXPECT_TRUE(never([](RecoveryInputs& in) { in.cornered = false; }));
  EXPECT_TRUE(never([](RecoveryInputs& in) { in.moving_candidate = true; }));
  EXPECT_TRUE(never([](RecoveryInputs& in) { in.way_back_free = false; }));
  EXPECT_TRUE(never([](RecoveryInputs& in) { in.odometry.reset(); }));
  EXPECT_TRUE(never([](RecoveryInputs& in) { in.suspended = true; }));
  RecoveryConfig off;
  off.enabled = false;
  EXPECT_TRUE(never([](RecoveryInputs&) {}, off));
}

TEST(StuckRecovery, TheWayBehindClosingOrASuspensionEndsTheBackOff) {
  StuckRecovery recovery({});
  for (double t = 0.0; t <= 3.0; t += 0.5) recovery.update(stuckAt(t));
  ASSERT_TRUE(recovery.update(stuckAt(3.1, {-0.05, 0.0, 0.0})).backing_off);
  RecoveryInputs closed = stuckAt(3.2, {-0.1, 0.0, 0.0});
  closed.way_back_free = false;  // someone walked up behind
  const RecoveryPlan plan = recovery.update(closed);
  EXPECT_FALSE(plan.backing_off);
  EXPECT_TRUE(plan.ended);
  EXPECT_NEAR(plan.backed_off_m, 0.1, 1e-9);

  StuckRecovery paused({});
  for (double t = 0.0; t <= 3.0; t += 0.5) paused.update(stuckAt(t));
  ASSERT_TRUE(paused.update(stuckAt(3.1)).backing_off);
  RecoveryInputs in = stuckAt(3.2);
  in.suspended = true;
  EXPECT_FALSE(paused.update(in).backing_off);
  EXPECT_FALSE(paused.update(stuckAt(3.3)).backing_off);  // the clock starts again
}

TEST(StuckRecoveryMotion, BacksStraightOutWhenTheWayBehindIsFreeAndSeen) {
  const auto scan = deskCornerAhead();
  const ObstacleGrid grid = buildObstacleGrid(scan, {});
  ASSERT_TRUE(grid.blocked(0.0, 0.0));  // inside the margin
  const RecoveryConfig config;
  const CandidateConfig candidates;
  const auto back = backOffCandidate(grid, scan, config, candidates, {});
  ASSERT_TRUE(back.has_value());
  EXPECT_DOUBLE_EQ(back->v, -config.backoff_speed);
  EXPECT_EQ(back->omega, 0.0);
  EXPECT_NEAR(back->command.v, -candidates.max_accel * candidates.control_period_s, 1e-12);  // within the acceleration limit
  EXPECT_EQ(back->command.omega, 0.0);
  ASSERT_FALSE(back->points.empty());
  EXPECT_NEAR(back->points.back()[0], -(config.backoff_m + 0.1), 1e-9);

  // A wall 0.6 m behind: the 0.4 m of the path, inflated by 0.4 m, is blocked.
  const auto walled = makeScan([](double a) {
    const double desk = std::abs(a - 30.0 * M_PI / 180.0) < 0.5 ? 0.42 / std::cos(a - 30.0 * M_PI / 180.0) : kInf;
    const double wall = std::cos(a) < -0.1 ? -0.6 / std::cos(a) : kInf;
    return std::min(desk, wall);
  });
  EXPECT_FALSE(backOffCandidate(buildObstacleGrid(walled, {}), walled, config, candidates, {}).has_value());
  // Touching the desk (0.31 m, the robot's radius): backing away gets it clear, and is allowed...
  const auto touching = makeScan([](double a) { return std::abs(a - 0.5) < 0.5 ? 0.31 / std::cos(a - 0.5) : kInf; });
  EXPECT_TRUE(backOffCandidate(buildObstacleGrid(touching, {}), touching, config, candidates, {}).has_value());
  // ...but not along a wall behind and beside it that it would scrape (0.35 m to its right, all along).
  const auto alongside = makeScan([](double a) {
    const double desk = std::abs(a - 0.5) < 0.5 ? 0.31 / std::cos(a - 0.5) : kInf;
    const double wall = std::sin(a) < -0.05 && std::cos(a) < 0.0 ? -0.35 / std::sin(a) : kInf;
    return std::min(desk, wall);
  });
  EXPECT_FALSE(backOffCandidate(buildObstacleGrid(alongside, {}), alongside, config, candidates, {}).has_value());
}

TEST(StuckRecoveryMotion, ALidarThatDoesNotSeeBehindNeverBacksOff) {
  // A 270-degree scan (-135..+135 deg): the grid behind is empty, which is not "free".
  ffi::msg::LaserScan front;
  front.angle_min = -135.0 * M_PI / 180.0;
  front.angle_increment = M_PI / 180.0;
  front.range_min = 0.05;
  front.range_max = 20.0;
  for (int i = 0; i <= 270; ++i) {
    const double a = front.angle_min + i * front.angle_increment;
    front.ranges.push_back(std::abs(a - 0.5) < 0.5 ? static_cast<float>(0.35 / std::cos(a - 0.5)) : std::numeric_limits<float>::infinity());
  }
  EXPECT_FALSE(scanSeesBehind(front, 90.0, 0.3));
  EXPECT_FALSE(backOffCandidate(buildObstacleGrid(front, {}), front, {}, {}, {}).has_value());
  EXPECT_TRUE(scanSeesBehind(deskCornerAhead(), 90.0, 0.3));
  EXPECT_TRUE(scanSeesBehind(deskCornerAhead(), 360.0, 0.3));  // -180..+179 deg, one beam per degree
  // A scan given as 0..2 pi sees behind too; a broken one sees nothing.
  ffi::msg::LaserScan turned = deskCornerAhead();
  turned.angle_min = 0.0;
  EXPECT_TRUE(scanSeesBehind(turned, 90.0, 0.3));
  turned.angle_increment = std::nan("");
  EXPECT_FALSE(scanSeesBehind(turned, 90.0, 0.3));
  EXPECT_FALSE(scanSeesBehind(ffi::msg::LaserScan{}, 90.0, 0.3));
}

TEST(StuckRecoveryMotion, ARearThatIsMaskedOrHiddenByTheRobotItselfIsNotSeen) {
  const RecoveryConfig config;
  const CandidateConfig candidates;
  // The rear quarter NaN (a masked sector or a failing part of the sensor): the grid there is empty,
  // which is not "free".
  const auto masked = makeScan([](double a) {
    if (std::abs(std::remainder(a - M_PI, 2.0 * M_PI)) < 50.0 * M_PI / 180.0) return std::nan("");
    return std::abs(a - 0.5) < 0.5 ? 0.42 / std::cos(a - 0.5) : kInf;
  });
  EXPECT_FALSE(scanSeesBehind(masked, config.rear_fov_deg, 0.3));
  EXPECT_FALSE(backOffCandidate(buildObstacleGrid(masked, {}), masked, config, candidates, {}).has_value());
  // The robot's own mast 0.2 m behind the sensor stops the rear beams: hidden, not seen.
  const auto mast = makeScan([](double a) { return std::abs(std::remainder(a - M_PI, 2.0 * M_PI)) < 1.0 ? 0.2 : kInf; });
  EXPECT_FALSE(scanSeesBehind(mast, config.rear_fov_deg, 0.3));
  // A few dropped beams (5 of 91) are fine.
  int k = 0;
  const auto dropouts = makeScan([&k](double a) {
    const bool behind = std::abs(std::remainder(a - M_PI, 2.0 * M_PI)) <= 45.0 * M_PI / 180.0;
    return behind && k++ % 18 == 0 ? std::nan("") : kInf;
  });
  EXPECT_TRUE(scanSeesBehind(dropouts, config.rear_fov_deg, 0.3));
}

TEST(StuckRecovery, TheStuckClockRunsOnlyWhileEveryConditionHolds) {
  StuckRecovery recovery({});
  // A minute waiting behind a person at a distance (not cornered), then cornered: 3 s more before a back-off.
  for (double t = 0.0; t < 60.0; t += 0.5) {
    RecoveryInputs in = stuckAt(t);
    in.cornered = false;
    ASSERT_FALSE(recovery.update(in).backing_off);
  }
  EXPECT_FALSE(recovery.update(stuckAt(60.0)).backing_off);  // the clock runs from 59.5 s, the last uncornered cycle
  EXPECT_FALSE(recovery.update(stuckAt(62.0)).backing_off);
  // A usable moving candidate on one cycle restarts it too.
  RecoveryInputs moving = stuckAt(62.1);
  moving.moving_candidate = true;
  EXPECT_FALSE(recovery.update(moving).backing_off);
  EXPECT_FALSE(recovery.update(stuckAt(65.0)).backing_off);
  EXPECT_TRUE(recovery.update(stuckAt(65.2)).backing_off);
}

TEST(StuckRecovery, AtMostMaxBackoffsInADeadEndAndEachEndsInTime) {
  const RecoveryConfig config;
  StuckRecovery recovery(config);
  double t = 0.0;
  int backoffs = 0;
  // Stuck at x = 0 again and again: each back-off goes 0.3 m, the robot drives back to the same place.
  for (int round = 0; round < 6; ++round) {
    for (double until = t + 3.2; t < until; t += 0.1) {
      const RecoveryPlan plan = recovery.update(stuckAt(t));
      if (plan.started) ++backoffs;
      if (plan.backing_off) break;
    }
    if (recovery.backingOff()) {
      recovery.update(stuckAt(t += 0.1, {-0.3, 0.0, 0.0}));
      ASSERT_FALSE(recovery.backingOff());
    }
    recovery.update(stuckAt(t += 0.1, {0.0, 0.0, 0.0}));
  }
  EXPECT_EQ(backoffs, config.max_backoffs);
  // Once it has got on (1 m beyond where the series began), a new series may start.
  for (double x = 0.0; x <= 1.2; x += 0.1) recovery.update(stuckAt(t += 0.1, {x, 0.0, 0.0}));
  bool again = false;
  for (double until = t + 3.5; t < until && !again; t += 0.1) again = recovery.update(stuckAt(t, {1.2, 0.0, 0.0})).backing_off;
  EXPECT_TRUE(again);

  // Odometry frozen during a back-off (a wheel slipping in place, a stuck driver): it ends after twice
  // the time it should take, plus 1 s (7 s at 0.3 m and 0.1 m/s).
  StuckRecovery frozen(config);
  double u = 0.0;
  for (; u <= 3.05; u += 0.1) frozen.update(stuckAt(u));
  ASSERT_TRUE(frozen.backingOff());
  for (; u < 3.0 + 6.9; u += 0.1) ASSERT_TRUE(frozen.update(stuckAt(u)).backing_off) << u;
  EXPECT_FALSE(frozen.update(stuckAt(u + 0.2)).backing_off);
}
