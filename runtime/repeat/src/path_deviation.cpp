#include "ffi/repeat/path_deviation.hpp"

#include <algorithm>
#include <cmath>

namespace ffi::repeat {

double distanceToSegment(double x, double y, const std::array<double, 2>& a, const std::array<double, 2>& b) {
  const double ex = b[0] - a[0], ey = b[1] - a[1];
  const double len_sq = ex * ex + ey * ey;
  double t = len_sq > 0.0 ? ((x - a[0]) * ex + (y - a[1]) * ey) / len_sq : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(x - (a[0] + t * ex), y - (a[1] + t * ey));
}

PathDeviationMeter::PathDeviationMeter(std::vector<std::array<double, 2>> path, int window_back, int window_ahead)
    : path_(std::move(path)), window_back_(std::max(0, window_back)), window_ahead_(std::max(0, window_ahead)) {}

std::optional<double> PathDeviationMeter::add(double x, double y) {
  if (path_.empty() || !std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  double d = 0.0;
  if (path_.size() == 1) {
    d = std::hypot(x - path_[0][0], y - path_[0][1]);
  } else {
    const std::size_t segments = path_.size() - 1;
    std::size_t first = 0, last = segments - 1;
    if (nearest_segment_) {
      first = *nearest_segment_ > static_cast<std::size_t>(window_back_) ? *nearest_segment_ - window_back_ : 0;
      last = std::min(segments - 1, *nearest_segment_ + window_ahead_);
    }
    std::size_t best = first;
    d = distanceToSegment(x, y, path_[first], path_[first + 1]);
    for (std::size_t s = first + 1; s <= last; ++s) {
      const double ds = distanceToSegment(x, y, path_[s], path_[s + 1]);
      if (ds < d) {
        d = ds;
        best = s;
      }
    }
    nearest_segment_ = best;
  }
  ++samples_;
  sum_sq_ += d * d;
  max_ = std::max(max_, d);
  return d;
}

PathDeviationSummary PathDeviationMeter::summary() const {
  PathDeviationSummary s;
  s.samples = samples_;
  if (samples_ > 0) s.rmse_m = std::sqrt(sum_sq_ / samples_);
  s.max_m = max_;
  return s;
}

}  // namespace ffi::repeat
