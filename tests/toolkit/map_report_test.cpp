// ffi-map report renders in a real browser (Debian's headless Chromium) without errors; inspect --plot
// writes the flow picture.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <sstream>

#include "ffi/mapformat/map_store.hpp"
#include "ffi/toolkit/map_review.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

using ffi::test::runCommand;

namespace {

class MapReport : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"one", "two"}) {
      const auto session = (dir_ / (std::string(name) + ".ffisession")).string();
      ASSERT_EQ(runCommand(std::string(FFI_SAMPLE_SESSION_EXE) + " --frames 40 -o " + session, dir_.path()).exit_code, 0);
      sessions_ += session + " ";
    }
    const auto r = ffiMap("build " + sessions_ + "-o " + map() + " --features orb");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  ffi::test::CommandResult ffiMap(const std::string& args) { return runCommand(std::string(FFI_MAP_EXE) + " " + args, dir_.path()); }
  std::string map() const { return (dir_ / "two.ffimap").string(); }
  ffi::test::TempDir dir_;
  std::string sessions_;
};

}  // namespace

TEST_F(MapReport, RendersInHeadlessChromiumWithEveryImage) {
  const auto html = (dir_ / "report.html").string();
  auto r = ffiMap("report " + map() + " -o " + html);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(html);
  std::stringstream text;
  text << in.rdbuf();
  const std::string page = text.str();
  EXPECT_NE(page.find("<h2>Warnings</h2>"), std::string::npos);
  EXPECT_NE(page.find("unconnected"), std::string::npos);  // two segments, no route
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);   // self-contained: nothing to fetch

  if (!std::filesystem::exists("/usr/bin/chromium")) GTEST_SKIP() << "chromium is not installed (scripts/install-deps.sh installs it)";
  const std::string profile = (dir_ / "chromium-profile").string();
  r = runCommand("/usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                 "--disable-background-networking --disable-component-update --disable-sync --enable-logging=stderr "
                 "--user-data-dir=" + profile + " --virtual-time-budget=10000 --dump-dom file://" + html,
                 dir_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto body = r.out.find("<body");
  ASSERT_NE(body, std::string::npos) << r.out.substr(0, 500);
  const std::string tag = r.out.substr(body, r.out.find('>', body) - body);
  EXPECT_NE(tag.find("data-rendered=\"ok\""), std::string::npos) << tag;  // the page's script ran after load
  const auto images = tag.find("data-images=\"");
  ASSERT_NE(images, std::string::npos) << tag;
  const std::string counts = tag.substr(images + 13, tag.find('"', images + 13) - images - 13);
  const auto slash = counts.find('/');
  EXPECT_EQ(counts.substr(0, slash), counts.substr(slash + 1)) << "images that did not decode: " << counts;
  EXPECT_GT(std::stoi(counts.substr(slash + 1)), 5);
  EXPECT_EQ(r.err.find("Uncaught"), std::string::npos) << r.err;  // no script errors on the console
}

TEST_F(MapReport, InspectPlotAndWarnings) {
  const auto png = (dir_ / "plot.png").string();
  ASSERT_EQ(ffiMap("inspect " + map() + " --plot " + png).exit_code, 0);
  const cv::Mat plot = cv::imread(png);
  ASSERT_FALSE(plot.empty());
  EXPECT_GE(plot.rows, 2 * 360);  // one chart per segment and the view from above
  const auto store = ffi::mapformat::MapStore::open(map());
  const auto warnings = ffi::toolkit::reviewMap(store);
  int unconnected = 0;
  for (const auto& w : warnings) unconnected += w.kind == "unconnected";
  EXPECT_EQ(unconnected, 2);
  ffi::toolkit::ReviewThresholds strict;
  strict.few_features = 2000;  // more than any keyframe has
  int few = 0;
  for (const auto& w : ffi::toolkit::reviewMap(store, strict)) few += w.kind == "few_features";
  EXPECT_EQ(few, store.keyframeCount());
}

TEST_F(MapReport, BadInputIsAnError) {
  auto r = ffiMap("report " + (dir_ / "one.ffisession").string() + " -o " + (dir_ / "x.html").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a map"), std::string::npos) << r.err;
  EXPECT_EQ(ffiMap("report " + (dir_ / "missing.ffimap").string()).exit_code, 2);
  EXPECT_EQ(ffiMap("report " + map() + " -o /nonexistent-dir/r.html").exit_code, 2);
}
