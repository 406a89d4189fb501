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
  EXPECT_DOUBLE_EQ(scan.angle_min, -M_PI);
  EXPECT_NEAR(scan.angle_increment, M_PI / 180.0, 1e-12);
  // Beam i covers [-pi + i deg, -pi + (i+1) deg): straight ahead (0 rad) is beam 180, left (pi/2) beam 270.
  EXPECT_FLOAT_EQ(scan.ranges[180], 2.0f);
  EXPECT_FLOAT_EQ(scan.ranges[270], 1.5f);
  int returns = 0;
  for (float r : scan.ranges) returns += std::isfinite(r) ? 1 : 0;
  EXPECT_EQ(returns, 2);  // everything else: +inf, no return (REP-117)
  EXPECT_GE(scan.range_max, 2.0);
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
  EXPECT_EQ(ffi::ros1::cloudToScan(cloudOf({}), {}).ranges.size(), 360u);  // an empty cloud: no returns, not an error
}
