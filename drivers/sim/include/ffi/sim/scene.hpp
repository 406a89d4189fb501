#pragma once
// The world's vertical surfaces, ready for ray casting by the camera and the LiDAR: walls, box sides,
// pillars, and the agents where they are now.

#include <vector>

#include "ffi/sim/geometry.hpp"
#include "ffi/sim/texture_bank.hpp"

namespace ffi::sim {

struct Surface {
  bool circle = false;
  Vec2 a, b;            // segment ends, or (centre, unused) for a circle
  double radius = 0.0;  // circles
  double height = 0.0;
  int texture = 0;
};

struct AgentState {
  Vec2 position;
  double yaw = 0.0;
  bool box = false;
  double radius = 0.25;
  double height = 1.7;
  int texture = 0;
};

struct SurfaceHit {
  double t = 0.0;  // along the ray (m)
  double s = 0.0;  // along the surface (m)
  const Surface* surface = nullptr;
};

class Scene {
 public:
  Scene(const World& world, const TextureBank& textures);

  // Static surfaces plus the agents given.
  void setAgents(const std::vector<AgentState>& agents);
  const std::vector<Surface>& surfaces() const { return all_; }

  // Every surface the ray hits, nearest first, that is taller than `min_height`.
  void castAll(Vec2 origin, Vec2 direction, std::vector<SurfaceHit>& hits, double min_height = 0.0) const;
  // The nearest hit taller than `min_height`.
  std::optional<SurfaceHit> castNearest(Vec2 origin, Vec2 direction, double min_height) const;
  // Whether `p` lies inside a solid circle (a pillar, a person) taller than `min_height`: a ray from
  // there hits nothing (rays leave a circle without a surface facing them), so a sensor there must be
  // treated as covered, not as seeing open space. Walls and boxes are segments: a ray from inside a
  // box still meets its inner face.
  bool insideSolid(Vec2 p, double min_height) const;

 private:
  std::vector<Surface> static_, all_;
};

}  // namespace ffi::sim
