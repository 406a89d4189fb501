// CARMEN replay on the real Intel lab logs: every scan parses, and an occupancy grid accumulated with the
// corrected poses is crisp where the one from raw odometry is not.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "ffi/drivers/carmen_log.hpp"
#include "ffi/drivers/opencv_camera.hpp"
#include "shared_data.hpp"
#include "temp_dir.hpp"

using namespace ffi::drivers;

namespace {

std::filesystem::path carmenDir() { return ffi::test::sharedDir() / "datasets" / "carmen"; }

// Share of distinct 10 cm cells among all scan endpoints: walls drawn with good poses fall into the
// same thin line of cells again and again; with drifting poses they smear over many more.
double cellsPerEndpoint(const std::vector<CarmenScan>& scans, bool use_odometry, std::size_t count) {
  std::set<std::pair<long, long>> cells;
  std::size_t endpoints = 0;
  const double step = static_cast<double>(scans.size()) / static_cast<double>(count);
  for (std::size_t k = 0; k < count; ++k) {
    const CarmenScan& s = scans[static_cast<std::size_t>(k * step)];
    const auto& pose = use_odometry ? s.odom_pose : s.laser_pose;
    for (std::size_t i = 0; i < s.scan.ranges.size(); ++i) {
      const float r = s.scan.ranges[i];
      if (!std::isfinite(r)) continue;
      const double a = pose.theta + s.scan.angle_min + static_cast<double>(i) * s.scan.angle_increment;
      cells.emplace(std::lround(std::floor((pose.x + r * std::cos(a)) / 0.1)), std::lround(std::floor((pose.y + r * std::sin(a)) / 0.1)));
      ++endpoints;
    }
  }
  return static_cast<double>(cells.size()) / static_cast<double>(endpoints);
}

}  // namespace

TEST(CarmenLog, ParsesEveryScanOfTheIntelLog) {
  const auto file = carmenDir() / "intel.clf";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "dataset not found at " << file;
  const CarmenLog log = readCarmenLog(file);
  EXPECT_EQ(log.scans.size(), 13631u);
  EXPECT_EQ(log.odometry.size(), 26915u);
  EXPECT_EQ(log.skipped_lines, 0);
  const auto& first = log.scans.front().scan;
  EXPECT_EQ(first.ranges.size(), 180u);
  EXPECT_NEAR(first.angle_min, -M_PI / 2, 1e-12);
  EXPECT_NEAR(first.angle_min + 179 * first.angle_increment, M_PI / 2, 1e-9);
  EXPECT_FLOAT_EQ(first.ranges[0], 1.07f);

  CarmenReplay replay(log);
  ffi::msg::LaserScan scan;
  int n = 0;
  while (replay.read(scan, std::chrono::milliseconds(0)) == ReadStatus::Ok) ++n;
  EXPECT_EQ(n, 13631);
  EXPECT_TRUE(replay.odometry().has_value());
}

TEST(CarmenLog, CorrectedPosesGiveACrispGridAndRawOdometryDoesNot) {
  const auto raw_file = carmenDir() / "intel.clf";
  const auto corrected_file = carmenDir() / "intel-corrected.log";
  if (!std::filesystem::exists(raw_file) || !std::filesystem::exists(corrected_file)) GTEST_SKIP() << "dataset not found";
  const CarmenLog raw = readCarmenLog(raw_file);
  const CarmenLog corrected = readCarmenLog(corrected_file);
  ASSERT_EQ(corrected.scans.size(), 910u);
  const std::size_t n = corrected.scans.size();  // the same number of scans from both logs
  const double crisp = cellsPerEndpoint(corrected.scans, false, n);
  const double drifted = cellsPerEndpoint(raw.scans, true, n);
  std::printf("[ info ] distinct 10 cm cells per endpoint over %zu scans: corrected %.3f, raw odometry %.3f\n", n, crisp,
              drifted);
  EXPECT_LT(crisp, 0.6 * drifted);
}

TEST(CarmenLog, MalformedLinesAreSkippedAndReported) {
  ffi::test::TempDir dir;
  const auto file = dir / "bad.clf";
  std::ofstream(file) << "# comment\n"
                      << "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 10.5 host 10.5\n"
                      << "FLASER 3 1.0 2.0\n"
                      << "FLASER 3 nan 99.0 1.5 1 2 0.5 1 2 0.5 11.0 host 11.0\n"
                      << "ODOM 1 2 0.5 0 0 0 11.0 host 11.0\n"
                      << "ODOM 1 2\n"
                      << "PARAM robot_width 0.5\n";
  const CarmenLog log = readCarmenLog(file);
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_EQ(log.odometry.size(), 1u);
  EXPECT_EQ(log.skipped_lines, 2);
  ASSERT_EQ(log.problems.size(), 2u);
  EXPECT_NE(log.problems[0].find("bad.clf:3"), std::string::npos) << log.problems[0];
  EXPECT_TRUE(std::isnan(log.scans[1].scan.ranges[0]));  // NaN stays "no return"
  EXPECT_TRUE(std::isnan(log.scans[1].scan.ranges[1]));  // beyond range_max
  EXPECT_FLOAT_EQ(log.scans[1].scan.ranges[2], 1.5f);
  EXPECT_THROW(readCarmenLog(dir / "missing.clf"), DriverError);
}
