#include "ffi/sim/geometry.hpp"

#include <algorithm>

namespace ffi::sim {

namespace {
int orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double v = cross(b - a, c - a);
  return v > 1e-12 ? 1 : (v < -1e-12 ? -1 : 0);
}
bool onSegment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) - 1e-12 <= p.x && p.x <= std::max(a.x, b.x) + 1e-12 && std::min(a.y, b.y) - 1e-12 <= p.y &&
         p.y <= std::max(a.y, b.y) + 1e-12;
}
}  // namespace

bool segmentsIntersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && onSegment(a, b, c)) || (o2 == 0 && onSegment(a, b, d)) || (o3 == 0 && onSegment(c, d, a)) ||
         (o4 == 0 && onSegment(c, d, b));
}

double distanceToSegment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  const double u = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + u * ab));
}

double distanceBetweenSegments(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segmentsIntersect(a, b, c, d)) return 0.0;
  return std::min({distanceToSegment(a, c, d), distanceToSegment(b, c, d), distanceToSegment(c, a, b), distanceToSegment(d, a, b)});
}

std::array<std::pair<Vec2, Vec2>, 4> boxEdges(Vec2 centre, Vec2 size, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw), hx = size.x / 2, hy = size.y / 2;
  const auto corner = [&](double x, double y) { return Vec2{centre.x + c * x - s * y, centre.y + s * x + c * y}; };
  const Vec2 p0 = corner(-hx, -hy), p1 = corner(hx, -hy), p2 = corner(hx, hy), p3 = corner(-hx, hy);
  return {{{p0, p1}, {p1, p2}, {p2, p3}, {p3, p0}}};
}

std::array<std::pair<Vec2, Vec2>, 4> boxEdges(const BoxSpec& box) { return boxEdges(box.centre, box.size, box.yaw); }

std::optional<RayHit> raySegment(Vec2 o, Vec2 d, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double denom = cross(d, e);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const Vec2 ao = a - o;
  const double t = cross(ao, e) / denom;
  const double u = cross(ao, d) / denom;
  if (t <= 1e-9 || u < 0.0 || u > 1.0) return std::nullopt;
  return RayHit{t, u * norm(e)};
}

std::optional<RayHit> rayCircle(Vec2 o, Vec2 d, Vec2 centre, double radius) {
  const Vec2 oc = o - centre;
  const double b = dot(oc, d);
  const double c = dot(oc, oc) - radius * radius;
  if (c <= 0.0) return std::nullopt;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t <= 1e-9) return std::nullopt;
  const Vec2 p = o + t * d;
  const double angle = std::atan2(p.y - centre.y, p.x - centre.x);
  return RayHit{t, (angle + M_PI) * radius};
}

}  // namespace ffi::sim
