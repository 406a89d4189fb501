// ffi-map edit / stitch / diff on maps built from sessions recorded in the simulator.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <thread>

#include "ffi/mapformat/integrity.hpp"
#include "ffi/toolkit/map_builder.hpp"
#include "ffi/toolkit/map_diff.hpp"
#include "ffi/toolkit/map_editor.hpp"
#include "run_command.hpp"
#include "shared_fixture.hpp"
#include "sim_session.hpp"
#include "temp_dir.hpp"

using namespace ffi::toolkit;
using namespace ffi::mapformat;

namespace {

// Two sessions of the office route: "a" drives the corridor and turns, "b" continues from where "a"
// ended through the walkway. Built once for the whole suite.
class MapEditing : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(ffi::test::sharedFixture("office-two-segments", [](const std::filesystem::path& d) {
      const std::string world = std::string(FFI_SOURCE_DIR) + "/samples/worlds/office.yaml";
      // The teach path split in the middle of a straight, where a real operator would stop and go on.
      ffi::test::recordSimSession({world, "static", {{1.5, 1.5}, {15.5, 1.5}, {15.5, 5.0}}}, d / "a.ffisession");
      ffi::test::recordSimSession({world, "static", {{15.5, 5.0}, {15.5, 7.5}, {8.0, 7.5}, {8.0, 10.5}}}, d / "b.ffisession");
      MapBuildConfig config;
      config.vision.backend = ffi::vision::Backend::Orb;
      MapBuilder(config).build({d / "a.ffisession", d / "b.ffisession"}, d / "office.ffimap", false);
    }));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  // A fresh copy of the fixture map for one test.
  std::filesystem::path copy(const std::string& name) {
    const auto path = scratch_ / name;
    std::filesystem::copy_file(*dir_ / "office.ffimap", path);
    return path;
  }
  ffi::test::CommandResult ffiMap(const std::string& args) { return ffi::test::runCommand(std::string(FFI_MAP_EXE) + " " + args, scratch_.path()); }

  static std::filesystem::path* dir_;  // the shared fixture folder (read only)
  ffi::test::TempDir scratch_;
};
std::filesystem::path* MapEditing::dir_ = nullptr;

std::vector<KeyframeHeader> headersOf(const MapStore& map, const std::string& segment) {
  return map.keyframeHeaders(map.segment(segment)->id);
}

void expectCompleteChain(const MapStore& map, const std::string& segment) {
  const auto headers = headersOf(map, segment);
  const auto edges = map.edgesOfSegment(map.segment(segment)->id);
  std::size_t temporal = 0;
  for (const auto& e : edges) temporal += e.kind == EdgeKind::Temporal;
  EXPECT_EQ(temporal, headers.size() - 1) << segment;
  for (std::size_t i = 1; i < headers.size(); ++i) {
    const bool found = std::any_of(edges.begin(), edges.end(), [&](const Edge& e) {
      return e.kind == EdgeKind::Temporal && e.from_keyframe == headers[i - 1].id && e.to_keyframe == headers[i].id;
    });
    EXPECT_TRUE(found) << segment << ": no edge " << headers[i - 1].id << " -> " << headers[i].id;
  }
}

}  // namespace

TEST_F(MapEditing, StitchFindsAndVerifiesTheJunction) {
  const auto file = copy("stitch.ffimap");
  {
    auto map = MapStore::open(file, MapAccess::ReadWrite);
    ASSERT_EQ(map.segments().size(), 2u);
    MapEditor editor(map);
    const auto summary = editor.stitch("office", {"a", "b"});
    EXPECT_NE(summary.description.find("1 verified junction"), std::string::npos);
  }
  const auto map = MapStore::open(file);
  const auto route = map.route("office");
  ASSERT_TRUE(route);
  ASSERT_EQ(route->spans.size(), 2u);
  EXPECT_EQ(route->spans[0].segment_id, map.segment("a")->id);
  ASSERT_TRUE(route->spans[1].first_seq.has_value());
  EXPECT_LT(*route->spans[1].first_seq, 5);
  int junctions = 0;
  for (const auto& e : map.edges()) {
    if (e.kind != EdgeKind::Junction) continue;
    ++junctions;
    EXPECT_EQ(e.from_keyframe, headersOf(map, "a").back().id);
    EXPECT_GE(e.inliers, 40);
  }
  EXPECT_EQ(junctions, 1);
  EXPECT_EQ(map.history().back().command, "stitch");
  EXPECT_TRUE(checkIntegrity(file).ok());
  // A second route over the same junction shares its edge (it failed with a raw "UNIQUE constraint
  // failed" before); a segment that follows itself is refused.
  {
    auto writable = MapStore::open(file, MapAccess::ReadWrite);
    MapEditor editor(writable);
    EXPECT_NO_THROW(editor.stitch("office_again", {"a", "b"}));
    try {
      editor.stitch("loop", {"a", "a"});
      ADD_FAILURE() << "a route looping back on one segment was accepted";
    } catch (const ffi::toolkit::EditError& e) {
      EXPECT_NE(std::string(e.what()).find("follows itself"), std::string::npos) << e.what();
    }
  }
  const auto after = MapStore::open(file);
  EXPECT_EQ(after.routes().size(), 2u);
  int shared = 0;
  for (const auto& e : after.edges()) shared += e.kind == EdgeKind::Junction ? 1 : 0;
  EXPECT_EQ(shared, 1);
  EXPECT_TRUE(checkIntegrity(file).ok());
}

TEST_F(MapEditing, StitchRefusesSegmentsThatDoNotConnect) {
  const auto file = copy("bad-stitch.ffimap");
  const auto r = ffiMap("stitch " + file.string() + " --route back b a");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("segment 'b' does not connect to 'a'"), std::string::npos) << r.err;
  const auto unknown = ffiMap("stitch " + file.string() + " --route x a nowhere");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("no segment named 'nowhere'"), std::string::npos) << unknown.err;
  EXPECT_TRUE(MapStore::open(file).routes().empty());
  EXPECT_EQ(MapStore::open(file).history().size(), 1u);  // only the build
}

// Issue 14: stitch accepted segments in the wrong order when one segment's end looked like the other's
// start (the repeat then drove 9 m past the route). Here the look-alike is made perfect: the last
// keyframe of "b" gets the features of the first keyframe of "a", so "b" then "a" passes the junction
// test itself (the views are identical); the junction's neighbours do not match, and it is refused.
TEST_F(MapEditing, StitchRefusesAJunctionWhoseViewsOnlyLookAlike) {
  const auto file = copy("alike.ffimap");
  {
    const auto map = MapStore::open(file);
    const auto a0 = headersOf(map, "a").front().id, b_last = headersOf(map, "b").back().id;
    const std::string sql = "UPDATE keyframe_features SET (keypoints, scores, descriptor_encoding, descriptor_dim, descriptors) = "
                            "(SELECT keypoints, scores, descriptor_encoding, descriptor_dim, descriptors FROM keyframe_features WHERE keyframe_id = " +
                            std::to_string(a0) + ") WHERE keyframe_id = " + std::to_string(b_last) +
                            "; UPDATE keyframes SET feature_count = (SELECT feature_count FROM keyframes WHERE id = " + std::to_string(a0) +
                            ") WHERE id = " + std::to_string(b_last) + ";";
    std::ofstream(scratch_ / "alike.sql") << sql << "\n";
  }
  const auto w = ffi::test::runCommand("sqlite3 " + file.string() + " < " + (scratch_ / "alike.sql").string(), scratch_.path());
  ASSERT_EQ(w.exit_code, 0) << w.err;
  const auto r = ffiMap("stitch " + file.string() + " --route wrong b a");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("only look alike. Check the order of the segments"), std::string::npos) << r.err;
  EXPECT_TRUE(MapStore::open(file).routes().empty());
  // The right order still stitches, and the history records how well the neighbours agreed.
  const auto good = ffiMap("stitch " + file.string() + " --route right a b");
  ASSERT_EQ(good.exit_code, 0) << good.err;
  const auto history = MapStore::open(file).history().back();
  const auto junction = nlohmann::json::parse(history.parameters_json)["junctions"][0];
  EXPECT_GE(junction["approach_inliers"].get<int>(), 20) << history.parameters_json;
  EXPECT_GE(junction["onward_inliers"].get<int>(), 20) << history.parameters_json;
  std::printf("junction a -> b: %s\n", junction.dump().c_str());
}

TEST_F(MapEditing, SplitThenMergeGivesBackTheSameMap) {
  const auto file = copy("split.ffimap");
  const auto original = copy("original.ffimap");
  const int n = static_cast<int>(headersOf(MapStore::open(file), "a").size());
  ASSERT_GT(n, 6);
  auto r = ffiMap("edit " + file.string() + " split --segment a --at " + std::to_string(n / 2) + " --name a2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  {
    const auto map = MapStore::open(file);
    EXPECT_EQ(static_cast<int>(headersOf(map, "a").size()), n / 2);
    EXPECT_EQ(static_cast<int>(headersOf(map, "a2").size()), n - n / 2);
    EXPECT_EQ(headersOf(map, "a2").front().seq, 0);
    expectCompleteChain(map, "a");
    expectCompleteChain(map, "a2");
  }
  r = ffiMap("diff " + original.string() + " " + file.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("+ segment a2"), std::string::npos) << r.out;
  r = ffiMap("edit " + file.string() + " merge a a2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto map = MapStore::open(file);
  expectCompleteChain(map, "a");
  // The rejoined edge is recomputed from the stored features: same flow as the build computed.
  r = ffiMap("diff " + original.string() + " " + file.string());
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(map.history().size(), 3u);
  EXPECT_EQ(map.history()[1].command, "split");
  EXPECT_EQ(map.history()[2].command, "merge");
}

TEST_F(MapEditing, MergeRefusesSegmentsThatDoNotJoin) {
  const auto file = copy("merge.ffimap");
  const auto r = ffiMap("edit " + file.string() + " merge b a");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("do not match"), std::string::npos) << r.err;
  EXPECT_EQ(MapStore::open(file).segments().size(), 2u);
}

TEST_F(MapEditing, PruneTrimRenameAndTheirBadInput) {
  const auto file = copy("prune.ffimap");
  const auto before = headersOf(MapStore::open(file), "a");
  const std::string ids = std::to_string(before[2].id) + "," + std::to_string(before[4].id) + "-" + std::to_string(before[5].id);
  auto r = ffiMap("edit " + file.string() + " prune --keyframes " + ids);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("removed 3 keyframe(s)"), std::string::npos) << r.out;
  {
    const auto map = MapStore::open(file);
    EXPECT_EQ(headersOf(map, "a").size(), before.size() - 3);
    expectCompleteChain(map, "a");
  }
  EXPECT_EQ(ffiMap("edit " + file.string() + " prune --keyframes 7-3").exit_code, 2);          // empty range
  r = ffiMap("edit " + file.string() + " prune --keyframes 10-12,12-14");                       // overlapping
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("overlapping"), std::string::npos) << r.err;
  r = ffiMap("edit " + file.string() + " prune --keyframes 99999");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no keyframe with id 99999"), std::string::npos) << r.err;
  const auto all_b = headersOf(MapStore::open(file), "b");
  r = ffiMap("edit " + file.string() + " prune --keyframes " + std::to_string(all_b.front().id) + "-" + std::to_string(all_b.back().id));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("every keyframe of segment 'b'"), std::string::npos) << r.err;

  r = ffiMap("edit " + file.string() + " trim --segment b --head 1 --tail 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(headersOf(MapStore::open(file), "b").size(), all_b.size() - 3);
  EXPECT_EQ(ffiMap("edit " + file.string() + " trim --segment b").exit_code, 2);  // nothing to trim
  EXPECT_EQ(ffiMap("edit " + file.string() + " trim --segment b --head 500").exit_code, 2);

  EXPECT_EQ(ffiMap("edit " + file.string() + " rename b walkway").exit_code, 0);
  r = ffiMap("edit " + file.string() + " rename a walkway");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("already exists"), std::string::npos) << r.err;
  EXPECT_EQ(ffiMap("edit " + file.string() + " rename nope x").exit_code, 2);
  // Editing a session, or a file that is not there.
  r = ffiMap("edit " + (*dir_ / "a.ffisession").string() + " rename a b");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a map"), std::string::npos) << r.err;
  EXPECT_EQ(ffiMap("edit " + (scratch_ / "missing.ffimap").string() + " rename a b").exit_code, 2);

  const auto map = MapStore::open(file);
  std::vector<std::string> commands;
  for (const auto& h : map.history()) commands.push_back(h.command);
  EXPECT_EQ(commands, (std::vector<std::string>{"build", "prune", "trim", "rename"}));
  EXPECT_TRUE(checkIntegrity(file).ok());
}

TEST_F(MapEditing, RedundantKeyframesArePrunedKeepingTheEnds) {
  const auto file = copy("redundant.ffimap");
  const auto before = headersOf(MapStore::open(file), "a");
  auto map = MapStore::open(file, MapAccess::ReadWrite);
  EditConfig config;
  config.redundant_min_inliers = 100;
  config.redundant_max_flow_px = 40.0;
  const auto summary = MapEditor(map, config).pruneRedundant("a");
  const auto after = headersOf(map, "a");
  EXPECT_GT(summary.keyframes_removed, 0);
  EXPECT_EQ(after.size() + static_cast<std::size_t>(summary.keyframes_removed), before.size());
  EXPECT_EQ(after.front().id, before.front().id);
  EXPECT_EQ(after.back().id, before.back().id);
  expectCompleteChain(map, "a");
  for (const auto& e : map.edgesOfSegment(map.segment("a")->id)) EXPECT_GE(e.inliers, 100);
}

TEST_F(MapEditing, AnEditKilledHalfWayLeavesTheMapAsItWas) {
  const auto file = copy("killed.ffimap");
  const auto before = MapStore::open(file).keyframeCount();
  int killed = 0, completed = 0;
  // The redundant-keyframe pass recomputes many flows; kill it at different moments.
  for (int delay_ms : {40, 80, 160}) {
    const pid_t pid = fork();
    if (pid == 0) {
      execl(FFI_MAP_EXE, FFI_MAP_EXE, "edit", file.c_str(), "prune", "--redundant", "--segment", "a", static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    const auto report = checkIntegrity(file);
    ASSERT_TRUE(report.ok()) << report.problems.front().message;
    const auto map = MapStore::open(file);
    if (WIFSIGNALED(status)) {
      ++killed;
      EXPECT_EQ(map.keyframeCount(), before) << "killed after " << delay_ms << " ms";
      EXPECT_EQ(map.history().size(), 1u);
    } else {
      ++completed;  // finished before the kill: then it must have landed whole
      EXPECT_EQ(map.history().back().command, "prune");
      break;
    }
  }
  EXPECT_GT(killed, 0) << "the edit always finished before the kill; the test proved nothing";
}

TEST_F(MapEditing, BuildEditStitchAndDiffAgainstTheExpectedMap) {
  // The result: edits through the library.
  const auto result = copy("result.ffimap");
  {
    auto map = MapStore::open(result, MapAccess::ReadWrite);
    MapEditor editor(map);
    editor.prune({headersOf(map, "a")[3].id});
    editor.rename("b", "walkway");
    editor.stitch("office", {"a", "walkway"});
  }
  // The expected map: built again from the same sessions, the same edits through the command line.
  const auto expected = scratch_ / "expected.ffimap";
  auto r = ffiMap("build " + (*dir_ / "a.ffisession").string() + " " + (*dir_ / "b.ffisession").string() + " -o " +
                  expected.string() + " --features orb");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto id = headersOf(MapStore::open(expected), "a")[3].id;
  ASSERT_EQ(ffiMap("edit " + expected.string() + " prune --keyframes " + std::to_string(id)).exit_code, 0);
  ASSERT_EQ(ffiMap("edit " + expected.string() + " rename b walkway").exit_code, 0);
  ASSERT_EQ(ffiMap("stitch " + expected.string() + " --route office a walkway").exit_code, 0);
  r = ffiMap("diff " + result.string() + " " + expected.string() + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["same"].get<bool>());
  // Against the unedited map, diff lists what the edits changed.
  r = ffiMap("diff " + (*dir_ / "office.ffimap").string() + " " + result.string() + " --json");
  EXPECT_EQ(r.exit_code, 1);
  const auto j = nlohmann::json::parse(r.out);
  std::set<std::string> kinds;
  for (const auto& d : j["differences"]) kinds.insert(d["what"].get<std::string>() + " " + d["change"].get<std::string>());
  EXPECT_TRUE(kinds.count("keyframe removed")) << r.out;
  EXPECT_TRUE(kinds.count("segment added")) << r.out;   // walkway
  EXPECT_TRUE(kinds.count("segment removed")) << r.out; // b
  EXPECT_TRUE(kinds.count("route added")) << r.out;
  EXPECT_EQ(ffiMap("diff " + result.string() + " " + (scratch_ / "none.ffimap").string()).exit_code, 2);
}
