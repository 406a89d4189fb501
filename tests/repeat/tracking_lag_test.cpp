// The tracking-lag metric (evaluation only) against hand computation: keyframes every metre along x,
// then back along a parallel line 0.5 m away, so the nearest keyframe by position alone is ambiguous.
#include <gtest/gtest.h>

#include "ffi/repeat/tracking_lag.hpp"

using ffi::repeat::TrackingLagMeter;

namespace {
std::vector<std::optional<std::array<double, 2>>> outAndBack() {
  std::vector<std::optional<std::array<double, 2>>> k;
  for (int i = 0; i <= 10; ++i) k.push_back(std::array<double, 2>{double(i), 0.0});        // 0..10 out
  for (int i = 10; i >= 0; --i) k.push_back(std::array<double, 2>{double(i), 0.5});        // 11..21 back
  return k;
}
}  // namespace

TEST(TrackingLag, LagIsTrackedMinusNearestAndTheFractionCountsWithinTolerance) {
  TrackingLagMeter m(outAndBack());
  EXPECT_EQ(m.add(0, 0.1, 0.0), 0);
  EXPECT_EQ(m.add(4, 1.0, 0.0), 3);   // tracker 3 ahead
  EXPECT_EQ(m.add(2, 2.2, 0.0), 0);
  EXPECT_EQ(m.add(0, 3.1, 0.0), -3);  // 3 behind
  const auto s = m.summary();
  EXPECT_EQ(s.frames, 4);
  EXPECT_DOUBLE_EQ(s.within_fraction, 0.5);
  EXPECT_EQ(s.max_ahead, 3);
  EXPECT_EQ(s.max_behind, 3);
  EXPECT_DOUBLE_EQ(s.mean_abs_lag, 1.5);
}

TEST(TrackingLag, APlacePassedTwiceIsTheOneAroundTheLastNearest) {
  TrackingLagMeter m(outAndBack());
  for (int i = 0; i <= 10; ++i) m.add(static_cast<std::size_t>(i), i, 0.0);          // out
  for (int i = 11; i <= 18; ++i) m.add(static_cast<std::size_t>(i), 21 - i, 0.5);   // back to x = 3 (keyframe 18)
  // At (3, 0.1) keyframe 3 of the way out is nearer (0.1 m) than keyframe 18 (0.4 m), but it lies far
  // behind the last nearest (18): the robot is on its way back, at keyframe 18.
  EXPECT_EQ(m.add(18, 3.0, 0.1), 0);
  EXPECT_DOUBLE_EQ(m.summary().within_fraction, 1.0);
}

TEST(TrackingLag, KeyframesWithoutGroundTruthAreNeverNearestAndNoneMeansNoMetric) {
  std::vector<std::optional<std::array<double, 2>>> k{std::array<double, 2>{0.0, 0.0}, std::nullopt, std::array<double, 2>{2.0, 0.0},
                                                      std::array<double, 2>{3.0, 0.0}};
  TrackingLagMeter m(k);
  EXPECT_EQ(m.add(1, 1.1, 0.0), -1);  // keyframe 1 has no ground truth: the nearest is 2 (0.9 m), not 0 (1.1 m)
  TrackingLagMeter none(std::vector<std::optional<std::array<double, 2>>>(3));
  EXPECT_FALSE(none.add(0, 0, 0));
  EXPECT_EQ(none.summary().frames, 0);
}
