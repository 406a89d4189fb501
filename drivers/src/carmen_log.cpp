#include "ffi/drivers/carmen_log.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "ffi/drivers/opencv_camera.hpp"

namespace ffi::drivers {

namespace {

// Like `in >> value`, but also reads "nan" and "inf" (which loggers do write).
bool readNumber(std::istringstream& in, double& value) {
  std::string token;
  if (!(in >> token)) return false;
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0';
}

Nanoseconds toNs(double seconds) { return static_cast<Nanoseconds>(std::llround(seconds * 1e9)); }

bool parseFlaser(std::istringstream& in, const CarmenConfig& config, CarmenScan& out, std::string& why) {
  int n = 0;
  if (!(in >> n) || n <= 1 || n > 100000) {
    why = "bad beam count";
    return false;
  }
  auto& s = out.scan;
  s.ranges.resize(static_cast<std::size_t>(n));
  for (auto& r : s.ranges) {
    double value = 0.0;
    if (!readNumber(in, value)) {
      why = "fewer than " + std::to_string(n) + " ranges";
      return false;
    }
    r = static_cast<float>(value);
    if (!std::isfinite(value) || value >= config.range_max || value < config.range_min) r = std::nanf("");
  }
  double x, y, th, ox, oy, oth, stamp;
  if (!readNumber(in, x) || !readNumber(in, y) || !readNumber(in, th) || !readNumber(in, ox) || !readNumber(in, oy) ||
      !readNumber(in, oth) || !readNumber(in, stamp) || !std::isfinite(x + y + th + ox + oy + oth + stamp)) {
    why = "missing poses or timestamp";
    return false;
  }
  out.laser_pose = {x, y, th};
  out.odom_pose = {ox, oy, oth};
  s.stamp_ns = toNs(stamp);
  s.angle_min = -M_PI / 2.0;
  s.angle_increment = M_PI / (n - 1);
  s.range_min = config.range_min;
  s.range_max = config.range_max;
  return true;
}

}  // namespace

CarmenLog readCarmenLog(const std::filesystem::path& path, const CarmenConfig& config) {
  std::ifstream file(path);
  if (!file) throw DriverError(path.string() + ": cannot read the CARMEN log");
  CarmenLog log;
  std::string line;
  int line_no = 0;
  const auto skip = [&](const std::string& why) {
    ++log.skipped_lines;
    if (log.problems.size() < 10) log.problems.push_back(path.string() + ":" + std::to_string(line_no) + ": " + why);
  };
  while (std::getline(file, line)) {
    ++line_no;
    std::istringstream in(line);
    std::string tag;
    if (!(in >> tag) || tag[0] == '#') continue;
    if (tag == "FLASER") {
      CarmenScan scan;
      std::string why;
      if (parseFlaser(in, config, scan, why)) {
        log.scans.push_back(std::move(scan));
      } else {
        skip("FLASER line: " + why);
      }
    } else if (tag == "ODOM") {
      double x, y, th, tv, rv, accel, stamp;
      if (in >> x >> y >> th >> tv >> rv >> accel >> stamp && std::isfinite(x) && std::isfinite(y) && std::isfinite(th)) {
        log.odometry.push_back({toNs(stamp), x, y, th, tv, rv});
      } else {
        skip("ODOM line: missing or non-finite fields");
      }
    }
  }
  return log;
}

CarmenReplay::CarmenReplay(CarmenLog log) : log_(std::move(log)) {
  if (log_.odometry.empty()) {
    for (const auto& s : log_.scans) {
      log_.odometry.push_back({s.scan.stamp_ns, s.odom_pose.x, s.odom_pose.y, s.odom_pose.theta, 0.0, 0.0});
    }
  }
}

ReadStatus CarmenReplay::read(msg::LaserScan& scan, std::chrono::milliseconds) {
  if (next_scan_ >= log_.scans.size()) return ReadStatus::EndOfStream;
  scan = log_.scans[next_scan_++].scan;
  time_ = scan.stamp_ns;
  return ReadStatus::Ok;
}

std::optional<msg::Odometry> CarmenReplay::odometry() {
  std::optional<msg::Odometry> newest;
  while (next_odom_ < log_.odometry.size() && log_.odometry[next_odom_].stamp_ns <= time_) newest = log_.odometry[next_odom_++];
  return newest;
}

std::string CarmenReplay::describe() const {
  return "CARMEN log replay (" + std::to_string(log_.scans.size()) + " scans, " + std::to_string(log_.odometry.size()) +
         " odometry samples)";
}

}  // namespace ffi::drivers
