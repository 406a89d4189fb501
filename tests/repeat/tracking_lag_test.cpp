// The tracking-lag metric (evaluation only) against hand computation: keyframes every metre along x,
// then back along a parallel line 0.5 m away, so the nearest keyframe by position alone is ambiguous;
// and a corner taught a keyframe every 3 degrees, where the nearest pose is not the nearest position.
#include <gtest/gtest.h>

#include <cmath>

#include "ffi/repeat/tracking_lag.hpp"

using ffi::repeat::TrackingLagMeter;
using ffi::repeat::TruePose;

namespace {
std::vector<std::optional<TruePose>> outAndBack() {
  std::vector<std::optional<TruePose>> k;
  for (int i = 0; i <= 10; ++i) k.push_back(TruePose{double(i), 0.0, 0.0});        // 0..10 out
  for (int i = 10; i >= 0; --i) k.push_back(TruePose{double(i), 0.5, M_PI});        // 11..21 back
  return k;
}
}  // namespace

TEST(TrackingLag, LagIsTrackedMinusNearestAndTheFractionCountsWithinTolerance) {
  TrackingLagMeter m(outAndBack());
  EXPECT_EQ(m.add(0, 0.1, 0.0, 0.0), 0);
  EXPECT_EQ(m.add(4, 1.0, 0.0, 0.0), 3);   // tracker 3 ahead
  EXPECT_EQ(m.add(2, 2.2, 0.0, 0.0), 0);
  EXPECT_EQ(m.add(0, 3.1, 0.0, 0.0), -3);  // 3 behind
  const auto s = m.summary();
  EXPECT_EQ(s.frames, 4);
  EXPECT_DOUBLE_EQ(s.within_fraction, 0.5);
  EXPECT_EQ(s.max_ahead, 3);
  EXPECT_EQ(s.max_behind, 3);
  EXPECT_DOUBLE_EQ(s.mean_abs_lag, 1.5);
}

TEST(TrackingLag, APlacePassedTwiceIsTheOneAroundTheLastNearest) {
  TrackingLagMeter m(outAndBack());
  for (int i = 0; i <= 10; ++i) m.add(static_cast<std::size_t>(i), i, 0.0, 0.0);          // out
  for (int i = 11; i <= 18; ++i) m.add(static_cast<std::size_t>(i), 21 - i, 0.5, M_PI);   // back to x = 3 (keyframe 18)
  // At (3, 0.1) keyframe 3 of the way out is nearer (0.1 m) than keyframe 18 (0.4 m), but it lies far
  // behind the last nearest (18): the robot is on its way back, at keyframe 18.
  EXPECT_EQ(m.add(18, 3.0, 0.1, M_PI), 0);
  EXPECT_DOUBLE_EQ(m.summary().within_fraction, 1.0);
}

TEST(TrackingLag, KeyframesWithoutGroundTruthAreNeverNearestAndNoneMeansNoMetric) {
  std::vector<std::optional<TruePose>> k{TruePose{0.0, 0.0, 0.0}, std::nullopt, TruePose{2.0, 0.0, 0.0},
                                                      TruePose{3.0, 0.0, 0.0}};
  TrackingLagMeter m(k);
  EXPECT_EQ(m.add(1, 1.1, 0.0, 0.0), -1);  // keyframe 1 has no ground truth: the nearest is 2 (0.9 m), not 0 (1.1 m)
  TrackingLagMeter none(std::vector<std::optional<TruePose>>(3));
  EXPECT_FALSE(none.add(0, 0, 0, 0));
  EXPECT_EQ(none.summary().frames, 0);
}

TEST(TrackingLag, TheNearestKeyframeIsTheNearestPoseNotTheNearestPosition) {
  // A corner taught with a keyframe every 0.03 m and 3 degrees (keyframe i at 0.03 i m, 3 i degrees).
  std::vector<std::optional<TruePose>> k;
  for (int i = 0; i <= 20; ++i) k.push_back(TruePose{0.03 * i, 0.0, 3.0 * i * M_PI / 180.0});
  TrackingLagMeter m(k);
  // The robot is at keyframe 10's position but has turned only 30 - 9 = 21 degrees, keyframe 7's heading.
  // d^2 to keyframe j = (0.03 (j - 10))^2 + (0.5 (3 j - 21) pi / 180)^2: to 9, 0.0009 + 0.0027 = 0.0036;
  // to 8, 0.0036 + 0.0007 = 0.0043; to 10, 0.0062; to 7, 0.0081: the nearest pose is keyframe 9.
  // Tracking keyframe 7 (the view the robot sees) is 2 behind; by position alone it is 3 behind.
  EXPECT_EQ(m.add(7, 0.30, 0.0, 21.0 * M_PI / 180.0), -2);
  const auto s = m.summary();
  EXPECT_DOUBLE_EQ(s.within_fraction, 1.0);
  EXPECT_DOUBLE_EQ(s.position_within_fraction, 0.0);
  // The heading difference is wrapped: keyframes at 179 and -179 degrees are 2 degrees apart.
  TrackingLagMeter wrap({TruePose{0.0, 0.0, 179.0 * M_PI / 180.0}, TruePose{0.0, 0.0, 0.0}});
  EXPECT_EQ(wrap.add(0, 0.0, 0.0, -179.0 * M_PI / 180.0), 0);
}
