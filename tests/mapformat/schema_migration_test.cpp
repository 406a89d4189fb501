// A map of schema 1, written by the last build that wrote it (tests/data/schema1_orb.ffimap, see
// tests/data/README.md), is refused read-only with the command that migrates it, and migrated in place
// when opened for writing: every keyframe, feature and route kept, edges with the statistic their
// builder used, and int8 descriptors storable afterwards.

#include <gtest/gtest.h>

#include "ffi/mapformat/errors.hpp"
#include "ffi/mapformat/integrity.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "fixtures.hpp"
#include "sqlite_raw.hpp"
#include "temp_dir.hpp"

using namespace ffi::mapformat;
using ffi::test::rawQuery;
using ffi::test::TempDir;

namespace {

std::filesystem::path copyOfSchema1Map(const TempDir& dir) {
  const auto copy = dir / "old.ffimap";
  std::filesystem::copy_file(std::filesystem::path(FFI_SOURCE_DIR) / "tests" / "data" / "schema1_orb.ffimap", copy);
  return copy;
}

}  // namespace

TEST(SchemaMigration, ASchema1MapIsRefusedReadOnlyNamingTheUpgradeCommand) {
  TempDir dir;
  const auto file = copyOfSchema1Map(dir);
  try {
    (void)MapStore::open(file);
    FAIL() << "a schema 1 map opened read-only";
  } catch (const MapFormatError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::OlderVersion);
    const std::string message = e.what();
    EXPECT_NE(message.find("schema version 1"), std::string::npos) << message;
    EXPECT_NE(message.find("ffi-map upgrade " + file.string()), std::string::npos) << message;
  }
  EXPECT_EQ(rawQuery(file, "PRAGMA user_version"), "1");  // not touched
  const auto report = checkIntegrity(file);
  ASSERT_FALSE(report.ok());
  EXPECT_NE(report.problems[0].message.find("ffi-map upgrade"), std::string::npos) << report.problems[0].message;
}

TEST(SchemaMigration, OpeningForWritingMigratesEveryRowToSchema2) {
  TempDir dir;
  const auto file = copyOfSchema1Map(dir);
  const int keyframes = std::stoi(rawQuery(file, "SELECT count(*) FROM keyframes"));
  const int edges = std::stoi(rawQuery(file, "SELECT count(*) FROM edges"));
  const double old_flow = std::stod(rawQuery(file, "SELECT flow_mean FROM edges ORDER BY id LIMIT 1"));
  const std::string old_descriptors = rawQuery(file, "SELECT hex(descriptors) FROM keyframe_features ORDER BY keyframe_id LIMIT 1");
  ASSERT_GT(keyframes, 5);
  ASSERT_GT(edges, 5);
  {
    auto map = MapStore::open(file, MapAccess::ReadWrite);
    EXPECT_EQ(map.info().schema_version, kMapSchemaVersion);
    EXPECT_EQ(map.keyframeCount(), keyframes);
    const auto migrated = map.edges();
    ASSERT_EQ(static_cast<int>(migrated.size()), edges);
    // Schema 1's builder stored the histogram mode in flow_mean: the edge keeps it as its flow, the
    // mean is unknown.
    for (const Edge& e : migrated) {
      EXPECT_EQ(e.flow_statistic, EdgeFlowStatistic::Mode);
      EXPECT_FALSE(e.flow_mean.has_value());
    }
    EXPECT_DOUBLE_EQ(migrated.front().flow(), old_flow);
    const auto route = map.route("all");
    ASSERT_TRUE(route);
    EXPECT_EQ(route->spans.size(), 1u);
    const auto first = map.keyframeHeaders(map.segments().front().id).front();
    EXPECT_EQ(map.loadFeatures(first.id).encoding, DescriptorEncoding::Binary);
    // Schema 2 stores int8 descriptors (schema 1's CHECK refused them).
    Keyframe kf;
    kf.header.segment_id = first.segment_id;
    kf.header.seq = 1000;
    kf.features = ffi::test::sampleFeatures(10, 3, 64, DescriptorEncoding::Int8);
    EXPECT_NO_THROW(map.addKeyframe(kf));
  }
  EXPECT_EQ(rawQuery(file, "SELECT hex(descriptors) FROM keyframe_features ORDER BY keyframe_id LIMIT 1"), old_descriptors);
  EXPECT_EQ(rawQuery(file, "PRAGMA user_version"), std::to_string(kMapSchemaVersion));
  const auto report = checkIntegrity(file);
  EXPECT_TRUE(report.ok()) << (report.problems.empty() ? "" : report.problems[0].message);
  // Read-only readers open it now.
  EXPECT_NO_THROW((void)MapStore::open(file));
}

TEST(SchemaMigration, AnEdgeWhoseStatisticWasTheMeanKeepsItsMean) {
  TempDir dir;
  const auto file = copyOfSchema1Map(dir);
  // A schema 1 map built with vision.estimator.statistic: mean holds a flow_mean unlike its median and mode.
  ffi::test::rawExec(file, "UPDATE edges SET flow_mean = flow_mode + 0.25 WHERE id = (SELECT min(id) FROM edges)");
  auto map = MapStore::open(file, MapAccess::ReadWrite);
  const auto first = map.edges().front();
  EXPECT_EQ(first.flow_statistic, EdgeFlowStatistic::Mean);
  ASSERT_TRUE(first.flow_mean.has_value());
  EXPECT_DOUBLE_EQ(*first.flow_mean, first.flow_mode + 0.25);
}
