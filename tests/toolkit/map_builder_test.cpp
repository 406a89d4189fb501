// ffi-map build as a library: keyframes, edges and provenance from generated sessions, and bad sessions.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>

#include "ffi/mapformat/integrity.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "ffi/toolkit/map_builder.hpp"
#include "ffi/vision/feature_set_codec.hpp"
#include "ffi/vision/flow_estimator.hpp"
#include "fixtures.hpp"
#include "run_command.hpp"
#include "synthetic_images.hpp"
#include "temp_dir.hpp"

using namespace ffi::toolkit;
using namespace ffi::mapformat;
using ffi::test::TempDir;

namespace {

MapBuildConfig orbConfig() {
  MapBuildConfig config;
  config.vision.backend = ffi::vision::Backend::Orb;
  return config;
}

std::filesystem::path sampleSession(const TempDir& dir, const std::string& name, int frames = 60) {
  const auto path = dir / name;
  const auto r = ffi::test::runCommand(std::string(FFI_SAMPLE_SESSION_EXE) + " --frames " + std::to_string(frames) +
                                           " -o " + path.string(), dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return path;
}

// A session whose frames are windows of one scene moving right by `step` px per frame.
std::filesystem::path panningSession(const TempDir& dir, const std::string& name, int frames, int step,
                                     std::int64_t gap_after = -1) {
  const auto path = dir / name;
  SessionWriter writer(path, ffi::test::sampleSessionInfo());
  const cv::Mat scene = ffi::test::texturedScene({640 + frames * step + 10, 500}, 5);
  std::int64_t stamp = 0;
  for (int i = 0; i < frames; ++i) {
    std::vector<std::uint8_t> png;
    cv::imencode(".png", ffi::test::window(scene, i * step), png);
    stamp += (i == gap_after) ? 5'000'000'000 : 100'000'000;
    writer.addFrame({0, stamp, 640, 480, "png", png});
    writer.addOdometry({0, stamp, 0.1 * i, 0.0, 0.0, 1.0, 0.0});
  }
  return path;
}

}  // namespace

TEST(MapBuilder, BuildsKeyframesEdgesAndProvenance) {
  TempDir dir;
  const auto session = sampleSession(dir, "loop.ffisession", 80);
  const auto out = dir / "route.ffimap";
  int progress_calls = 0;
  const auto report = MapBuilder(orbConfig(), [&](const BuildProgress&) { ++progress_calls; }).build({session}, out, false);
  EXPECT_EQ(progress_calls, 80);
  ASSERT_EQ(report.segments.size(), 1u);
  const auto& s = report.segments[0];
  EXPECT_EQ(s.frames, 80);
  EXPECT_EQ(s.unusable_frames, 0);
  EXPECT_GT(s.keyframes, 5);
  EXPECT_LT(s.keyframes, 60);
  EXPECT_EQ(s.gaps, 0);
  EXPECT_NEAR(s.length_m, 3.0, 1e-6);  // first and last frame are keyframes

  auto map = MapStore::open(out);
  EXPECT_EQ(map.info().features.name, "orb");
  EXPECT_EQ(map.info().source_sessions.size(), 1u);
  EXPECT_NE(map.info().build_parameters_yaml.find("min_displacement_px"), std::string::npos);
  ASSERT_TRUE(map.info().camera);
  EXPECT_DOUBLE_EQ(map.info().camera->fx, 500.0);
  const auto segment = map.segment("loop");
  ASSERT_TRUE(segment);
  const auto headers = map.keyframeHeaders(segment->id);
  ASSERT_EQ(static_cast<int>(headers.size()), s.keyframes);
  EXPECT_EQ(headers.front().stamp_ns, 0);
  EXPECT_EQ(headers.back().stamp_ns, 79 * 100'000'000LL);  // the taught end
  EXPECT_TRUE(headers.front().ground_truth.has_value());
  const auto edges = map.edgesOfSegment(segment->id);
  ASSERT_EQ(edges.size(), headers.size() - 1);
  // The sample turns left in its first half: the edges there carry negative flow, positive on the way back.
  const auto [lowest, highest] = std::minmax_element(edges.begin(), edges.end(),
                                                     [](const Edge& a, const Edge& b) { return a.flow() < b.flow(); });
  EXPECT_LT(lowest->flow(), -10.0);
  EXPECT_GT(highest->flow(), 10.0);
  EXPECT_LT(lowest - edges.begin(), highest - edges.begin());
  EXPECT_LT(edges.front().flow(), 0.0);
  for (const auto& e : edges) {
    EXPECT_GT(e.inliers, 30);
    // The edge's flow is the configured statistic (the histogram mode by default); flow_mean is the mean.
    EXPECT_EQ(e.flow_statistic, ffi::mapformat::EdgeFlowStatistic::Mode);
    EXPECT_DOUBLE_EQ(e.flow(), e.flow_mode);
    ASSERT_TRUE(e.flow_mean.has_value());
  }
  // flow_mean is what its name says: the mean of the flow between the two keyframes' stored features
  // (schema 1 stored the mode there). Estimated again from the map, it is the same number.
  const auto& first = edges.front();
  const auto fa = ffi::vision::fromFeatureSet(map.loadFeatures(first.from_keyframe), {640, 480});
  const auto fb = ffi::vision::fromFeatureSet(map.loadFeatures(first.to_keyframe), {640, 480});
  const auto again = ffi::vision::FlowEstimator(orbConfig().vision.estimator).estimate(fb, fa);
  ASSERT_TRUE(again.flow.valid);
  EXPECT_DOUBLE_EQ(*first.flow_mean, again.flow.mean);
  EXPECT_DOUBLE_EQ(first.flow_mode, again.flow.mode);
  EXPECT_TRUE(map.loadImage(headers[1].id).has_value());
  ASSERT_EQ(map.history().size(), 1u);
  EXPECT_EQ(map.history()[0].command, "build");
  EXPECT_TRUE(checkIntegrity(out).ok());
}

TEST(MapBuilder, KeyframeSpacingFollowsTheDisplacementThreshold) {
  TempDir dir;
  const auto session = panningSession(dir, "pan.ffisession", 30, 6);  // 6 px per frame
  MapBuildConfig config = orbConfig();
  config.keyframes.min_displacement_px = 100.0;
  config.keyframes.max_flow_px = 29.0;  // x-flow reaches 30 px every 5 frames
  const auto report = MapBuilder(config).build({session}, dir / "a.ffimap", false);
  // Frames 0, 5, 10, 15, 20, 25 and the last one (29).
  EXPECT_EQ(report.segments[0].keyframes, 7);
  auto map = MapStore::open(dir / "a.ffimap");
  for (const auto& e : map.edges()) {
    if (e.to_keyframe != map.keyframeCount()) {
      EXPECT_NEAR(e.flow(), 30.0, 1.0);
      EXPECT_NEAR(e.flow_mean.value_or(0.0), 30.0, 1.0);
    }
  }
}

TEST(MapBuilder, ReportsGapsAndUnusableFrames) {
  TempDir dir;
  const auto path = dir / "gappy.ffisession";
  {
    SessionWriter writer(path, ffi::test::sampleSessionInfo());
    const cv::Mat scene = ffi::test::texturedScene({1400, 500}, 9);
    std::vector<std::uint8_t> png, black;
    cv::imencode(".png", cv::Mat::zeros(480, 640, CV_8UC3), black);
    for (int i = 0; i < 12; ++i) {
      cv::imencode(".png", ffi::test::window(scene, i < 6 ? i * 5 : 600 + i * 5), png);  // jump after frame 5
      writer.addFrame({0, i * 100'000'000LL + (i >= 6 ? 3'000'000'000LL : 0), 640, 480, "png", i == 3 ? black : png});
    }
    writer.addFrame({0, 2'000'000'000'000LL, 640, 480, "png", {1, 2, 3}});  // not an image
  }
  const auto report = MapBuilder(orbConfig()).build({path}, dir / "g.ffimap", false);
  const auto& s = report.segments[0];
  EXPECT_EQ(s.unusable_frames, 2);  // the black frame and the broken one
  EXPECT_EQ(s.gaps, 1);
  std::string all;
  for (const auto& w : s.warnings) all += w + "\n";
  EXPECT_NE(all.find("gap of"), std::string::npos) << all;
  EXPECT_NE(all.find("no overlap"), std::string::npos) << all;
  EXPECT_NE(all.find("cannot decode"), std::string::npos) << all;
}

TEST(MapBuilder, SessionWithoutUsableFramesIsAnErrorAndWritesNothing) {
  TempDir dir;
  const auto good = sampleSession(dir, "good.ffisession", 10);
  const auto dark = dir / "dark.ffisession";
  {
    SessionWriter writer(dark, ffi::test::sampleSessionInfo());
    std::vector<std::uint8_t> black;
    cv::imencode(".png", cv::Mat::zeros(480, 640, CV_8UC1), black);
    for (int i = 0; i < 5; ++i) writer.addFrame({0, i, 640, 480, "png", black});
  }
  const auto out = dir / "never.ffimap";
  try {
    MapBuilder(orbConfig()).build({good, dark}, out, false);
    FAIL() << "built a map from a session without usable frames";
  } catch (const BuildError& e) {
    EXPECT_NE(std::string(e.what()).find("no usable frames"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(dark.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out.string() + ".partial"));
}

TEST(MapBuilder, RefusesToOverwriteAndKeepsTheOldMap) {
  TempDir dir;
  const auto session = sampleSession(dir, "s.ffisession", 10);
  const auto out = dir / "m.ffimap";
  MapBuilder(orbConfig()).build({session}, out, false);
  const auto id = MapStore::open(out).info().map_id;
  EXPECT_THROW(MapBuilder(orbConfig()).build({session}, out, false), BuildError);
  EXPECT_EQ(MapStore::open(out).info().map_id, id);
  // A failing rebuild with --force must not destroy the existing map either.
  EXPECT_ANY_THROW(MapBuilder(orbConfig()).build({session, dir / "missing.ffisession"}, out, true));
  EXPECT_EQ(MapStore::open(out).info().map_id, id);
  MapBuilder(orbConfig()).build({session}, out, true);
  EXPECT_NE(MapStore::open(out).info().map_id, id);
}

TEST(MapBuilder, TwoSessionsMakeTwoSegmentsWithDistinctNames) {
  TempDir dir;
  const auto a = sampleSession(dir, "same.ffisession", 10);
  std::filesystem::create_directories(dir / "other");
  const auto b = sampleSession(dir, "other/same.ffisession", 10);
  const auto report = MapBuilder(orbConfig()).build({a, b}, dir / "two.ffimap", false);
  ASSERT_EQ(report.segments.size(), 2u);
  EXPECT_EQ(report.segments[0].segment_name, "same");
  EXPECT_EQ(report.segments[1].segment_name, "same-2");
  EXPECT_EQ(MapStore::open(dir / "two.ffimap").info().source_sessions.size(), 2u);
}

// Issue 14's sizes: keyframe images are stored as JPEG by default (the sample session's frames are PNG:
// re-encoded, a fraction of the size), as PNG on request; the stored JPEG decodes to the frame's size.
TEST(MapBuilder, KeyframeImagesAreStoredAsJpegUnlessPngIsAsked) {
  TempDir dir;
  const auto session = sampleSession(dir, "teach.ffisession", 20);
  MapBuildConfig config = orbConfig();
  MapBuilder(config).build({session}, dir / "jpeg.ffimap", false);
  config.image_encoding = ffi::toolkit::KeyframeImageEncoding::Png;
  MapBuilder(config).build({session}, dir / "png.ffimap", false);
  auto jpeg = MapStore::open(dir / "jpeg.ffimap");
  auto png = MapStore::open(dir / "png.ffimap");
  const auto jh = jpeg.keyframeHeaders(jpeg.segments().front().id);
  const auto ph = png.keyframeHeaders(png.segments().front().id);
  ASSERT_EQ(jh.size(), ph.size());
  std::size_t jpeg_bytes = 0, png_bytes = 0;
  for (std::size_t i = 0; i < jh.size(); ++i) {
    const auto a = jpeg.loadImage(jh[i].id), b = png.loadImage(ph[i].id);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->encoding, "jpeg");
    EXPECT_EQ(b->encoding, "png");
    jpeg_bytes += a->data.size();
    png_bytes += b->data.size();
    const cv::Mat decoded = cv::imdecode(a->data, cv::IMREAD_COLOR);
    EXPECT_EQ(decoded.cols, jh[i].image_width);
    EXPECT_EQ(decoded.rows, jh[i].image_height);
  }
  EXPECT_LT(jpeg_bytes * 3, png_bytes) << jpeg_bytes << " bytes of JPEG against " << png_bytes << " of PNG";
}
