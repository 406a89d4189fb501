// A 3D LiDAR's PointCloud2 reduced to the scan plane (drivers/ros/cloud_to_scan.hpp), against hand
// computation: which points the height band keeps, the nearest per direction, and clouds that are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "ffi/ros/cloud_to_scan.hpp"
#include "ffi/ros/message_conversions.hpp"
#include "point_clouds.hpp"

using ffi::test::cloudOf;

TEST(CloudToScan, KeepsTheHeightBandAndTheNearestPointPerDirection) {
  const float nan = std::nanf("");
  const auto scan = ffi::ros1::cloudToScan(cloudOf({{2.0f, 0.0f, 0.5f},     // ahead, 2 m, in the band
                                                    {3.0f, 0.0f, 0.5f},     // behind it in the same direction: not the nearest
                                                    {1.0f, 0.0f, 2.5f},     // above the band (a ceiling)
                                                    {0.5f, 0.0f, 0.0f},     // below it (the floor)
                                                    {0.0f, 1.5f, 1.0f},     // left, 1.5 m
                                                    {nan, 1.0f, 1.0f}}),    // a failed return
                                           {0.05, 1.5, 360});
  EXPECT_EQ(scan.stamp_ns, 12'000'000'500);
  ASSERT_EQ(scan.ranges.size(), 360u);
  EXPECT_NEAR(scan.angle_increment, M_PI / 180.0, 1e-12);
  EXPECT_NEAR(scan.angle_min, -M_PI + M_PI / 360.0, 1e-12);  // the centre of beam 0
  // Beam i covers [-pi + i deg, -pi + (i+1) deg): straight ahead (0 rad) is beam 180, left (pi/2) beam 270.
  EXPECT_FLOAT_EQ(scan.ranges[180], 2.0f);
  EXPECT_FLOAT_EQ(scan.ranges[270], 1.5f);
  int returns = 0, free = 0;
  for (float r : scan.ranges) {
    returns += std::isfinite(r) ? 1 : 0;
    free += std::isinf(r) ? 1 : 0;
  }
  EXPECT_EQ(returns, 2);
  EXPECT_EQ(free, 0);  // every other direction had no point at all: NaN, not free space
  EXPECT_GE(scan.range_max, 2.0);
  // A direction with points only above or below the band is free (+inf).
  const auto over = ffi::ros1::cloudToScan(cloudOf({{0.0f, -2.0f, 3.0f}}), {0.05, 1.5, 360});
  EXPECT_TRUE(std::isinf(over.ranges[90]) && over.ranges[90] > 0) << over.ranges[90];  // right (-pi/2): beam 90
}

// A blinded or covered sensor (an empty cloud, or every point NaN) is no measurement at all, not open
// space: every beam NaN, which the safety supervisor stops on (scan_invalid).
TEST(CloudToScan, ABlindSensorIsNoMeasurementNotFreeSpace) {
  const float nan = std::nanf("");
  for (const auto& cloud : {cloudOf({}), cloudOf({{nan, nan, nan}, {nan, 1.0f, 0.5f}})}) {
    const auto scan = ffi::ros1::cloudToScan(cloud, {});
    ASSERT_EQ(scan.ranges.size(), 360u);
    for (float r : scan.ranges) EXPECT_TRUE(std::isnan(r));
  }
}

TEST(CloudToScan, ACloudWithoutCoordinatesOrShorterThanItsHeaderIsRefused) {
  auto no_z = cloudOf({{1, 0, 0}});
  no_z.fields.pop_back();
  EXPECT_THROW(ffi::ros1::cloudToScan(no_z, {}), ffi::ros1::ConversionError);
  auto doubles = cloudOf({{1, 0, 0}});
  doubles.fields[0].datatype = sensor_msgs::PointField::FLOAT64;
  EXPECT_THROW(ffi::ros1::cloudToScan(doubles, {}), ffi::ros1::ConversionError);
  auto short_data = cloudOf({{1, 0, 0}, {2, 0, 0}});
  short_data.data.resize(20);
  EXPECT_THROW(ffi::ros1::cloudToScan(short_data, {}), ffi::ros1::ConversionError);
  // A header whose width x point_step overflows 32 bits, and a field beyond the point, are refused too.
  auto huge = cloudOf({{1, 0, 0}});
  huge.width = 0x10000001u;
  huge.row_step = 16;
  EXPECT_THROW(ffi::ros1::cloudToScan(huge, {}), ffi::ros1::ConversionError);
  auto outside = cloudOf({{1, 0, 0}});
  outside.fields[2].offset = 1000;
  EXPECT_THROW(ffi::ros1::cloudToScan(outside, {}), ffi::ros1::ConversionError);
}
