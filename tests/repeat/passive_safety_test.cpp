// Passive safety near people (runtime/repeat/passive_safety.hpp): the speed limit against hand
// computation, which tracks count as someone who has walked, and the supervisor's stop for it.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ffi/repeat/moving_obstacles.hpp"
#include "ffi/repeat/passive_safety.hpp"
#include "ffi/repeat/repeat_config.hpp"
#include "ffi/repeat/safety_supervisor.hpp"
#include "laser_scans.hpp"

using namespace ffi::repeat;

namespace {

MovingObstacle person(double x, double y, double peak_speed = 0.8) {
  MovingObstacle m;
  m.x = x;
  m.y = y;
  m.radius_m = 0.25;
  m.near_m = 0.25;  // their centre, 0.25 m behind their near face
  m.peak_speed = peak_speed;
  return m;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// Robot radius 0.3 m, margin C = 0.1 m, braking a = 0.8 m/s^2; T_r = 0.4 s (the defaults).
// The slowest candidate set v_s = 0.15 m/s (repeat.candidates.slow_speed).
constexpr PassiveSafetyInputs kRobot{0.3, 0.1, 0.8, 0.15};

PassiveSafetyConfig on() {
  PassiveSafetyConfig c;  // on by default, creeping at slow_speed where it may
  EXPECT_TRUE(c.enabled);
  EXPECT_TRUE(c.creep);
  return c;
}

// A scan from the robot's centre of one circle (robot frame), nothing else in range.
ffi::msg::LaserScan circleScan(double cx, double cy, double r) {
  return ffi::test::makeScan([&](double a) {
    const double b = cx * std::cos(a) + cy * std::sin(a), q = cx * cx + cy * cy - r * r, disc = b * b - q;
    return disc >= 0.0 && b - std::sqrt(disc) > 0.0 ? b - std::sqrt(disc) : std::numeric_limits<double>::infinity();
  });
}

}  // namespace

// Someone straight ahead at 1.55 m (clearance d = 1.55 - 0.25 - 0.3 = 1.0 m), tracked at 0.8 m/s:
//   0.8 (0.4 + v / 0.8) + (0.4 v + v^2 / 1.6) + 0.1 <= 1.0
//   0.625 v^2 + 1.4 v - 0.58 <= 0  ->  v = (-1.4 + sqrt(1.96 + 1.45)) / 1.25 = 0.35730 m/s.
// A hair ahead of beside (c -> 0): 0.8 (0.4 + v / 0.8) + 0.1 <= 1.0  ->  v = 0.58 m/s.
// Beside or behind (c <= 0): no limit; the robot is not driving towards them.
TEST(PassiveSafety, SpeedLimitMatchesHandComputation) {
  const PassiveSafetyConfig config = on();
  const auto ahead = passiveSafetySpeed({person(1.55, 0.0)}, kRobot, config);
  ASSERT_TRUE(ahead);
  EXPECT_NEAR(*ahead, 0.35730, 1e-4);
  const double v = *ahead;
  EXPECT_NEAR(0.8 * (0.4 + v / 0.8) + (0.4 * v + v * v / 1.6) + 0.1, 1.0, 1e-9);  // at rest exactly at the margin
  EXPECT_NEAR(*passiveSafetySpeed({person(6e-17, 1.55)}, kRobot, config), 0.58, 1e-9) << "the root cancelled for someone a rotation left a hair ahead";
  EXPECT_FALSE(passiveSafetySpeed({person(0.0, 1.55)}, kRobot, config)) << "someone exactly beside limited the speed";
  EXPECT_FALSE(passiveSafetySpeed({person(-1.55, 0.0)}, kRobot, config)) << "someone behind limited the speed";
  EXPECT_FALSE(passiveSafetySpeed({person(-0.2, 0.7)}, kRobot, config)) << "someone behind, within reach, stopped the robot";
  // Half-way round (60 degrees ahead): between the two.
  const auto diagonal = passiveSafetySpeed({person(1.55 * 0.5, 1.55 * std::sqrt(3.0) / 2.0)}, kRobot, config);
  EXPECT_GT(*diagonal, *ahead);
  EXPECT_LT(*diagonal, 0.58);
  // The nearest limits: the minimum over everyone.
  EXPECT_NEAR(*passiveSafetySpeed({person(1e-9, 1.55), person(1.55, 0.0), person(-0.5, 0.0)}, kRobot, config), v, 1e-12);
  // The gap is to their near face: the same centre seen with its near face 0.1 m closer (near_m 0.35).
  MovingObstacle nearer = person(1.55, 0.0);
  nearer.near_m = 0.35;  // d = 0.9: 0.625 v^2 + 1.4 v - 0.48 -> v = (-1.4 + sqrt(1.96 + 1.2)) / 1.25 = 0.30211
  EXPECT_NEAR(*passiveSafetySpeed({nearer}, kRobot, config), 0.30211, 1e-4);
}

TEST(PassiveSafety, WithinReachTheRobotStandsAndNoOneMeansNoLimit) {
  const PassiveSafetyConfig config = on();
  // d = 0.9 - 0.55 = 0.35 m < v_p T_r + C = 0.42 m: no speed is safe.
  EXPECT_EQ(*passiveSafetySpeed({person(0.9, 0.0)}, kRobot, config), 0.0);
  EXPECT_EQ(*passiveSafetySpeed({person(0.1, 0.3)}, kRobot, config), 0.0);  // overlapping already
  EXPECT_FALSE(passiveSafetySpeed({}, kRobot, config));
  PassiveSafetyConfig off;
  off.enabled = false;
  EXPECT_FALSE(passiveSafetySpeed({person(0.9, 0.0)}, kRobot, off));
}

// Someone paused 60 degrees ahead (c = 0.5) at d = 0.54 m (centre 1.09 m away), tracked at 0.8 m/s:
// 0.3125 v^2 + 1.2 v - 0.12 <= 0 -> root v = 0.24 / (1.2 + sqrt(1.44 + 0.15)) = 0.097523 m/s, below
// v_s = 0.15 (this test's slowest set). At v_s without the margin: 0.8 (0.4 + 0.15 / 0.8)
// + 0.5 (0.15 * 0.4 + 0.0225 / 1.6) = 0.50703 m <= 0.54 m, so the robot creeps at 0.15 (creep off: 0.0975).
// Straight ahead at the same d (c = 1): root 0.24 / (1.4 + sqrt(1.96 + 0.3)) = 0.082664; at v_s
// 0.47 + 0.06 + 0.0140625 = 0.54406 m > 0.54 m: it would not stop in time, so the root stands.
// 60 degrees ahead but nearer (d = 0.45 m): root 0.06 / (1.2 + sqrt(1.44 + 0.0375)) = 0.024839; at v_s
// 0.50703 > 0.45: the root stands.
TEST(PassiveSafety, CreepsAtTheSlowestSetOnlyWhereItStillStopsBeforeThePersonReachesIt) {
  PassiveSafetyConfig config = on();
  const auto at60 = [](double distance) { return person(distance * 0.5, distance * std::sqrt(3.0) / 2.0); };
  EXPECT_NEAR(*passiveSafetySpeed({at60(1.09)}, kRobot, config), 0.15, 1e-12);
  EXPECT_NEAR(*passiveSafetySpeed({person(1.09, 0.0)}, kRobot, config), 0.082664, 1e-5);
  EXPECT_NEAR(*passiveSafetySpeed({at60(1.0)}, kRobot, config), 0.024839, 1e-5);
  EXPECT_NEAR(*passiveSafetySpeed({at60(1.09), person(1.09, 0.0)}, kRobot, config), 0.082664, 1e-5) << "the minimum over everyone";
  const double v_s = kRobot.creep_speed;
  EXPECT_LE(0.8 * (0.4 + v_s / 0.8) + 0.5 * (v_s * 0.4 + v_s * v_s / 1.6), 0.54);  // 60 degrees: at rest before they arrive (margin given up)
  EXPECT_GT(0.8 * (0.4 + v_s / 0.8) + v_s * 0.4 + v_s * v_s / 1.6, 0.54);            // ahead: would not be
  config.creep = false;
  EXPECT_NEAR(*passiveSafetySpeed({at60(1.09)}, kRobot, config), 0.097523, 1e-5);
  // A NaN position stands the robot.
  EXPECT_EQ(*passiveSafetySpeed({person(std::nan(""), 1.09)}, kRobot, on()), 0.0);
  EXPECT_EQ(*passiveSafetySpeed({person(kInf, 1.09), person(1.55, 0.0)}, kRobot, on()), 0.0) << "an infinite position dropped everyone's limit";
}

// Someone tracked only slowly may still walk at min_person_speed; someone tracked faster (a jogger) is
// assumed at their own speed: 2.5 m/s beside at d = 1.0: 2.5 (0.4 + v / 0.8) + 0.1 <= 1 -> v < 0 -> 0.
TEST(PassiveSafety, ThePersonsSpeedIsTheFastestTheyWereSeenAtButNotSlowerThanTheFloor) {
  const PassiveSafetyConfig config = on();  // min_person_speed 0.5
  // 0.5 (0.4 + v / 0.8) + 0.1 <= 1.0 -> v = 0.7 / 0.625 = 1.12 m/s.
  EXPECT_NEAR(*passiveSafetySpeed({person(1e-9, 1.55, 0.1)}, kRobot, config), 1.12, 1e-6);
  EXPECT_EQ(*passiveSafetySpeed({person(1e-9, 1.55, 2.5)}, kRobot, config), 0.0);
}

// A person walks 1.2 m across and stops 1 m beside the robot's path: still dynamic (they may walk on)
// while moving() no longer predicts them; after dynamic_memory_s standing they are not. A pillar never is.
TEST(PassiveSafety, SomeoneWhoWalkedStaysDynamicWhileStandingForAWhile) {
  MovingObstacleConfig c;
  c.dynamic_memory_s = 3.0;
  MovingObstacleTracker tracker(c);
  const ffi::msg::Pose2D pose{};
  double t = 0.0;
  auto observe = [&](double person_y) {
    tracker.observeOdometry(t, pose);
    auto objects = foregroundObjects(circleScan(2.0, person_y, 0.25), {}, 0.2, 0.8);
    const auto pillar = foregroundObjects(circleScan(-2.0, 2.0, 0.2), {}, 0.2, 0.8);
    objects.insert(objects.end(), pillar.begin(), pillar.end());
    tracker.observeScan(t, objects);
  };
  for (int k = 0; k <= 15; ++k, t += 0.1) observe(-2.2 + 0.8 * t);  // walks from y = -2.2 to -1.0
  for (int k = 0; k < 10; ++k, t += 0.1) observe(-1.0);               // stands for 1 s
  EXPECT_TRUE(tracker.moving(t, pose).empty()) << "a standing person was predicted as moving";
  auto dynamic = tracker.dynamic(t, pose);
  ASSERT_EQ(dynamic.size(), 1u) << "the pillar counted as someone who walked, or the person was forgotten";
  EXPECT_NEAR(dynamic[0].y, -1.0 + 0.1, 0.12);  // the seen arc's centre lies short of the person's
  EXPECT_NEAR(dynamic[0].vy, 0.0, 1e-12);
  EXPECT_NEAR(dynamic[0].peak_speed, 0.8, 0.15);
  for (int k = 0; k < 30; ++k, t += 0.1) observe(-1.0);  // 4 s standing in all
  EXPECT_TRUE(tracker.dynamic(t, pose).empty()) << "someone who stays put is still treated as about to walk";
}

TEST(PassiveSafety, BelowTheSlowestCandidateTheSupervisorStopsForThePerson) {
  SafetyInputs in;
  in.scan_age_s = 0.05;
  in.free_candidates = 40;
  in.usable_candidates = 0;
  in.have_candidate = false;
  in.person_speed_limit = 0.04;
  in.slowest_speed = 0.1;
  const SafetyDecision d = superviseCycle(in, SafetyConfig{});
  EXPECT_FALSE(d.drive);
  EXPECT_EQ(d.reason, StopReason::PersonNear);
  EXPECT_NE(d.detail.find("0.04 m/s"), std::string::npos) << d.detail;
  EXPECT_EQ(stopReasonFromString("person_near"), StopReason::PersonNear);
  // Blocked by the grid stays "blocked"; a limit above the slowest set is not a stop of its own.
  in.free_candidates = 0;
  EXPECT_EQ(superviseCycle(in, SafetyConfig{}).reason, StopReason::Blocked);
  in.free_candidates = 40;
  in.person_speed_limit = 0.3;
  EXPECT_EQ(superviseCycle(in, SafetyConfig{}).reason, StopReason::NoCandidateTowardsRoute);
}

TEST(PassiveSafety, BadValuesAreRefusedByKey) {
  RepeatConfig c;
  c.passive.reaction_s = -0.1;
  EXPECT_THROW(validate(c), ffi::config::ConfigError);
  c = {};
  c.passive.min_person_speed = 0.0;
  try {
    validate(c);
    FAIL() << "a person speed of 0 was accepted";
  } catch (const ffi::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("repeat.passive.min_person_speed"), std::string::npos) << e.what();
  }
  c = {};
  c.moving.dynamic_after_m = std::nan("");
  EXPECT_THROW(validate(c), ffi::config::ConfigError);
}
