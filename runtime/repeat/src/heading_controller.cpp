#include "ffi/repeat/heading_controller.hpp"

#include <algorithm>
#include <cmath>

namespace ffi::repeat {

double focalFromFov(int width_px, double hfov_deg) {
  return 0.5 * static_cast<double>(width_px) / std::tan(0.5 * hfov_deg * M_PI / 180.0);
}

SteeringResult steerTowardsRoute(const SteeringInputs& in, const SteeringConfig& c) {
  SteeringResult s;
  double sum = 0.0, weights = 0.0, place = 0.0;
  const auto weigh = [&](double centre, double sigma) {
    sum = weights = place = 0.0;
    for (std::size_t n = 0; n < in.flows.size(); ++n) {
      if (!in.flows[n] || !std::isfinite(*in.flows[n])) continue;
      const double offset = static_cast<double>(n) - centre;
      const double w = std::exp(-offset * offset / (2.0 * sigma * sigma));
      sum += w * *in.flows[n];
      if (c.heading_at_place && n < in.turn_to_place_rad.size() && std::isfinite(in.turn_to_place_rad[n])) place += w * in.turn_to_place_rad[n];
      weights += w;
    }
  };
  const bool at_place = c.place_sigma_kf > 0.0 && in.place_from_l_kf && std::isfinite(*in.place_from_l_kf);
  if (at_place) weigh(*in.place_from_l_kf, c.place_sigma_kf);
  if (!at_place || weights <= 0.0) weigh(0.0, c.sigma_w);  // (a place so far from the window that no weight is left: the paper's)
  // The feed-forward follows the taught shape even on a frame without a valid flow.
  if (in.taught_turn_over_m > 0.0) s.feedforward_rad_s = std::max(0.0, in.speed) * in.taught_turn_rad / in.taught_turn_over_m;
  double correction = 0.0;
  if (weights > 0.0) {
    const bool known_fx = in.fx_px && std::isfinite(*in.fx_px) && *in.fx_px > 0.0;
    const double fx = known_fx ? *in.fx_px : focalFromFov(in.image_width_px, c.fallback_hfov_deg);
    const double error = std::atan(sum / weights / fx) + place / weights - in.turn_rate * std::max(0.0, in.latency_s);
    const double tau = std::max(0.0, in.latency_s) + 0.5 * std::max(0.0, in.period_s);
    s.valid = true;
    s.gain_per_s = tau > 0.0 ? std::min(c.gain_per_s, c.delay_margin / tau) : c.gain_per_s;
    s.heading_error_deg = error * 180.0 / M_PI;
    correction = s.gain_per_s * error;
  }
  const double turn_rate = correction + s.feedforward_rad_s;
  s.goal_deg = std::clamp(turn_rate * in.horizon_s / 2.0 * 180.0 / M_PI, -c.max_goal_deg, c.max_goal_deg);
  return s;
}

}  // namespace ffi::repeat
