#pragma once
// A 3D LiDAR's sensor_msgs/PointCloud2 as the 2D scan the repeat runtime's obstacle grid reads: the
// points whose height lies in the band [min_z_m, max_z_m] (the cloud's frame, z up, REP-103) are kept
// with PCL's pass-through filter, and each of `beams` directions (from -pi, counter-clockwise) gets the
// nearest kept point's distance in the x-y plane; a direction without a point is +inf (REP-117: no
// return). Points with a non-finite coordinate are dropped. The header includes no PCL header.
// C++17 (ROS 1's message headers).

#include <sensor_msgs/PointCloud2.h>

#include "ffi/messages/laser_scan.hpp"
#include "ffi/ros/ros_drivers.hpp"

namespace ffi::ros1 {

// Throws ConversionError (message_conversions.hpp) for a cloud without float32 x, y and z fields or
// whose data is shorter than its header says.
msg::LaserScan cloudToScan(const sensor_msgs::PointCloud2& cloud, const CloudBand& band);

}  // namespace ffi::ros1
