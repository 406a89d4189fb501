#include "ffi/repeat/moving_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ffi::repeat {

namespace {

constexpr double kOdometryKeptS = 2.0;   // odometry history kept for placing scans
constexpr double kOdometryReachS = 0.25;  // a scan further than this from every odometry sample is not placed

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

std::vector<ScanObject> foregroundObjects(const msg::LaserScan& scan, const ScanMount& mount, double gap_m, double max_radius_m) {
  std::vector<ScanObject> out;
  const int n = static_cast<int>(scan.ranges.size());
  if (n < 3 || !(scan.angle_increment > 0.0)) return out;
  // Each beam: a hit (its range), no return within range, or nothing to say (NaN, below range_min, the
  // robot's own parts). Too close to measure (-inf, REP-117) is a hit at range_min: it hides what is behind.
  enum class Beam { Hit, NoReturn, Invalid };
  std::vector<Beam> kind(static_cast<std::size_t>(n));
  std::vector<double> range(static_cast<std::size_t>(n), 0.0);
  const auto angle = [&](int i) { return scan.angle_min + static_cast<double>(i) * scan.angle_increment; };
  for (int i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const float r = scan.ranges[u];
    if (std::isinf(r) && r < 0.f) {
      kind[u] = Beam::Hit;
      range[u] = scan.range_min;
    } else if (std::isnan(r) || r < scan.range_min) {
      kind[u] = Beam::Invalid;
    } else if (!std::isfinite(r) || r > scan.range_max) {
      kind[u] = Beam::NoReturn;
    } else {
      kind[u] = Beam::Hit;
      range[u] = r;
    }
    if (kind[u] == Beam::Hit) {
      const double x = mount.x_m + range[u] * std::cos(angle(i)), y = mount.y_m + range[u] * std::sin(angle(i));
      if (std::hypot(x, y) <= mount.self_filter_radius_m) kind[u] = Beam::Invalid;
    }
  }
  // A full turn is a ring: start where no segment continues across (a no-return, or a hit that the
  // beam before it, or the one before a missing beam, does not continue), so none is cut at the seam.
  const bool ring = std::abs(scan.angle_increment * n - 2.0 * M_PI) < 1.5 * scan.angle_increment;
  const auto at = [&](int k) { return static_cast<std::size_t>(ring ? ((k % n) + n) % n : k); };
  const auto continues = [&](int k, int back) { return kind[at(k - back)] == Beam::Hit && std::abs(range[at(k)] - range[at(k - back)]) <= gap_m; };
  const auto breaks = [&](int k) {
    if (kind[at(k)] == Beam::NoReturn) return true;
    return kind[at(k)] == Beam::Hit && !continues(k, 1) && !(kind[at(k - 1)] == Beam::Invalid && continues(k, 2));
  };
  int start = 0;
  if (ring) {
    while (start < n && !breaks(start)) ++start;
    if (start == n) start = 0;  // no break anywhere (one ring of hits): cut anywhere
  }
  const auto inside = [&](int k) { return ring || (k >= 0 && k < n); };
  // The first beam with something to say stepping away from k (at most 3 beams): its kind and range.
  const auto neighbour = [&](int k, int step) -> std::optional<std::pair<Beam, double>> {
    for (int j = 1; j <= 3 && inside(k + step * j); ++j) {
      const auto u = at(k + step * j);
      if (kind[u] != Beam::Invalid) return std::pair{kind[u], range[u]};
    }
    return std::nullopt;
  };
  const int end = ring ? start + n : n;
  for (int i = ring ? start : 0; i < end;) {
    if (kind[at(i)] != Beam::Hit) {
      ++i;
      continue;
    }
    // Grow the segment: the next hit within gap_m in range, over at most one missing beam.
    std::vector<int> members{i};
    int j = i + 1;
    while (j < end) {
      const auto last = at(members.back());
      if (kind[at(j)] == Beam::Hit && std::abs(range[at(j)] - range[last]) <= gap_m) {
        members.push_back(j++);
      } else if (kind[at(j)] == Beam::Invalid && j + 1 < end && kind[at(j + 1)] == Beam::Hit && std::abs(range[at(j + 1)] - range[last]) <= gap_m) {
        members.push_back(j + 1);
        j += 2;
      } else {
        break;
      }
    }
    i = j;
    // In front of both sides?
    const auto in_front = [&](int edge, int step) {
      const auto side = neighbour(edge, step);
      return side && (side->first == Beam::NoReturn || side->second > range[at(edge)] + gap_m);
    };
    if (!in_front(members.front(), -1) || !in_front(members.back(), +1)) continue;
    ScanObject o;
    double nearest = std::numeric_limits<double>::infinity();
    std::vector<std::array<double, 2>> pts;
    for (int k : members) {
      const auto u = at(k);
      nearest = std::min(nearest, range[u]);
      pts.push_back({mount.x_m + range[u] * std::cos(angle(static_cast<int>(u))), mount.y_m + range[u] * std::sin(angle(static_cast<int>(u)))});
      o.x += pts.back()[0];
      o.y += pts.back()[1];
    }
    if (nearest > mount.max_range_m) continue;
    o.beams = static_cast<int>(pts.size());
    o.x /= o.beams;
    o.y /= o.beams;
    for (const auto& p : pts) o.radius_m = std::max(o.radius_m, std::hypot(p[0] - o.x, p[1] - o.y));
    o.near_m = std::clamp(std::hypot(o.x - mount.x_m, o.y - mount.y_m) - nearest, 0.0, o.radius_m);
    if (o.radius_m <= max_radius_m) out.push_back(o);
  }
  return out;
}

MovingObstacleTracker::MovingObstacleTracker(MovingObstacleConfig config) : config_(config) {}

void MovingObstacleTracker::observeOdometry(double t_s, const msg::Pose2D& pose) {
  if (!std::isfinite(t_s) || !std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) return;  // not a pose
  if (!odometry_.empty() && t_s < odometry_.back().first) odometry_.clear();  // time went back: start again
  odometry_.emplace_back(t_s, pose);
  while (odometry_.size() > 2 && odometry_.front().first < t_s - kOdometryKeptS) odometry_.pop_front();
}

std::optional<msg::Pose2D> MovingObstacleTracker::poseAt(double t_s) const {
  if (odometry_.empty()) return std::nullopt;
  if (t_s <= odometry_.front().first) {
    return odometry_.front().first - t_s <= kOdometryReachS ? std::optional(odometry_.front().second) : std::nullopt;
  }
  if (t_s >= odometry_.back().first) {
    return t_s - odometry_.back().first <= kOdometryReachS ? std::optional(odometry_.back().second) : std::nullopt;
  }
  const auto after = std::find_if(odometry_.begin(), odometry_.end(), [t_s](const auto& o) { return o.first >= t_s; });
  const auto before = std::prev(after);
  const double span = after->first - before->first;
  const double f = span > 0.0 ? (t_s - before->first) / span : 0.0;
  const msg::Pose2D& a = before->second;
  const msg::Pose2D& b = after->second;
  return msg::Pose2D{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.theta + f * wrapAngle(b.theta - a.theta)};
}

void MovingObstacleTracker::fitVelocity(Track& track) {
  track.vx = track.vy = 0.0;
  const auto n = static_cast<double>(track.seen.size());
  if (track.seen.size() < 2) return;
  double mt = 0.0, mx = 0.0, my = 0.0;
  for (const auto& o : track.seen) {
    mt += o.t;
    mx += o.x;
    my += o.y;
  }
  mt /= n;
  mx /= n;
  my /= n;
  double stt = 0.0, stx = 0.0, sty = 0.0;
  for (const auto& o : track.seen) {
    stt += (o.t - mt) * (o.t - mt);
    stx += (o.t - mt) * (o.x - mx);
    sty += (o.t - mt) * (o.y - my);
  }
  if (stt <= 1e-12) return;
  track.vx = stx / stt;
  track.vy = sty / stt;
}

void MovingObstacleTracker::observeScan(double t_s, const std::vector<ScanObject>& seen) {
  if (!config_.enabled || !std::isfinite(t_s)) return;
  const auto pose = poseAt(t_s);
  // Tracks not seen for a while are forgotten, also when this scan cannot be placed.
  std::erase_if(tracks_, [&](const Track& k) { return t_s - k.seen.back().t > config_.forget_after_s || t_s < k.seen.back().t; });
  if (!pose) return;
  const double c = std::cos(pose->theta), s = std::sin(pose->theta);
  std::vector<ScanObject> objects;
  for (const ScanObject& k : seen) {
    if (!std::isfinite(k.x) || !std::isfinite(k.y) || !(k.radius_m <= config_.max_object_radius_m)) continue;  // background, or not an object
    objects.push_back({pose->x + c * k.x - s * k.y, pose->y + s * k.x + c * k.y, k.radius_m, k.near_m, k.beams});  // odometry frame
  }
  // Greedy association, nearest pairs first, within the gate around each track's prediction.
  struct Pair {
    double d;
    std::size_t track, object;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& k = tracks_[i];
    const double dt = t_s - k.seen.back().t;
    const double px = k.seen.back().x + k.vx * dt, py = k.seen.back().y + k.vy * dt;
    const double gate = config_.gate_m + config_.max_speed * dt;
    for (std::size_t j = 0; j < objects.size(); ++j) {
      const double d = std::hypot(objects[j].x - px, objects[j].y - py);
      if (d <= gate) pairs.push_back({d, i, j});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<bool> track_used(tracks_.size(), false), object_used(objects.size(), false);
  for (const Pair& p : pairs) {
    if (track_used[p.track] || object_used[p.object]) continue;
    track_used[p.track] = object_used[p.object] = true;
    Track& k = tracks_[p.track];
    k.seen.push_back({t_s, objects[p.object].x, objects[p.object].y});
    ++k.observations;
    k.radius_m = objects[p.object].radius_m;
    k.near_m = objects[p.object].near_m;
    while (k.seen.size() > 2 && k.seen.front().t < t_s - config_.velocity_window_s) k.seen.pop_front();
    fitVelocity(k);
    if (predicted(k)) {
      k.peak_speed = std::max(k.peak_speed, std::hypot(k.vx, k.vy));
      k.last_moving_t = t_s;
    }
    if (!k.moved && std::hypot(objects[p.object].x - k.first_x, objects[p.object].y - k.first_y) >= config_.dynamic_after_m) {
      k.moved = true;
      k.last_moving_t = std::max(k.last_moving_t, t_s);
    }
  }
  for (std::size_t j = 0; j < objects.size(); ++j) {
    if (object_used[j]) continue;
    Track k{next_id_++, {}, objects[j].radius_m, objects[j].near_m, objects[j].x, objects[j].y};
    k.seen.push_back({t_s, objects[j].x, objects[j].y});
    tracks_.push_back(std::move(k));
  }
}

bool MovingObstacleTracker::predicted(const Track& k) const {
  if (k.observations < config_.min_observations) return false;
  const double speed = std::hypot(k.vx, k.vy);
  return speed >= config_.min_speed && speed <= config_.max_speed;
}

MovingObstacle MovingObstacleTracker::inRobotFrame(const Track& k, double t_s, const msg::Pose2D& pose) const {
  const bool moving = predicted(k);
  const double vx = moving ? k.vx : 0.0, vy = moving ? k.vy : 0.0;
  const double dt = std::clamp(t_s - k.seen.back().t, 0.0, config_.forget_after_s);
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double dx = k.seen.back().x + vx * dt - pose.x, dy = k.seen.back().y + vy * dt - pose.y;
  MovingObstacle m;
  m.id = k.id;
  m.x = c * dx + s * dy;  // into the robot frame
  m.y = -s * dx + c * dy;
  m.vx = c * vx + s * vy;
  m.vy = -s * vx + c * vy;
  m.radius_m = k.radius_m;
  m.near_m = k.near_m;
  m.observations = k.observations;
  m.peak_speed = k.peak_speed;
  return m;
}

std::vector<MovingObstacle> MovingObstacleTracker::moving(double t_s, const msg::Pose2D& pose) const {
  std::vector<MovingObstacle> out;
  if (!config_.enabled) return out;
  for (const Track& k : tracks_) {
    if (predicted(k)) out.push_back(inRobotFrame(k, t_s, pose));
  }
  return out;
}

std::vector<MovingObstacle> MovingObstacleTracker::dynamic(double t_s, const msg::Pose2D& pose) const {
  std::vector<MovingObstacle> out;
  if (!config_.enabled) return out;
  for (const Track& k : tracks_) {
    if (k.moved && t_s - k.last_moving_t <= config_.dynamic_memory_s) out.push_back(inRobotFrame(k, t_s, pose));
  }
  return out;
}

bool PredictedObstacles::conflicts(double x, double y, double t_s) const {
  if (t_s > predict_s) return false;
  for (const MovingObstacle& m : moving) {
    const double reach = clearance_m + m.radius_m + prediction_margin_m;
    const double d = std::hypot(x - (m.x + m.vx * t_s), y - (m.y + m.vy * t_s));
    if (!std::isfinite(d)) return true;  // fail closed
    if (d < std::min(reach, std::hypot(m.x, m.y))) return true;  // inside already: only closer than now conflicts
  }
  return false;
}

std::optional<double> PredictedObstacles::firstConflict(const std::vector<std::array<double, 2>>& points, double step_s) const {
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double t = static_cast<double>(k + 1) * step_s;
    if (t > predict_s) break;
    if (conflicts(points[k][0], points[k][1], t)) return t;
  }
  return std::nullopt;
}

}  // namespace ffi::repeat
