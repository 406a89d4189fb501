#pragma once
// Random worlds for testing on places nobody tuned for: `ffi-sim generate` lays a route of straight
// segments joined by random turns, lines it with facades (outdoors) or corridor walls (indoors) at random
// distances, with openings, trees or pillars and boxes beside the path, and people who cross the path and
// stop in it (the `dynamic` scenario). The result is an ordinary world file (docs/simulator.md), the same
// for the same parameters wherever the maths library gives the same sin, cos and tan (its own uniform
// numbers from mt19937's specified sequence, not the standard library's distributions, which differ
// between implementations; compiled without fused multiply-adds).
//
// Guarantees, checked by tests/sim/world_generator_test.cpp, in the file as written (two decimals): the
// teach path keeps `clearance_m` from every wall, box and pillar; straights that share no turn stay
// `path_separation_m` apart; turns are within [turn_min_deg, turn_max_deg]; the route is at least
// `length_m` long; people start and end beside the path, clear of every surface, and stop on it.

#include <filesystem>
#include <string>

namespace ffi::sim {

enum class GeneratedKind { outdoor, indoor };

struct WorldGeneratorConfig {
  GeneratedKind kind = GeneratedKind::outdoor;
  int seed = 1;                        // [0, 9999999]; the same seed and parameters give the same file
  double length_m = 80.0;              // m, route length to reach (the last segment may overshoot)
  double segment_min_m = 8.0;          // m, shortest straight between turns
  double segment_max_m = 25.0;         // m, longest straight
  double turn_min_deg = 25.0;          // deg, smallest turn between two straights
  double turn_max_deg = 110.0;         // deg, sharpest turn
  double half_width_min_m = 3.0;       // m, nearest a wall stands to the path (per side, per straight)
  double half_width_max_m = 12.0;      // m, farthest
  double wall_height_min_m = 3.0;      // m
  double wall_height_max_m = 15.0;     // m
  double opening_probability = 0.35;   // chance that a facade has an opening (a street, a door)
  double trees_per_100m = 8.0;         // trees (outdoors) or pillars (indoors) beside the path
  double boxes_per_100m = 4.0;         // benches, hedges, desks beside the path
  int people = 2;                      // people who cross the path and stop in it (scenario dynamic)
  double clearance_m = 1.2;            // m, least distance from the teach path to any surface
  double path_separation_m = 10.0;     // m, least distance between non-adjacent straights of the path
  double max_speed_mps = 0.9;          // m/s, the robot's top speed (limits the repeat; the scripted teach drives at 0.5 m/s)

  // The defaults of a kind: indoors shorter straights, 90-degree-like turns, corridors 1.1 to 1.8 m to a
  // side, 2.8 m walls under a ceiling, doors, pillars, no boxes, one person, a slower robot.
  static WorldGeneratorConfig forKind(GeneratedKind kind);
};

// Throws std::runtime_error naming the first parameter outside its range, or an inconsistent pair
// ("generate.segment_min_m = 30 is more than segment_max_m = 25").
void validate(const WorldGeneratorConfig& config);

// Reads a `generate:` section (YAML file): `kind` first (its defaults), then any other parameter; unknown
// keys are refused by name. The result is validated.
WorldGeneratorConfig loadWorldGeneratorConfig(const std::filesystem::path& file);

struct GeneratedWorld {
  std::string yaml;               // the world file's text, its parameters recorded in the header comment
  double route_length_m = 0.0;    // length of the teach path
  int straights = 0;              // segments of the teach path
  double sharpest_turn_deg = 0.0;
  int walls = 0, boxes = 0, pillars = 0, people = 0;  // laid
  int boxes_asked = 0, pillars_asked = 0;              // from the densities: those that found no room are left out
};

// Validates `config`, then lays the world. Throws std::runtime_error when no route can be laid with these
// parameters (for example a long route with a large path separation and short straights).
GeneratedWorld generateWorld(const WorldGeneratorConfig& config);

// The rows of docs/simulator.md's parameter table: | `generate.key` | default | unit | range | meaning |
std::string worldGeneratorReference();

}  // namespace ffi::sim
