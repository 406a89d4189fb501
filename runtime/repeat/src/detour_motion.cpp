#include "ffi/repeat/detour_motion.hpp"

#include <algorithm>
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

constexpr double kDeg = 180.0 / M_PI;
constexpr double kReachBehindM = 0.3;
constexpr double kMinAimM = 0.3;  // the goal points at the lane at least this far ahead  // where a lane's reachability is checked, behind the robot

// A motion with no forward travel: braked towards the target within one control period.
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

// Robot-frame geometry of the route's frame: u along the route, n to its left.
struct RouteFrame {
  double ux, uy, nx, ny, lateral;
  // The robot-frame point `ahead` metres along the route from the robot, in the lane at `lane` metres
  // from the route.
  std::array<double, 2> at(double lane, double ahead) const {
    const double side = lane - lateral;
    return {side * nx + ahead * ux, side * ny + ahead * uy};
  }
};

}  // namespace

DetourChoice chooseDetourMotion(const std::vector<Candidate>& candidates, const ObstacleGrid& grid, const DetourPlanner& planner,
                                const DetourPlan& plan, double speed, const CandidateConfig& cc, const DetourConfig& dc,
                                Velocity current) {
  DetourChoice out;
  const double rd = plan.route_direction_deg / kDeg;
  const RouteFrame route{std::cos(rd), std::sin(rd), -std::sin(rd), std::cos(rd), plan.lateral_m};
  // The lane: nearest the route on the detour's side, free for lane_clear_m ahead.
  // Free for lane_clear_m ahead, and reachable: the way sideways to it, a little behind the robot (where
  // it came from, clear of the obstacle's front and of the robot's own inflated surroundings), is free
  // too: a free line beyond a wall is no lane.
  const auto laneFree = [&](double lane) {
    for (double a = 0.0; a <= dc.lane_clear_m + 1e-9; a += 0.1) {
      const auto p = route.at(lane, a);
      if (grid.blocked(p[0], p[1])) return false;
    }
    const double step = lane > plan.lateral_m ? 0.05 : -0.05;
    for (double l = plan.lateral_m; (lane - l) * step > 0.0; l += step) {
      const auto p = route.at(l, -kReachBehindM);
      if (grid.blocked(p[0], p[1])) return false;
    }
    return true;
  };
  const int steps = static_cast<int>(std::floor(dc.max_lateral_m / kLaneStepM + 1e-9));
  for (int k = 0; k <= steps && !out.lane_m; ++k) {
    for (int sign : {1, -1}) {
      if (k == 0 && sign < 0) continue;
      if (plan.side != 0 && k > 0 && sign != plan.side) continue;
      const double lane = sign * k * kLaneStepM;
      if (laneFree(lane)) {
        out.lane_m = lane;
        break;
      }
    }
  }
  const auto choiceOf = [&](const std::function<bool(const Candidate&)>& allowed) {
    return chooseCandidate(candidates, grid, out.goal_deg, speed, 180.0, allowed);
  };
  if (!out.lane_m) {
    out.choice = choiceOf([](const Candidate&) { return false; });  // counts only: nothing is taken
    return out;
  }
  // Aim at the lane lane_aim_m ahead, or nearer when the route is blocked nearer (the lane must be
  // reached beside the obstacle's front, not beyond it): the closer the obstacle, the steeper the goal.
  double aim_ahead = dc.lane_aim_m;
  for (double a = 0.0; a < dc.lane_aim_m; a += 0.05) {
    const auto p = route.at(0.0, a);
    if (grid.blocked(p[0], p[1])) {
      aim_ahead = std::max(kMinAimM, a);
      break;
    }
  }
  const auto aim = route.at(*out.lane_m, aim_ahead);
  out.goal_deg = std::atan2(aim[1], aim[0]) * kDeg;
  if (*out.lane_m != 0.0) out.side = *out.lane_m > 0.0 ? 1 : -1;

  // 1. A moving candidate towards the lane.
  const double c = std::cos(plan.heading_offset_rad), s = std::sin(plan.heading_offset_rad);
  const auto lateralEnd = [&](const Candidate& k) { return plan.lateral_m + s * k.points.back()[0] + c * k.points.back()[1]; };
  const auto onItsSide = [&](const Candidate& k) { return plan.side == 0 || plan.side * lateralEnd(k) >= -dc.done_lateral_m; };
  out.choice = choiceOf([&](const Candidate& k) {
    return planner.allows(plan, k.points.back()[0], k.points.back()[1], k.end_direction_deg) && onItsSide(k);
  });
  if (grid.blocked(0.0, 0.0)) {
    out.choice.best.reset();
    return out;
  }
  // A back-off under way goes on first (going forward again at once would meet the same corner).
  if (plan.backing_off) {
    if (auto k = backOff(grid, plan, cc, dc, current)) {
      out.motion = DetourMotion::BackOff;
      out.choice.best = *k;
      return out;
    }
  }
  if (out.choice.best) {
    out.motion = DetourMotion::Candidate;
    return out;
  }
  // 2. Too close to go round: back off, facing roughly along the route.
  if (std::abs(plan.route_direction_deg) <= 45.0) {
    if (auto k = backOff(grid, plan, cc, dc, current)) {
      out.motion = DetourMotion::BackOff;
      out.choice.best = *k;
      return out;
    }
  }
  // 3. Turn on the spot towards the lane; turning left moves the route's direction (robot frame) to the
  // right: stay within the window.
  const int side = out.goal_deg >= 0.0 ? 1 : -1;
  if (std::abs(plan.route_direction_deg - side * 5.0) <= dc.max_deviation_deg) {
    out.motion = DetourMotion::TurnOnTheSpot;
    out.choice.best = inPlace(cc, current, {0.0, side * 0.5 * cc.max_turn_rate}, {{0.0, 0.0}}, side * 90.0);
    return out;
  }
  return out;
}

}  // namespace ffi::repeat
