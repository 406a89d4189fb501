#include "ffi/repeat/stuck_recovery.hpp"

#include <cmath>
#include <limits>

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
  const auto endBackOff = [&](bool cautious) {
    plan.ended = true;
    if (in.odometry) plan.backed_off_m = travelled(*backoff_from_, *in.odometry);
    backoff_from_.reset();
    if (cautious && config_.cautious_m > 0.0 && in.odometry) cautious_from_ = in.odometry;
    restart();
  };
  if (!config_.enabled || !in.odometry || in.suspended) {
    if (backoff_from_) endBackOff(false);
    restart();
    return plan;
  }
  const msg::Pose2D& here = *in.odometry;
  if (series_from_ && travelled(*series_from_, here) >= config_.backoff_series_m) {
    series_from_.reset();  // got on: a new series may begin
    series_backoffs_ = 0;
  }
  if (backoff_from_) {
    const double time_limit_s = 2.0 * config_.backoff_m / config_.backoff_speed + 1.0;
    if (travelled(*backoff_from_, here) < config_.backoff_m && in.way_back_free && in.t_s - backoff_t_ <= time_limit_s) {
      plan.backing_off = true;
      return plan;
    }
    endBackOff(true);
    return plan;
  }
  // The clock runs only while every condition holds; progress restarts it.
  if (!anchor_ || in.moving_candidate || !in.cornered || travelled(*anchor_, here) >= config_.progress_m ||
      turnedDeg(*anchor_, here) >= config_.progress_turn_deg) {
    restart();
    return plan;
  }
  const double stuck_s = in.t_s - anchor_t_;
  if (stuck_s >= config_.stuck_after_s && in.way_back_free && series_backoffs_ < config_.max_backoffs) {
    backoff_from_ = here;
    backoff_t_ = in.t_s;
    if (!series_from_) series_from_ = here;
    ++series_backoffs_;
    plan.backing_off = plan.started = true;
    plan.stuck_s = stuck_s;
  }
  return plan;
}

bool scanSeesBehind(const msg::LaserScan& scan, double width_deg, double self_radius_m) {
  if (scan.ranges.empty() || !(scan.angle_increment > 0.0) || !std::isfinite(scan.angle_min)) return false;
  const double first = scan.angle_min;
  const double last = scan.angle_min + scan.angle_increment * static_cast<double>(scan.ranges.size() - 1);
  const double tolerance = scan.angle_increment;  // a direction between two beams is seen
  const double half = 0.5 * width_deg / kDeg;
  for (double a = M_PI - half; a <= M_PI + half + 1e-9; a += 1.0 / kDeg) {
    bool covered = false;
    for (int wrap = -2; wrap <= 2 && !covered; ++wrap) {
      const double d = a + 2.0 * M_PI * wrap;
      covered = d >= first - tolerance && d <= last + tolerance;
    }
    if (!covered) return false;
  }
  // The beams in the sector: valid ones only (REP-117), and not stopped by the robot's own body.
  int in_sector = 0, valid = 0;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double a = scan.angle_min + scan.angle_increment * static_cast<double>(i);
    const double from_behind = std::abs(std::remainder(a - M_PI, 2.0 * M_PI));
    if (from_behind > half) continue;
    ++in_sector;
    const float r = scan.ranges[i];
    const bool no_return = r == std::numeric_limits<float>::infinity() || (std::isfinite(r) && r > scan.range_max);
    const bool hit = std::isfinite(r) && r >= scan.range_min && r <= scan.range_max && r > self_radius_m;
    if (no_return || hit) ++valid;
  }
  return in_sector > 0 && valid >= 0.9 * in_sector;
}

std::optional<Candidate> backOffCandidate(const ObstacleGrid& grid, const msg::LaserScan& scan, const RecoveryConfig& config,
                                          const CandidateConfig& candidates, Velocity current) {
  if (!scanSeesBehind(scan, config.rear_fov_deg, grid.robot_radius_m)) return std::nullopt;
  // Inside the margin (even touching: backing away is how a robot gets clear) each point of the path must
  // be further from everything than the one before it, or outside the margin.
  double previous_m = grid.distanceAt(0.0, 0.0);
  constexpr double kStep = 0.05;
  const double beyond_m = 0.1 + config.backoff_speed * config.backoff_speed / (2.0 * candidates.max_accel);  // and its braking
  Candidate k;
  for (double d = kStep; d <= config.backoff_m + beyond_m + 1e-9; d += kStep) {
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
