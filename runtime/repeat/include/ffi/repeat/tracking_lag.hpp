#pragma once
// Evaluation only (ground truth; nothing here is fed back to the loop): how far the tracked keyframe is
// from the keyframe nearest to the robot's true pose. The distance between two poses is the odometry
// model's (odometry_travel.hpp),
//     d^2 = dx^2 + dy^2 + (kTurnMetresPerRadian * dtheta)^2,
// so that in a corner taught with a keyframe every few centimetres and degrees the nearest keyframe is
// the one that also faces the robot's way: by position alone, a robot a little wide of a corner is
// "nearest" to keyframes turned 8 degrees further than it (and than the keyframe it sees). The
// position-only figure is kept beside it (position_within_fraction) for comparison with earlier runs.
// Per processed frame, the nearest keyframe is searched around the previous nearest (window_back behind,
// window_ahead ahead; the whole route at the first frame), so a route that passes one place twice is not
// confused; lag = tracked - nearest (positive: the tracker is ahead of the robot). Issue 13's target:
// |lag| <= 2 on at least 95 % of frames.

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
  double within_fraction = 0.0; // of them, |lag| <= tolerance (nearest by pose)
  int max_ahead = 0, max_behind = 0;  // largest lag each way (keyframes, both >= 0)
  double mean_abs_lag = 0.0;
  double position_within_fraction = 0.0;  // the same with the nearest by position alone
};

// A keyframe's true pose: x, y (m), theta (rad).
using TruePose = std::array<double, 3>;

class TrackingLagMeter {
 public:
  // Keyframe poses along the route (ground truth); a keyframe without one is never "nearest".
  explicit TrackingLagMeter(std::vector<std::optional<TruePose>> keyframes, TrackingLagConfig config = {});
  // One processed frame: the keyframe the loop tracks and the robot's true pose. Returns the lag.
  std::optional<int> add(std::size_t tracked, double x, double y, double theta);
  TrackingLagSummary summary() const;

 private:
  std::optional<std::size_t> nearest(std::optional<std::size_t> previous, double x, double y, std::optional<double> theta) const;

  std::vector<std::optional<TruePose>> keyframes_;
  TrackingLagConfig config_;
  std::optional<std::size_t> nearest_, nearest_by_position_;
  int frames_ = 0, within_ = 0, within_by_position_ = 0, max_ahead_ = 0, max_behind_ = 0;
  double abs_sum_ = 0.0;
};

}  // namespace ffi::repeat
