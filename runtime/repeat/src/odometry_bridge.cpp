#include "ffi/repeat/odometry_bridge.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "ffi/messages/angles.hpp"
#include "ffi/repeat/odometry_travel.hpp"

namespace ffi::repeat {

TaughtPose taughtPoseAt(const KeyframeSource& route, double position) {
  const double last = static_cast<double>(route.size() - 1);
  const double p = std::clamp(position, 0.0, last);
  const auto i = static_cast<std::size_t>(std::floor(p));
  const TaughtPose a = route.taughtPose(i);
  if (i + 1 >= route.size()) return a;
  const TaughtPose b = route.taughtPose(i + 1);
  if (b.segment_id != a.segment_id) return a;
  const double f = p - static_cast<double>(i);
  TaughtPose out = a;
  out.x = a.x + f * (b.x - a.x);
  out.y = a.y + f * (b.y - a.y);
  out.theta = msg::wrapAngle(a.theta + f * msg::wrapAngle(b.theta - a.theta));
  return out;
}

void OdometryBridge::anchor(const KeyframeSource& route, double position, const msg::Pose2D& odometry) {
  if (route.size() == 0) return;
  const double p = std::clamp(position, 0.0, static_cast<double>(route.size() - 1));
  Anchor a;
  a.keyframe = static_cast<std::size_t>(std::floor(p));
  a.fraction = p - static_cast<double>(a.keyframe);
  // Past the last keyframe of a segment, nearer the next segment's first (a match's cell reaches half an
  // edge back across a junction): anchored there, in the segment the robot is in, not at the old
  // segment's end, where the bridge would end at once.
  if (a.fraction >= 0.5 && a.keyframe + 1 < route.size() &&
      route.taughtPose(a.keyframe + 1).segment_id != route.taughtPose(a.keyframe).segment_id) {
    ++a.keyframe;
    a.fraction = 0.0;
  }
  a.taught = taughtPoseAt(route, static_cast<double>(a.keyframe) + a.fraction);
  a.odometry = odometry;
  anchor_ = a;
  last_odometry_ = odometry;
  travelled_m_ = 0.0;
  last_along_m_ = 0.0;
}

std::optional<BridgeGuidance> OdometryBridge::guide(const KeyframeSource& route, const std::optional<msg::Pose2D>& odometry) {
  if (!config_.enabled || !anchor_ || !odometry) return std::nullopt;
  if (last_odometry_) travelled_m_ += std::hypot(odometry->x - last_odometry_->x, odometry->y - last_odometry_->y);
  last_odometry_ = *odometry;
  if (travelled_m_ > config_.max_distance_m) return std::nullopt;

  // E = A (+) (P_a^-1 (+) P_now).
  const Anchor& an = *anchor_;
  const BodyMotion d = bodyMotion(an.odometry.x, an.odometry.y, an.odometry.theta, odometry->x, odometry->y, odometry->theta);
  const double ca = std::cos(an.taught.theta), sa = std::sin(an.taught.theta);
  const double ex = an.taught.x + ca * d.forward_m - sa * d.left_m;
  const double ey = an.taught.y + sa * d.forward_m + ca * d.left_m;
  const double etheta = an.taught.theta + d.turn_rad;

  // The taught polyline from the anchor point to the segment's last keyframe, with along-route distances.
  struct Vertex {
    double x, y, along, position;
  };
  std::vector<Vertex> path{{an.taught.x, an.taught.y, 0.0, static_cast<double>(an.keyframe) + an.fraction}};
  std::size_t last_in_segment = an.keyframe;
  const double reach = travelled_m_ + config_.lookahead_m + 1.0;  // never project onto a later pass of the same place
  for (std::size_t i = an.keyframe + 1; i < route.size(); ++i) {
    const TaughtPose k = route.taughtPose(i);
    if (k.segment_id != an.taught.segment_id) break;
    const Vertex& prev = path.back();
    path.push_back({k.x, k.y, prev.along + std::hypot(k.x - prev.x, k.y - prev.y), static_cast<double>(i)});
    last_in_segment = i;
  }
  const bool route_ends_here = last_in_segment + 1 >= route.size();

  // Project E on the polyline.
  double along = 0.0, position = path.front().position, best = std::numeric_limits<double>::infinity();
  const double behind = last_along_m_ - 1.0;
  for (std::size_t k = 0; k + 1 < path.size() && path[k].along <= reach; ++k) {
    if (path[k + 1].along < behind) continue;
    const double sx = path[k + 1].x - path[k].x, sy = path[k + 1].y - path[k].y, len2 = sx * sx + sy * sy;
    const double t = len2 > 0.0 ? std::clamp(((ex - path[k].x) * sx + (ey - path[k].y) * sy) / len2, 0.0, 1.0) : 0.0;
    const double px = path[k].x + t * sx, py = path[k].y + t * sy;
    const double dist = std::hypot(ex - px, ey - py);
    if (dist < best) {
      best = dist;
      along = path[k].along + t * (path[k + 1].along - path[k].along);
      position = path[k].position + t * (path[k + 1].position - path[k].position);
    }
  }
  if (path.size() == 1) position = path.front().position;
  last_along_m_ = along;
  BridgeGuidance g;
  g.travelled_m = travelled_m_;
  g.along_m = along;
  g.anchor_keyframe = an.keyframe;
  g.position = position;
  const double end_along = path.back().along;
  g.to_end_m = std::max(0.0, end_along - along);
  if (end_along - along <= config_.end_tolerance_m) {
    if (!route_ends_here) return std::nullopt;  // a junction: the next segment's odometry frame is another
    g.at_end = true;
  }

  // The pure-pursuit target lookahead_m further along (the polyline's end at most).
  const double target_along = std::min(along + config_.lookahead_m, end_along);
  double tx = path.back().x, ty = path.back().y;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    if (path[k + 1].along >= target_along) {
      const double span = path[k + 1].along - path[k].along;
      const double t = span > 0.0 ? (target_along - path[k].along) / span : 1.0;
      tx = path[k].x + t * (path[k + 1].x - path[k].x);
      ty = path[k].y + t * (path[k + 1].y - path[k].y);
      break;
    }
  }
  const double dx = tx - ex, dy = ty - ey, ce = std::cos(etheta), se = std::sin(etheta);
  const double lx = ce * dx + se * dy, ly = -se * dx + ce * dy;
  g.goal_deg = std::hypot(lx, ly) > 1e-9 ? std::atan2(ly, lx) * 180.0 / M_PI : 0.0;
  return g;
}

}  // namespace ffi::repeat
