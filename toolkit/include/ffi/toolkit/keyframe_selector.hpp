#pragma once
// Keyframe selection (DESIGN.md section 7), as a pure state machine over per-frame match statistics.
//
// The first usable frame is a keyframe. Each later frame is matched with the last keyframe; it becomes a
// keyframe when the motion since then is large enough:
//   - the mean 2D displacement of the verified matches reaches min_displacement_px (the authors' code
//     uses this, 5 px at 1280x720; the signed x-flow alone stays near 0 on straight runs), or
//   - the x-flow |f| reaches max_flow_px (turns), or
//   - the overlap is about to be lost: when a frame has fewer than min_inliers verified matches with the
//     last keyframe, the previous frame (the last one that still overlapped) becomes a keyframe and the
//     frame is considered again against it.
// The last usable frame is always a keyframe, so a route ends where teaching ended.

#include <cstdint>
#include <optional>

namespace ffi::toolkit {

struct KeyframeSelectionConfig {
  double min_displacement_px = 24.0;  // mean |u_r - u_q| of the inliers that starts a new keyframe (px)
  double max_flow_px = 24.0;          // |f(frame | keyframe)| that starts a new keyframe (px)
  int min_inliers = 60;               // fewer verified matches with the last keyframe: overlap is lost
};

// What matching a frame against the current keyframe gave.
struct FrameMatch {
  bool valid = false;         // the flow could be computed
  int inliers = 0;
  double displacement_px = 0.0;  // mean 2D displacement of the inliers
  double flow_px = 0.0;          // x-flow f(frame | keyframe)
};

enum class SelectionAction {
  Skip,                    // not a keyframe
  MakeKeyframe,            // this frame becomes a keyframe
  PromotePreviousAndRetry, // the previous frame becomes a keyframe; match this frame against it again
  MakeKeyframeAfterGap,    // no overlap even with the previous frame: keyframe here, and report a gap
};

class KeyframeSelector {
 public:
  explicit KeyframeSelector(KeyframeSelectionConfig config = {}) : config_(config) {}

  // `previous_is_keyframe`: whether the frame before this one is already the current keyframe.
  SelectionAction consider(const FrameMatch& match, bool previous_is_keyframe) const;

  const KeyframeSelectionConfig& config() const { return config_; }

 private:
  KeyframeSelectionConfig config_;
};

}  // namespace ffi::toolkit
