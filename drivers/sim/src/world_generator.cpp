#include "ffi/sim/world_generator.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "ffi/config/field_table.hpp"
#include "ffi/sim/geometry.hpp"

namespace ffi::sim {

namespace {

constexpr double kPi = 3.141592653589793;
// Coordinates are written with two decimals, which moves a point by up to 0.0071 m and a distance by up
// to 0.0142 m: every distance promised is laid this much wider, so that the file keeps the promise.
constexpr double kWritten = 0.015;
constexpr double kPersonRadius = 0.3;
constexpr double kTeachSpeed = 0.5;  // m/s, the scripted operator's cruise speed (scripted_operator.hpp)

const std::map<std::string, GeneratedKind> kKinds{{"outdoor", GeneratedKind::outdoor}, {"indoor", GeneratedKind::indoor}};

using config::Field;
using config::FieldTable;
using C = WorldGeneratorConfig;

const FieldTable<C>& fields() {
  static const FieldTable<C> table{
      {"kind", config::enumMember(&C::kind, kKinds), "", 0, 0, "outdoor (facades, trees, open sky) or indoor (corridors under a ceiling); sets the other defaults"},
      {"seed", &C::seed, "", 0, 9999999, "random seed: the same seed and parameters give the same world file"},
      {"length_m", &C::length_m, "m", 10, 1000, "route length to reach (the last straight may overshoot)"},
      {"segment_min_m", &C::segment_min_m, "m", 2, 200, "shortest straight between two turns"},
      {"segment_max_m", &C::segment_max_m, "m", 2, 200, "longest straight between two turns"},
      {"turn_min_deg", &C::turn_min_deg, "deg", 0, 150, "smallest turn between two straights"},
      {"turn_max_deg", &C::turn_max_deg, "deg", 0, 150, "sharpest turn between two straights"},
      {"half_width_min_m", &C::half_width_min_m, "m", 0.6, 50, "nearest a wall stands to the path (drawn per side and straight)"},
      {"half_width_max_m", &C::half_width_max_m, "m", 0.6, 50, "farthest a wall stands to the path"},
      {"wall_height_min_m", &C::wall_height_min_m, "m", 0.5, 100, "lowest wall or facade"},
      {"wall_height_max_m", &C::wall_height_max_m, "m", 0.5, 100, "highest wall or facade"},
      {"opening_probability", &C::opening_probability, "", 0, 1, "chance that a facade or wall has an opening (a street, a door)"},
      {"trees_per_100m", &C::trees_per_100m, "1/100 m", 0, 100, "trees (outdoors) or pillars (indoors) beside the path"},
      {"boxes_per_100m", &C::boxes_per_100m, "1/100 m", 0, 100, "benches and hedges (outdoors) or desks (indoors) beside the path"},
      {"people", &C::people, "", 0, 20, "people who cross the path and stop in it (scenario dynamic)"},
      {"clearance_m", &C::clearance_m, "m", 0.4, 20, "least distance from the teach path to any wall, box or pillar"},
      {"path_separation_m", &C::path_separation_m, "m", 0, 100, "least distance between straights of the path that do not share a turn"},
      {"max_speed_mps", &C::max_speed_mps, "m/s", 0.1, 5, "the robot's top speed (limits the repeat; the scripted teach drives at 0.5 m/s)"},
  };
  return table;
}

// Uniform numbers from mt19937's specified output sequence: the same on every standard library.
class Random {
 public:
  explicit Random(int seed) : engine_(static_cast<std::uint32_t>(seed)) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(engine_()) / 4294967296.0); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  int below(int n) { return std::min(n - 1, static_cast<int>(uniform(0.0, n))); }
  double sign() { return chance(0.5) ? 1.0 : -1.0; }

 private:
  std::mt19937 engine_;
};

Vec2 direction(double heading) { return {std::cos(heading), std::sin(heading)}; }
Vec2 leftOf(Vec2 u) { return {-u.y, u.x}; }
double degrees(double rad) { return rad * 180.0 / kPi; }

struct Route {
  std::vector<Vec2> points;
  std::vector<double> turns_deg;  // signed, one per inner waypoint
  double length = 0.0;
};

// Straights of random length joined by random turns, each new straight kept path_separation_m from every
// earlier one it does not touch. Nothing when this draw boxes itself in.
std::optional<Route> layRoute(const C& c, Random& rng) {
  Route r;
  r.points.push_back({0.0, 0.0});
  double heading = rng.uniform(-kPi, kPi);
  const double separation = c.path_separation_m > 0.0 ? c.path_separation_m + kWritten : 0.0;
  while (r.length < c.length_m - 1e-9) {
    bool placed = false;
    for (int attempt = 0; attempt < 60 && !placed; ++attempt) {
      const double remaining = c.length_m - r.length;
      const bool last = remaining <= c.segment_max_m;
      const double length = last ? std::max(remaining, c.segment_min_m) : rng.uniform(c.segment_min_m, c.segment_max_m);
      double turn = 0.0;
      if (r.points.size() > 1) {
        const double sign = rng.sign();  // two statements: the order of two draws in one expression is unspecified
        turn = sign * rng.uniform(c.turn_min_deg, c.turn_max_deg);
      }
      const double h = heading + turn * kPi / 180.0;
      const Vec2 a = r.points.back(), b = a + length * direction(h);
      bool apart = true;
      for (std::size_t k = 0; k + 2 < r.points.size() && apart; ++k) apart = distanceBetweenSegments(r.points[k], r.points[k + 1], a, b) >= separation;
      // The next straight starts at b and will be held apart from the one before this: a b too near it
      // would leave no way on (every later draw would fail), so it is drawn again now.
      if (apart && !last && r.points.size() > 1) apart = distanceToSegment(b, r.points[r.points.size() - 2], a) >= separation;
      if (!apart) continue;
      if (r.points.size() > 1) r.turns_deg.push_back(turn);
      r.points.push_back(b);
      r.length += length;
      heading = h;
      placed = true;
    }
    if (!placed) return std::nullopt;
  }
  return r;
}

struct Wall {
  Vec2 from, to;
  double height = 3.0;
  std::string texture;
};
struct Box {
  Vec2 centre, size;
  double yaw = 0.0, height = 1.0;
  std::string texture;
};
struct Pillar {
  Vec2 centre;
  double radius = 0.3, height = 3.0;
  std::string texture;
};
struct Person {
  std::vector<Vec2> waypoints;
  double speed = 1.0, pause_s = 4.0, start_within = 7.0;
  std::string texture;
};
struct Texture {
  std::string name, kind;
  int seed = 1;
  int r = 128, g = 128, b = 128;
  double tile_m = 2.0;
};

// The unit vector along straight `i`.
Vec2 unitAlong(const Route& route, std::size_t i) {
  const Vec2 d = route.points[i + 1] - route.points[i];
  return (1.0 / norm(d)) * d;
}

// A point beside straight `i`, `t` metres along it, `offset` to its left (negative: right).
Vec2 besideRoute(const Route& route, std::size_t i, double t, double offset) {
  const Vec2 u = unitAlong(route, i);
  return route.points[i] + t * u + offset * leftOf(u);
}

// +1 for the left side (0), -1 for the right (1).
double sideSign(int side) { return side == 0 ? 1.0 : -1.0; }

const std::string& pickOne(const std::vector<std::string>& names, Random& rng) {
  return names[static_cast<std::size_t>(rng.below(static_cast<int>(names.size())))];
}

double distanceToRoute(const Route& route, Vec2 a, Vec2 b) {
  double d = 1e300;
  for (std::size_t k = 0; k + 1 < route.points.size(); ++k) d = std::min(d, distanceBetweenSegments(route.points[k], route.points[k + 1], a, b));
  return d;
}
double distanceToRoute(const Route& route, Vec2 p) { return distanceToRoute(route, p, p); }

// The two sides of every straight: a line at a random distance, joined to the next straight's line at their
// intersection where that is a sensible corner, else left open there; cut into facades of 6 to 20 m (4 to 10
// m indoors) with their own texture and height, some with an opening; any piece within clearance_m of the
// path (where the route passes near itself) left out.
std::vector<Wall> layWalls(const C& c, const Route& route, const std::vector<std::array<double, 2>>& half_widths,
                           const std::vector<std::string>& facades, Random& rng) {
  const bool indoor = c.kind == GeneratedKind::indoor;
  const std::size_t n = route.points.size() - 1;
  const double clearance = c.clearance_m + kWritten;
  std::vector<Wall> walls;
  // The far end: a facade across the route's end that the robot sees arriving (half of the worlds), or
  // open ground; the side walls of the last straight stop half a metre before it.
  const bool end_facade = rng.chance(0.5);
  const double end_facade_at = rng.uniform(6.0, 15.0);
  for (int side = 0; side < 2; ++side) {
    const double s = sideSign(side);
    std::vector<double> t0(n, 0.0), t1(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) t1[i] = norm(route.points[i + 1] - route.points[i]);
    t0[0] = -rng.uniform(1.0, 5.0);
    t1[n - 1] += end_facade ? end_facade_at - 0.5 : rng.uniform(3.0, 10.0);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const Vec2 pa = route.points[i], pb = route.points[i + 1];
      const double la = norm(pb - pa), lb = norm(route.points[i + 2] - pb);
      const Vec2 ua = unitAlong(route, i), ub = unitAlong(route, i + 1);
      const Vec2 a0 = pa + s * half_widths[i][side] * leftOf(ua), b0 = pb + s * half_widths[i + 1][side] * leftOf(ub);
      const double det = cross(ua, ub);
      const Vec2 w = b0 - a0;
      const double reach = 3.0 * c.half_width_max_m;
      bool joined = false;
      if (std::abs(det) > 0.05) {
        const double ta = cross(w, ub) / det, tb = cross(w, ua) / det;
        if (ta >= 0.25 * la && ta <= la + reach && tb >= -reach && tb <= 0.75 * lb) {
          t1[i] = ta;
          t0[i + 1] = tb;
          joined = true;
        }
      }
      if (!joined) {  // an open corner: both lines stop short of it
        const double half_turn = std::abs(route.turns_deg[i]) * kPi / 360.0;
        t1[i] = std::max(0.0, la - half_widths[i][side] * std::tan(half_turn) - 1.0);
        t0[i + 1] = std::min(lb, half_widths[i + 1][side] * std::tan(half_turn) + 1.0);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double offset = s * half_widths[i][side];
      double t = t0[i];
      while (t1[i] - t > 0.5) {
        const double piece = std::min(t1[i] - t, indoor ? rng.uniform(4.0, 10.0) : rng.uniform(6.0, 20.0));
        const double height = rng.uniform(c.wall_height_min_m, c.wall_height_max_m);
        const std::string& texture = pickOne(facades, rng);
        std::vector<std::array<double, 2>> parts{{t, t + piece}};
        const double gap = indoor ? rng.uniform(0.9, 1.4) : rng.uniform(2.0, 6.0);
        if (rng.chance(c.opening_probability) && piece > gap + 2.0) {
          const double at = rng.uniform(t + 1.0, t + piece - gap - 1.0);
          parts = {{t, at}, {at + gap, t + piece}};
        }
        for (const auto& [from, to] : parts) {
          const Wall wall{besideRoute(route, i, from, offset), besideRoute(route, i, to, offset), height, texture};
          if (distanceToRoute(route, wall.from, wall.to) >= clearance) walls.push_back(wall);
        }
        t += piece;
      }
    }
  }
  if (end_facade) {
    const Vec2 u = unitAlong(route, n - 1);
    const Vec2 centre = route.points.back() + end_facade_at * u;
    const double left = half_widths[n - 1][0] + 1.0, right = half_widths[n - 1][1] + 1.0;
    const double height = rng.uniform(c.wall_height_min_m, c.wall_height_max_m);
    const Wall wall{centre + left * leftOf(u), centre - right * leftOf(u), height, pickOne(facades, rng)};
    if (distanceToRoute(route, wall.from, wall.to) >= clearance) walls.push_back(wall);
  }
  return walls;
}

// The straight and distance along it at `s` metres along the route.
std::pair<std::size_t, double> alongRoute(const Route& route, double s) {
  for (std::size_t i = 0; i + 1 < route.points.size(); ++i) {
    const double l = norm(route.points[i + 1] - route.points[i]);
    if (s <= l || i + 2 == route.points.size()) return {i, std::min(s, l)};
    s -= l;
  }
  return {0, 0.0};
}

double distanceToWalls(const std::vector<Wall>& walls, Vec2 a, Vec2 b) {
  double d = 1e300;
  for (const Wall& w : walls) d = std::min(d, distanceBetweenSegments(w.from, w.to, a, b));
  return d;
}

std::string number(double v) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << v;
  std::string text = out.str();
  if (text == "-0.00") text = "0.00";
  return text;
}
std::string point(Vec2 p) { return "[" + number(p.x) + ", " + number(p.y) + "]"; }

std::string recordedParameters(const C& c) {
  YAML::Node root;
  config::writeFields(root["generate"], c, fields());
  YAML::Emitter out;
  out << YAML::Flow << root["generate"];
  return out.c_str();
}

// A `generate:` mapping: `kind` first (its defaults), then every other key; unknown keys refused.
WorldGeneratorConfig readParameters(const YAML::Node& node, const std::string& where) {
  config::YamlSection section(node, where);
  GeneratedKind kind = GeneratedKind::outdoor;
  section.readEnum("kind", kind, kKinds);
  WorldGeneratorConfig c = WorldGeneratorConfig::forKind(kind);
  config::readFields(section, c, fields());
  section.finish();
  return c;
}

}  // namespace

WorldGeneratorConfig WorldGeneratorConfig::forKind(GeneratedKind kind) {
  WorldGeneratorConfig c;
  c.kind = kind;
  if (kind == GeneratedKind::indoor) {
    c.length_m = 35.0;
    c.segment_min_m = 4.0;
    c.segment_max_m = 12.0;
    c.turn_min_deg = 70.0;
    c.turn_max_deg = 100.0;
    c.half_width_min_m = 1.1;
    c.half_width_max_m = 1.8;
    c.wall_height_min_m = 2.8;
    c.wall_height_max_m = 2.8;
    c.opening_probability = 0.25;
    c.trees_per_100m = 6.0;
    c.boxes_per_100m = 0.0;  // a desk does not fit beside the path in a corridor this narrow
    c.people = 1;
    c.clearance_m = 0.65;
    c.path_separation_m = 4.0;
    c.max_speed_mps = 0.6;
  }
  return c;
}

void validate(const WorldGeneratorConfig& c) {
  config::validateFields(c, fields(), "generate");
  const auto pair = [](const char* low, double lo, const char* high, double hi) {
    if (lo > hi) {
      std::ostringstream what;
      what << "generate." << low << " = " << config::shortDecimal(lo) << " is more than " << high << " = " << config::shortDecimal(hi)
           << "; lower it or raise " << high;
      throw std::runtime_error(what.str());
    }
  };
  pair("segment_min_m", c.segment_min_m, "segment_max_m", c.segment_max_m);
  pair("turn_min_deg", c.turn_min_deg, "turn_max_deg", c.turn_max_deg);
  pair("half_width_min_m", c.half_width_min_m, "half_width_max_m", c.half_width_max_m);
  pair("wall_height_min_m", c.wall_height_min_m, "wall_height_max_m", c.wall_height_max_m);
  if (c.kind == GeneratedKind::indoor && c.wall_height_max_m < 2.2) {
    throw std::runtime_error("generate.wall_height_max_m = " + config::shortDecimal(c.wall_height_max_m) +
                             " is the ceiling indoors: it must be at least 2.2 m (the camera stands 1 m high, people 1.75 m)");
  }
  if (c.path_separation_m >= c.segment_max_m && c.length_m > 2.0 * c.segment_max_m) {
    throw std::runtime_error("generate.path_separation_m = " + config::shortDecimal(c.path_separation_m) + " is not less than segment_max_m = " +
                             config::shortDecimal(c.segment_max_m) + ": no third straight can keep that far from the first; lower it or allow longer straights");
  }
  if (c.clearance_m >= c.half_width_min_m) {
    throw std::runtime_error("generate.clearance_m = " + config::shortDecimal(c.clearance_m) + " must be less than half_width_min_m = " +
                             config::shortDecimal(c.half_width_min_m) + " (walls nearer than the clearance would all be left out)");
  }
}

WorldGeneratorConfig loadWorldGeneratorConfig(const std::filesystem::path& file) {
  const YAML::Node root = config::loadYamlFile(file.string());
  if (!root.IsMap() || !root["generate"]) throw config::ConfigError(file.string() + ": expected a `generate:` section");
  for (const auto& entry : root) {
    if (entry.first.as<std::string>() != "generate") {
      throw config::ConfigError(file.string() + ": unknown section '" + entry.first.as<std::string>() + "' (known: generate)");
    }
  }
  WorldGeneratorConfig c = readParameters(root["generate"], file.string() + ": generate");
  validate(c);
  return c;
}

GeneratedWorld generateWorld(const WorldGeneratorConfig& asked) {
  validate(asked);
  // The world is laid from the parameters as the file records them (7 significant digits), so that the
  // recorded line always writes the same file again.
  const WorldGeneratorConfig c = readParameters(YAML::Load(recordedParameters(asked)), "generate");
  validate(c);
  const bool indoor = c.kind == GeneratedKind::indoor;
  Random rng(c.seed);
  std::optional<Route> laid;
  for (int attempt = 0; attempt < 200 && !laid; ++attempt) laid = layRoute(c, rng);
  if (!laid) {
    throw std::runtime_error("generate: no route of " + config::shortDecimal(c.length_m) + " m keeps its straights " +
                             config::shortDecimal(c.path_separation_m) + " m apart in 200 tries (seed " + std::to_string(c.seed) +
                             "): lower length_m or path_separation_m, allow longer straights (segment_max_m) or sharper turns (turn_min_deg, turn_max_deg)");
  }
  const Route& route = *laid;
  const std::size_t n = route.points.size() - 1;

  // Textures: facades (or walls), trees or pillars, boxes, the floor, people.
  std::vector<Texture> textures;
  std::vector<std::string> facades;
  const char* facade_kinds[] = {"bricks", "posters", "tiles", "stones"};
  const int facade_count = indoor ? 4 : 6;
  for (int k = 0; k < facade_count; ++k) {
    Texture t{"facade_" + std::to_string(k), facade_kinds[(k + rng.below(4)) % 4], 10 + k};
    t.r = static_cast<int>(rng.uniform(70, 230));
    t.g = static_cast<int>(rng.uniform(70, 230));
    t.b = static_cast<int>(rng.uniform(70, 230));
    t.tile_m = indoor ? rng.uniform(1.5, 3.0) : rng.uniform(3.0, 9.0);
    facades.push_back(t.name);
    textures.push_back(t);
  }
  textures.push_back({"tree", indoor ? "posters" : "foliage", 30, indoor ? 200 : static_cast<int>(rng.uniform(40, 80)),
                      indoor ? 200 : static_cast<int>(rng.uniform(100, 140)), indoor ? 200 : static_cast<int>(rng.uniform(40, 70)), indoor ? 1.5 : 2.0});
  textures.push_back({"box", indoor ? "stones" : "foliage", 31, static_cast<int>(rng.uniform(60, 140)), static_cast<int>(rng.uniform(80, 130)),
                      static_cast<int>(rng.uniform(50, 90)), 1.5});
  const int grey = static_cast<int>(rng.uniform(100, 160));
  textures.push_back({"ground", indoor ? "tiles" : "stones", 32, grey, grey, grey + 5, indoor ? 2.0 : 3.0});
  if (indoor) textures.push_back({"ceiling", "tiles", 33, 230, 230, 225, 2.4});
  for (int k = 0; k < c.people; ++k) {
    textures.push_back({"person_" + std::to_string(k), k % 2 ? "posters" : "foliage", 40 + k, static_cast<int>(rng.uniform(30, 220)),
                        static_cast<int>(rng.uniform(30, 120)), static_cast<int>(rng.uniform(30, 220)), 1.0});
  }

  std::vector<std::array<double, 2>> half_widths(n);
  for (auto& hw : half_widths) hw = {rng.uniform(c.half_width_min_m, c.half_width_max_m), rng.uniform(c.half_width_min_m, c.half_width_max_m)};
  const std::vector<Wall> walls = layWalls(c, route, half_widths, facades, rng);

  // Trees or pillars, then boxes, beside the path: between the clearance and the wall on that side.
  std::vector<Pillar> pillars;
  std::vector<Box> boxes;
  const int pillar_count = static_cast<int>(std::lround(c.trees_per_100m * route.length / 100.0));
  const int box_count = static_cast<int>(std::lround(c.boxes_per_100m * route.length / 100.0));
  const auto clearOfPillars = [&](Vec2 p, double radius) {
    return std::all_of(pillars.begin(), pillars.end(), [&](const Pillar& q) { return norm(q.centre - p) >= q.radius + radius + 0.5; });
  };
  for (int k = 0; k < pillar_count; ++k) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      const auto [i, t] = alongRoute(route, rng.uniform(0.0, route.length));
      const int side = rng.below(2);
      const double radius = indoor ? rng.uniform(0.15, 0.3) : rng.uniform(0.25, 0.5);
      const double lo = c.clearance_m + radius + 0.3, hi = half_widths[i][side] - radius - 0.3;
      if (hi <= lo) continue;
      const Vec2 centre = besideRoute(route, i, t, sideSign(side) * rng.uniform(lo, hi));
      if (distanceToRoute(route, centre) < c.clearance_m + kWritten + radius || distanceToWalls(walls, centre, centre) < radius + 0.2 || !clearOfPillars(centre, radius)) continue;
      pillars.push_back({centre, radius, indoor ? c.wall_height_max_m : rng.uniform(4.0, 9.0), "tree"});
      break;
    }
  }
  for (int k = 0; k < box_count; ++k) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      const auto [i, t] = alongRoute(route, rng.uniform(0.0, route.length));
      const int side = rng.below(2);
      const Vec2 size = indoor ? Vec2{rng.uniform(1.2, 2.0), rng.uniform(0.6, 0.9)} : Vec2{rng.uniform(1.0, 3.0), rng.uniform(0.5, 1.2)};
      const double half_diagonal = norm(size) / 2.0;
      const double lo = c.clearance_m + half_diagonal + 0.2, hi = half_widths[i][side] - half_diagonal - 0.2;
      if (hi <= lo) continue;
      const Vec2 centre = besideRoute(route, i, t, sideSign(side) * rng.uniform(lo, hi));
      const Vec2 along = route.points[i + 1] - route.points[i];
      const double yaw = std::atan2(along.y, along.x);
      bool clear = clearOfPillars(centre, half_diagonal);
      for (const auto& [a, b] : boxEdges(centre, size, yaw)) clear = clear && distanceToRoute(route, a, b) >= c.clearance_m + kWritten && distanceToWalls(walls, a, b) >= 0.2;
      for (const Box& other : boxes) clear = clear && norm(other.centre - centre) >= norm(other.size) / 2.0 + half_diagonal + 0.3;
      if (!clear) continue;
      boxes.push_back({centre, size, yaw, indoor ? rng.uniform(0.75, 1.2) : rng.uniform(0.5, 1.2), "box"});
      break;
    }
  }

  // People: each walks from beside the path onto it, stops there, and walks on to the other side. They are
  // spread along the route (not its first or last metres) and start so as to reach the path when the robot,
  // at the teach's speed, is 2.5 to 5 m before the crossing: the robot has to stop for them. A crossing is
  // laid only where the person, from start to end, keeps clear of every wall, pillar and box, and starts and
  // ends beside the whole path (not next to the straight round a corner).
  std::vector<Person> people;
  const auto clearOfSurfaces = [&](Vec2 a, Vec2 b, double margin) {
    if (distanceToWalls(walls, a, b) < margin) return false;
    for (const Pillar& p : pillars) {
      if (distanceToSegment(p.centre, a, b) < p.radius + margin) return false;
    }
    for (const Box& box : boxes) {
      for (const auto& [e0, e1] : boxEdges(box.centre, box.size, box.yaw)) {
        if (distanceBetweenSegments(e0, e1, a, b) < margin) return false;
      }
    }
    return true;
  };
  for (int k = 0; k < c.people; ++k) {
    const double margin = std::min(8.0, 0.2 * route.length);
    for (int attempt = 0; attempt < 40; ++attempt) {
      const double spread = attempt == 0 ? 0.08 : 0.3;  // near its share of the route first, then anywhere
      const double s = std::clamp(route.length * (k + 1) / (c.people + 1) + rng.uniform(-spread, spread) * route.length, margin, route.length - margin);
      const auto [i, t] = alongRoute(route, s);
      const int side = rng.below(2);  // 0: from the left
      const double cap = indoor ? 1.5 : 5.0;
      const double reach = std::min(half_widths[i][side] - kPersonRadius - 0.3, cap);       // start: this far beside the path
      const double beyond = std::min(half_widths[i][1 - side] - kPersonRadius - 0.3, cap);  // end: on the other side
      if (reach < 0.5 || beyond < 0.5) continue;
      const double sign = sideSign(side);
      const Vec2 from = besideRoute(route, i, t, sign * reach), to = besideRoute(route, i, t, -sign * beyond);
      if (distanceToRoute(route, from) < 0.9 * reach || distanceToRoute(route, to) < 0.9 * beyond) continue;
      if (!clearOfSurfaces(from, to, kPersonRadius + 0.15)) continue;
      const double speed = rng.uniform(0.8, 1.3);
      const double arrive_before = rng.uniform(2.5, 5.0);  // m between the robot and the crossing when the person is on it
      const double trigger_along = arrive_before + kTeachSpeed * reach / speed;
      people.push_back({{from, besideRoute(route, i, t, 0.0), to}, speed, rng.uniform(4.0, 8.0), std::hypot(trigger_along, reach),
                        "person_" + std::to_string(k)});
      break;
    }
  }

  // The file.
  double sharpest = 0.0, gentlest = 180.0;
  for (double turn : route.turns_deg) {
    sharpest = std::max(sharpest, std::abs(turn));
    gentlest = std::min(gentlest, std::abs(turn));
  }
  const std::string kind_name = indoor ? "indoor" : "outdoor";
  std::ostringstream y;
  y << "# Generated by `ffi-sim generate` (drivers/sim/src/world_generator.cpp): a random " << kind_name << " route of "
    << number(route.length) << " m, " << n << " straights";
  if (!route.turns_deg.empty()) y << ", turns of " << std::lround(gentlest) << " to " << std::lround(sharpest) << " degrees";
  y << ", " << walls.size() << " wall pieces, " << pillars.size() << (indoor ? " pillars, " : " trees, ") << boxes.size() << " boxes; "
    << people.size() << (people.size() == 1 ? " person crosses" : " people cross") << " the path and stop" << (people.size() == 1 ? "s" : "") << " in it (scenario dynamic).\n"
    << "# Scenarios: static (no people), dynamic (as written), " << (indoor ? "dim" : "evening") << ". The parameters, for\n"
    << "# `ffi-sim generate --config FILE` (under `generate:`):\n"
    << "# generate: " << recordedParameters(c) << "\n";
  y << "name: generated_" << kind_name << "_" << c.seed << "\n";
  y << "seed: " << c.seed << "\n";
  y << "textures:\n";
  for (const Texture& t : textures) {
    y << "  " << t.name << ": {kind: " << t.kind << ", seed: " << t.seed << ", colour: [" << t.r << ", " << t.g << ", " << t.b
      << "], tile_m: " << number(t.tile_m) << "}\n";
  }
  y << "floor: {texture: ground}\n";
  if (indoor) {
    y << "ceiling: {texture: ceiling, height: " << number(c.wall_height_max_m) << "}\n";
  } else {
    y << "sky: {colour: [" << static_cast<int>(rng.uniform(150, 190)) << ", " << static_cast<int>(rng.uniform(190, 215)) << ", "
      << static_cast<int>(rng.uniform(220, 245)) << "]}\n";
  }
  y << "walls:\n";
  for (const Wall& w : walls) y << "  - {from: " << point(w.from) << ", to: " << point(w.to) << ", height: " << number(w.height) << ", texture: " << w.texture << "}\n";
  y << "boxes:" << (boxes.empty() ? " []" : "") << "\n";
  for (const Box& b : boxes) {
    y << "  - {centre: " << point(b.centre) << ", size: " << point(b.size) << ", yaw_deg: " << number(degrees(b.yaw)) << ", height: " << number(b.height)
      << ", texture: " << b.texture << "}\n";
  }
  y << "pillars:" << (pillars.empty() ? " []" : "") << "\n";
  for (const Pillar& p : pillars) {
    y << "  - {centre: " << point(p.centre) << ", radius: " << number(p.radius) << ", height: " << number(p.height) << ", texture: " << p.texture << "}\n";
  }
  y << "agents:" << (people.empty() ? " []" : "") << "\n";
  for (std::size_t k = 0; k < people.size(); ++k) {
    const Person& p = people[k];
    y << "  - {name: person_" << k << ", shape: cylinder, radius: 0.3, height: 1.75, texture: " << p.texture << ", waypoints: [";
    for (std::size_t w = 0; w < p.waypoints.size(); ++w) y << (w ? ", " : "") << point(p.waypoints[w]);
    y << "], speed: " << number(p.speed) << ", pause_s: " << number(p.pause_s) << ", start_when_robot_within: " << number(p.start_within) << "}\n";
  }
  y << "teach_path: [";
  for (std::size_t k = 0; k < route.points.size(); ++k) y << (k ? ", " : "") << point(route.points[k]);
  y << "]\n";
  if (indoor) {
    y << "robot: {radius: 0.3, max_speed: " << number(c.max_speed_mps) << ", max_turn_rate: 1.2, max_accel: 0.8, max_turn_accel: 3.0}\n"
      << "camera: {width: 640, height: 480, fx: 500, rate_hz: 15, noise_sigma: 2.0, mount: {x: 0.2, z: 1.0}}\n"
      << "lidar: {beams: 360, fov_deg: 360, range_min: 0.1, range_max: 12, rate_hz: 10, noise_sigma: 0.01, dropout: 0.01, mount: {z: 0.3}}\n"
      << "base: {latency_s: 0.05, slip_sigma: 0.02, odom_scale_error: 0.01, odom_heading_drift: 0.005}\n"
      << "scenarios:\n  static: {agents: false}\n  dynamic: {}\n  dim: {agents: false, lighting: {gain: 0.55, gamma: 1.25}}\n";
  } else {
    y << "robot: {radius: 0.35, max_speed: " << number(c.max_speed_mps) << ", max_turn_rate: 1.0, max_accel: 0.8, max_turn_accel: 2.5}\n"
      << "camera: {width: 640, height: 480, fx: 500, rate_hz: 15, noise_sigma: 2.5, mount: {x: 0.25, z: 1.1}}\n"
      << "lidar: {beams: 360, fov_deg: 360, range_min: 0.1, range_max: 20, rate_hz: 10, noise_sigma: 0.02, dropout: 0.02, mount: {z: 0.4}}\n"
      << "base: {latency_s: 0.05, slip_sigma: 0.03, odom_scale_error: 0.015, odom_heading_drift: 0.004}\n"
      << "scenarios:\n  static: {agents: false}\n  dynamic: {}\n"
      << "  evening: {agents: false, lighting: {gain: 0.5, gamma: 1.35}, camera_noise_sigma: 4.0}\n";
  }
  GeneratedWorld out;
  out.yaml = y.str();
  out.route_length_m = route.length;
  out.straights = static_cast<int>(n);
  out.sharpest_turn_deg = sharpest;
  out.walls = static_cast<int>(walls.size());
  out.boxes = static_cast<int>(boxes.size());
  out.pillars = static_cast<int>(pillars.size());
  out.people = static_cast<int>(people.size());
  out.pillars_asked = pillar_count;
  out.boxes_asked = box_count;
  return out;
}

std::string worldGeneratorReference() { return config::markdownRows(WorldGeneratorConfig{}, fields(), "generate"); }

}  // namespace ffi::sim
