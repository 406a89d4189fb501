#pragma once
// Guidance stage of the repeat loop (DESIGN.md section 8, steps 3-4): the flow window of the tracking
// result -> movement probability -> goal direction, and the speed wanted: from slow_speed (turning or
// unsure) to speed (confident of going straight) with p(straight), and slow_speed where the taught
// odometry shows a corner within corner_lookahead_m (slow down before a corner, not in it).

#include "ffi/repeat/keyframe_source.hpp"
#include "ffi/repeat/keyframe_tracker.hpp"
#include "ffi/repeat/motion_probability.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"

namespace ffi::repeat {

struct GuidanceResult {
  MotionDecision decision;
  double goal_deg = 0.0;           // left positive
  double wanted_speed = 0.0;       // m/s
  double upcoming_turn_deg = 0.0;  // largest taught heading change within the look-ahead
};

GuidanceResult guide(const TrackingResult& tracking, int image_width_px, const KeyframeSource& route,
                     const MotionProbabilityConfig& probability, const CandidateConfig& candidates);

// The largest heading change of the taught route within `lookahead_m` after keyframe `from` (degrees);
// stops at a segment boundary (another odometry frame).
double upcomingTurnDeg(const KeyframeSource& route, std::size_t from, double lookahead_m);

}  // namespace ffi::repeat
