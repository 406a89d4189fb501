#include "ffi/repeat/tracking_lag.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "ffi/messages/angles.hpp"
#include "ffi/repeat/odometry_travel.hpp"

namespace ffi::repeat {

TrackingLagMeter::TrackingLagMeter(std::vector<std::optional<TruePose>> keyframes, TrackingLagConfig config)
    : keyframes_(std::move(keyframes)), config_(config) {}

std::optional<std::size_t> TrackingLagMeter::nearest(std::optional<std::size_t> previous, double x, double y,
                                                     std::optional<double> theta) const {
  const long n = static_cast<long>(keyframes_.size());
  long from = 0, to = n - 1;
  if (previous) {
    from = std::max(0L, static_cast<long>(*previous) - config_.window_back);
    to = std::min(n - 1, static_cast<long>(*previous) + config_.window_ahead);
  }
  std::optional<std::size_t> best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (long i = from; i <= to; ++i) {
    const auto& k = keyframes_[static_cast<std::size_t>(i)];
    if (!k) continue;
    const double turn = theta ? kTurnMetresPerRadian * msg::wrapAngle((*k)[2] - *theta) : 0.0;
    const double d2 = ((*k)[0] - x) * ((*k)[0] - x) + ((*k)[1] - y) * ((*k)[1] - y) + turn * turn;
    if (d2 < best_d2) {
      best_d2 = d2;
      best = static_cast<std::size_t>(i);
    }
  }
  return best;
}

std::optional<int> TrackingLagMeter::add(std::size_t tracked, double x, double y, double theta) {
  const auto by_pose = nearest(nearest_, x, y, theta);
  if (!by_pose) return std::nullopt;
  nearest_ = by_pose;
  nearest_by_position_ = nearest(nearest_by_position_, x, y, std::nullopt);
  const auto lagTo = [&](std::size_t k) { return static_cast<int>(static_cast<long>(tracked) - static_cast<long>(k)); };
  const int lag = lagTo(*by_pose);
  ++frames_;
  within_ += std::abs(lag) <= config_.tolerance ? 1 : 0;
  within_by_position_ += std::abs(lagTo(*nearest_by_position_)) <= config_.tolerance ? 1 : 0;
  max_ahead_ = std::max(max_ahead_, lag);
  max_behind_ = std::max(max_behind_, -lag);
  abs_sum_ += std::abs(lag);
  return lag;
}

TrackingLagSummary TrackingLagMeter::summary() const {
  TrackingLagSummary s;
  s.frames = frames_;
  s.within_fraction = frames_ > 0 ? static_cast<double>(within_) / frames_ : 0.0;
  s.position_within_fraction = frames_ > 0 ? static_cast<double>(within_by_position_) / frames_ : 0.0;
  s.max_ahead = max_ahead_;
  s.max_behind = max_behind_;
  s.mean_abs_lag = frames_ > 0 ? abs_sum_ / frames_ : 0.0;
  return s;
}

}  // namespace ffi::repeat
