#include "ffi/ros/cloud_to_scan.hpp"

#include <pcl/filters/passthrough.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "ffi/ros/message_conversions.hpp"

namespace ffi::ros1 {

namespace {

// The float32 field `name`'s byte offset in a point; throws when absent or of another type.
std::size_t floatField(const sensor_msgs::PointCloud2& cloud, const char* name) {
  for (const auto& f : cloud.fields) {
    if (f.name != name) continue;
    if (f.datatype != sensor_msgs::PointField::FLOAT32) throw ConversionError(std::string("PointCloud2 field ") + name + " is not float32");
    return f.offset;
  }
  throw ConversionError(std::string("PointCloud2 has no ") + name + " field");
}

pcl::PointCloud<pcl::PointXYZ>::Ptr pointsOf(const sensor_msgs::PointCloud2& cloud) {
  const std::size_t ox = floatField(cloud, "x"), oy = floatField(cloud, "y"), oz = floatField(cloud, "z");
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (cloud.point_step < 12 || cloud.row_step < cloud.width * cloud.point_step ||
      cloud.data.size() < static_cast<std::size_t>(cloud.row_step) * cloud.height || cloud.is_bigendian) {
    throw ConversionError("PointCloud2 data does not match its header (width, height, point_step, row_step) or is big-endian");
  }
  auto points = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  points->reserve(n);
  for (std::uint32_t row = 0; row < cloud.height; ++row) {
    for (std::uint32_t col = 0; col < cloud.width; ++col) {
      const std::uint8_t* p = cloud.data.data() + static_cast<std::size_t>(row) * cloud.row_step + static_cast<std::size_t>(col) * cloud.point_step;
      float x = 0, y = 0, z = 0;
      std::memcpy(&x, p + ox, 4);
      std::memcpy(&y, p + oy, 4);
      std::memcpy(&z, p + oz, 4);
      if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) points->push_back({x, y, z});
    }
  }
  return points;
}

}  // namespace

msg::LaserScan cloudToScan(const sensor_msgs::PointCloud2& cloud, const CloudBand& band) {
  const auto points = pointsOf(cloud);
  pcl::PointCloud<pcl::PointXYZ> kept;
  pcl::PassThrough<pcl::PointXYZ> pass;
  pass.setInputCloud(points);
  pass.setFilterFieldName("z");
  pass.setFilterLimits(static_cast<float>(band.min_z_m), static_cast<float>(band.max_z_m));
  pass.filter(kept);

  msg::LaserScan scan;
  scan.stamp_ns = toNanoseconds(cloud.header.stamp);
  scan.angle_min = -M_PI;
  scan.angle_increment = 2.0 * M_PI / band.beams;
  scan.range_min = 0.0;
  scan.range_max = 0.0;
  scan.ranges.assign(static_cast<std::size_t>(band.beams), std::numeric_limits<float>::infinity());
  for (const auto& p : kept) {
    const double r = std::hypot(p.x, p.y);
    int beam = static_cast<int>(std::floor((std::atan2(p.y, p.x) + M_PI) / scan.angle_increment));
    beam = std::clamp(beam, 0, band.beams - 1);
    auto& slot = scan.ranges[static_cast<std::size_t>(beam)];
    if (r < slot) slot = static_cast<float>(r);
    scan.range_max = std::max(scan.range_max, r);
  }
  scan.range_max = std::max(scan.range_max * 1.01, 1.0);  // every kept point is a return within range
  return scan;
}

}  // namespace ffi::ros1
