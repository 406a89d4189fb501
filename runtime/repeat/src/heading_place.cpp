#include "ffi/repeat/heading_place.hpp"

#include <cmath>

#include "ffi/messages/angles.hpp"

namespace ffi::repeat {

namespace {

constexpr std::size_t kMaxEdges = 64;
constexpr double kTurnBackRad = 0.2 * M_PI / 180.0;  // an edge turning back by more than this ends the turn (less: odometry jitter)

// Walk from k in `direction` (+1 ahead, -1 back) until the taught heading, relative to K_k's, reaches
// `delta`: the place, or none.
std::optional<double> walk(const KeyframeSource& route, std::size_t k, int direction, double delta, double min_curvature_per_m) {
  const double want = std::abs(delta), sign = delta > 0.0 ? 1.0 : -1.0;
  double turned = 0.0, travel = 0.0;
  std::size_t at = k;
  for (std::size_t step = 0; step < kMaxEdges; ++step) {
    if (direction > 0 ? at + 1 >= route.size() : at == 0) return std::nullopt;
    const std::size_t next = direction > 0 ? at + 1 : at - 1;
    const TaughtPose a = route.taughtPose(at), b = route.taughtPose(next);
    if (a.segment_id != b.segment_id) return std::nullopt;
    // The edge's turn as seen walking this way, towards delta when positive.
    const double turn = sign * msg::wrapAngle(b.theta - a.theta);
    if (turn < -kTurnBackRad) return std::nullopt;  // the route turns back: not one turn
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    if (turn > 0.0 && turned + turn >= want) {
      const double fraction = (want - turned) / turn;
      travel += fraction * length;
      if (!(want >= min_curvature_per_m * travel)) return std::nullopt;  // a gentle curve: the heading is steering, not place (NaN: none)
      return static_cast<double>(at) + direction * fraction;
    }
    turned += turn;
    travel += length;
    if (!(want >= min_curvature_per_m * travel)) return std::nullopt;  // travel only grows: no turn tight enough further on
    at = next;
  }
  return std::nullopt;
}

// Walk from k in `direction` over the turn edges (see turnEndBeyond): the keyframe ending the turn when
// the edges walked turn by less than |delta|; none otherwise.
std::optional<std::size_t> walkToTurnEnd(const KeyframeSource& route, std::size_t k, int direction, double delta, double min_curvature_per_m) {
  const double want = std::abs(delta), sign = delta > 0.0 ? 1.0 : -1.0;
  double turned = 0.0;
  std::size_t at = k;
  for (std::size_t step = 0; step < kMaxEdges; ++step) {
    const bool last = direction > 0 ? at + 1 >= route.size() : at == 0;
    const std::size_t next = last ? at : direction > 0 ? at + 1 : at - 1;
    const TaughtPose a = route.taughtPose(at), b = route.taughtPose(next);
    const double turn = last ? 0.0 : sign * msg::wrapAngle(b.theta - a.theta);
    if (turn < -kTurnBackRad) return std::nullopt;  // the route turns back: not one turn
    const bool turn_edge = !last && a.segment_id == b.segment_id && turn > 0.0 && turn >= min_curvature_per_m * std::hypot(b.x - a.x, b.y - a.y);
    if (!turn_edge) {
      if (last || a.segment_id != b.segment_id) return std::nullopt;  // the turn runs to the segment's end: nothing beyond it to be at
      return at != k ? std::optional<std::size_t>(at) : std::nullopt;
    }
    if (turned + turn >= want) return std::nullopt;  // the heading is met within the turn
    turned += turn;
    at = next;
  }
  return std::nullopt;
}

}  // namespace

double headingOffsetFromFlow(double flow_px, double fx_px) { return -std::atan(flow_px / fx_px); }

std::optional<double> placeByHeading(const KeyframeSource& route, std::size_t k, double heading_offset_rad, double min_curvature_per_m,
                                     double max_offset_rad) {
  if (k >= route.size() || !std::isfinite(heading_offset_rad) || std::abs(heading_offset_rad) > max_offset_rad) return std::nullopt;
  if (heading_offset_rad == 0.0) return static_cast<double>(k);
  const auto ahead = walk(route, k, +1, heading_offset_rad, min_curvature_per_m);
  const auto back = walk(route, k, -1, heading_offset_rad, min_curvature_per_m);
  if (ahead && back) return std::abs(*ahead - static_cast<double>(k)) <= std::abs(*back - static_cast<double>(k)) ? ahead : back;
  return ahead ? ahead : back;
}

std::optional<std::size_t> turnEndBeyond(const KeyframeSource& route, std::size_t k, double heading_offset_rad, double min_curvature_per_m,
                                         double max_offset_rad) {
  if (k >= route.size() || !std::isfinite(heading_offset_rad) || heading_offset_rad == 0.0 || std::abs(heading_offset_rad) > max_offset_rad) {
    return std::nullopt;
  }
  const auto ahead = walkToTurnEnd(route, k, +1, heading_offset_rad, min_curvature_per_m);
  const auto back = walkToTurnEnd(route, k, -1, heading_offset_rad, min_curvature_per_m);
  if (ahead && back) return std::nullopt;  // both ways turn towards delta: not one turn
  return ahead ? ahead : back;
}

}  // namespace ffi::repeat
