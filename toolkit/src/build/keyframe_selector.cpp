#include "ffi/toolkit/keyframe_selector.hpp"

#include <cmath>

namespace ffi::toolkit {

SelectionAction KeyframeSelector::consider(const FrameMatch& match, bool previous_is_keyframe) const {
  const bool overlapping = match.valid && match.inliers >= config_.min_inliers;
  if (!overlapping) {
    return previous_is_keyframe ? SelectionAction::MakeKeyframeAfterGap : SelectionAction::PromotePreviousAndRetry;
  }
  if (match.displacement_px >= config_.min_displacement_px || std::abs(match.flow_px) >= config_.max_flow_px) {
    return SelectionAction::MakeKeyframe;
  }
  return SelectionAction::Skip;
}

}  // namespace ffi::toolkit
