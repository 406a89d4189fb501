#pragma once
// The authors' published behaviour (`repeat.method: published`; issue 12's baseline 5, not ffi-vtr):
// what the code released with the paper does, as issue 12 describes it, on ffi-vtr's tracker, local
// planner and safety rules:
//   - one decision per decision_every_frames camera frames (40): the frames between are not looked at,
//     and the robot keeps the last decision's goal direction and speed (the planner and the safety
//     rules still run on every frame's LiDAR scan);
//   - a decision compares the live image with the tracked keyframe K_g and with K_{g+ahead_keyframes}
//     (K_{g+3}); the steering flow is K_{g+3}'s (K_g's when K_{g+3} has none);
//   - a single-value dead band: |flow| <= dead_band_px (28.5 px at reference_width_px 640, scaled to the
//     image's width) is straight on, beyond it the goal is turn_goal_deg to the side the flow points
//     (flow > 0: the reference lies to the left, turn left);
//   - the run ends stop_keyframes_before_end (9) keyframes before the route's last keyframe.
// Our reading of a description, not the authors' code (which is not copied).

#include <cstddef>
#include <optional>

namespace ffi::repeat {

struct PublishedBehaviourConfig {
  int decision_every_frames = 40;      // frames: one decision per this many camera frames
  int ahead_keyframes = 3;             // keyframes: the steering keyframe is K_{g+this}
  double dead_band_px = 28.5;          // px at reference_width_px: a flow within +-this is straight on
  double reference_width_px = 640.0;   // px: the dead band scales with image width / this
  double turn_goal_deg = 45.0;         // deg: the goal direction of a left or right decision
  int stop_keyframes_before_end = 9;   // keyframes: the run ends this many before the last
};

class PublishedBehaviour {
 public:
  explicit PublishedBehaviour(PublishedBehaviourConfig config = {}) : config_(config) {}
  // One camera frame: true on the first and then every decision_every_frames-th.
  bool decisionDue();
  // The goal direction (deg, left positive) from the flows against K_g and K_{g+ahead} (px) for an image
  // `image_width_px` wide; 0 (straight on) without either.
  double goalDeg(std::optional<double> flow_g, std::optional<double> flow_ahead, int image_width_px) const;
  // The run ends at keyframe `tracked` of a route of `keyframes`.
  bool atEnd(std::size_t tracked, std::size_t keyframes) const;
  const PublishedBehaviourConfig& config() const { return config_; }

 private:
  PublishedBehaviourConfig config_;
  long frames_ = 0;
};

}  // namespace ffi::repeat
