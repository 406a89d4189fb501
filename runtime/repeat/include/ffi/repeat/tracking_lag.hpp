#pragma once
// Evaluation only (ground truth; nothing here is fed back to the loop): how far the tracked keyframe is
// from the keyframe nearest to where the robot really is. Per processed frame, the nearest keyframe is
// searched around the previous nearest (window_back behind, window_ahead ahead; the whole route at the
// first frame), so a route that passes one place twice is not confused; lag = tracked - nearest
// (positive: the tracker is ahead of the robot). Issue 13's target: |lag| <= 2 on at least 95 % of frames.

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

namespace ffi::repeat {

struct TrackingLagConfig {
  int tolerance = 2;      // keyframes
  int window_back = 5;    // keyframes behind the previous nearest
  int window_ahead = 30;  // keyframes ahead of it
};

struct TrackingLagSummary {
  int frames = 0;               // frames evaluated
  double within_fraction = 0.0; // of them, |lag| <= tolerance
  int max_ahead = 0, max_behind = 0;  // largest lag each way (keyframes, both >= 0)
  double mean_abs_lag = 0.0;
};

class TrackingLagMeter {
 public:
  // Keyframe positions along the route (ground truth, m); a keyframe without one is never "nearest".
  explicit TrackingLagMeter(std::vector<std::optional<std::array<double, 2>>> keyframes, TrackingLagConfig config = {});
  // One processed frame: the keyframe the loop tracks and the robot's true position. Returns the lag.
  std::optional<int> add(std::size_t tracked, double x, double y);
  TrackingLagSummary summary() const;

 private:
  std::vector<std::optional<std::array<double, 2>>> keyframes_;
  TrackingLagConfig config_;
  std::optional<std::size_t> nearest_;
  int frames_ = 0, within_ = 0, max_ahead_ = 0, max_behind_ = 0;
  double abs_sum_ = 0.0;
};

}  // namespace ffi::repeat
