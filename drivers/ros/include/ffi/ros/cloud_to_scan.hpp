#pragma once
// A 3D LiDAR's sensor_msgs/PointCloud2 as the 2D scan the repeat runtime's obstacle grid reads: the
// points whose height lies in the band [min_z_m, max_z_m] (the cloud's own frame, z up, REP-103: for a
// driver that publishes in the sensor frame, heights relative to the sensor) are kept with PCL's
// pass-through filter, and each of `beams` directions (beam i covers [-pi + i inc, -pi + (i+1) inc),
// angle_min is its centre) gets the nearest kept point's distance in the x-y plane. A direction with
// points but none in the band is +inf (free); one without any point is NaN (no valid measurement: a
// blinded or covered sensor must not look like open space). Points with a non-finite coordinate are
// dropped. The header includes no PCL header.
// C++17 (ROS 1's message headers).

#include <sensor_msgs/PointCloud2.h>

#include "ffi/messages/laser_scan.hpp"
#include "ffi/ros/ros_drivers.hpp"

namespace ffi::ros1 {

// Throws ConversionError (message_conversions.hpp) for a cloud without float32 x, y and z fields or
// whose data is shorter than its header says.
msg::LaserScan cloudToScan(const sensor_msgs::PointCloud2& cloud, const CloudBand& band);

}  // namespace ffi::ros1
