#include "ffi/repeat/motion_probability.hpp"

#include <cmath>

namespace ffi::repeat {

MotionDecision motionProbability(const std::vector<std::optional<double>>& flows, double image_width_px,
                                 const MotionProbabilityConfig& config) {
  MotionDecision d;
  const double sigma = config.sigma_px * image_width_px / config.reference_width_px;
  std::array<double, 3> p{0.0, 0.0, 0.0};
  for (std::size_t n = 0; n < flows.size(); ++n) {
    if (!flows[n]) continue;
    const double f = *flows[n];
    const double w = std::exp(-static_cast<double>(n * n) / (2.0 * config.sigma_w * config.sigma_w));
    const double g = std::exp(-f * f / (2.0 * sigma * sigma));
    p[0] += w * g;
    if (f > 0) p[1] += w * (1.0 - g);
    if (f < 0) p[2] += w * (1.0 - g);
    d.valid = true;
  }
  const double total = p[0] + p[1] + p[2];
  if (!d.valid || total <= 0.0) return d;
  for (int e = 0; e < 3; ++e) d.probability[static_cast<std::size_t>(e)] = p[static_cast<std::size_t>(e)] / total;
  int best = 0;
  for (int e = 1; e < 3; ++e) {
    if (d.probability[static_cast<std::size_t>(e)] > d.probability[static_cast<std::size_t>(best)]) best = e;
  }
  d.event = static_cast<MotionEvent>(best);
  return d;
}

std::array<double, 2> localGoal(MotionEvent event) {
  switch (event) {
    case MotionEvent::Straight: return {1.0, 0.0};
    case MotionEvent::Left: return {1.0, 1.0};
    case MotionEvent::Right: return {1.0, -1.0};
  }
  return {1.0, 0.0};
}

double goalDirectionDeg(const MotionDecision& d, const MotionProbabilityConfig& config) {
  if (config.expected_direction) return 45.0 * (d.probability[1] - d.probability[2]);
  const auto goal = localGoal(d.event);
  return std::atan2(goal[1], goal[0]) * 180.0 / M_PI;
}

}  // namespace ffi::repeat
