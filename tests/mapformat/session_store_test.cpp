// Session store: what is written comes back, in order, and bad values are refused.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "ffi/mapformat/errors.hpp"
#include "ffi/mapformat/file_kind.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "fixtures.hpp"
#include "temp_dir.hpp"

using namespace ffi::mapformat;
using ffi::test::TempDir;

TEST(SessionStore, RoundTripsEveryRecordKind) {
  TempDir dir;
  const auto file = dir / "teach.ffisession";
  std::string session_id;
  {
    SessionWriter writer(file, ffi::test::sampleSessionInfo());
    session_id = writer.info().session_id;
    writer.addFrame(ffi::test::sampleFrame(2000, 100, 7));
    writer.addFrame(ffi::test::sampleFrame(1000, 50, 8));  // out of order on purpose
    LaserScan scan{0, 1500, -1.5, 0.01, 0.1, 30.0, {1.f, 2.f, std::numeric_limits<float>::quiet_NaN(), 4.f}};
    writer.addScan(scan);
    writer.addOdometry({0, 1000, 1.0, 2.0, 0.5, 0.3, -0.1});
    writer.addCommand({0, 1000, 0.3, -0.1, "scripted"});
    writer.addGroundTruth({0, 1000, 1.1, 2.1, 0.51});
    writer.addEvent({0, 900, EventLevel::Warning, "too_dark", "mean intensity 12"});
  }
  SessionReader reader(file);
  EXPECT_EQ(reader.info().session_id, session_id);
  EXPECT_EQ(reader.info().schema_version, kSessionSchemaVersion);
  EXPECT_EQ(reader.info().robot, "test-robot");
  ASSERT_TRUE(reader.info().camera.has_value());
  EXPECT_DOUBLE_EQ(reader.info().camera->fx, 500.0);
  EXPECT_EQ(reader.info().camera->distortion.size(), 4u);
  EXPECT_EQ(reader.info().config_yaml, "teach:\n  rate_hz: 15\n");

  const auto counts = reader.counts();
  EXPECT_EQ(counts.frames, 2);
  EXPECT_EQ(counts.scans, 1);
  EXPECT_EQ(counts.first_stamp_ns, 1000);
  EXPECT_EQ(counts.last_stamp_ns, 2000);

  std::vector<CameraFrame> frames(reader.frames().begin(), reader.frames().end());
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].stamp_ns, 1000);  // stamp order
  EXPECT_EQ(frames[0].data, ffi::test::sampleFrame(1000, 50, 8).data);
  EXPECT_EQ(frames[1].data.size(), 100u);

  int scans = 0;
  for (const LaserScan& s : reader.scans()) {
    ++scans;
    ASSERT_EQ(s.ranges.size(), 4u);
    EXPECT_FLOAT_EQ(s.ranges[1], 2.f);
    EXPECT_TRUE(std::isnan(s.ranges[2]));  // "no return" survives
    EXPECT_DOUBLE_EQ(s.range_max, 30.0);
  }
  EXPECT_EQ(scans, 1);
  for (const auto& o : reader.odometry()) EXPECT_DOUBLE_EQ(o.theta, 0.5);
  for (const auto& c : reader.commands()) EXPECT_EQ(c.source, "scripted");
  for (const auto& g : reader.groundTruth()) EXPECT_DOUBLE_EQ(g.x, 1.1);
  for (const auto& e : reader.events()) {
    EXPECT_EQ(e.level, EventLevel::Warning);
    EXPECT_EQ(e.kind, "too_dark");
  }
  auto one = reader.frame(frames[1].id);
  ASSERT_TRUE(one.has_value());
  EXPECT_EQ(one->stamp_ns, 2000);
  EXPECT_FALSE(reader.frame(12345).has_value());
}

TEST(SessionStore, RefusesNonFiniteNumbersAndKeepsWhatWasWritten) {
  TempDir dir;
  const auto file = dir / "teach.ffisession";
  {
    SessionWriter writer(file, ffi::test::sampleSessionInfo());
    writer.addOdometry({0, 1, 0.0, 0.0, 0.0, 0.0, 0.0});
    try {
      writer.addOdometry({0, 2, std::nan(""), 0.0, 0.0, 0.0, 0.0});
      FAIL() << "NaN accepted";
    } catch (const MapFormatError& e) {
      EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos);
    }
    EXPECT_THROW(writer.addCommand({0, 3, std::numeric_limits<double>::infinity(), 0.0, "x"}), MapFormatError);
    EXPECT_THROW(writer.addFrame(CameraFrame{}), MapFormatError);  // empty image
    writer.addOdometry({0, 4, 1.0, 0.0, 0.0, 0.0, 0.0});
  }
  SessionReader reader(file);
  EXPECT_EQ(reader.counts().odometry, 2);
  EXPECT_EQ(reader.counts().commands, 0);
}

TEST(SessionStore, RefusesToOverwriteARecording) {
  TempDir dir;
  const auto file = dir / "teach.ffisession";
  { SessionWriter writer(file, ffi::test::sampleSessionInfo()); writer.addFrame(ffi::test::sampleFrame(1)); }
  try {
    SessionWriter again(file, ffi::test::sampleSessionInfo());
    FAIL() << "overwrote an existing recording";
  } catch (const MapFormatError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("refusing to overwrite"), std::string::npos);
  }
  EXPECT_EQ(SessionReader(file).counts().frames, 1);
  SessionWriterOptions options;
  options.overwrite = true;
  { SessionWriter replaced(file, ffi::test::sampleSessionInfo(), options); }
  EXPECT_EQ(SessionReader(file).counts().frames, 0);
}

// A finished recording is left in rollback mode: reading it (as `ffi-map build` does) leaves no -wal or
// -shm file beside it. Until 2026-12-23 every read of a session left both behind.
TEST(SessionStoreWal, AFinishedRecordingIsReadWithoutLeavingWalFiles) {
  TempDir dir;
  const auto file = dir / "teach.ffisession";
  {
    SessionWriter writer(file, ffi::test::sampleSessionInfo());
    for (int i = 0; i < 3; ++i) writer.addFrame(ffi::test::sampleFrame(i, 32, static_cast<unsigned>(i)));
  }
  EXPECT_FALSE(std::filesystem::exists(file.string() + "-wal"));
  { EXPECT_EQ(SessionReader(file).counts().frames, 3); }
  EXPECT_FALSE(std::filesystem::exists(file.string() + "-wal")) << "reading the session left a -wal file";
  EXPECT_FALSE(std::filesystem::exists(file.string() + "-shm")) << "reading the session left a -shm file";
}

TEST(SessionStoreWal, ReaderSeesCommittedFramesWhileWriterAppends) {
  TempDir dir;
  const auto file = dir / "live.ffisession";
  SessionWriter writer(file, ffi::test::sampleSessionInfo());
  for (int i = 0; i < 5; ++i) writer.addFrame(ffi::test::sampleFrame(i, 32, static_cast<unsigned>(i)));
  writer.flush();

  SessionReader reader(file);  // opened while the writer holds the file
  EXPECT_EQ(reader.counts().frames, 5);
  for (int i = 5; i < 12; ++i) writer.addFrame(ffi::test::sampleFrame(i, 32, static_cast<unsigned>(i)));
  writer.flush();
  EXPECT_EQ(reader.counts().frames, 12);  // a new read transaction sees the new commits
  std::int64_t last = -1;
  int n = 0;
  for (const auto& f : reader.frames()) {
    EXPECT_GT(f.stamp_ns, last);
    last = f.stamp_ns;
    ++n;
  }
  EXPECT_EQ(n, 12);
}

TEST(SessionStore, BackgroundCommitMakesIdleRecordsVisible) {
  TempDir dir;
  const auto file = dir / "idle.ffisession";
  SessionWriterOptions options;
  options.commit_interval = std::chrono::milliseconds(100);
  SessionWriter writer(file, ffi::test::sampleSessionInfo(), options);
  writer.addFrame(ffi::test::sampleFrame(1));
  // No further add and no flush: the writer's own timer must commit.
  std::int64_t seen = 0;
  for (int i = 0; i < 50 && seen == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    seen = SessionReader(file).counts().frames;
  }
  EXPECT_EQ(seen, 1);
}
