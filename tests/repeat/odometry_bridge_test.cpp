// The odometry bridge (odometry_bridge.hpp) against hand computation: a taught route along x with
// keyframes every 0.5 m, then a left turn; the robot's odometry in its own frame, rotated and shifted
// against the teach's, as on a real robot.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "pose_only_keyframes.hpp"
#include "ffi/repeat/odometry_bridge.hpp"

using namespace ffi::repeat;
using ffi::msg::Pose2D;

namespace {

using ffi::test::PoseOnlyKeyframes;

// Keyframes 0..8 at x = 0, 0.5, ..., 4 (heading 0), the last at (4, 0).
PoseOnlyKeyframes straightRoute(int segment_of_last = 1) {
  std::vector<TaughtPose> p;
  for (int i = 0; i <= 8; ++i) p.push_back({i == 8 ? segment_of_last : 1, 0.5 * i, 0.0, 0.0});
  return PoseOnlyKeyframes(p);
}

// The robot's odometry frame: the teach's turned by 90 degrees and shifted (another session).
Pose2D odomAt(double taught_x, double taught_y, double taught_theta) {
  return {10.0 - taught_y, 5.0 + taught_x, taught_theta + M_PI / 2};
}

}  // namespace

TEST(OdometryBridge, TaughtPoseAtInterpolatesWithinASegment) {
  const auto route = straightRoute();
  EXPECT_NEAR(taughtPoseAt(route, 2.5).x, 1.25, 1e-12);
  EXPECT_NEAR(taughtPoseAt(route, -1.0).x, 0.0, 1e-12);
  EXPECT_NEAR(taughtPoseAt(route, 99.0).x, 4.0, 1e-12);
  // Between keyframes of different segments: the earlier keyframe's pose, not a mix of two frames.
  const auto junction = straightRoute(2);
  EXPECT_NEAR(taughtPoseAt(junction, 7.5).x, 3.5, 1e-12);
}

TEST(OdometryBridge, SteersTowardsTheTaughtPathLookaheadAheadInTheRobotsOwnOdometryFrame) {
  const auto route = straightRoute();
  OdometryBridge bridge;  // lookahead 0.6 m
  EXPECT_FALSE(bridge.guide(route, odomAt(0, 0, 0)));  // never anchored: nothing
  bridge.anchor(route, 2.0, odomAt(1.0, 0.0, 0.0));    // at keyframe 2 (x = 1)
  // Driven 0.5 m on and drifted 0.2 m to the right: E = (1.5, -0.2), heading 0. Projection 0.5 m along,
  // target at along 1.1 m = (2.1, 0): goal = atan2(0.2, 0.6) = 18.43 deg to the left.
  const auto g = bridge.guide(route, odomAt(1.5, -0.2, 0.0));
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->goal_deg, std::atan2(0.2, 0.6) * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(g->along_m, 0.5, 1e-9);
  EXPECT_NEAR(g->travelled_m, std::hypot(0.5, 0.2), 1e-9);
  EXPECT_NEAR(g->to_end_m, 3.0 - 0.5, 1e-9);
  EXPECT_FALSE(g->at_end);
  EXPECT_EQ(g->anchor_keyframe, 2u);
  // Facing 30 degrees left of the route at the same place: the goal is 30 degrees less.
  const auto turned = bridge.guide(route, odomAt(1.5, -0.2, 30.0 * M_PI / 180.0));
  ASSERT_TRUE(turned);
  EXPECT_NEAR(turned->goal_deg, std::atan2(0.2, 0.6) * 180.0 / M_PI - 30.0, 1e-9);
}

TEST(OdometryBridge, ArrivesAtTheRoutesEndByOdometryAndGivesUpAfterMaxDistance) {
  const auto route = straightRoute();
  OdometryBridgeConfig c;
  c.max_distance_m = 3.0;
  OdometryBridge bridge(c);
  bridge.anchor(route, 6.5, odomAt(3.25, 0.0, 0.0));
  const auto before = bridge.guide(route, odomAt(3.9, 0.0, 0.0));
  ASSERT_TRUE(before);
  EXPECT_FALSE(before->at_end);            // 0.1 m short (tolerance 0.05 m)
  EXPECT_NEAR(before->to_end_m, 0.1, 1e-9);
  const auto there = bridge.guide(route, odomAt(3.97, 0.01, 0.0));
  ASSERT_TRUE(there);
  EXPECT_TRUE(there->at_end);
  // Another anchor far from the end: 3 m of odometry, then nothing (stop as lost).
  bridge.anchor(route, 0.0, odomAt(0.0, 0.0, 0.0));
  double x = 0.0;
  for (int k = 0; k < 29; ++k) ASSERT_TRUE(bridge.guide(route, odomAt(x += 0.1, 0.0, 0.0))) << k;  // 2.9 m
  EXPECT_FALSE(bridge.guide(route, odomAt(x += 0.2, 0.0, 0.0)));                                    // 3.1 m
  // Turning back and forth counts its path, not its displacement.
  bridge.anchor(route, 0.0, odomAt(0.0, 0.0, 0.0));
  for (int k = 0; k < 15; ++k) {
    ASSERT_TRUE(bridge.guide(route, odomAt(0.1, 0.0, 0.0)));
    bridge.guide(route, odomAt(0.0, 0.0, 0.0));
  }
  EXPECT_FALSE(bridge.guide(route, odomAt(0.1, 0.0, 0.0)));  // 3.1 m of path, 0.1 m from where it began
}

TEST(OdometryBridge, EndsAtAJunctionAndWithoutOdometryAndWhenDisabled) {
  const auto junction = straightRoute(2);  // the last keyframe is in another segment
  OdometryBridge bridge;
  bridge.anchor(junction, 6.0, odomAt(3.0, 0.0, 0.0));
  EXPECT_TRUE(bridge.guide(junction, odomAt(3.2, 0.0, 0.0)));
  // At the segment's end (x = 3.5) the next keyframe's odometry frame is another: no bridge across.
  EXPECT_FALSE(bridge.guide(junction, odomAt(3.49, 0.0, 0.0)));
  EXPECT_FALSE(bridge.guide(junction, std::nullopt));
  OdometryBridgeConfig off;
  off.enabled = false;
  OdometryBridge disabled(off);
  const auto route = straightRoute();
  disabled.anchor(route, 2.0, odomAt(1.0, 0.0, 0.0));
  EXPECT_FALSE(disabled.guide(route, odomAt(1.1, 0.0, 0.0)));
}

// The tracker's cell position reaches half an edge back across a junction: a robot placed at 7.6,
// nearer the next segment's first keyframe (8) than the old segment's last (7), is anchored at 8, in
// the segment it is in; at 7.4 at 7, where the bridge ends (the junction is there).
TEST(OdometryBridge, APlaceBetweenSegmentsNearerTheNextIsAnchoredInTheNext) {
  const auto junction = straightRoute(2);  // keyframes 0..7 in segment 1, keyframe 8 in segment 2
  OdometryBridge bridge;
  bridge.anchor(junction, 7.6, odomAt(3.8, 0.0, 0.0));
  const auto g = bridge.guide(junction, odomAt(3.8, 0.0, 0.0));
  ASSERT_TRUE(g);
  EXPECT_EQ(g->anchor_keyframe, 8u);
  bridge.anchor(junction, 7.4, odomAt(3.7, 0.0, 0.0));
  EXPECT_FALSE(bridge.guide(junction, odomAt(3.7, 0.0, 0.0)));
}

TEST(OdometryBridge, APlacePassedTwiceIsProjectedOnThePassUnderWay) {
  // Out along x to 2 m, back along y = 0.3: from the anchor at the start, a robot 0.5 m out lies 0.3 m
  // from the way back too, but that pass is beyond the reach of the distance driven.
  std::vector<TaughtPose> p;
  for (int i = 0; i <= 4; ++i) p.push_back({1, 0.5 * i, 0.0, 0.0});
  for (int i = 4; i >= 0; --i) p.push_back({1, 0.5 * i, 0.3, M_PI});
  const PoseOnlyKeyframes route(p);
  OdometryBridge bridge;
  bridge.anchor(route, 0.0, odomAt(0.0, 0.0, 0.0));
  const auto g = bridge.guide(route, odomAt(0.5, 0.16, 0.0));  // nearer the way back (0.14 m) than out (0.16 m)
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->along_m, 0.5, 1e-9);
}
