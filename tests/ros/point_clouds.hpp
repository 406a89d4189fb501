#pragma once
// Test clouds: sensor_msgs/PointCloud2 with float32 x, y, z (and 4 bytes of padding per point, as many
// drivers pad). C++17: ROS 1's message headers.

#include <sensor_msgs/PointCloud2.h>

#include <array>
#include <cstring>
#include <vector>

namespace ffi::test {

inline sensor_msgs::PointCloud2 cloudOf(const std::vector<std::array<float, 3>>& points, ros::Time stamp = ros::Time(12, 500)) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = stamp;
  c.height = 1;
  c.width = static_cast<std::uint32_t>(points.size());
  for (const char* name : {"x", "y", "z"}) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = static_cast<std::uint32_t>(4 * c.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.point_step = 16;
  c.row_step = c.point_step * c.width;
  c.data.resize(c.row_step);
  for (std::size_t i = 0; i < points.size(); ++i) std::memcpy(c.data.data() + i * 16, points[i].data(), 12);
  return c;
}

}  // namespace ffi::test
