#pragma once
// Evaluation only (ground truth; nothing here is fed back to the loop): how far the robot's true
// position is from the taught path, the polyline through the keyframes' true positions. Per sample,
// the distance to the nearest segment of that polyline, searched around the previous nearest segment
// (window_back behind, window_ahead ahead; the whole path at the first sample) so that a route passing
// one place twice is not confused. Summaries: the root mean square and the largest of these distances
// (issue 12's "lateral deviation from the taught path, RMSE and max").

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

namespace ffi::repeat {

struct PathDeviationSummary {
  int samples = 0;
  double rmse_m = 0.0;  // sqrt(mean d^2)
  double max_m = 0.0;
};

class PathDeviationMeter {
 public:
  // The taught path's true positions (x, y in metres), in route order; keyframes without ground truth
  // are left out by the caller. Fewer than 2 points: every sample is measured to the single point (or
  // none is, with no point at all).
  explicit PathDeviationMeter(std::vector<std::array<double, 2>> path, int window_back = 5, int window_ahead = 30);
  // One true position; returns its distance to the taught path (empty without a path).
  std::optional<double> add(double x, double y);
  PathDeviationSummary summary() const;

 private:
  std::vector<std::array<double, 2>> path_;
  int window_back_, window_ahead_;
  std::optional<std::size_t> nearest_segment_;
  int samples_ = 0;
  double sum_sq_ = 0.0, max_ = 0.0;
};

// The distance from (x, y) to the segment a-b (a point when a == b).
double distanceToSegment(double x, double y, const std::array<double, 2>& a, const std::array<double, 2>& b);

}  // namespace ffi::repeat
