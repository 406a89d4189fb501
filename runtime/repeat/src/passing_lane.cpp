#include "ffi/repeat/passing_lane.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ffi/repeat/odometry_bridge.hpp"

namespace ffi::repeat {
namespace {

constexpr double kMinVertexSpacingM = 1e-3;  // closer vertices (a turn on the spot) add nothing
constexpr double kProjectionWindowM = 1.0;   // a pass under way projects the robot within this of its last place

// The odometry-frame point (x, y) in the robot frame at odometry pose `robot`.
std::array<double, 2> inRobotFrame(const msg::Pose2D& robot, double x, double y) {
  const double c = std::cos(robot.theta), s = std::sin(robot.theta), dx = x - robot.x, dy = y - robot.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

}  // namespace

TaughtPath taughtPathInOdometry(const KeyframeSource& route, double position, double heading_error_rad, const msg::Pose2D& odometry,
                                double length_m) {
  TaughtPath path;
  if (route.size() == 0 || !std::isfinite(position) || !std::isfinite(heading_error_rad)) return path;
  const TaughtPose a = taughtPoseAt(route, position);
  // Taught frame -> robot frame (the robot at a, heading a.theta - heading_error) -> odometry frame.
  const double robot_in_taught = a.theta - heading_error_rad;
  const double rotation = odometry.theta - robot_in_taught;
  const double c = std::cos(rotation), s = std::sin(rotation);
  auto toOdometry = [&](double x, double y) {
    const double dx = x - a.x, dy = y - a.y;
    return PathVertex{odometry.x + c * dx - s * dy, odometry.y + s * dx + c * dy, 0.0};
  };
  path.push_back(toOdometry(a.x, a.y));
  const auto first = static_cast<std::size_t>(std::floor(std::clamp(position, 0.0, static_cast<double>(route.size() - 1)))) + 1;
  for (std::size_t i = first; i < route.size() && path.back().along_m < length_m; ++i) {
    const TaughtPose k = route.taughtPose(i);
    if (k.segment_id != a.segment_id) break;
    PathVertex v = toOdometry(k.x, k.y);
    const double step = std::hypot(v.x - path.back().x, v.y - path.back().y);
    if (step < kMinVertexSpacingM) continue;
    v.along_m = path.back().along_m + step;
    path.push_back(v);
  }
  return path;
}

PathPlace placeOnPath(const TaughtPath& path, const msg::Pose2D& pose, double from_m, double to_m) {
  PathPlace place;
  if (path.empty()) return place;
  if (path.size() == 1) {
    place.lateral_m = std::hypot(pose.x - path[0].x, pose.y - path[0].y);
    return place;
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const PathVertex& p = path[k];
    const PathVertex& q = path[k + 1];
    if (q.along_m < from_m || p.along_m > to_m) continue;  // outside the window
    const double sx = q.x - p.x, sy = q.y - p.y, len = std::hypot(sx, sy);
    const double t = std::clamp(((pose.x - p.x) * sx + (pose.y - p.y) * sy) / (len * len), 0.0, 1.0);
    const double px = p.x + t * sx, py = p.y + t * sy, d = std::hypot(pose.x - px, pose.y - py);
    if (d < best) {
      best = d;
      place.along_m = p.along_m + t * len;
      place.lateral_m = (sx * (pose.y - p.y) - sy * (pose.x - p.x)) / len;
    }
  }
  return place;
}

PathPlace placeOnPath(const TaughtPath& path, const msg::Pose2D& pose) {
  return placeOnPath(path, pose, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
}

std::array<double, 2> pathPoint(const TaughtPath& path, double along_m, double offset_m) {
  if (path.empty()) return {0.0, 0.0};
  if (path.size() == 1) return {path[0].x, path[0].y};
  const double s = std::max(along_m, 0.0);  // beyond the end: on along the last edge's direction
  std::size_t k = 0;
  while (k + 2 < path.size() && path[k + 1].along_m < s) ++k;
  const PathVertex& p = path[k];
  const PathVertex& q = path[k + 1];
  const double len = q.along_m - p.along_m, t = (s - p.along_m) / len;
  const double ux = (q.x - p.x) / len, uy = (q.y - p.y) / len;  // along; the left normal is (-uy, ux)
  return {p.x + t * (q.x - p.x) - offset_m * uy, p.y + t * (q.y - p.y) + offset_m * ux};
}

std::optional<double> laneBlockedAt(const ObstacleGrid& grid, const TaughtPath& path, const msg::Pose2D& robot, double from_m, double to_m,
                                    double offset_m, double step_m) {
  if (path.size() < 2 || !(step_m > 0.0)) return std::nullopt;
  const int n = static_cast<int>(std::ceil(std::max(0.0, to_m - from_m) / step_m));
  for (int i = 0; i <= n; ++i) {
    const double s = std::min(from_m + i * step_m, to_m);
    const auto p = pathPoint(path, s, offset_m);
    const auto r = inRobotFrame(robot, p[0], p[1]);
    if (grid.blocked(r[0], r[1])) return s;
  }
  return std::nullopt;
}

namespace {

// The last along-path distance in [from_m, to_m] where the lane at offset 0 meets an inflated cell.
std::optional<double> pathBlockedLastAt(const ObstacleGrid& grid, const TaughtPath& path, const msg::Pose2D& robot, double from_m, double to_m) {
  std::optional<double> last;
  for (double s = from_m; s <= to_m + 1e-9; s += grid.cell_m) {
    const auto p = pathPoint(path, s, 0.0);
    const auto r = inRobotFrame(robot, p[0], p[1]);
    if (grid.blocked(r[0], r[1])) last = s;
  }
  return last;
}

}  // namespace

std::optional<double> nearestFreeLane(const ObstacleGrid& grid, const TaughtPath& path, const msg::Pose2D& robot, double from_m, double to_m,
                                      const PassingConfig& config, int side) {
  const int steps = static_cast<int>(std::floor(config.max_offset_m / config.offset_step_m + 1e-9));
  for (int k = 0; k <= steps; ++k) {
    for (const int sign : {1, -1}) {
      if ((k == 0 && sign < 0) || (side != 0 && sign != side && k != 0)) continue;
      const double offset = sign * k * config.offset_step_m;
      if (!laneBlockedAt(grid, path, robot, from_m, to_m, offset, grid.cell_m)) return offset;
    }
  }
  return std::nullopt;
}

std::optional<double> passingLane(const ObstacleGrid& grid, const TaughtPath& path, const msg::Pose2D& robot, double from_m, double to_m,
                                  const PassingConfig& config, int side) {
  const auto nearest = nearestFreeLane(grid, path, robot, from_m, to_m, config, side);
  if (!nearest || *nearest == 0.0) return nearest;
  const double sign = *nearest > 0.0 ? 1.0 : -1.0, o1 = std::abs(*nearest);
  double o2 = o1;
  for (double o = o1 + config.offset_step_m; o <= config.max_offset_m + 1e-9 && o <= o1 + 2.0 * config.clearance_m + 1e-9; o += config.offset_step_m) {
    if (laneBlockedAt(grid, path, robot, from_m, to_m, sign * o, grid.cell_m)) break;
    o2 = o;
  }
  return sign * std::min(o1 + config.clearance_m, 0.5 * (o1 + o2));
}

PassingPlan PassingPlanner::update(const PassingInputs& in, const ObstacleGrid& grid) {
  PassingPlan plan;
  if (!config_.enabled) return plan;
  if (path_ && (in.suspend || !in.odometry)) {
    path_.reset();
    no_lane_since_.reset();
    plan.ended = true;
    return plan;
  }
  if (!path_) {
    if (in.odometry && restart_from_ && std::hypot(in.odometry->x - restart_from_->x, in.odometry->y - restart_from_->y) >= config_.lookahead_m) {
      restart_from_.reset();
    }
    if (restart_from_ || !in.may_start || !in.fresh_path || !in.odometry || in.fresh_path->size() < 2) {
      blocked_since_.reset();
      return plan;
    }
    const TaughtPath& fresh = *in.fresh_path;
    const PathPlace here = placeOnPath(fresh, *in.odometry);
    const double to = std::min(here.along_m + config_.lookahead_m, fresh.back().along_m);
    const auto blocked = laneBlockedAt(grid, fresh, *in.odometry, here.along_m, to, 0.0, grid.cell_m);
    if (!blocked) {
      blocked_since_.reset();
      return plan;
    }
    plan.blocked_ahead_m = *blocked - here.along_m;
    const auto lane = passingLane(grid, fresh, *in.odometry, here.along_m, to, config_, 0);
    if (!lane || *lane == 0.0) {  // no way past within max_offset_m: the candidates wait as before
      blocked_since_.reset();
      return plan;
    }
    if (!blocked_since_) blocked_since_ = in.t_s;
    if (in.t_s - *blocked_since_ < config_.confirm_s) return plan;  // not yet: someone may be walking in
    blocked_since_.reset();
    no_lane_since_.reset();
    path_ = fresh;
    start_along_m_ = here.along_m;
    last_along_m_ = here.along_m;
    last_pose_ = *in.odometry;
    blocked_until_m_ = pathBlockedLastAt(grid, fresh, *in.odometry, here.along_m, to).value_or(*blocked);
    lane_m_ = *lane;
    side_ = *lane > 0.0 ? 1 : -1;
    plan.started = true;
  }
  const TaughtPath& path = *path_;
  const msg::Pose2D& robot = *in.odometry;
  // Near where it was last cycle (a route that comes back past itself is not projected onto its other leg).
  // (ahead, as far as the odometry moved since: the loop may have skipped cycles).
  const double moved = last_pose_ ? std::hypot(robot.x - last_pose_->x, robot.y - last_pose_->y) : 0.0;
  const PathPlace here = placeOnPath(path, robot, last_along_m_ - kProjectionWindowM, last_along_m_ + kProjectionWindowM + moved);
  last_along_m_ = here.along_m;
  last_pose_ = robot;
  plan.lateral_m = here.lateral_m;
  const double end = path.back().along_m;
  const double to = std::min(here.along_m + config_.lookahead_m, end);
  if (const auto blocked = laneBlockedAt(grid, path, robot, here.along_m, to, 0.0, grid.cell_m)) {
    plan.blocked_ahead_m = *blocked - here.along_m;
    blocked_until_m_ = std::max(blocked_until_m_, pathBlockedLastAt(grid, path, robot, *blocked, to).value_or(*blocked));
    if (const auto lane = passingLane(grid, path, robot, here.along_m, to, config_, side_); lane && *lane != 0.0) {
      lane_m_ = *lane;
      no_lane_since_.reset();
    } else if (!no_lane_since_) {
      no_lane_since_ = in.t_s;
    }
  } else if (here.along_m > blocked_until_m_) {
    lane_m_ = 0.0;  // past the last place the path was seen blocked, and free ahead: back onto the taught path
  }
  const bool back = lane_m_ == 0.0 && std::abs(here.lateral_m) <= config_.done_lateral_m;
  const bool too_far = here.along_m - start_along_m_ > config_.max_distance_m || here.along_m >= end;
  const bool shut = no_lane_since_ && in.t_s - *no_lane_since_ >= config_.give_up_s;
  if (back || too_far || shut) {
    no_lane_since_.reset();
    path_.reset();
    if (too_far) restart_from_ = robot;  // the images steer for lookahead_m before another pass is laid from here
    plan.ended = true;
    plan.started = false;
    return plan;
  }
  // Pure pursuit of the lane, aim_m ahead (beyond the path's end, on along its last edge).
  const auto target = pathPoint(path, here.along_m + config_.aim_m, lane_m_);
  const auto t = inRobotFrame(robot, target[0], target[1]);
  plan.goal_deg = std::atan2(t[1], t[0]) * 180.0 / M_PI;
  plan.lane_m = lane_m_;
  plan.active = true;
  return plan;
}

}  // namespace ffi::repeat
