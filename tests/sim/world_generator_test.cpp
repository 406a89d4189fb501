// Random worlds (ffi-sim generate): every generated world loads in every scenario and keeps the
// generator's promises (clearance from the teach path, separation of the path's straights, turns within
// their range, people who cross the path); the same parameters give the same file; bad parameters are
// refused by name; the worlds committed under samples/worlds/generated are what the generator writes today.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "ffi/sim/geometry.hpp"
#include "ffi/sim/world_generator.hpp"
#include "ffi/sim/world_loader.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

using namespace ffi::sim;

namespace {


double pathLength(const World& w) {
  double length = 0.0;
  for (std::size_t k = 0; k + 1 < w.teach_path.size(); ++k) length += norm(w.teach_path[k + 1] - w.teach_path[k]);
  return length;
}

double distanceToPath(const World& w, Vec2 a, Vec2 b) {
  double d = 1e300;
  for (std::size_t k = 0; k + 1 < w.teach_path.size(); ++k) d = std::min(d, distanceBetweenSegments(w.teach_path[k], w.teach_path[k + 1], a, b));
  return d;
}

// The promises hold in the file as written (two decimals): no tolerance on distances. `all_people`: every
// person asked for was laid (the defaults leave room for them).
void expectPromisesKept(const WorldGeneratorConfig& c, bool all_people = true) {
  const std::string what = std::string(c.kind == GeneratedKind::indoor ? "indoor" : "outdoor") + " seed " + std::to_string(c.seed);
  const GeneratedWorld generated = generateWorld(c);
  const World w = loadWorldFromString(generated.yaml, what, "static");
  EXPECT_GE(pathLength(w), c.length_m - 0.05) << what;
  EXPECT_LE(pathLength(w), c.length_m + c.segment_min_m + 0.05) << what;
  EXPECT_NEAR(pathLength(w), generated.route_length_m, 0.05) << what;
  ASSERT_EQ(static_cast<int>(w.teach_path.size()), generated.straights + 1) << what;
  // A waypoint moved by up to 0.0071 m turns a straight of L metres by up to 0.0142 / L rad.
  const double turn_tolerance = 0.0142 / c.segment_min_m * 2.0 * 180.0 / M_PI + 0.01;
  for (std::size_t k = 1; k + 1 < w.teach_path.size(); ++k) {
    const Vec2 a = w.teach_path[k] - w.teach_path[k - 1], b = w.teach_path[k + 1] - w.teach_path[k];
    const double turn = std::abs(std::atan2(cross(a, b), dot(a, b))) * 180.0 / M_PI;
    EXPECT_GE(turn, c.turn_min_deg - turn_tolerance) << what << " turn at waypoint " << k;
    EXPECT_LE(turn, c.turn_max_deg + turn_tolerance) << what << " turn at waypoint " << k;
  }
  for (std::size_t i = 0; i + 1 < w.teach_path.size(); ++i) {
    for (std::size_t j = i + 2; j + 1 < w.teach_path.size(); ++j) {
      EXPECT_GE(distanceBetweenSegments(w.teach_path[i], w.teach_path[i + 1], w.teach_path[j], w.teach_path[j + 1]), c.path_separation_m)
          << what << " straights " << i << " and " << j;
    }
  }
  ASSERT_FALSE(w.walls.empty()) << what;
  EXPECT_EQ(static_cast<int>(w.walls.size()), generated.walls) << what;
  for (std::size_t i = 0; i < w.walls.size(); ++i) {
    EXPECT_GE(distanceToPath(w, w.walls[i].from, w.walls[i].to), c.clearance_m) << what << " walls[" << i << "]";
  }
  for (std::size_t i = 0; i < w.boxes.size(); ++i) {
    for (const auto& [a, b] : boxEdges(w.boxes[i])) EXPECT_GE(distanceToPath(w, a, b), c.clearance_m) << what << " boxes[" << i << "]";
  }
  for (std::size_t i = 0; i < w.pillars.size(); ++i) {
    EXPECT_GE(distanceToPath(w, w.pillars[i].centre, w.pillars[i].centre) - w.pillars[i].radius, c.clearance_m) << what << " pillars[" << i << "]";
  }
  EXPECT_TRUE(w.agents.empty()) << what;
  const World dynamic = loadWorldFromString(generated.yaml, what, "dynamic");
  ASSERT_EQ(static_cast<int>(dynamic.agents.size()), generated.people) << what;
  if (all_people) {
    EXPECT_EQ(generated.people, c.people) << what;
  }
  for (const AgentSpec& person : dynamic.agents) {
    ASSERT_EQ(person.waypoints.size(), 3u) << what;
    EXPECT_LT(distanceToPath(dynamic, person.waypoints[1], person.waypoints[1]), 0.02) << what << " " << person.name << " stops on the path";
    EXPECT_GT(distanceToPath(dynamic, person.waypoints[0], person.waypoints[0]), 0.45)
        << what << " " << person.name << " comes from beside it";
    EXPECT_GT(distanceToPath(dynamic, person.waypoints[2], person.waypoints[2]), 0.45) << what << " " << person.name << " comes from beside it";
    EXPECT_GT(person.pause_s, 0.0) << what;
    // Clear of every surface all the way across (a person is a 0.3 m cylinder).
    for (std::size_t leg = 0; leg + 1 < person.waypoints.size(); ++leg) {
      const Vec2 a = person.waypoints[leg], b = person.waypoints[leg + 1];
      for (std::size_t i = 0; i < dynamic.walls.size(); ++i) {
        EXPECT_GE(distanceBetweenSegments(a, b, dynamic.walls[i].from, dynamic.walls[i].to), person.radius) << what << " " << person.name << " walks into walls[" << i << "]";
      }
      for (std::size_t i = 0; i < dynamic.pillars.size(); ++i) {
        EXPECT_GE(distanceToSegment(dynamic.pillars[i].centre, a, b), dynamic.pillars[i].radius + person.radius) << what << " " << person.name << " walks into pillars[" << i << "]";
      }
      for (std::size_t i = 0; i < dynamic.boxes.size(); ++i) {
        for (const auto& [e0, e1] : boxEdges(dynamic.boxes[i])) {
          EXPECT_GE(distanceBetweenSegments(a, b, e0, e1), person.radius) << what << " " << person.name << " walks into boxes[" << i << "]";
        }
      }
    }
    // On the path when the robot, at the teach's 0.5 m/s, is still a few metres before the crossing.
    const double walk_s = norm(person.waypoints[1] - person.waypoints[0]) / person.speed;
    const double trigger_along = std::sqrt(std::max(0.0, std::pow(person.start_when_robot_within, 2) - std::pow(norm(person.waypoints[1] - person.waypoints[0]), 2)));
    EXPECT_GT(trigger_along - 0.5 * walk_s, 2.0) << what << " " << person.name << " reaches the path after the robot";
  }
  EXPECT_NO_THROW(loadWorldFromString(generated.yaml, what, c.kind == GeneratedKind::indoor ? "dim" : "evening")) << what;
}

WorldGeneratorConfig withSeed(GeneratedKind kind, int seed) {
  WorldGeneratorConfig c = WorldGeneratorConfig::forKind(kind);
  c.seed = seed;
  return c;
}

std::string generationError(const WorldGeneratorConfig& c) {
  try {
    generateWorld(c);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// The numeric keys and their documented ranges, from the reference rows (so a new key is swept too).
struct KeyRange {
  std::string key;
  double min = 0.0, max = 0.0;
};
std::vector<KeyRange> numericKeys() {
  std::vector<KeyRange> keys;
  const std::regex row(R"(\| `generate\.([a-z0-9_]+)` \| [^|]* \| [^|]* \| \[([-0-9.e+]+), ([-0-9.e+]+)\])");
  std::istringstream rows(worldGeneratorReference());
  for (std::string line; std::getline(rows, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) keys.push_back({m[1], std::stod(m[2]), std::stod(m[3])});
  }
  return keys;
}

}  // namespace

TEST(WorldGenerator, OutdoorWorldsKeepTheirPromises) {
  for (int seed = 1; seed <= 12; ++seed) expectPromisesKept(withSeed(GeneratedKind::outdoor, seed));
}

TEST(WorldGenerator, IndoorWorldsKeepTheirPromises) {
  for (int seed = 1; seed <= 12; ++seed) expectPromisesKept(withSeed(GeneratedKind::indoor, seed));
}

TEST(WorldGenerator, ParametersAtTheirLimitsStillKeepThePromises) {
  WorldGeneratorConfig c = withSeed(GeneratedKind::outdoor, 5);
  c.length_m = 150.0;
  c.segment_min_m = c.segment_max_m = 14.0;
  c.turn_min_deg = c.turn_max_deg = 120.0;  // sharp zig-zags
  c.half_width_min_m = c.half_width_max_m = 4.0;
  c.people = 5;
  expectPromisesKept(c, false);
  c = withSeed(GeneratedKind::outdoor, 2);
  c.length_m = 1000.0;  // the longest route, gentle turns, people all along it
  c.turn_min_deg = 0.0;
  c.turn_max_deg = 30.0;
  c.people = 20;
  expectPromisesKept(c, false);
  c = withSeed(GeneratedKind::outdoor, 3);
  c.segment_min_m = 2.0;  // short straights, hairpins, walls as near as allowed, the path allowed to cross itself
  c.segment_max_m = 4.0;
  c.turn_min_deg = c.turn_max_deg = 150.0;
  c.half_width_min_m = c.half_width_max_m = 0.6;
  c.clearance_m = 0.55;
  c.path_separation_m = 0.0;
  c.people = 20;
  expectPromisesKept(c, false);
  c = withSeed(GeneratedKind::indoor, 3);
  c.turn_min_deg = c.turn_max_deg = 0.0;  // one straight corridor
  c.trees_per_100m = c.boxes_per_100m = 0.0;
  c.people = 0;
  c.opening_probability = 1.0;
  expectPromisesKept(c);
}

TEST(WorldGenerator, TheSameParametersGiveTheSameFileAndAnotherSeedAnotherWorld) {
  const WorldGeneratorConfig c = withSeed(GeneratedKind::outdoor, 7);
  EXPECT_EQ(generateWorld(c).yaml, generateWorld(c).yaml);
  EXPECT_NE(generateWorld(c).yaml, generateWorld(withSeed(GeneratedKind::outdoor, 8)).yaml);
  const std::string text = generateWorld(c).yaml;
  EXPECT_NE(text.find("# generate: {kind: outdoor, seed: 7, length_m: 80"), std::string::npos) << "the parameters are recorded in the file";
  // A value with more digits than the record keeps: the world is laid from the value as recorded, so the
  // record writes the same file again.
  WorldGeneratorConfig fine = c;
  fine.length_m = 80.000000001;
  EXPECT_EQ(generateWorld(fine).yaml, text);
}

TEST(WorldGenerator, EveryNumericParameterOutsideItsRangeIsRefusedByName) {
  const auto keys = numericKeys();
  ASSERT_GE(keys.size(), 15u) << "the reference rows were not parsed";
  ffi::test::TempDir dir;
  const auto file = dir / "generate.yaml";
  for (const KeyRange& k : keys) {
    for (const std::string value : {"0", "-1", ".nan", ".inf", "1e12"}) {
      std::ofstream(file) << "generate: {" << k.key << ": " << value << "}\n";
      std::string error;
      try {
        generateWorld(loadWorldGeneratorConfig(file));
      } catch (const std::exception& e) {
        error = e.what();
      }
      const double v = value == ".nan" ? NAN : value == ".inf" ? INFINITY : std::stod(value);
      const bool in_range = std::isfinite(v) && v >= k.min && v <= k.max;
      if (!in_range) {
        EXPECT_NE(error.find("generate." + k.key), std::string::npos) << k.key << " = " << value << " was not refused by name: '" << error << "'";
      } else if (!error.empty()) {
        EXPECT_NE(error.find(k.key), std::string::npos) << k.key << " = " << value << ": the refusal does not name the key: " << error;
      }
    }
  }
}

TEST(WorldGenerator, InconsistentOrImpossibleParametersAreRefusedWithWhatToChange) {
  WorldGeneratorConfig c = withSeed(GeneratedKind::outdoor, 1);
  c.segment_min_m = 30.0;
  EXPECT_NE(generationError(c).find("generate.segment_min_m = 30 is more than segment_max_m = 25"), std::string::npos) << generationError(c);
  c = withSeed(GeneratedKind::outdoor, 1);
  c.clearance_m = 3.0;
  EXPECT_NE(generationError(c).find("clearance_m"), std::string::npos) << generationError(c);
  c = withSeed(GeneratedKind::outdoor, 1);
  c.length_m = 500.0;
  c.segment_min_m = 2.0;
  c.segment_max_m = 5.0;
  c.path_separation_m = 100.0;
  EXPECT_NE(generationError(c).find("path_separation_m"), std::string::npos) << generationError(c);
  c = withSeed(GeneratedKind::outdoor, 1);
  c.length_m = 300.0;
  c.turn_min_deg = c.turn_max_deg = 0.0;  // a straight line always keeps apart: this one must succeed
  EXPECT_EQ(generationError(c), "");
  c.segment_min_m = c.segment_max_m = 10.0;  // hairpins: each straight ends 5 m from the one before
  c.turn_min_deg = c.turn_max_deg = 150.0;
  c.path_separation_m = 9.9;
  EXPECT_NE(generationError(c).find("turn_max_deg"), std::string::npos) << generationError(c);
  c = WorldGeneratorConfig::forKind(GeneratedKind::indoor);
  c.wall_height_min_m = c.wall_height_max_m = 1.5;
  EXPECT_NE(generationError(c).find("generate.wall_height_max_m"), std::string::npos) << generationError(c);
}

TEST(WorldGenerator, AConfigurationFileStartsFromItsKindsDefaultsAndRefusesUnknownKeys) {
  ffi::test::TempDir dir;
  const auto file = dir / "generate.yaml";
  std::ofstream(file) << "generate: {kind: indoor, seed: 4, people: 3}\n";
  const WorldGeneratorConfig c = loadWorldGeneratorConfig(file);
  EXPECT_EQ(c.kind, GeneratedKind::indoor);
  EXPECT_EQ(c.seed, 4);
  EXPECT_EQ(c.people, 3);
  EXPECT_DOUBLE_EQ(c.half_width_max_m, WorldGeneratorConfig::forKind(GeneratedKind::indoor).half_width_max_m);
  for (const char* bad : {"generate: {peeple: 3}\n", "generate: {kind: underwater}\n", "generat: {seed: 3}\n", "generate: {seed: 3}\nrepeat: {}\n"}) {
    std::ofstream(file) << bad;
    EXPECT_THROW(loadWorldGeneratorConfig(file), std::runtime_error) << bad;
  }
  std::ofstream(file) << "generate: {peeple: 3}\n";
  try {
    loadWorldGeneratorConfig(file);
    ADD_FAILURE() << "a misspelled key was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("peeple"), std::string::npos) << e.what();
  }
}

TEST(WorldGenerator, TheCommandWritesAWorldThatRendersAndKeepsAnExistingFile) {
  ffi::test::TempDir dir;
  const std::string out = (dir / "w.yaml").string();
  auto r = ffi::test::runCommand(std::string(FFI_SIM_EXE) + " generate -o " + out + " --kind indoor --seed 3 --json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary.at("kind"), "indoor");
  EXPECT_EQ(summary.at("seed"), 3);
  EXPECT_GE(summary.at("route_length_m").get<double>(), 35.0);
  EXPECT_NO_THROW(loadWorld(out, "dynamic"));
  r = ffi::test::runCommand(std::string(FFI_SIM_EXE) + " render " + out + " -o " + (dir / "render").string(), dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::ifstream before_stream(out);
  const std::string before((std::istreambuf_iterator<char>(before_stream)), std::istreambuf_iterator<char>());
  r = ffi::test::runCommand(std::string(FFI_SIM_EXE) + " generate -o " + out + " --seed 9", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  std::ifstream after_stream(out);
  EXPECT_EQ(before, std::string((std::istreambuf_iterator<char>(after_stream)), std::istreambuf_iterator<char>())) << "the existing file was changed";
  EXPECT_EQ(ffi::test::runCommand(std::string(FFI_SIM_EXE) + " generate -o " + out + " --seed 9 --force", dir.path()).exit_code, 0);
  std::ofstream(dir / "p.yaml") << "generate: {kind: indoor}\n";
  const std::string with_config = " --config " + (dir / "p.yaml").string();
  for (const std::string& bad : {std::string(" --kind underwater"), std::string(" --length nan"), std::string(" --length 5"), std::string(" --people -1"),
                                std::string(" --seed -3"), " --kind outdoor" + with_config}) {
    r = ffi::test::runCommand(std::string(FFI_SIM_EXE) + " generate -o " + (dir / "x.yaml").string() + bad, dir.path());
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.yaml")) << bad;
  }
}

TEST(WorldGenerator, TheCommittedGeneratedWorldsAreWhatTheGeneratorWritesToday) {
  const std::filesystem::path folder = std::filesystem::path(FFI_SOURCE_DIR) / "samples/worlds/generated";
  int checked = 0;
  ffi::test::TempDir dir;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find("# generate: ");
    ASSERT_NE(at, std::string::npos) << entry.path() << " records no parameters";
    const std::string parameters = text.substr(at + 2, text.find('\n', at) - at - 2);
    std::ofstream(dir / "p.yaml") << parameters << "\n";
    EXPECT_EQ(generateWorld(loadWorldGeneratorConfig(dir / "p.yaml")).yaml, text)
        << entry.path() << " differs from what the generator writes for its parameters: regenerate it (docs/simulator.md)";
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST(WorldGenerator, TheDocumentationListsEveryParameterAsTheCodeDefinesIt) {
  std::ifstream in(std::filesystem::path(FFI_SOURCE_DIR) / "docs/simulator.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream rows(worldGeneratorReference());
  int rows_checked = 0;
  for (std::string row; std::getline(rows, row); ++rows_checked) {
    EXPECT_NE(doc.find(row), std::string::npos) << "docs/simulator.md lacks (or has another version of) the row\n" << row;
  }
  EXPECT_GE(rows_checked, 15);
}
