#include "ffi/repeat/detour_motion.hpp"

#include <cmath>
#include <optional>

namespace ffi::repeat {

const char* toString(DetourMotion motion) {
  switch (motion) {
    case DetourMotion::Candidate: return "candidate";
    case DetourMotion::TurnOnTheSpot: return "turn_on_the_spot";
    case DetourMotion::BackOff: return "back_off";
    case DetourMotion::None: return "none";
  }
  return "?";
}

namespace {

// A motion with no forward travel: v, omega braked towards the target within one control period.
Candidate inPlace(const CandidateConfig& c, Velocity current, Velocity target, std::vector<std::array<double, 2>> points,
                  double end_direction_deg) {
  Candidate k;
  k.v = target.v;
  k.omega = target.omega;
  k.command = accelerationLimited(current, target, c.max_accel, c.max_turn_accel, c.control_period_s);
  if (target.v == 0.0) k.command.v = 0.0;  // braking at once: only the robot's own place is checked
  k.points = std::move(points);
  k.end_direction_deg = end_direction_deg;
  return k;
}

// Back off straight while the way behind is free, not further than max_backoff_m behind the start.
std::optional<Candidate> backOff(const ObstacleGrid& grid, const DetourPlan& plan, const CandidateConfig& cc, const DetourConfig& dc,
                                 Velocity current) {
  constexpr double kPathBehind = 0.5;  // m behind the robot checked free (a few cycles at slow_speed)
  if (dc.max_backoff_m <= 0.0 || plan.forward_m <= -dc.max_backoff_m) return std::nullopt;
  std::vector<std::array<double, 2>> behind;
  for (double d = 0.05; d <= kPathBehind + 1e-9; d += 0.05) {
    if (grid.blocked(-d, 0.0)) return std::nullopt;
    behind.push_back({-d, 0.0});
  }
  return inPlace(cc, current, {-cc.slow_speed, 0.0}, std::move(behind), 180.0);
}

}  // namespace

DetourChoice chooseDetourMotion(const std::vector<Candidate>& candidates, const ObstacleGrid& grid, const DetourPlanner& planner,
                                const DetourPlan& plan, double speed, const CandidateConfig& cc, const DetourConfig& dc,
                                Velocity current) {
  DetourChoice out;
  const double c = std::cos(plan.heading_offset_rad), s = std::sin(plan.heading_offset_rad);
  const auto lateralEnd = [&](const Candidate& k) { return plan.lateral_m + s * k.points.back()[0] + c * k.points.back()[1]; };
  const auto onItsSide = [&](const Candidate& k) { return plan.side == 0 || plan.side * lateralEnd(k) >= -dc.done_lateral_m; };
  const auto allowed = [&](const Candidate& k) {
    return planner.allows(plan, k.points.back()[0], k.points.back()[1], k.end_direction_deg) && onItsSide(k);
  };
  out.choice = chooseCandidate(candidates, grid, plan.goal_deg, speed, 180.0, allowed);
  if (out.choice.best) {
    out.motion = DetourMotion::Candidate;
    const double off = out.choice.best->end_direction_deg - plan.route_direction_deg;
    if (std::abs(off) > 10.0) out.side = off > 0.0 ? 1 : -1;
    return out;
  }
  if (grid.blocked(0.0, 0.0)) return out;
  const auto backing = [&]() -> std::optional<DetourChoice> {
    auto k = backOff(grid, plan, cc, dc, current);
    if (!k) return std::nullopt;
    DetourChoice b;
    b.motion = DetourMotion::BackOff;
    b.choice = out.choice;
    b.choice.best = *k;
    return b;
  };
  if (std::abs(plan.route_direction_deg) <= 30.0) {
    if (auto b = backing()) return *b;
  }
  // Turn on the spot towards the detour's side, or the free way nearest the goal.
  const auto corridor = [&](const Candidate& k) { return planner.withinCorridor(plan, k.points.back()[0], k.points.back()[1]) && onItsSide(k); };
  const CandidateChoice any = chooseCandidate(candidates, grid, plan.goal_deg, speed, 180.0, corridor);
  int side = plan.side;
  if (side == 0 && any.best) side = any.best->end_direction_deg >= plan.route_direction_deg ? 1 : -1;
  // Turning left moves the route's direction (robot frame) to the right: stay within the window.
  if (side != 0 && std::abs(plan.route_direction_deg - side * 5.0) <= dc.max_deviation_deg) {
    out.motion = DetourMotion::TurnOnTheSpot;
    out.choice = any;
    out.choice.best = inPlace(cc, current, {0.0, side * 0.5 * cc.max_turn_rate}, {{0.0, 0.0}}, side * 90.0);
    out.side = side;
    return out;
  }
  if (auto b = backing()) return *b;
  return out;
}

}  // namespace ffi::repeat
