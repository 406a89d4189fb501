#include "ffi/repeat/heading_damper.hpp"

#include <algorithm>
#include <cmath>

namespace ffi::repeat {

double HeadingDamper::update(double t_s, double goal_deg) {
  if (!config_.enabled || !std::isfinite(goal_deg)) return goal_deg;
  if (!started_) {
    started_ = true;
    calm_since_ = t_s;
  }
  const int side = goal_deg > config_.min_goal_deg ? 1 : goal_deg < -config_.min_goal_deg ? -1 : 0;
  if (side != 0) {
    if (last_side_ != 0 && side != last_side_) {
      reversals_.push_back(t_s);
      calm_since_ = t_s;
    }
    last_side_ = side;
  }
  while (!reversals_.empty() && t_s - reversals_.front() > config_.window_s) reversals_.pop_front();
  if (static_cast<int>(reversals_.size()) >= config_.reversals_to_damp) {
    gain_ = std::max(config_.min_gain, gain_ * config_.cut_factor);
    reversals_.clear();
    calm_since_ = t_s;
  } else if (gain_ < 1.0 && t_s - calm_since_ >= config_.recover_s) {
    gain_ = std::min(1.0, gain_ / config_.cut_factor);
    calm_since_ = t_s;
  }
  return gain_ * goal_deg;
}

}  // namespace ffi::repeat
