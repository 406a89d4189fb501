// Replaying a recorded session as camera + LiDAR + base.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "ffi/drivers/session_replay.hpp"
#include "ffi/mapformat/errors.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "fixtures.hpp"
#include "synthetic_images.hpp"
#include "temp_dir.hpp"

using namespace ffi::drivers;
using namespace std::chrono_literals;

namespace {

std::filesystem::path recordSession(const ffi::test::TempDir& dir) {
  const auto path = dir / "rec.ffisession";
  ffi::mapformat::SessionWriter writer(path, ffi::test::sampleSessionInfo());
  const cv::Mat scene = ffi::test::texturedScene({900, 500}, 4);
  for (int i = 0; i < 10; ++i) {
    const std::int64_t t = 1'000'000'000 + i * 100'000'000LL;
    std::vector<std::uint8_t> png;
    cv::imencode(".png", ffi::test::window(scene, 10 * i), png);
    writer.addFrame({0, t, 640, 480, "png", png});
    writer.addScan({0, t + 50'000'000, -1.0, 0.5, 0.1, 10.0, {1.f, 2.f, 3.f, 4.f, 5.f}});
    writer.addOdometry({0, t, 0.1 * i, 0.0, 0.0, 1.0, 0.0});
  }
  return path;
}

}  // namespace

TEST(SessionReplay, DeliversEverythingInOrderAndIgnoresCommands) {
  ffi::test::TempDir dir;
  SessionReplay replay(recordSession(dir), {0.0});
  EXPECT_TRUE(replay.intrinsics().has_value());
  TimedImage frame;
  ffi::msg::LaserScan scan;
  int frames = 0, scans = 0;
  std::optional<ffi::msg::Odometry> odom;
  while (replay.camera().read(frame, 10ms) == ReadStatus::Ok) {
    EXPECT_EQ(frame.stamp_ns, 1'000'000'000 + frames * 100'000'000LL);
    ++frames;
    if (auto o = replay.base().odometry()) odom = o;
    EXPECT_TRUE(odom.has_value());
    EXPECT_LE(odom->stamp_ns, replay.replayTime());  // never odometry from the future
    replay.base().command(0.5, 0.1);
    if (replay.lidar().read(scan, 10ms) == ReadStatus::Ok) ++scans;
  }
  EXPECT_EQ(frames, 10);
  EXPECT_EQ(scans, 10);
  EXPECT_EQ(replay.commandsIgnored(), 10);
  EXPECT_EQ(replay.lidar().read(scan, 10ms), ReadStatus::EndOfStream);
}

TEST(SessionReplay, RecordedRateAndAcceleration) {
  ffi::test::TempDir dir;
  const auto path = recordSession(dir);
  for (double rate : {1.0, 4.0}) {
    auto clock = std::make_shared<SimulatedClock>();
    SessionReplay replay(path, {rate}, clock);
    TimedImage frame;
    int n = 0;
    while (replay.camera().read(frame, 1s) == ReadStatus::Ok) ++n;
    EXPECT_EQ(n, 10);
    // 9 frame intervals of 100 ms, played at `rate`.
    EXPECT_EQ(clock->now(), static_cast<std::int64_t>(900'000'000 / rate)) << "rate " << rate;
  }
  // A timeout shorter than the wait for the next frame gives Timeout, then the frame.
  auto clock = std::make_shared<SimulatedClock>();
  SessionReplay replay(path, {1.0}, clock);
  TimedImage frame;
  EXPECT_EQ(replay.camera().read(frame, 10ms), ReadStatus::Ok);
  EXPECT_EQ(replay.camera().read(frame, 10ms), ReadStatus::Timeout);
  EXPECT_EQ(replay.camera().read(frame, 200ms), ReadStatus::Ok);
}

TEST(SessionReplay, AMapIsNotASession) {
  ffi::test::TempDir dir;
  EXPECT_THROW(SessionReplay(dir / "missing.ffisession"), ffi::mapformat::MapFormatError);
}
