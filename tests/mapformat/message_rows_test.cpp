// The robot's messages become session rows and back without losing a field (message_rows.hpp), and a
// scan recorded through the writer reads back as the message that was recorded.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ffi/mapformat/message_rows.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "fixtures.hpp"
#include "temp_dir.hpp"

using namespace ffi::mapformat;

TEST(MessageRows, EveryFieldSurvivesTheRoundTrip) {
  const ffi::msg::LaserScan scan{123, -1.5, 0.01, 0.1, 30.0, {1.0f, std::numeric_limits<float>::infinity(), 2.5f}};
  const ffi::msg::LaserScan scan_back = toMessage(toRow(scan));
  EXPECT_EQ(scan_back.stamp_ns, 123);
  EXPECT_EQ(scan_back.angle_min, -1.5);
  EXPECT_EQ(scan_back.angle_increment, 0.01);
  EXPECT_EQ(scan_back.range_min, 0.1);
  EXPECT_EQ(scan_back.range_max, 30.0);
  EXPECT_EQ(scan_back.ranges, scan.ranges);
  EXPECT_EQ(toRow(scan).id, 0);  // the writer assigns ids

  const ffi::msg::Odometry odom{77, 1.0, -2.0, 0.5, 0.3, -0.1};
  const ffi::msg::Odometry odom_back = toMessage(toRow(odom));
  EXPECT_EQ(odom_back.stamp_ns, 77);
  EXPECT_EQ(odom_back.x, 1.0);
  EXPECT_EQ(odom_back.y, -2.0);
  EXPECT_EQ(odom_back.theta, 0.5);
  EXPECT_EQ(odom_back.v, 0.3);
  EXPECT_EQ(odom_back.omega, -0.1);

  const VelocityCommand command = toRow(5, {0.4, 0.2}, "joystick");
  EXPECT_EQ(command.stamp_ns, 5);
  EXPECT_EQ(command.source, "joystick");
  EXPECT_EQ(toMessage(command).v, 0.4);
  EXPECT_EQ(toMessage(command).omega, 0.2);
}

TEST(MessageRows, ARecordedScanReadsBackAsTheMessageRecorded) {
  ffi::test::TempDir dir;
  const ffi::msg::LaserScan scan{1'000, -1.0, 0.5, 0.1, 10.0, {1.0f, std::nanf(""), -std::numeric_limits<float>::infinity()}};
  {
    SessionWriter writer(dir / "s.ffisession", ffi::test::sampleSessionInfo());
    writer.addScan(toRow(scan));
    writer.flush();
  }
  SessionReader reader(dir / "s.ffisession");
  int n = 0;
  for (const LaserScan& row : reader.scans()) {
    const ffi::msg::LaserScan back = toMessage(row);
    EXPECT_EQ(back.stamp_ns, scan.stamp_ns);
    ASSERT_EQ(back.ranges.size(), 3u);
    EXPECT_EQ(back.ranges[0], 1.0f);
    EXPECT_TRUE(std::isnan(back.ranges[1]));  // REP-117 values are stored as they are
    EXPECT_TRUE(std::isinf(back.ranges[2]) && back.ranges[2] < 0);
    ++n;
  }
  EXPECT_EQ(n, 1);
}
