// Map store: segments, keyframes, edges, routes and history round-trip; edits are transactions.

#include <gtest/gtest.h>

#include <cmath>

#include "ffi/mapformat/errors.hpp"
#include "ffi/mapformat/integrity.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "fixtures.hpp"
#include "temp_dir.hpp"

using namespace ffi::mapformat;
using ffi::test::TempDir;

namespace {

Keyframe makeKeyframe(std::int64_t segment, int seq, int features = 10) {
  Keyframe kf;
  kf.header.segment_id = segment;
  kf.header.seq = seq;
  kf.header.stamp_ns = 1'000'000 * seq;
  kf.header.image_width = 640;
  kf.header.image_height = 480;
  kf.header.odom = {0.5 * seq, 0.0, 0.01 * seq};
  if (seq % 2 == 0) kf.header.ground_truth = Pose2D{0.5 * seq, 0.1, 0.0};
  kf.features = ffi::test::sampleFeatures(features, static_cast<unsigned>(seq + 100 * segment));
  kf.image_encoding = "jpeg";
  kf.image = {0xff, 0xd8, 0xff, 0xd9};
  return kf;
}

}  // namespace

TEST(MapStore, RoundTripsTheKeyframeGraph) {
  TempDir dir;
  const auto file = dir / "route.ffimap";
  std::vector<std::int64_t> ids;
  std::int64_t seg = 0;
  {
    auto map = MapStore::create(file, ffi::test::sampleMapInfo());
    seg = map.addSegment({0, "corridor", "abc123", ""});
    for (int i = 0; i < 4; ++i) ids.push_back(map.addKeyframe(makeKeyframe(seg, i)));
    for (int i = 0; i + 1 < 4; ++i) {
      map.addEdge({0, EdgeKind::Temporal, ids[i], ids[i + 1], -3.5 * i, -3.0, -2.0, 80, 60 - i, 1.02});
    }
    map.addRoute({0, "main", {{seg, std::nullopt, std::nullopt}}});
    map.appendHistory({0, "", "build", R"({"sessions":["teach.ffisession"]})", ""});
  }
  auto map = MapStore::open(file);
  EXPECT_EQ(map.info().schema_version, kMapSchemaVersion);
  EXPECT_EQ(map.info().features.name, "xfeat");
  EXPECT_EQ(map.info().features.keypoint_budget, 1000);
  EXPECT_EQ(map.info().source_sessions, std::vector<std::string>{"abc123"});
  ASSERT_TRUE(map.info().camera);
  EXPECT_EQ(map.info().camera->width, 640);
  EXPECT_FALSE(map.info().map_id.empty());

  ASSERT_EQ(map.segments().size(), 1u);
  EXPECT_EQ(map.segment("corridor")->id, seg);
  EXPECT_FALSE(map.segment("nope").has_value());
  EXPECT_EQ(map.keyframeCount(), 4);
  const auto headers = map.keyframeHeaders(seg);
  ASSERT_EQ(headers.size(), 4u);
  EXPECT_EQ(headers[2].seq, 2);
  EXPECT_DOUBLE_EQ(headers[2].odom.x, 1.0);
  EXPECT_TRUE(headers[2].ground_truth.has_value());
  EXPECT_FALSE(headers[1].ground_truth.has_value());
  EXPECT_EQ(headers[3].feature_count, 10);

  const Keyframe kf = map.loadKeyframe(ids[1]);
  const FeatureSet expected = makeKeyframe(seg, 1).features;
  ASSERT_EQ(kf.features.keypoints.size(), 10u);
  EXPECT_FLOAT_EQ(kf.features.keypoints[3].x, expected.keypoints[3].x);
  EXPECT_EQ(kf.features.descriptors, expected.descriptors);
  EXPECT_EQ(kf.features.encoding, DescriptorEncoding::Float16);
  EXPECT_EQ(kf.image_encoding, "jpeg");
  EXPECT_EQ(kf.image.size(), 4u);

  const auto edges = map.edgesOfSegment(seg);
  ASSERT_EQ(edges.size(), 3u);
  ASSERT_TRUE(edges[2].flow_mean.has_value());
  EXPECT_DOUBLE_EQ(*edges[2].flow_mean, -7.0);
  EXPECT_EQ(edges[2].flow_statistic, ffi::mapformat::EdgeFlowStatistic::Mode);
  EXPECT_EQ(edges[2].inliers, 58);
  EXPECT_EQ(map.edgesFrom(ids[0]).size(), 1u);

  const auto route = map.route("main");
  ASSERT_TRUE(route);
  ASSERT_EQ(route->spans.size(), 1u);
  EXPECT_EQ(route->spans[0].segment_id, seg);
  ASSERT_EQ(map.history().size(), 1u);
  EXPECT_EQ(map.history()[0].command, "build");

  EXPECT_TRUE(checkIntegrity(file).ok());
}

TEST(MapStore, FailedTransactionLeavesTheMapAsItWas) {
  TempDir dir;
  const auto file = dir / "route.ffimap";
  auto map = MapStore::create(file, ffi::test::sampleMapInfo());
  const auto seg = map.addSegment({0, "a", "", ""});
  for (int i = 0; i < 3; ++i) map.addKeyframe(makeKeyframe(seg, i));
  EXPECT_THROW(map.transaction([&] {
    map.removeKeyframe(map.keyframeHeaders(seg).front().id);
    map.renameSegment(seg, "b");
    map.appendHistory({0, "", "prune", "{}", ""});
    throw std::runtime_error("edit failed half way");
  }),
               std::runtime_error);
  EXPECT_EQ(map.keyframeCount(), 3);
  EXPECT_TRUE(map.segment("a").has_value());
  EXPECT_TRUE(map.history().empty());
}

TEST(MapStore, RefusesBadEditsWithClearErrors) {
  TempDir dir;
  auto map = MapStore::create(dir / "m.ffimap", ffi::test::sampleMapInfo());
  const auto seg = map.addSegment({0, "a", "", ""});
  const auto kf = map.addKeyframe(makeKeyframe(seg, 0));
  map.addSegment({0, "b", "", ""});
  auto expectKind = [](ErrorKind kind, auto&& action) {
    try {
      action();
      ADD_FAILURE() << "no error";
    } catch (const MapFormatError& e) {
      EXPECT_EQ(e.kind(), kind) << e.what();
    }
  };
  expectKind(ErrorKind::InvalidArgument, [&] { map.addSegment({0, "a", "", ""}); });
  expectKind(ErrorKind::InvalidArgument, [&] { map.renameSegment(seg, "b"); });
  expectKind(ErrorKind::NotFoundRecord, [&] { map.renameSegment(999, "c"); });
  expectKind(ErrorKind::NotFoundRecord, [&] { map.loadFeatures(999); });
  expectKind(ErrorKind::NotFoundRecord, [&] { map.addEdge({0, EdgeKind::Temporal, kf, 999, 0, 0, 0, 0, 0, 1}); });
  expectKind(ErrorKind::InvalidArgument, [&] { map.addEdge({0, EdgeKind::Temporal, kf, kf, std::nan(""), 0, 0, 0, 0, 1}); });
  expectKind(ErrorKind::NotFoundRecord, [&] { map.addRoute({0, "r", {{999, {}, {}}}}); });
  expectKind(ErrorKind::InvalidArgument, [&] { map.addRoute({0, "r", {}}); });
  Keyframe bad = makeKeyframe(seg, 1);
  bad.features.scores.pop_back();
  expectKind(ErrorKind::InvalidArgument, [&] { map.addKeyframe(bad); });
  bad = makeKeyframe(seg, 1);
  bad.features.keypoints[0].x = std::nanf("");
  expectKind(ErrorKind::InvalidArgument, [&] { map.addKeyframe(bad); });
  EXPECT_EQ(map.keyframeCount(), 1);
  map.addRoute({0, "r", {{seg, 0, 0}}});
  expectKind(ErrorKind::InvalidArgument, [&] { map.removeSegment(seg); });
}

TEST(MapStore, RemovingAKeyframeRemovesItsEdges) {
  TempDir dir;
  auto map = MapStore::create(dir / "m.ffimap", ffi::test::sampleMapInfo());
  const auto seg = map.addSegment({0, "a", "", ""});
  const auto a = map.addKeyframe(makeKeyframe(seg, 0));
  const auto b = map.addKeyframe(makeKeyframe(seg, 1));
  map.addEdge({0, EdgeKind::Temporal, a, b, 1, 1, 1, 10, 8, 1});
  map.removeKeyframe(b);
  EXPECT_TRUE(map.edges().empty());
  EXPECT_TRUE(checkIntegrity(map.path()).ok());
}
