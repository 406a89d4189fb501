#include "ffi/repeat/published_behaviour.hpp"

#include <algorithm>
#include <cmath>

namespace ffi::repeat {

bool PublishedBehaviour::decisionDue() {
  const bool due = frames_ % std::max(1, config_.decision_every_frames) == 0;
  ++frames_;
  return due;
}

double PublishedBehaviour::goalDeg(std::optional<double> flow_g, std::optional<double> flow_ahead, int image_width_px) const {
  const std::optional<double> flow = flow_ahead ? flow_ahead : flow_g;
  if (!flow || !std::isfinite(*flow)) return 0.0;
  const double band = config_.dead_band_px * static_cast<double>(image_width_px) / config_.reference_width_px;
  if (std::abs(*flow) <= band) return 0.0;
  return *flow > 0.0 ? config_.turn_goal_deg : -config_.turn_goal_deg;
}

bool PublishedBehaviour::atEnd(std::size_t tracked, std::size_t keyframes) const {
  if (keyframes == 0) return false;
  const std::size_t stop = static_cast<std::size_t>(std::max(0, config_.stop_keyframes_before_end));
  const std::size_t last = keyframes - 1;
  return tracked + stop >= last;
}

}  // namespace ffi::repeat
