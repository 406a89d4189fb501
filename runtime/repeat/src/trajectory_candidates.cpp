#include "ffi/repeat/trajectory_candidates.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace ffi::repeat {

Velocity accelerationLimited(Velocity current, Velocity target, double max_accel, double max_turn_accel, double dt) {
  const auto approach = [dt](double from, double to, double accel) { return from + std::clamp(to - from, -accel * dt, accel * dt); };
  return {approach(current.v, target.v, max_accel), approach(current.omega, target.omega, max_turn_accel)};
}

std::vector<Candidate> sampleCandidates(const CandidateConfig& c, Velocity current, std::optional<double> top_speed) {
  std::vector<Candidate> out;
  std::vector<double> speeds;
  if (top_speed) speeds.push_back(std::max(*top_speed, c.slow_speed));
  for (int k = 0; k < std::max(1, c.speed_levels); ++k) {
    const double v = c.speed_levels > 1 ? c.speed - (c.speed - c.slow_speed) * k / (c.speed_levels - 1) : c.speed;
    if (!top_speed || v < speeds.front() - 1e-9) speeds.push_back(v);
  }
  for (double v : speeds) {
    for (int i = 0; i < c.turn_samples; ++i) {
      const double omega = c.turn_samples > 1 ? -c.max_turn_rate + 2.0 * c.max_turn_rate * i / (c.turn_samples - 1) : 0.0;
      if (c.min_turn_radius_m > 0.0 && std::abs(omega) > 1e-9 && v / std::abs(omega) < c.min_turn_radius_m) continue;
      Candidate cand;
      cand.v = v;
      cand.omega = omega;
      cand.step_s = c.step_s;
      cand.command = accelerationLimited(current, {v, omega}, c.max_accel, c.max_turn_accel, c.control_period_s);
      double x = 0.0, y = 0.0, th = 0.0;
      Velocity at = current;
      // At least horizon_s; slow candidates sweep on until they cover min_lookahead_m (or have turned by
      // 90 degrees), so that the robot stops at the same distance from an obstacle at any speed and keeps
      // room to go round it.
      double swept = 0.0;
      for (double t = c.step_s; t <= c.horizon_s + 1e-9 || (swept < c.min_lookahead_m && std::abs(th) < M_PI / 2 && t < 60.0);
           t += c.step_s) {
        const Velocity next = accelerationLimited(at, {v, omega}, c.max_accel, c.max_turn_accel, c.step_s);
        const double mv = 0.5 * (at.v + next.v), mw = 0.5 * (at.omega + next.omega);
        x += mv * c.step_s * std::cos(th + 0.5 * mw * c.step_s);
        y += mv * c.step_s * std::sin(th + 0.5 * mw * c.step_s);
        th += mw * c.step_s;
        at = next;
        swept += std::abs(mv) * c.step_s;
        cand.points.push_back({x, y});
      }
      cand.end_direction_deg = std::atan2(y, x) * 180.0 / M_PI;
      out.push_back(std::move(cand));
    }
  }
  return out;
}

double candidateScore(double goal_direction_deg, double end_direction_deg) {
  const double theta_a = std::abs(goal_direction_deg - end_direction_deg);
  return 1.0 - std::sqrt(std::sqrt(0.005 * theta_a));
}

double candidateClearance(const Candidate& candidate, const ObstacleGrid& grid) {
  double nearest = std::numeric_limits<double>::infinity();  // the swept points only: a path away from a near wall gains
  for (const auto& p : candidate.points) nearest = std::min(nearest, grid.distanceAt(p[0], p[1]));
  return nearest - grid.robot_radius_m;
}

CandidateChoice chooseCandidate(const std::vector<Candidate>& candidates, const ObstacleGrid& grid, double goal_direction_deg,
                                double speed, double max_deviation_deg, const std::function<bool(const Candidate&)>& allowed,
                                ClearanceTerm clearance) {
  CandidateChoice choice;
  choice.total = static_cast<int>(candidates.size());
  // Best free candidate per speed set.
  std::vector<double> speeds;
  for (const Candidate& c : candidates) {
    if (std::find(speeds.begin(), speeds.end(), c.v) == speeds.end()) speeds.push_back(c.v);
  }
  std::sort(speeds.begin(), speeds.end(), std::greater<>());
  std::vector<std::optional<std::pair<double, const Candidate*>>> best(speeds.size());
  // Inside the margin already (obstacle_grid.hpp): a path of the slowest set that never gets closer
  // counts as free.
  const bool inside_margin = grid.blocked(0.0, 0.0);
  const double here_m = grid.pointDistance(0.0, 0.0);
  for (const Candidate& c : candidates) {
    bool free = true;
    const bool may_escape = inside_margin && !speeds.empty() && c.v <= speeds.back() + 1e-9;
    for (std::size_t k = 0; k < c.points.size() && free; ++k) {
      const auto& p = c.points[k];
      free = !(grid.blocked(p[0], p[1]) && !(may_escape && grid.escapes(p[0], p[1], here_m))) &&
             !grid.predicted.conflicts(p[0], p[1], static_cast<double>(k + 1) * c.step_s);
    }
    if (!free) continue;
    ++choice.free;
    if (std::abs(goal_direction_deg - c.end_direction_deg) > max_deviation_deg) continue;
    if (allowed && !allowed(c)) continue;
    ++choice.usable;
    const auto level = static_cast<std::size_t>(std::find(speeds.begin(), speeds.end(), c.v) - speeds.begin());
    double s = candidateScore(goal_direction_deg, c.end_direction_deg);
    if (clearance.weight > 0.0 && clearance.ref_m > 0.0) {
      s -= clearance.weight * std::max(0.0, 1.0 - candidateClearance(c, grid) / clearance.ref_m);
    }
    if (!best[level] || s > best[level]->first) best[level] = std::pair{s, &c};
  }
  // The fastest set not faster than `speed`, then slower ones; never a set faster than `speed` (a speed
  // cap below every set means no candidate).
  std::size_t start = 0;
  while (start < speeds.size() && speeds[start] > speed + 1e-9) ++start;
  for (std::size_t level = start; level < speeds.size(); ++level) {
    if (best[level]) {
      choice.best = *best[level]->second;
      choice.score = best[level]->first;
      break;
    }
  }
  return choice;
}

}  // namespace ffi::repeat
