#include "ffi/repeat/stuck_recovery.hpp"

#include <cmath>

#include "ffi/repeat/odometry_travel.hpp"

namespace ffi::repeat {

namespace {

constexpr double kDeg = 180.0 / M_PI;

double travelled(const msg::Pose2D& a, const msg::Pose2D& b) { return std::hypot(b.x - a.x, b.y - a.y); }
double turnedDeg(const msg::Pose2D& a, const msg::Pose2D& b) {
  return std::abs(bodyMotion(a.x, a.y, a.theta, b.x, b.y, b.theta).turn_rad) * kDeg;
}

}  // namespace

void StuckRecovery::updateCaution(const std::optional<msg::Pose2D>& odometry) {
  if (cautious_from_ && odometry && travelled(*cautious_from_, *odometry) >= config_.cautious_m) cautious_from_.reset();
}

RecoveryPlan StuckRecovery::update(const RecoveryInputs& in) {
  RecoveryPlan plan;
  const auto restart = [&] {
    anchor_ = in.odometry;
    anchor_t_ = in.t_s;
  };
  if (!config_.enabled || !in.odometry || in.suspended) {
    if (backoff_from_) {
      plan.ended = true;
      if (in.odometry) plan.backed_off_m = travelled(*backoff_from_, *in.odometry);
      backoff_from_.reset();
    }
    restart();
    return plan;
  }
  const msg::Pose2D& here = *in.odometry;
  if (backoff_from_) {
    const double back_m = travelled(*backoff_from_, here);
    if (back_m < config_.backoff_m && in.way_back_free) {
      plan.backing_off = true;
      return plan;
    }
    plan.ended = true;
    plan.backed_off_m = back_m;
    backoff_from_.reset();
    if (config_.cautious_m > 0.0) cautious_from_ = here;
    restart();
    return plan;
  }
  if (!anchor_ || travelled(*anchor_, here) >= config_.progress_m || turnedDeg(*anchor_, here) >= config_.progress_turn_deg) {
    restart();
    return plan;
  }
  const double stuck_s = in.t_s - anchor_t_;
  if (stuck_s >= config_.stuck_after_s && !in.moving_candidate && in.cornered && in.way_back_free) {
    backoff_from_ = here;
    plan.backing_off = plan.started = true;
    plan.stuck_s = stuck_s;
  }
  return plan;
}

bool scanSeesBehind(const msg::LaserScan& scan, double width_deg) {
  if (scan.ranges.empty() || !(scan.angle_increment > 0.0) || !std::isfinite(scan.angle_min)) return false;
  const double first = scan.angle_min;
  const double last = scan.angle_min + scan.angle_increment * static_cast<double>(scan.ranges.size() - 1);
  const double tolerance = scan.angle_increment;  // a direction between two beams is seen
  const double half = 0.5 * width_deg / kDeg;
  for (double a = M_PI - half; a <= M_PI + half + 1e-9; a += 1.0 / kDeg) {
    bool seen = false;
    for (int wrap = -2; wrap <= 2 && !seen; ++wrap) {
      const double d = a + 2.0 * M_PI * wrap;
      seen = d >= first - tolerance && d <= last + tolerance;
    }
    if (!seen) return false;
  }
  return true;
}

std::optional<Candidate> backOffCandidate(const ObstacleGrid& grid, const msg::LaserScan& scan, const RecoveryConfig& config,
                                          const CandidateConfig& candidates, Velocity current) {
  if (!scanSeesBehind(scan, config.rear_fov_deg)) return std::nullopt;
  // Inside the margin (even touching: backing away is how a robot gets clear) each point of the path must
  // be further from everything than the one before it, or outside the margin.
  double previous_m = grid.distanceAt(0.0, 0.0);
  constexpr double kStep = 0.05, kBeyond = 0.1;
  Candidate k;
  for (double d = kStep; d <= config.backoff_m + kBeyond + 1e-9; d += kStep) {
    const double at_m = grid.distanceAt(-d, 0.0);
    if (grid.blocked(-d, 0.0) && !(at_m > previous_m)) return std::nullopt;
    previous_m = at_m;
    k.points.push_back({-d, 0.0});
  }
  k.v = -config.backoff_speed;
  k.omega = 0.0;
  k.command = accelerationLimited(current, {k.v, 0.0}, candidates.max_accel, candidates.max_turn_accel, candidates.control_period_s);
  k.end_direction_deg = 180.0;
  return k;
}

}  // namespace ffi::repeat
