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

// What a walk from k over a turn's edges found (turnEndBeyond).
struct TurnWalk {
  enum class Found { Nothing, Met, Beyond } found = Found::Nothing;
  std::size_t end = 0;  // Beyond: the keyframe ending the turn
};

// Walk from k in `direction` over the edges that turn towards delta by at least min_curvature_per_m per
// metre of their own length (and more than kTurnBackRad): the heading met within them, or the keyframe
// where a gentle edge (of either sign: a straight's drift) ends them; nothing where k is not in such a
// turn this way, where a tight edge turns back (an S-bend), or at a segment's or the route's end.
TurnWalk walkToTurnEnd(const KeyframeSource& route, std::size_t k, int direction, double delta, double min_curvature_per_m) {
  const double want = std::abs(delta), sign = delta > 0.0 ? 1.0 : -1.0;
  double turned = 0.0;
  std::size_t at = k;
  for (std::size_t step = 0; step < kMaxEdges; ++step) {
    if (direction > 0 ? at + 1 >= route.size() : at == 0) return {};  // the turn runs to the route's end
    const std::size_t next = direction > 0 ? at + 1 : at - 1;
    const TaughtPose a = route.taughtPose(at), b = route.taughtPose(next);
    if (a.segment_id != b.segment_id) return {};  // ... or to its segment's: nothing beyond it to be at
    const double turn = sign * msg::wrapAngle(b.theta - a.theta);  // towards delta when positive
    if (!isTightTurnEdge(a, b, min_curvature_per_m)) return at != k ? TurnWalk{TurnWalk::Found::Beyond, at} : TurnWalk{};
    if (turn < 0.0) return {};  // the route turns back: not one turn
    if (turned + turn >= want) return {TurnWalk::Found::Met, 0};
    turned += turn;
    at = next;
  }
  return {};
}

}  // namespace

double headingOffsetFromFlow(double flow_px, double fx_px) { return -std::atan(flow_px / fx_px); }

bool isTightTurnEdge(const TaughtPose& a, const TaughtPose& b, double min_curvature_per_m) {
  const double turn = std::abs(msg::wrapAngle(b.theta - a.theta));
  return turn > kTurnBackRad && turn >= min_curvature_per_m * std::hypot(b.x - a.x, b.y - a.y);
}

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
  const TurnWalk ahead = walkToTurnEnd(route, k, +1, heading_offset_rad, min_curvature_per_m);
  const TurnWalk back = walkToTurnEnd(route, k, -1, heading_offset_rad, min_curvature_per_m);
  using Found = TurnWalk::Found;
  if (ahead.found == Found::Met || back.found == Found::Met) return std::nullopt;  // the heading is one the turn has (at an inflection too)
  if (ahead.found == Found::Beyond && back.found == Found::Beyond) return std::nullopt;  // both ways turn towards delta: not one turn
  if (ahead.found == Found::Beyond) return ahead.end;
  if (back.found == Found::Beyond) return back.end;
  return std::nullopt;
}

}  // namespace ffi::repeat
