// The lateral-deviation metric (evaluation only) against hand computation: an L-shaped taught path, and
// an out-and-back path whose return leg runs 0.5 m beside the outward one, so that the nearest segment
// of the whole path is the wrong leg and only the search around the previous one gets it right.
#include <gtest/gtest.h>

#include <cmath>

#include "ffi/repeat/path_deviation.hpp"

using ffi::repeat::PathDeviationMeter;

TEST(PathDeviation, DistanceToASegmentIsPerpendicularInsideAndToTheEndOutside) {
  EXPECT_DOUBLE_EQ(ffi::repeat::distanceToSegment(1.0, 0.3, {0, 0}, {2, 0}), 0.3);
  EXPECT_DOUBLE_EQ(ffi::repeat::distanceToSegment(3.0, 0.0, {0, 0}, {2, 0}), 1.0);    // beyond the end
  EXPECT_DOUBLE_EQ(ffi::repeat::distanceToSegment(-3.0, 4.0, {0, 0}, {2, 0}), 5.0);   // before the start
  EXPECT_DOUBLE_EQ(ffi::repeat::distanceToSegment(3.0, 4.0, {0, 0}, {0, 0}), 5.0);    // a point
}

TEST(PathDeviation, RmseAndMaxOverSamplesOfAnLShapedPath) {
  PathDeviationMeter m({{0, 0}, {4, 0}, {4, 4}});
  EXPECT_NEAR(*m.add(1.0, 0.2), 0.2, 1e-12);
  EXPECT_NEAR(*m.add(3.0, -0.4), 0.4, 1e-12);
  EXPECT_NEAR(*m.add(4.1, 2.0), 0.1, 1e-12);   // on the second leg, outside the corner
  const auto s = m.summary();
  EXPECT_EQ(s.samples, 3);
  EXPECT_NEAR(s.rmse_m, std::sqrt((0.04 + 0.16 + 0.01) / 3.0), 1e-12);
  EXPECT_NEAR(s.max_m, 0.4, 1e-12);
}

TEST(PathDeviation, OnAnOutAndBackPathTheSearchFollowsTheLegTheRobotIsOn) {
  std::vector<std::array<double, 2>> path;
  for (int i = 0; i <= 10; ++i) path.push_back({double(i), 0.0});   // out along y = 0
  for (int i = 10; i >= 0; --i) path.push_back({double(i), 0.5});   // back along y = 0.5
  PathDeviationMeter m(path, 2, 4);
  // Going out the robot drifts 0.4 m to the left: nearer the return leg (0.1 m), but it is on the way out.
  double x = 0.0;
  for (; x <= 5.0; x += 0.5) EXPECT_NEAR(*m.add(x, x < 2.0 ? 0.0 : 0.4), x < 2.0 ? 0.0 : 0.4, 1e-12) << "at x = " << x;
  EXPECT_NEAR(m.summary().max_m, 0.4, 1e-12);
}

TEST(PathDeviation, NoPathMeasuresNothingAndNonFiniteSamplesAreSkipped) {
  PathDeviationMeter none({});
  EXPECT_FALSE(none.add(1.0, 1.0));
  EXPECT_EQ(none.summary().samples, 0);
  PathDeviationMeter one({{1, 1}});
  EXPECT_DOUBLE_EQ(*one.add(4.0, 5.0), 5.0);
  EXPECT_FALSE(one.add(NAN, 0.0));
  EXPECT_EQ(one.summary().samples, 1);
}
