#pragma once
// 2D geometry for ray casting: segments, circles, rays. Pure functions.

#include <array>
#include <cmath>
#include <optional>
#include <utility>

#include "ffi/sim/world.hpp"

namespace ffi::sim {

inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }

// Proper or touching intersection of segments ab and cd.
bool segmentsIntersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

// Distance from p to segment ab.
double distanceToSegment(Vec2 p, Vec2 a, Vec2 b);

// Least distance between segments ab and cd (0 when they intersect).
double distanceBetweenSegments(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

// The four edges of a box, counter-clockwise.
std::array<std::pair<Vec2, Vec2>, 4> boxEdges(const BoxSpec& box);
std::array<std::pair<Vec2, Vec2>, 4> boxEdges(Vec2 centre, Vec2 size, double yaw);

struct RayHit {
  double t = 0.0;  // distance along the (unit) ray
  double s = 0.0;  // position along the surface (m): along the segment, or around the circle
};

// Ray origin o, unit direction d, against segment ab.
std::optional<RayHit> raySegment(Vec2 o, Vec2 d, Vec2 a, Vec2 b);
// Ray against a circle (the entry point only; rays starting inside see nothing).
std::optional<RayHit> rayCircle(Vec2 o, Vec2 d, Vec2 centre, double radius);

}  // namespace ffi::sim
