#include "ffi/ros/cloud_to_scan.hpp"

#include <pcl/filters/passthrough.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "ffi/ros/message_conversions.hpp"

namespace ffi::ros1 {

namespace {

// The float32 field `name`'s byte offset in a point; throws when absent or of another type.
std::size_t floatField(const sensor_msgs::PointCloud2& cloud, const char* name) {
  for (const auto& f : cloud.fields) {
    if (f.name != name) continue;
    if (f.datatype != sensor_msgs::PointField::FLOAT32) throw ConversionError(std::string("PointCloud2 field ") + name + " is not float32");
    if (static_cast<std::uint64_t>(f.offset) + 4 > cloud.point_step) {
      throw ConversionError(std::string("PointCloud2 field ") + name + " lies outside the point (offset " + std::to_string(f.offset) + ", point_step " +
                            std::to_string(cloud.point_step) + ")");
    }
    return f.offset;
  }
  throw ConversionError(std::string("PointCloud2 has no ") + name + " field");
}

pcl::PointCloud<pcl::PointXYZ>::Ptr pointsOf(const sensor_msgs::PointCloud2& cloud) {
  const std::size_t ox = floatField(cloud, "x"), oy = floatField(cloud, "y"), oz = floatField(cloud, "z");
  const std::uint64_t n = static_cast<std::uint64_t>(cloud.width) * cloud.height;
  // In 64 bits: a header whose sizes overflow 32 bits must not pass for a small cloud.
  if (cloud.point_step < 12 || static_cast<std::uint64_t>(cloud.row_step) < static_cast<std::uint64_t>(cloud.width) * cloud.point_step ||
      static_cast<std::uint64_t>(cloud.data.size()) < static_cast<std::uint64_t>(cloud.row_step) * cloud.height || cloud.is_bigendian) {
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
  const double increment = 2.0 * M_PI / band.beams;
  const auto beamOf = [&](double x, double y) {
    return std::clamp(static_cast<int>(std::floor((std::atan2(y, x) + M_PI) / increment)), 0, band.beams - 1);
  };
  // A direction in which the sensor returned nothing at all (blinded, covered, out of range) is not
  // free space: NaN (REP-117: no valid measurement), so a blind LiDAR stops the robot (scan_invalid).
  // A direction whose points all lie above or below the band is free: +inf.
  std::vector<bool> returned(static_cast<std::size_t>(band.beams), false);
  for (const auto& p : *points) returned[static_cast<std::size_t>(beamOf(p.x, p.y))] = true;
  pcl::PointCloud<pcl::PointXYZ> kept;
  pcl::PassThrough<pcl::PointXYZ> pass;
  pass.setInputCloud(points);
  pass.setFilterFieldName("z");
  pass.setFilterLimits(static_cast<float>(band.min_z_m), static_cast<float>(band.max_z_m));
  pass.filter(kept);

  msg::LaserScan scan;
  scan.stamp_ns = toNanoseconds(cloud.header.stamp);
  scan.angle_min = -M_PI + increment / 2.0;  // beam i covers [-pi + i inc, -pi + (i + 1) inc): its centre
  scan.angle_increment = increment;
  scan.range_min = 0.0;
  scan.range_max = 0.0;
  scan.ranges.resize(static_cast<std::size_t>(band.beams));
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    scan.ranges[i] = returned[i] ? std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
  }
  for (const auto& p : kept) {
    const double r = std::hypot(p.x, p.y);
    auto& slot = scan.ranges[static_cast<std::size_t>(beamOf(p.x, p.y))];
    if (r < slot) slot = static_cast<float>(r);
    scan.range_max = std::max(scan.range_max, r);
  }
  scan.range_max = std::max(scan.range_max * 1.01, 1.0);  // every kept point is a return within range
  return scan;
}

}  // namespace ffi::ros1
