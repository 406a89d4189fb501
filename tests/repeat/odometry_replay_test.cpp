// The odometry-replay baseline (odometry_replay.hpp) against hand computation: a straight taught route
// along x with keyframes every 0.5 m taught at 0.5 m/s, the robot's odometry in another frame (rotated
// and shifted, as a new session's is).

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "ffi/repeat/odometry_replay.hpp"
#include "pose_only_keyframes.hpp"

using namespace ffi::repeat;
using ffi::msg::Pose2D;
using ffi::test::PoseOnlyKeyframes;

namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

// Keyframes 0..16 at x = 0, 0.5, ..., 8 (heading 0), one per second: 0.5 m/s.
PoseOnlyKeyframes straightRoute(int segment_of_last = 1) {
  std::vector<TaughtPose> p;
  for (int i = 0; i <= 16; ++i) p.push_back({i == 16 ? segment_of_last : 1, 0.5 * i, 0.0, 0.0, i * kSecond});
  return PoseOnlyKeyframes(p);
}

Pose2D odomAt(double taught_x, double taught_y, double taught_theta) { return {10.0 - taught_y, 5.0 + taught_x, taught_theta + M_PI / 2}; }

CandidateConfig candidates() {
  CandidateConfig c;
  c.slow_speed = 0.1;
  c.max_speed = 1.0;
  c.corner_decel = 0.3;
  return c;
}

}  // namespace

TEST(OdometryReplay, FollowsTheTaughtPathFromTheFirstOdometrySampleAtTheTaughtSpeed) {
  auto route = straightRoute();
  OdometryReplay replay(candidates(), 0.6, 0.05);
  EXPECT_FALSE(replay.guide(route, std::nullopt));  // no odometry: nothing to follow
  auto g = replay.guide(route, odomAt(0.0, 0.0, 0.0));  // the first sample is the route's start
  ASSERT_TRUE(g);
  EXPECT_EQ(g->keyframe, 0u);
  EXPECT_NEAR(g->path.goal_deg, 0.0, 1e-9);
  // 2.1 m on, 0.2 m right of the path: keyframe round(4.2) = 4, the target 0.6 m further on the path:
  // atan2(0.2, 0.6) = 18.43 deg to the left; taught speed 0.5 m/s, no corner, the end 5.9 m away
  // (braking from 0.5 needs (0.25 - 0.01) / 0.6 = 0.4 m): 0.5 m/s.
  g = replay.guide(route, odomAt(2.1, -0.2, 0.0));
  ASSERT_TRUE(g);
  EXPECT_EQ(g->keyframe, 4u);
  EXPECT_NEAR(g->path.position, 4.2, 1e-9);
  EXPECT_NEAR(g->path.goal_deg, std::atan2(0.2, 0.6) * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(g->wanted_speed, 0.5, 1e-9);
  EXPECT_FALSE(g->path.at_end);
  // 0.2 m before the end: keyframe 16 (7.8 / 0.5 = 15.6), braked from the odometry's distance to the end:
  // sqrt(0.01 + 0.6 x 0.2) = 0.36 m/s.
  g = replay.guide(route, odomAt(7.8, 0.0, 0.0));
  ASSERT_TRUE(g);
  EXPECT_EQ(g->keyframe, 16u);
  EXPECT_NEAR(g->wanted_speed, std::sqrt(0.01 + 0.6 * 0.2), 1e-9);
  // Rounded down (7.7 m: keyframe 15 of 15.4) the end is braked for from the robot, 0.3 m:
  // sqrt(0.01 + 0.6 x 0.3) = 0.436, not from keyframe 15, 0.5 m (0.557, above the taught 0.5).
  OdometryReplay later(candidates(), 0.6, 0.05);
  later.guide(route, odomAt(0.0, 0.0, 0.0));
  g = later.guide(route, odomAt(7.7, 0.0, 0.0));
  ASSERT_TRUE(g);
  EXPECT_EQ(g->keyframe, 15u);
  EXPECT_NEAR(g->wanted_speed, std::sqrt(0.01 + 0.6 * 0.3), 1e-9);
  // At the last keyframe by odometry: arrived.
  g = replay.guide(route, odomAt(7.97, 0.0, 0.0));
  ASSERT_TRUE(g);
  EXPECT_TRUE(g->path.at_end);
}

TEST(OdometryReplay, BrakesForACornerFromWhereTheOdometryPutsTheRobot) {
  // Keyframes every 0.5 m along x to x = 8, then turned 90 degrees left (a corner at keyframe 17).
  std::vector<TaughtPose> p;
  for (int i = 0; i <= 16; ++i) p.push_back({1, 0.5 * i, 0.0, 0.0, i * kSecond});
  p.push_back({1, 8.0, 0.0, M_PI / 2, 17 * kSecond});
  for (int i = 1; i <= 6; ++i) p.push_back({1, 8.0, 0.5 * i, M_PI / 2, (17 + i) * kSecond});
  PoseOnlyKeyframes route(p);
  OdometryReplay replay(candidates(), 0.6, 0.05);
  replay.guide(route, odomAt(0.0, 0.0, 0.0));
  // At x = 7.0 (keyframe 14): the corner is 1.0 m on, beyond the 0.8 m look-ahead: the taught 0.5 m/s.
  auto g = replay.guide(route, odomAt(7.0, 0.0, 0.0));
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->wanted_speed, 0.5, 1e-9);
  // At x = 7.9 (position 15.8): 0.5 m from keyframe 15 to the corner, 0.4 m of it driven: braked for
  // 0.1 m, sqrt(0.01 + 0.6 x 0.1) = 0.265 (the taught speed there is 1.5 m in 4 s = 0.375).
  g = replay.guide(route, odomAt(7.9, 0.0, 0.0));
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->wanted_speed, std::sqrt(0.07), 1e-9);
}

TEST(OdometryReplay, HasNoDistanceLimitUnlikeTheBridge) {
  auto route = straightRoute();
  OdometryReplay replay(candidates(), 0.6, 0.05);
  replay.guide(route, odomAt(0.0, 0.0, 0.0));
  std::optional<ReplayGuidance> g;
  for (double x = 0.1; x <= 7.5; x += 0.1) g = replay.guide(route, odomAt(x, 0.0, 0.0));  // 7.5 m, more than the bridge's 5
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->path.travelled_m, 7.5, 0.11);
}

TEST(OdometryReplay, RefusesARouteOfSeveralSegments) {
  EXPECT_NO_THROW(OdometryReplay::checkRoute(straightRoute()));
  try {
    OdometryReplay::checkRoute(straightRoute(2));
    FAIL() << "a two-segment route was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("keyframe 16"), std::string::npos) << e.what();
  }
}
