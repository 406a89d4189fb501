#pragma once
// ROS 1 bag -> teach session (.ffisession), so that recordings people already have become maps with
// `ffi-map build`. Reads with Debian's rosbag storage library; converts with drivers/ros's message
// conversions; writes the session through mapformat's SessionWriter into OUT.partial and renames it to
// OUT only when everything was read: a damaged bag, a missing topic, an unsupported encoding or
// odometry that does not cover the images leave nothing behind.
//
// Times: header stamps (a message whose stamp is zero takes the time it was recorded at, counted in
// the result); Twist commands carry no header and always take the recording time.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ffi::toolkit {

struct BagImportOptions {
  std::string image_topic;        // sensor_msgs/Image or sensor_msgs/CompressedImage (required)
  std::string odom_topic;         // nav_msgs/Odometry (required)
  std::string scan_topic;         // sensor_msgs/LaserScan (optional)
  std::string cmd_topic;          // geometry_msgs/Twist, the operator's commands (optional)
  std::string camera_info_topic;  // sensor_msgs/CameraInfo; empty: <image topic's namespace>/camera_info if the bag has it
  std::string encoding = "jpeg";  // how frames are stored: jpeg or png (lossless); CompressedImage bytes are kept as they are
  int jpeg_quality = 85;          // 1..100, for encoding jpeg (as ffi-teach)
  double coverage_tolerance_s = 0.2;     // an image this close outside the odometry's time span still counts as covered
  double max_uncovered_fraction = 0.1;   // more images than this outside the odometry span: refused
  std::string robot;              // free text for the session's metadata
  bool overwrite = false;         // replace OUT if it exists
};

struct BagImportResult {
  std::int64_t frames = 0, scans = 0, odometry = 0, commands = 0;
  std::int64_t skipped_frames = 0;     // outside the odometry's time span (within max_uncovered_fraction)
  std::int64_t stamps_from_bag = 0;    // messages with a zero header stamp, given their recording time
  double duration_s = 0.0;             // first to last image
  bool intrinsics = false;             // CameraInfo found and stored
  std::string image_type;              // sensor_msgs/Image or sensor_msgs/CompressedImage
  std::vector<std::string> topics;     // every topic of the bag, "name (type, count)"
};

// What went wrong, for people: the file, the topic, what to do.
class BagImportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `progress(done, total)`: messages read so far of those to import.
BagImportResult importBag(const std::filesystem::path& bag, const std::filesystem::path& out, const BagImportOptions& options,
                          const std::function<void(std::int64_t, std::int64_t)>& progress = {});

}  // namespace ffi::toolkit
