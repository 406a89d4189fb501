// The authors' published behaviour (published_behaviour.hpp) against hand computation.
#include <gtest/gtest.h>

#include "ffi/repeat/published_behaviour.hpp"

using ffi::repeat::PublishedBehaviour;
using ffi::repeat::PublishedBehaviourConfig;

TEST(PublishedBehaviour, DecidesOnTheFirstFrameAndThenEveryFortieth) {
  PublishedBehaviour p;
  std::vector<int> due;
  for (int frame = 0; frame < 100; ++frame) {
    if (p.decisionDue()) due.push_back(frame);
  }
  EXPECT_EQ(due, (std::vector<int>{0, 40, 80}));
}

TEST(PublishedBehaviour, ASingleValueDeadBandScaledToTheImageWidth) {
  PublishedBehaviour p;  // +-28.5 px at 640 px, 45 degrees
  EXPECT_DOUBLE_EQ(p.goalDeg(0.0, 28.0, 640), 0.0);
  EXPECT_DOUBLE_EQ(p.goalDeg(0.0, 29.0, 640), 45.0);    // the reference lies to the left: turn left
  EXPECT_DOUBLE_EQ(p.goalDeg(0.0, -29.0, 640), -45.0);
  EXPECT_DOUBLE_EQ(p.goalDeg(0.0, 50.0, 1280), 0.0);    // 57 px at 1280 px
  EXPECT_DOUBLE_EQ(p.goalDeg(60.0, 58.0, 1280), 45.0);
  // K_g+3's flow steers; K_g's only when K_g+3 has none; neither: straight on.
  EXPECT_DOUBLE_EQ(p.goalDeg(-40.0, 10.0, 640), 0.0);
  EXPECT_DOUBLE_EQ(p.goalDeg(-40.0, std::nullopt, 640), -45.0);
  EXPECT_DOUBLE_EQ(p.goalDeg(std::nullopt, std::nullopt, 640), 0.0);
}

TEST(PublishedBehaviour, TheRunEndsNineKeyframesBeforeTheLast) {
  PublishedBehaviour p;
  EXPECT_FALSE(p.atEnd(89, 100));
  EXPECT_TRUE(p.atEnd(90, 100));  // last is 99
  EXPECT_TRUE(p.atEnd(3, 5));     // a route shorter than 9 keyframes ends at once
  EXPECT_FALSE(p.atEnd(0, 0));
  PublishedBehaviourConfig c;
  c.stop_keyframes_before_end = 0;
  EXPECT_FALSE(PublishedBehaviour(c).atEnd(98, 100));
  EXPECT_TRUE(PublishedBehaviour(c).atEnd(99, 100));
}
