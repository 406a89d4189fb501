// Malformed world files give a clear error naming the field; every sample world loads and renders.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>

#include "ffi/sim/scripted_operator.hpp"
#include "ffi/sim/simulation.hpp"
#include "ffi/sim/texture_bank.hpp"
#include "ffi/sim/world_loader.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

using namespace ffi::sim;

namespace {

const std::string kTextures = "textures: {grey: {kind: plain}}\n";
const std::string kWall = "walls: [{from: [0, 2], to: [10, 2], height: 2, texture: grey}]\n";
const std::string kPath = "teach_path: [[0, 0], [5, 0]]\n";

void expectWorldError(const std::string& yaml, const std::string& words) {
  try {
    loadWorldFromString(yaml, "bad.yaml");
    ADD_FAILURE() << "accepted:\n" << yaml;
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

std::vector<std::string> sampleWorlds() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(FFI_SOURCE_DIR) + "/samples/worlds")) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST(WorldLoader, MalformedFilesNameTheField) {
  expectWorldError(kTextures + kWall, "teach_path: missing");
  expectWorldError(kTextures + "walls: [{from: [0, 2], height: 2, texture: grey}]\n" + kPath, "walls[0].to: missing");
  expectWorldError(kTextures + "walls: [{from: [0, 2], to: [1, 2], texture: marble}]\n" + kPath,
                   "walls[0].texture: unknown texture 'marble' (defined: grey)");
  expectWorldError(kTextures + kPath, "walls: the plan is empty");
  expectWorldError(kTextures + "walls: [{from: [2, -1], to: [2, 1], texture: grey}]\n" + kPath,
                   "teach_path[0]: the path from this waypoint to the next crosses walls[0]");
  expectWorldError(kTextures + kWall + "pillars: [{centre: [3, 0], radius: 0.5, texture: grey}]\n" + kPath,
                   "runs through pillars[0]");
  expectWorldError(kTextures + "walls: [{from: [0, 2], to: [1, 2], height: -2, texture: grey}]\n" + kPath,
                   "walls[0].height: must be > 0");
  expectWorldError(kTextures + kWall + "boxes: [{centre: [1, 5], size: [1, -1], texture: grey}]\n" + kPath,
                   "boxes[0].size: must be > 0");
  expectWorldError(kTextures + kWall + kPath + "lidar: {range_min: 5, range_max: 2}\n", "lidar.range_max");
  expectWorldError(kTextures + kWall + kPath + "camera: {fx: abc}\n", "camera.fx: expected a number");
  expectWorldError("textures: {grey: {kind: velvet}}\n" + kWall + kPath, "textures.grey.kind: unknown texture kind 'velvet'");
  expectWorldError(kTextures + kWall + kPath + "agents: [{texture: grey}]\n", "agents[0].waypoints: missing");
  expectWorldError("- just\n- a list\n", "expected a map");
  EXPECT_THROW(loadWorld("/nonexistent/world.yaml"), WorldError);
  EXPECT_THROW(loadWorldFromString(kTextures + kWall + kPath, "w.yaml", "no-such-scenario"), WorldError);
}

// Issue 14's hostile probe: sensors no computer can simulate were accepted (1e9 LiDAR beams ran for
// minutes, 2e9 failed with a library message, a 1e9 Hz camera recorded thousands of frames in
// microseconds, a 100000-pixel camera took a gigabyte), and misspelled keys were skipped silently.
TEST(WorldLoader, ImpossibleSensorsAndMisspelledKeysAreRefusedByName) {
  const std::string world = kTextures + kWall + kPath;
  expectWorldError(world + "lidar: {beams: 1000000000}\n", "lidar.beams: must be within [1, 100000]");
  expectWorldError(world + "lidar: {beams: 2e9}\n", "lidar.beams: must be within");
  expectWorldError(world + "lidar: {beams: 90.5}\n", "lidar.beams: must be a whole number");
  expectWorldError(world + "lidar: {rate_hz: 1e9}\n", "lidar.rate_hz: must be within");
  expectWorldError(world + "lidar: {fov_deg: 7200}\n", "lidar.fov_deg: must be within");
  expectWorldError(world + "camera: {rate_hz: 1e9}\n", "camera.rate_hz: must be within [0.1, 200]");
  expectWorldError(world + "camera: {width: 100000, height: 100000}\n", "camera.width: must be within [16, 4096]");
  expectWorldError(world + "camera: {width: .nan}\n", "camera.width: must be a finite number");
  expectWorldError(world + "robot: {max_speed: 1e12}\n", "robot.max_speed: must be at most 20");
  expectWorldError(world + "camera: {widht: 640}\n", "camera.widht: unknown key");
  expectWorldError(world + "camerra: {width: 640}\n", "camerra: unknown key");
  expectWorldError(world + "lidar: {mount: {zz: 1}}\n", "lidar.mount.zz: unknown key");
  expectWorldError("textures: {grey: {kind: plain, colur: [1, 2, 3]}}\n" + kWall + kPath, "textures.grey.colur: unknown key");
  expectWorldError(kTextures + "walls: [{from: [0, 2], to: [10, 2], hieght: 2, texture: grey}]\n" + kPath, "walls[0].hieght: unknown key");
  EXPECT_NO_THROW(loadWorldFromString(world + "camera: {width: 320, height: 240, rate_hz: 30}\nlidar: {beams: 720}\n", "ok.yaml"));
}

// Found by fuzzing (scripts/fuzz.sh, world_file): a seed beyond 2^32 was cast to unsigned (undefined
// behaviour, caught by UBSan); a fractional or negative one was truncated silently.
TEST(WorldLoader, SeedsOutsideTheGeneratorsRangeAreRefusedByName) {
  expectWorldError("textures: {grey: {kind: plain, seed: 7.7e9}}\n" + kWall + kPath, "textures.grey.seed: must be within [0, 4.29497e+09]");
  expectWorldError("textures: {grey: {kind: plain, seed: -3}}\n" + kWall + kPath, "textures.grey.seed: must be within");
  expectWorldError("textures: {grey: {kind: plain, seed: 2.5}}\n" + kWall + kPath, "textures.grey.seed: must be a whole number");
  expectWorldError(kTextures + kWall + kPath + "seed: 1e300\n", "seed: must be within");
  EXPECT_EQ(loadWorldFromString("textures: {grey: {kind: plain, seed: 4294967295}}\n" + kWall + kPath, "ok.yaml").textures.front().seed, 4294967295u);
}

TEST(WorldLoader, TextureFileThatCannotBeReadIsAnError) {
  ffi::test::TempDir dir;
  const auto file = dir / "w.yaml";
  std::ofstream(file) << "textures: {photo: {file: missing.png}}\nwalls: [{from: [0, 2], to: [9, 2], texture: photo}]\n" << kPath;
  try {
    Simulation sim(loadWorld(file));
    ADD_FAILURE() << "loaded a missing texture file";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos) << e.what();
  }
  cv::imwrite((dir / "present.png").string(), cv::Mat(64, 64, CV_8UC3, cv::Scalar(10, 200, 30)));
  std::ofstream(file) << "textures: {photo: {file: present.png}}\nwalls: [{from: [0, 2], to: [9, 2], texture: photo}]\n" << kPath;
  EXPECT_NO_THROW(Simulation(loadWorld(file)));
}

TEST(SampleWorlds, EveryWorldAndScenarioLoadsAndRenders) {
  const auto worlds = sampleWorlds();
  ASSERT_GE(worlds.size(), 3u);
  ffi::test::TempDir dir;
  for (const auto& file : worlds) {
    std::vector<std::string> scenarios = worldScenarios(file);
    scenarios.insert(scenarios.begin(), "");
    for (const auto& scenario : scenarios) {
      const auto out = dir / (std::filesystem::path(file).stem().string() + "-" + scenario);
      const auto r = ffi::test::runCommand(std::string(FFI_SIM_EXE) + " render " + file + " -o " + out.string() +
                                               (scenario.empty() ? "" : " --scenario " + scenario), dir.path());
      EXPECT_EQ(r.exit_code, 0) << file << " " << scenario << ": " << r.err;
      for (const char* picture : {"topdown.png", "camera.png", "lidar.png"}) {
        const cv::Mat image = cv::imread((out / picture).string());
        EXPECT_FALSE(image.empty()) << file << " " << scenario << " " << picture;
      }
    }
  }
}

TEST(SampleWorlds, RoutesHaveTheLengthsOfThePaper) {
  const auto length = [](const World& w) {
    double l = 0.0;
    for (std::size_t i = 1; i < w.teach_path.size(); ++i) {
      l += std::hypot(w.teach_path[i].x - w.teach_path[i - 1].x, w.teach_path[i].y - w.teach_path[i - 1].y);
    }
    return l;
  };
  const std::string dir = std::string(FFI_SOURCE_DIR) + "/samples/worlds/";
  const double office = length(loadWorld(dir + "office.yaml"));
  EXPECT_GT(office, 25.0);
  EXPECT_LT(office, 35.0);
  for (const char* outdoor : {"campus_path1.yaml", "campus_path2.yaml"}) {
    const World w = loadWorld(dir + outdoor, "dynamic");
    EXPECT_GE(length(w), 80.0) << outdoor;
    EXPECT_LE(length(w), 150.0) << outdoor;
    EXPECT_FALSE(w.agents.empty()) << outdoor;
    EXPECT_TRUE(loadWorld(dir + outdoor, "static").agents.empty()) << outdoor;
  }
}

TEST(ScriptedOperator, DrivesTheOfficeTeachPathWithoutCollision) {
  const World world = loadWorld(std::string(FFI_SOURCE_DIR) + "/samples/worlds/office.yaml", "static");
  Simulation sim(world);
  ScriptedOperator op(world.teach_path);
  double max_deviation = 0.0;
  bool done = false;
  for (int step = 0; step < 20 * 200 && !done; ++step) {  // 200 s at 20 Hz
    const auto cmd = op.next(sim.truePose());
    done = cmd.done;
    sim.base().command(cmd.v, cmd.omega);
    sim.advanceTo(sim.time() + 0.05);
    double d = 1e9;
    for (std::size_t i = 0; i + 1 < world.teach_path.size(); ++i) {
      d = std::min(d, distanceToSegment({sim.truePose().x, sim.truePose().y}, world.teach_path[i], world.teach_path[i + 1]));
    }
    max_deviation = std::max(max_deviation, d);
  }
  EXPECT_TRUE(done);
  EXPECT_EQ(sim.collisions(), 0);
  const Vec2 end = world.teach_path.back();
  EXPECT_LT(std::hypot(sim.truePose().x - end.x, sim.truePose().y - end.y), 0.2);
  EXPECT_LT(max_deviation, 0.4);
  std::printf("[ info ] office teach drive: %.1f s simulated, max deviation %.2f m\n", sim.time(), max_deviation);
}

// A scenario changes the appearance, not the geometry: textures replaced by name (a season), the sky, the
// floor. Replacing a texture the world does not have is refused naming it.
TEST(WorldLoader, AScenarioReplacesTexturesSkyAndFloorByName) {
  const std::string yaml = "textures: {grey: {kind: plain, colour: [100, 100, 100]}, grass: {kind: foliage}}\n" + kWall + kPath +
                           "floor: {texture: grass}\nsky: {colour: [10, 20, 30]}\n"
                           "scenarios:\n  winter: {textures: {grey: {kind: plain, colour: [230, 230, 230]}}, sky: {colour: [200, 200, 200]}, "
                           "floor: {texture: grey}}\n  bad: {textures: {marble: {kind: plain}}}\n";
  const World summer = loadWorldFromString(yaml, "w.yaml");
  const World winter = loadWorldFromString(yaml, "w.yaml", "winter");
  const auto colour = [](const World& w, const std::string& name) {
    for (const auto& t : w.textures) {
      if (t.name == name) return t.colour;
    }
    return cv::Vec3b{};
  };
  EXPECT_EQ(colour(summer, "grey"), cv::Vec3b(100, 100, 100));
  EXPECT_EQ(colour(winter, "grey"), cv::Vec3b(230, 230, 230));
  EXPECT_EQ(winter.textures.size(), summer.textures.size());
  EXPECT_EQ(winter.walls.size(), summer.walls.size());
  EXPECT_EQ(winter.floor_texture, "grey");
  EXPECT_NE(winter.sky_colour, summer.sky_colour);
  try {
    loadWorldFromString(yaml, "w.yaml", "bad");
    ADD_FAILURE() << "replaced a texture the world does not have";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("scenarios.bad.textures.marble: no texture of that name"), std::string::npos) << e.what();
  }
}

// Photographs from the shared data folder ("shared:..."), never copied into the project: found through
// $FFI_SHARED_DIR; a missing one says what to set. shift_px rolls the image's columns (wrapping).
TEST(WorldLoader, SharedTexturesAreFoundThroughTheSharedFolderAndCanBeShifted) {
  ffi::test::TempDir dir;
  std::filesystem::create_directories(dir / "datasets");
  cv::Mat photo(4, 8, CV_8UC3);
  for (int c = 0; c < 8; ++c) photo.col(c).setTo(cv::Scalar(c * 10, 0, 0));
  cv::imwrite((dir / "datasets" / "photo.png").string(), photo);
  const char* before = std::getenv("FFI_SHARED_DIR");
  const std::string saved = before ? before : "";
  ::setenv("FFI_SHARED_DIR", dir.path().c_str(), 1);
  const std::string walls = "walls: [{from: [0, 2], to: [9, 2], texture: photo}]\n" + kPath;
  const World w = loadWorldFromString("textures: {photo: {file: 'shared:datasets/photo.png', shift_px: 3}}\n" + walls, "w.yaml");
  ASSERT_EQ(w.textures.size(), 1u);
  EXPECT_EQ(w.textures[0].file, (dir / "datasets" / "photo.png").string());
  const TextureBank bank(w);
  const cv::Mat& rolled = bank.at(0).image;
  EXPECT_EQ(rolled.at<cv::Vec3b>(0, 3)[0], 0);   // column 0 moved to 3
  EXPECT_EQ(rolled.at<cv::Vec3b>(0, 0)[0], 50);  // column 5 wrapped round to 0
  expectWorldError("textures: {photo: {file: 'shared:datasets/none.png'}}\n" + walls, "set FFI_SHARED_DIR");
  expectWorldError("textures: {photo: {kind: plain, shift_px: 3}}\n" + walls, "textures.photo.shift_px: only for kind: file");
  expectWorldError("textures: {photo: {file: 'shared:datasets/photo.png', shift_px: 2.5}}\n" + walls, "textures.photo.shift_px: must be a whole number");
  if (before) {
    ::setenv("FFI_SHARED_DIR", saved.c_str(), 1);
  } else {
    ::unsetenv("FFI_SHARED_DIR");
  }
}
