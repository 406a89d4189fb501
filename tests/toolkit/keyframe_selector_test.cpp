// The keyframe selection rules on hand-made match statistics.

#include <gtest/gtest.h>

#include "ffi/toolkit/keyframe_selector.hpp"

using namespace ffi::toolkit;

TEST(KeyframeSelector, Rules) {
  KeyframeSelectionConfig config;
  config.min_displacement_px = 20;
  config.max_flow_px = 15;
  config.min_inliers = 50;
  const KeyframeSelector s(config);
  EXPECT_EQ(s.consider({true, 200, 5.0, 1.0}, false), SelectionAction::Skip);
  EXPECT_EQ(s.consider({true, 200, 20.0, 1.0}, false), SelectionAction::MakeKeyframe);   // displacement
  EXPECT_EQ(s.consider({true, 200, 16.0, -15.0}, false), SelectionAction::MakeKeyframe); // turn
  EXPECT_EQ(s.consider({true, 49, 2.0, 0.0}, false), SelectionAction::PromotePreviousAndRetry);
  EXPECT_EQ(s.consider({false, 0, 0.0, 0.0}, false), SelectionAction::PromotePreviousAndRetry);
  EXPECT_EQ(s.consider({false, 0, 0.0, 0.0}, true), SelectionAction::MakeKeyframeAfterGap);
}
