#include "ffi/sim/scene.hpp"

#include <algorithm>

namespace ffi::sim {

Scene::Scene(const World& world, const TextureBank& textures) {
  for (const WallSpec& w : world.walls) static_.push_back({false, w.from, w.to, 0.0, w.height, textures.index(w.texture)});
  for (const BoxSpec& b : world.boxes) {
    for (const auto& [p, q] : boxEdges(b)) static_.push_back({false, p, q, 0.0, b.height, textures.index(b.texture)});
  }
  for (const PillarSpec& p : world.pillars) {
    static_.push_back({true, p.centre, {}, p.radius, p.height, textures.index(p.texture)});
  }
  all_ = static_;
}

void Scene::setAgents(const std::vector<AgentState>& agents) {
  all_ = static_;
  for (const AgentState& a : agents) {
    if (a.box) {
      for (const auto& [p, q] : boxEdges(a.position, {2 * a.radius, 2 * a.radius}, a.yaw)) {
        all_.push_back({false, p, q, 0.0, a.height, a.texture});
      }
    } else {
      all_.push_back({true, a.position, {}, a.radius, a.height, a.texture});
    }
  }
}

void Scene::castAll(Vec2 origin, Vec2 direction, std::vector<SurfaceHit>& hits, double min_height) const {
  hits.clear();
  for (const Surface& s : all_) {
    if (s.height <= min_height) continue;
    const auto hit = s.circle ? rayCircle(origin, direction, s.a, s.radius) : raySegment(origin, direction, s.a, s.b);
    if (hit) hits.push_back({hit->t, hit->s, &s});
  }
  std::sort(hits.begin(), hits.end(), [](const SurfaceHit& x, const SurfaceHit& y) { return x.t < y.t; });
}

bool Scene::insideSolid(Vec2 p, double min_height) const {
  for (const Surface& s : all_) {
    if (s.circle && s.height > min_height && norm(p - s.a) < s.radius) return true;
  }
  return false;
}

std::optional<SurfaceHit> Scene::castNearest(Vec2 origin, Vec2 direction, double min_height) const {
  std::optional<SurfaceHit> best;
  for (const Surface& s : all_) {
    if (s.height <= min_height) continue;
    const auto hit = s.circle ? rayCircle(origin, direction, s.a, s.radius) : raySegment(origin, direction, s.a, s.b);
    if (hit && (!best || hit->t < best->t)) best = SurfaceHit{hit->t, hit->s, &s};
  }
  return best;
}

}  // namespace ffi::sim
