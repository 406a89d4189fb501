// Every kind of bad file gives a typed MapFormatError naming the file, never a crash.

#include <gtest/gtest.h>

#include <fstream>

#include "ffi/mapformat/errors.hpp"
#include "ffi/mapformat/integrity.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "fixtures.hpp"
#include "sqlite_raw.hpp"
#include "temp_dir.hpp"

using namespace ffi::mapformat;
using ffi::test::rawExec;
using ffi::test::TempDir;

namespace {

std::filesystem::path writeMap(const std::filesystem::path& file, int keyframes = 50) {
  auto map = MapStore::create(file, ffi::test::sampleMapInfo());
  const auto seg = map.addSegment({0, "a", "", ""});
  std::int64_t previous = 0;
  for (int i = 0; i < keyframes; ++i) {
    Keyframe kf;
    kf.header.segment_id = seg;
    kf.header.seq = i;
    kf.features = ffi::test::sampleFeatures(200, static_cast<unsigned>(i));
    const auto id = map.addKeyframe(kf);
    if (previous) map.addEdge({0, EdgeKind::Temporal, previous, id, 1.0, 1.0, 1.0, 100, 90, 1.0});
    previous = id;
  }
  return file;
}

std::filesystem::path writeSession(const std::filesystem::path& file) {
  SessionWriter writer(file, ffi::test::sampleSessionInfo());
  for (int i = 0; i < 20; ++i) {
    writer.addFrame(ffi::test::sampleFrame(i, 2000, static_cast<unsigned>(i)));
    writer.addScan({0, i, -1.0, 0.1, 0.1, 10.0, std::vector<float>(21, 2.0f)});
    writer.addOdometry({0, i, 0.1 * i, 0.0, 0.0, 0.1, 0.0});
  }
  return file;
}

void writeBytes(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

// Runs `action`, which must throw MapFormatError of `kind` whose message names `file` and contains `words`.
template <class Action>
void expectError(ErrorKind kind, const std::filesystem::path& file, const std::string& words, Action&& action) {
  try {
    action();
    ADD_FAILURE() << "no error for " << file;
  } catch (const MapFormatError& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.kind(), kind) << message;
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    EXPECT_NE(message.find(words), std::string::npos) << message;
    EXPECT_EQ(e.file(), file);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "untyped error: " << e.what();
  }
}

}  // namespace

TEST(MapFormatCorrupt, MissingFileAndFolder) {
  TempDir dir;
  expectError(ErrorKind::NotFound, dir / "nope.ffimap", "no such file", [&] { MapStore::open(dir / "nope.ffimap"); });
  expectError(ErrorKind::NotFound, dir.path(), "folder", [&] { SessionReader reader(dir.path()); });
}

TEST(MapFormatCorrupt, NonSqliteFile) {
  TempDir dir;
  const auto file = dir / "notes.ffimap";
  writeBytes(file, "this is a text file, not a map\n");
  expectError(ErrorKind::NotSqlite, file, "not an SQLite database", [&] { MapStore::open(file); });
  expectError(ErrorKind::NotSqlite, file, "not an SQLite database", [&] { SessionReader r(file); });
  expectError(ErrorKind::NotSqlite, file, "not an SQLite database", [&] { probeFile(file); });
}

TEST(MapFormatCorrupt, EmptyFile) {
  TempDir dir;
  const auto file = dir / "empty.ffimap";
  writeBytes(file, "");
  expectError(ErrorKind::EmptyFile, file, "empty", [&] { MapStore::open(file); });
  expectError(ErrorKind::EmptyFile, file, "empty", [&] { SessionReader r(file); });
  EXPECT_EQ(std::filesystem::file_size(file), 0u);  // opening did not turn it into a database
}

TEST(MapFormatCorrupt, TruncatedFile) {
  TempDir dir;
  const auto file = writeMap(dir / "cut.ffimap");
  const auto size = std::filesystem::file_size(file);
  ASSERT_GT(size, 100'000u);
  std::filesystem::resize_file(file, size / 2);
  expectError(ErrorKind::Truncated, file, "truncated", [&] { MapStore::open(file); });
  std::filesystem::resize_file(file, 60);
  expectError(ErrorKind::Truncated, file, "truncated", [&] { MapStore::open(file); });
  EXPECT_FALSE(checkIntegrity(file).ok());
}

TEST(MapFormatCorrupt, MapGivenAsSessionAndSessionAsMap) {
  TempDir dir;
  const auto map = writeMap(dir / "route.ffimap", 3);
  const auto session = writeSession(dir / "teach.ffisession");
  expectError(ErrorKind::WrongKind, map, "is an ffi-vtr map, not a session", [&] { SessionReader r(map); });
  expectError(ErrorKind::WrongKind, session, "ffi-map build", [&] { MapStore::open(session); });
  EXPECT_EQ(probeFile(map).kind, FileKind::Map);
  EXPECT_EQ(probeFile(session).kind, FileKind::Session);
}

TEST(MapFormatCorrupt, ForeignSqliteDatabase) {
  TempDir dir;
  const auto file = dir / "other.db";
  rawExec(file, "CREATE TABLE customers (id INTEGER PRIMARY KEY, name TEXT); INSERT INTO customers VALUES (1, 'x');");
  expectError(ErrorKind::ForeignFile, file, "not an ffi-vtr file", [&] { MapStore::open(file); });
  expectError(ErrorKind::ForeignFile, file, "not an ffi-vtr file", [&] { probeFile(file); });
}

TEST(MapFormatCorrupt, MissingTableOrColumn) {
  TempDir dir;
  const auto file = writeMap(dir / "route.ffimap", 3);
  rawExec(file, "DROP TABLE edges");
  expectError(ErrorKind::MissingTable, file, "table 'edges' is missing", [&] { MapStore::open(file); });
  const auto session = writeSession(dir / "teach.ffisession");
  rawExec(session, "ALTER TABLE scans DROP COLUMN beam_count");
  expectError(ErrorKind::MissingTable, session, "scans.beam_count", [&] { SessionReader r(session); });
}

TEST(MapFormatCorrupt, NewerSchemaVersionIsRefused) {
  TempDir dir;
  const auto file = writeMap(dir / "future.ffimap", 3);
  rawExec(file, "PRAGMA user_version = " + std::to_string(kMapSchemaVersion + 1));
  expectError(ErrorKind::NewerVersion, file, "newer than version", [&] { MapStore::open(file); });
  expectError(ErrorKind::NewerVersion, file, "upgrade ffi-vtr", [&] { MapStore::open(file, MapAccess::ReadWrite); });
  const auto session = writeSession(dir / "future.ffisession");
  rawExec(session, "PRAGMA user_version = 7");
  expectError(ErrorKind::NewerVersion, session, "version 7", [&] { SessionReader r(session); });
}

TEST(MapFormatCorrupt, BlobsOfTheWrongSize) {
  TempDir dir;
  const auto file = writeMap(dir / "route.ffimap", 3);
  rawExec(file, "UPDATE keyframe_features SET descriptors = x'0001' WHERE keyframe_id = 2");
  auto map = MapStore::open(file);
  EXPECT_NO_THROW(map.loadFeatures(1));
  expectError(ErrorKind::BadBlob, file, "descriptors has 2 bytes", [&] { map.loadFeatures(2); });
  rawExec(file, "UPDATE keyframe_features SET keypoints = x'00' WHERE keyframe_id = 3");
  expectError(ErrorKind::BadBlob, file, "keypoints", [&] { map.loadFeatures(3); });
  const auto report = checkIntegrity(file);
  ASSERT_EQ(report.problems.size(), 2u);
  EXPECT_EQ(report.problems[0].check, "blob_size");

  const auto session = writeSession(dir / "teach.ffisession");
  rawExec(session, "UPDATE scans SET beam_count = 40 WHERE id = 5");
  SessionReader reader(session);
  expectError(ErrorKind::BadBlob, session, "scans.ranges of row id 5", [&] {
    for (const auto& scan : reader.scans()) (void)scan;
  });
  EXPECT_FALSE(checkIntegrity(session).ok());
}

TEST(MapFormatCorrupt, NanAndTextInNumericColumns) {
  TempDir dir;
  const auto file = writeMap(dir / "route.ffimap", 3);
  rawExec(file, "UPDATE keyframes SET odom_x = 'NaN' WHERE id = 2");
  auto map = MapStore::open(file);
  expectError(ErrorKind::BadValue, file, "keyframes.odom_x of keyframe 2", [&] { map.keyframeHeaders(1); });
  rawExec(file, "UPDATE keyframes SET odom_x = 0, gt_x = 1.0 WHERE id = 2");  // partial ground truth
  expectError(ErrorKind::BadValue, file, "partial ground-truth", [&] { map.keyframeHeaders(1); });
  rawExec(file, "UPDATE keyframes SET gt_x = NULL; UPDATE edges SET flow_mean = 'nan' WHERE id = 1");
  expectError(ErrorKind::BadValue, file, "edges.flow_mean of edge 1", [&] { map.edges(); });
  const auto report = checkIntegrity(file);
  ASSERT_FALSE(report.ok());
  EXPECT_NE(report.problems[0].message.find("edges.flow_mean of row 1"), std::string::npos) << report.problems[0].message;

  const auto session = writeSession(dir / "teach.ffisession");
  rawExec(session, "UPDATE odometry SET theta = 'NaN' WHERE id = 3");
  SessionReader reader(session);
  expectError(ErrorKind::BadValue, session, "odometry.theta of row id 3", [&] {
    for (const auto& o : reader.odometry()) (void)o;
  });
}

TEST(MapFormatCorrupt, DamagedPagesAreReportedNotCrashedOn) {
  TempDir dir;
  const auto file = writeMap(dir / "damaged.ffimap", 50);
  const auto size = std::filesystem::file_size(file);
  {
    // Scribble over the middle third: b-tree pages, overflow chains and all.
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 3));
    std::string junk(size / 3, '\0');
    for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<char>((i * 7919) & 0xff);
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  try {
    auto map = MapStore::open(file);
    for (const auto& s : map.segments()) {
      for (const auto& h : map.keyframeHeaders(s.id)) map.loadFeatures(h.id);
    }
    map.edges();
  } catch (const MapFormatError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos);
  }
  const auto report = checkIntegrity(file);
  EXPECT_FALSE(report.ok());
  for (const auto& p : report.problems) std::printf("[ info ] %s: %s\n", p.check.c_str(), p.message.c_str());
}

TEST(MapFormatCorrupt, MissingMetaKey) {
  TempDir dir;
  const auto file = writeMap(dir / "route.ffimap", 1);
  rawExec(file, "DELETE FROM meta WHERE key = 'map_id'");
  expectError(ErrorKind::MissingTable, file, "meta key 'map_id'", [&] { MapStore::open(file); });
  rawExec(file, "INSERT INTO meta VALUES ('map_id', 'x'); UPDATE meta SET value = 'many' WHERE key = 'feature_keypoint_budget'");
  expectError(ErrorKind::BadValue, file, "feature_keypoint_budget", [&] { MapStore::open(file); });
}
