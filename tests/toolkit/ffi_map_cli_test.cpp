// ffi-map as users run it: help, exit codes and messages for good and bad input.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "run_command.hpp"
#include "synthetic_images.hpp"
#include "temp_dir.hpp"

using ffi::test::runCommand;
using ffi::test::TempDir;

namespace {

const std::string kFfiMap = FFI_MAP_EXE;
const std::string kSample = FFI_SAMPLE_SESSION_EXE;

class FfiMapCli : public ::testing::Test {
 protected:
  ffi::test::CommandResult run(const std::string& args) { return runCommand(kFfiMap + " " + args, dir_.path()); }
  std::string path(const std::string& name) { return (dir_ / name).string(); }
  std::string makeSession(const std::string& name, int frames = 30) {
    const auto r = runCommand(kSample + " --frames " + std::to_string(frames) + " -o " + path(name), dir_.path());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return path(name);
  }
  std::string makeMap(const std::string& name) {
    const auto session = makeSession(name + ".ffisession");
    const auto r = run("build " + session + " -o " + path(name) + " --features orb");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return path(name);
  }
  TempDir dir_;
};

}  // namespace

TEST_F(FfiMapCli, EveryCommandHasHelp) {
  for (const char* command : {"", "build", "inspect", "report", "edit", "stitch", "diff", "check", "match", "config", "telemetry", "upgrade"}) {
    const auto r = run(std::string(command) + " --help");
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << command;
  }
  EXPECT_EQ(run("").exit_code, 2);          // a subcommand is required
  EXPECT_EQ(run("frobnicate").exit_code, 2);
}

TEST_F(FfiMapCli, BuildInspectCheckRoundTrip) {
  const auto session = makeSession("teach.ffisession", 40);
  auto r = run("build " + session + " -o " + path("route.ffimap") + " --features orb");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("keyframes in 1 segment"), std::string::npos) << r.out;

  r = run("inspect " + path("route.ffimap") + " --json --keyframes");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "map");
  EXPECT_EQ(j["features"]["backend"], "orb");
  ASSERT_EQ(j["segments"].size(), 1u);
  EXPECT_EQ(j["segments"][0]["name"], "teach");
  EXPECT_EQ(j["segments"][0]["keyframe_table"].size(), j["keyframes"].get<std::size_t>());

  r = run("inspect " + session);  // a session is described, with the hint to build it
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("40 frames"), std::string::npos) << r.out;

  r = run("check " + path("route.ffimap"));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find(": ok (map"), std::string::npos);
}

TEST_F(FfiMapCli, BadInputGivesExitCodesAndMessages) {
  const auto map = makeMap("m.ffimap");
  // A map given where a session is expected.
  auto r = run("build " + map + " -o " + path("x.ffimap"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is an ffi-vtr map, not a session"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("x.ffimap")));
  // Missing files.
  r = run("inspect " + path("nope.ffimap"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  EXPECT_EQ(run("check " + path("nope.ffimap")).exit_code, 2);
  // A truncated map: check says so with exit 1, inspect refuses with exit 2.
  std::filesystem::copy_file(map, path("cut.ffimap"));
  std::filesystem::resize_file(path("cut.ffimap"), std::filesystem::file_size(map) / 2);
  r = run("check " + path("cut.ffimap"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("truncated"), std::string::npos) << r.out;
  r = run("check --json " + path("cut.ffimap"));
  EXPECT_FALSE(nlohmann::json::parse(r.out)["ok"].get<bool>());
  r = run("inspect " + path("cut.ffimap"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  // Overwriting needs --force.
  const auto session = makeSession("s.ffisession", 10);
  r = run("build " + session + " -o " + map + " --features orb");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("refusing to overwrite"), std::string::npos) << r.err;
  // A configuration with a typo.
  std::ofstream(path("bad.yaml")) << "build:\n  keyframes:\n    min_inlier: 3\n";
  r = run("build " + session + " -o " + path("y.ffimap") + " --config " + path("bad.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown key(s): min_inlier"), std::string::npos) << r.err;
  // XFeat asked for explicitly with a model that does not exist.
  r = run("build " + session + " -o " + path("z.ffimap") + " --features xfeat --model " + path("none.onnx"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("XFeat model not found"), std::string::npos) << r.err;
}

TEST_F(FfiMapCli, MatchPrintsFlowAndDrawsAndReadsPairs) {
  const cv::Mat scene = ffi::test::texturedScene({900, 520}, 3);
  cv::imwrite(path("a.png"), ffi::test::window(scene, 100));
  cv::imwrite(path("b.png"), ffi::test::window(scene, 120));
  cv::imwrite(path("black.png"), cv::Mat::zeros(480, 640, CV_8UC1));
  auto r = run("match " + path("a.png") + " " + path("b.png") + " --features orb --json --draw " + path("m.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["flow"].get<double>(), 20.0, 1.0);
  EXPECT_GT(j["inliers"].get<int>(), 50);
  EXPECT_FALSE(cv::imread(path("m.png")).empty());

  std::ofstream(path("pairs.txt")) << path("a.png") << " " << path("b.png") << "\n"
                                   << "# a comment\n\n"
                                   << path("a.png") << " " << path("black.png") << "\n"
                                   << path("a.png") << " " << path("missing.png") << "\n";
  r = run("match --pairs " + path("pairs.txt") + " --json --features orb");
  EXPECT_EQ(r.exit_code, 1);  // one pair failed
  std::istringstream lines(r.out);
  std::vector<nlohmann::json> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_NEAR(rows[0]["flow"].get<double>(), 20.0, 1.0);
  EXPECT_TRUE(rows[1]["flow"].is_null());  // black image: no features, no flow, no error
  EXPECT_EQ(rows[1]["inliers"], 0);
  EXPECT_FALSE(rows[1].contains("error"));
  EXPECT_TRUE(rows[2]["flow"].is_null());
  EXPECT_NE(rows[2]["error"].get<std::string>().find("missing.png"), std::string::npos);

  r = run("match " + path("a.png") + " " + path("missing.png") + " --features orb");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot read the image"), std::string::npos) << r.err;
}

// An output that names one of its own inputs is refused before anything is written, even with --force
// (issue 14: `build S -o S --force` replaced the recording with its map, `report M -o M` the map with
// HTML); also through another spelling of the same path and through a hard link.
TEST_F(FfiMapCli, AnOutputThatIsItsOwnInputIsRefusedAndTheInputIsKept) {
  const auto session = makeSession("s.ffisession", 12);
  const auto map = makeMap("m.ffimap");
  const auto session_bytes = std::filesystem::file_size(session), map_bytes = std::filesystem::file_size(map);
  std::filesystem::create_hard_link(session, path("link.ffisession"));
  for (const std::string& output : {session, dir_.path().string() + "/./s.ffisession", path("link.ffisession")}) {
    const auto r = run("build " + session + " -o " + output + " --force --features orb");
    EXPECT_EQ(r.exit_code, 2) << output;
    EXPECT_NE(r.err.find("is also an input session"), std::string::npos) << r.err;
  }
  auto r = run("report " + map + " -o " + map);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is the map itself"), std::string::npos) << r.err;
  EXPECT_EQ(std::filesystem::file_size(session), session_bytes);
  EXPECT_EQ(std::filesystem::file_size(map), map_bytes);
  EXPECT_EQ(run("inspect " + session).exit_code, 0);
  r = run("check " + map);
  EXPECT_EQ(r.exit_code, 0) << r.out;
}

// A finished map is left without -wal/-shm files, reads in a folder nobody may write (a read-only
// mount), and readers leave nothing behind that would lock its owner out of editing.
TEST_F(FfiMapCli, AFinishedMapReadsFromAReadOnlyFolderAndReadersLeaveNoFiles) {
  const auto map = makeMap("m.ffimap");
  EXPECT_FALSE(std::filesystem::exists(map + "-wal"));
  EXPECT_FALSE(std::filesystem::exists(map + "-shm"));
  auto r = run("inspect " + map + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(map + "-wal")) << "inspect left a -wal file";
  EXPECT_FALSE(std::filesystem::exists(map + "-shm")) << "inspect left a -shm file";
  r = run("edit " + map + " rename m.ffimap renamed");  // the segment is named after its session, m.ffimap.ffisession
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(map + "-wal")) << "an edit left the map in WAL mode";

  // A read-only folder. Root ignores permissions, so the test drops to `nobody` where it runs as root
  // (CI does), and runs as the user otherwise.
  std::filesystem::create_directory(path("ro"));
  std::filesystem::copy_file(map, path("ro/m.ffimap"));
  std::filesystem::permissions(path("ro"), std::filesystem::perms::owner_write | std::filesystem::perms::group_write | std::filesystem::perms::others_write,
                               std::filesystem::perm_options::remove);
  std::filesystem::permissions(dir_.path(), std::filesystem::perms::others_exec | std::filesystem::perms::others_read, std::filesystem::perm_options::add);
  std::string as_user, ffi_map = kFfiMap;
  if (geteuid() == 0) {  // `nobody` may not reach the build folder (CI clones into a private one): a copy
    as_user = "setpriv --reuid=nobody --regid=nogroup --clear-groups ";
    ffi_map = path("ffi-map");
    std::filesystem::copy_file(kFfiMap, ffi_map);
  }
  for (const std::string command : {"inspect ", "check "}) {
    r = runCommand(as_user + ffi_map + " " + command + path("ro/m.ffimap"), dir_.path());
    EXPECT_EQ(r.exit_code, 0) << command << r.out << r.err;
  }
  // And a map still in WAL mode (written by an older build, or while another process had it open).
  std::filesystem::permissions(path("ro"), std::filesystem::perms::owner_write, std::filesystem::perm_options::add);
  {
    std::filesystem::copy_file(map, path("ro/wal.ffimap"));
    const auto w = runCommand("sqlite3 " + path("ro/wal.ffimap") + " 'PRAGMA journal_mode = WAL;'", dir_.path());
    ASSERT_EQ(w.exit_code, 0) << w.err;
  }
  std::filesystem::permissions(path("ro"), std::filesystem::perms::owner_write, std::filesystem::perm_options::remove);
  r = runCommand(as_user + ffi_map + " inspect " + path("ro/wal.ffimap"), dir_.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::filesystem::permissions(path("ro"), std::filesystem::perms::owner_write, std::filesystem::perm_options::add);  // so the folder can be removed
}

// `check` finds everything another command would refuse (issue 14: it said "ok" to maps that inspect,
// report and repeat refused): each damage below, made with the sqlite3 shell on a copy of a good map,
// is reported with exit 1, naming what is wrong.
TEST_F(FfiMapCli, CheckFindsWhatEveryReaderRefuses) {
  const auto map = makeMap("good.ffimap");
  ASSERT_EQ(run("check " + map).exit_code, 0);
  const std::string first_keyframe = "(SELECT min(id) FROM keyframes)", first_segment = "(SELECT min(id) FROM segments)";
  const std::vector<std::pair<std::string, std::string>> damages{
      {"UPDATE keyframes SET gt_x = 1.0, gt_y = NULL, gt_theta = 0.0 WHERE id = " + first_keyframe, "partial ground-truth pose"},
      {"UPDATE meta SET value = 'superpoint' WHERE key = 'feature_backend'", "not a feature backend of this build"},
      {"INSERT OR REPLACE INTO meta (key, value) VALUES ('camera_intrinsics', "
       "'{\"cx\":320.0,\"cy\":240.0,\"distortion\":[],\"fx\":0.0,\"fy\":500.0,\"height\":480,\"width\":640}')",
       "camera_intrinsics"},
      {"INSERT OR REPLACE INTO meta (key, value) VALUES ('camera_intrinsics', 'not json')", "meta"},
      // A width no int holds was cast as it was (undefined behaviour; the JSON readers were fuzzed).
      {"INSERT OR REPLACE INTO meta (key, value) VALUES ('camera_intrinsics', "
       "'{\"cx\":320.0,\"cy\":240.0,\"distortion\":[],\"fx\":500.0,\"fy\":500.0,\"height\":480,\"width\":1e55}')",
       "width 1e+55 is not a whole number of pixels"},
      {"UPDATE keyframe_features SET keypoints = X'0000C07F' || substr(keypoints, 5) WHERE keyframe_id = " + first_keyframe, "keyframe"},
      {"INSERT INTO routes (id, name, created_utc) VALUES (50, 'back', '2026-12-17T00:00:00Z'); "
       "INSERT INTO route_spans VALUES (50, 0, " + first_segment + ", 5, 2)",
       "runs backwards"},
      {"INSERT INTO routes (id, name, created_utc) VALUES (51, 'loop', '2026-12-17T00:00:00Z'); "
       "INSERT INTO route_spans VALUES (51, 0, " + first_segment + ", NULL, NULL); INSERT INTO route_spans VALUES (51, 1, " + first_segment + ", NULL, NULL)",
       "loops back"},
  };
  for (std::size_t i = 0; i < damages.size(); ++i) {
    const auto copy = path("damaged" + std::to_string(i) + ".ffimap");
    std::filesystem::copy_file(map, copy);
    std::ofstream(path("damage.sql")) << damages[i].first << ";\n";
    const auto w = runCommand("sqlite3 " + copy + " < " + path("damage.sql"), dir_.path());
    ASSERT_EQ(w.exit_code, 0) << damages[i].first << ": " << w.err;
    const auto r = run("check " + copy);
    EXPECT_EQ(r.exit_code, 1) << damages[i].first << ": " << r.out << r.err;
    EXPECT_NE(r.out.find(damages[i].second), std::string::npos) << damages[i].first << ": " << r.out;
  }
}

// File names need not be UTF-8 (Linux allows any bytes but '/' and NUL): `build --json` and `inspect
// --json` aborted with a JSON library message on such a name; the bytes are now replaced in the JSON.
TEST_F(FfiMapCli, FileNamesThatAreNotUtf8AreReportedNotFatal) {
  const auto session = makeSession("s.ffisession", 12);
  const std::string odd = path("caf\xe9-\xff.ffisession"), odd_map = path("caf\xe9-\xff.ffimap");
  std::filesystem::copy_file(session, odd);
  auto r = run("build '" + odd + "' -o '" + odd_map + "' --features orb --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::accept(r.out)) << r.out;
  r = run("inspect '" + odd_map + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::accept(r.out)) << r.out;
}

// A map of schema 1 (tests/data/schema1_orb.ffimap, written by the last build that wrote schema 1):
// readers refuse it naming `ffi-map upgrade`, which migrates it in place; a second upgrade has nothing
// to do; the migrated map reads everywhere and its history says what happened.
TEST_F(FfiMapCli, UpgradeMigratesASchema1MapInPlace) {
  const auto map = path("old.ffimap");
  std::filesystem::copy_file(std::filesystem::path(FFI_SOURCE_DIR) / "tests" / "data" / "schema1_orb.ffimap", map);
  auto r = run("inspect " + map);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ffi-map upgrade " + map), std::string::npos) << r.err;
  r = run("check " + map);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("ffi-map upgrade"), std::string::npos) << r.out;

  r = run("upgrade " + map + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["from_schema"], 1);
  EXPECT_EQ(j["schema"], 2);
  EXPECT_EQ(j["migrated"], true);
  r = run("upgrade " + map);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("nothing to do"), std::string::npos) << r.out;

  r = run("check " + map);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  r = run("inspect " + map + " --json --keyframes");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto inspected = nlohmann::json::parse(r.out);
  EXPECT_EQ(inspected["segments"][0]["keyframe_table"][0]["next_flow_statistic"], "mode");
  EXPECT_EQ(inspected["edits"], 3);  // build and stitch by the old build, then the upgrade

  // Not a map or session: refused, exit 2.
  std::ofstream(path("notes.txt")) << "hello";
  EXPECT_EQ(run("upgrade " + path("notes.txt")).exit_code, 2);
}
