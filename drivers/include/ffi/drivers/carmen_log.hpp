#pragma once
// CARMEN laser logs (`FLASER` and `ODOM` lines), as in shared/datasets/carmen:
//   FLASER n r_1 ... r_n x y theta odom_x odom_y odom_theta timestamp host logger_timestamp
//   ODOM x y theta tv rv accel timestamp host logger_timestamp
// FLASER beams go from -90 to +90 degrees (right to left) in n - 1 equal steps.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ffi/drivers/sensor_interfaces.hpp"
#include "ffi/messages/pose.hpp"

namespace ffi::drivers {

struct CarmenScan {
  msg::LaserScan scan;        // stamp from the log's timestamp field
  msg::Pose2D laser_pose;  // x y theta of the line (corrected in "-corrected" logs)
  msg::Pose2D odom_pose;   // odom_x odom_y odom_theta of the line
};

struct CarmenLog {
  std::vector<CarmenScan> scans;
  std::vector<msg::Odometry> odometry;  // from ODOM lines
  int skipped_lines = 0;                            // malformed FLASER / ODOM lines
  std::vector<std::string> problems;                // the first few, with line numbers
};

struct CarmenConfig {
  double range_max = 50.0;  // m; longer readings (the sensor's "no return" values) are marked invalid
  double range_min = 0.0;   // m
};

// Throws DriverError when the file cannot be read. Malformed lines are skipped and counted.
CarmenLog readCarmenLog(const std::filesystem::path& path, const CarmenConfig& config = {});

// A CARMEN log as LiDAR + base (odometry from ODOM lines, or from the FLASER odom fields when the log has
// no ODOM lines), delivered as fast as they are read.
class CarmenReplay final : public Lidar, public Base {
 public:
  explicit CarmenReplay(CarmenLog log);
  ReadStatus read(msg::LaserScan& scan, std::chrono::milliseconds timeout) override;
  void command(double, double) override {}
  std::optional<msg::Odometry> odometry() override;
  std::string describe() const override;

 private:
  CarmenLog log_;
  std::size_t next_scan_ = 0, next_odom_ = 0;
  Nanoseconds time_ = 0;
};

}  // namespace ffi::drivers
