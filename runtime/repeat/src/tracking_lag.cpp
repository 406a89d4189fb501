#include "ffi/repeat/tracking_lag.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace ffi::repeat {

TrackingLagMeter::TrackingLagMeter(std::vector<std::optional<std::array<double, 2>>> keyframes, TrackingLagConfig config)
    : keyframes_(std::move(keyframes)), config_(config) {}

std::optional<int> TrackingLagMeter::add(std::size_t tracked, double x, double y) {
  if (keyframes_.empty()) return std::nullopt;
  const long n = static_cast<long>(keyframes_.size());
  long from = 0, to = n - 1;
  if (nearest_) {
    from = std::max(0L, static_cast<long>(*nearest_) - config_.window_back);
    to = std::min(n - 1, static_cast<long>(*nearest_) + config_.window_ahead);
  }
  std::optional<std::size_t> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (long i = from; i <= to; ++i) {
    const auto& k = keyframes_[static_cast<std::size_t>(i)];
    if (!k) continue;
    const double d = std::hypot((*k)[0] - x, (*k)[1] - y);
    if (d < best_d) {
      best_d = d;
      best = static_cast<std::size_t>(i);
    }
  }
  if (!best) return std::nullopt;
  nearest_ = best;
  const int lag = static_cast<int>(static_cast<long>(tracked) - static_cast<long>(*best));
  ++frames_;
  within_ += std::abs(lag) <= config_.tolerance ? 1 : 0;
  max_ahead_ = std::max(max_ahead_, lag);
  max_behind_ = std::max(max_behind_, -lag);
  abs_sum_ += std::abs(lag);
  return lag;
}

TrackingLagSummary TrackingLagMeter::summary() const {
  TrackingLagSummary s;
  s.frames = frames_;
  s.within_fraction = frames_ > 0 ? static_cast<double>(within_) / frames_ : 0.0;
  s.max_ahead = max_ahead_;
  s.max_behind = max_behind_;
  s.mean_abs_lag = frames_ > 0 ? abs_sum_ / frames_ : 0.0;
  return s;
}

}  // namespace ffi::repeat
