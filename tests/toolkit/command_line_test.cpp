// Every executable as a careless or hostile user runs it: bad usage is exit 2 with a message that names
// the option (docs/cli.md), never CLI11's own codes (104 to 114), and a number outside its range, NaN or
// infinity is refused rather than silently ignored. Then ffi-repeat's refusals of a map it cannot drive
// safely: an unknown feature backend, another XFeat model, a damaged keyframe anywhere on the route (all
// before anything moves or is written).

#include <gtest/gtest.h>

#include <fstream>

#include "run_command.hpp"
#include "temp_dir.hpp"

using ffi::test::runCommand;

namespace {

struct Usage {
  std::string args, names;  // command line after the executable; what the message must name
};

void expectUsageError(const std::string& exe, const std::vector<Usage>& cases, const ffi::test::TempDir& dir) {
  for (const Usage& u : cases) {
    const auto r = runCommand(exe + " " + u.args, dir.path());
    EXPECT_EQ(r.exit_code, 2) << exe << " " << u.args << ": " << r.err;
    EXPECT_NE((r.err + r.out).find(u.names), std::string::npos) << exe << " " << u.args << ": " << r.err;
  }
}

std::string world() { return std::string(FFI_SOURCE_DIR) + "/samples/worlds/office.yaml"; }

}  // namespace

TEST(CommandLine, BadUsageIsExit2NamingTheOptionInEveryExecutable) {
  ffi::test::TempDir dir;
  const std::string map = (dir / "none.ffimap").string(), out = " -o " + (dir / "out").string();
  const std::string repeat = std::string(FFI_REPEAT_EXE) + " --map " + map + " --world " + world() + out;
  expectUsageError(FFI_REPEAT_EXE, {{"--bogus", "--bogus"}, {"--seed abc", "--seed"}}, dir);
  expectUsageError(repeat, {{"--start-offset 0 1e9", "--start-offset"},
                            {"--start-offset nan 0", "--start-offset"},
                            {"--start-offset 100 0", "--start-offset"},
                            {"--start-offset 1", "--start-offset"},
                            {"--camera-stops-at -1", "--camera-stops-at"},
                            {"--camera-stops-at nan", "--camera-stops-at"},
                            {"--lidar-stops-at -5", "--lidar-stops-at"},
                            {"--replay-rate -1", "--replay-rate"},
                            {"--replay-rate nan", "--replay-rate"},
                            {"--extra-latency inf", "--extra-latency"},
                            {"--compute-slowdown 0", "--compute-slowdown"},
                            {"--agent-delay -1", "--agent-delay"},
                            {"--agent-delay nan", "--agent-delay"}},
                   dir);
  EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "a refused command line wrote output";
  const std::string teach = std::string(FFI_TEACH_EXE) + " --world " + world() + " -o " + (dir / "t.ffisession").string();
  expectUsageError(FFI_TEACH_EXE, {{"--bogus", "--bogus"}}, dir);
  expectUsageError(teach, {{"--max-duration 0", "--max-duration"},
                           {"--max-duration -5", "--max-duration"},
                           {"--max-duration nan", "--max-duration"},
                           {"--camera-rate 0", "--camera-rate"},
                           {"--camera-rate nan", "--camera-rate"},
                           {"--camera-rate -3", "--camera-rate"}},
                   dir);
  EXPECT_FALSE(std::filesystem::exists(dir / "t.ffisession")) << "a refused command line recorded a session";
  expectUsageError(FFI_SIM_EXE, {{"--bogus", "subcommand is required"}, {"render " + world() + " --bogus", "--bogus"}, {"render " + world() + " --time nan", "--time"}, {"render " + world() + " --pose 0 nan 0", "--pose"}},
                   dir);
  expectUsageError(FFI_MAP_EXE, {{"stitch " + map + " --route r a b --min-inliers 0", "--min-inliers"}}, dir);
#ifdef FFI_SIM_ROS_EXE
  expectUsageError(FFI_SIM_ROS_EXE, {{"--world " + world() + " --bogus", "--bogus"}, {"--world " + world() + " --camera-rate 0", "--camera-rate"}}, dir);
#endif
  // --help is still exit 0.
  for (const std::string exe : {FFI_REPEAT_EXE, FFI_TEACH_EXE, FFI_SIM_EXE}) EXPECT_EQ(runCommand(exe + " --help", dir.path()).exit_code, 0) << exe;
}

namespace {

// A small map made with ORB from a sample session, and ffi-repeat run on it in shadow mode (replaying the
// same session: nothing is commanded, and the run starts at once).
class RepeatRefusals : public ::testing::Test {
 protected:
  void SetUp() override {
    session_ = (dir_ / "s.ffisession").string();
    map_ = (dir_ / "m.ffimap").string();
    auto r = runCommand(std::string(FFI_SAMPLE_SESSION_EXE) + " --frames 30 -o " + session_, dir_.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = runCommand(std::string(FFI_MAP_EXE) + " build " + session_ + " -o " + map_ + " --features orb", dir_.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  ffi::test::CommandResult repeat(const std::string& map) {
    return runCommand(std::string(FFI_REPEAT_EXE) + " --map " + map + " --replay " + session_ + " --no-lidar -o " + (dir_ / "out").string(), dir_.path());
  }
  void sql(const std::string& file, const std::string& statement) {
    const auto r = runCommand("sqlite3 " + file + " \"" + statement + "\"", dir_.path());
    ASSERT_EQ(r.exit_code, 0) << statement << ": " << r.err;
  }
  ffi::test::TempDir dir_;
  std::string session_, map_;
};

}  // namespace

TEST_F(RepeatRefusals, TheUntouchedMapRepeatsInShadowMode) {
  const auto r = repeat(map_);
  EXPECT_EQ(r.exit_code, 0) << r.err;  // the refusals below are not refusals of everything
}

TEST_F(RepeatRefusals, AMapWithAnUnknownFeatureBackendIsRefused) {
  for (const std::string backend : {"superpoint", ""}) {
    const auto copy = (dir_ / (backend.empty() ? "empty.ffimap" : "superpoint.ffimap")).string();
    std::filesystem::copy_file(map_, copy);
    sql(copy, "UPDATE meta SET value = '" + backend + "' WHERE key = 'feature_backend'");
    const auto r = repeat(copy);
    EXPECT_EQ(r.exit_code, 2) << "backend '" << backend << "': " << r.err;
    EXPECT_NE(r.err.find("which this build cannot extract"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_ / "out")) << "a refused map left output";
  }
}

TEST_F(RepeatRefusals, ADamagedKeyframeAnywhereOnTheRouteIsRefusedBeforeTheFirstCommand) {
  const auto copy = (dir_ / "cut.ffimap").string();
  std::filesystem::copy_file(map_, copy);
  // The last keyframe's descriptors cut short: the loop would reach it only at the end of the route.
  sql(copy, "UPDATE keyframe_features SET descriptors = substr(descriptors, 1, 100) WHERE keyframe_id = (SELECT max(id) FROM keyframes)");
  const auto r = repeat(copy);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("keyframe"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "telemetry.jsonl")) << "the repeat started on a damaged map";
}

TEST_F(RepeatRefusals, AMapBuiltWithAnotherModelIsRefused) {
  const auto copy = (dir_ / "model.ffimap").string();
  std::filesystem::copy_file(map_, copy);
  sql(copy, "UPDATE meta SET value = '004805831a50b73bd6c2605913508d65b938a690' WHERE key = 'feature_model_sha256'");
  const auto r = repeat(copy);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("descriptors of different models do not match"), std::string::npos) << r.err;
}
