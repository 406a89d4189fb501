#include "bag_import.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "ffi/mapformat/errors.hpp"
#include "ffi/mapformat/message_rows.hpp"
#include "ffi/mapformat/output_path.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "ffi/ros/message_conversions.hpp"
#include "import/bag_structure.hpp"

namespace ffi::toolkit {

namespace {

constexpr const char* kImage = "sensor_msgs/Image";
constexpr const char* kCompressed = "sensor_msgs/CompressedImage";
constexpr const char* kCameraInfo = "sensor_msgs/CameraInfo";
constexpr const char* kOdometry = "nav_msgs/Odometry";
constexpr const char* kScan = "sensor_msgs/LaserScan";
constexpr const char* kTwist = "geometry_msgs/Twist";

struct TopicInfo {
  std::string type;
  std::int64_t count = 0;
};

// <namespace of the image topic>/camera_info: /camera/image_raw and /camera/image_raw/compressed both
// give /camera/camera_info.
std::string defaultCameraInfoTopic(std::string image_topic) {
  const std::string compressed = "/compressed";
  if (image_topic.size() > compressed.size() && image_topic.compare(image_topic.size() - compressed.size(), compressed.size(), compressed) == 0) image_topic.resize(image_topic.size() - compressed.size());
  const auto slash = image_topic.rfind('/');
  return (slash == std::string::npos ? std::string() : image_topic.substr(0, slash)) + "/camera_info";
}

void removePartial(const std::filesystem::path& partial) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(partial.string() + suffix, ec);
}

std::string seconds(double s) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(2);
  out << s;
  return out.str();
}

class Importer {
 public:
  Importer(const std::filesystem::path& bag_path, const BagImportOptions& o) : path_(bag_path), o_(o) {}

  BagImportResult run(const std::filesystem::path& partial, const std::function<void(std::int64_t, std::int64_t)>& progress);

 private:
  std::string where() const { return path_.string(); }
  [[noreturn]] void fail(const std::string& what) const { throw BagImportError(where() + ": " + what); }
  std::string topicList() const {
    std::string out;
    for (const auto& [name, t] : topics_) out += (out.empty() ? "" : ", ") + name + " (" + t.type + ", " + std::to_string(t.count) + ")";
    return out.empty() ? "none" : out;
  }
  // The topic must be in the bag with one of `types`; returns its type.
  std::string require(const std::string& option, const std::string& topic, std::initializer_list<const char*> types) const {
    const auto it = topics_.find(topic);
    if (it == topics_.end()) fail("no topic " + topic + " (" + option + "); the bag's topics: " + topicList());
    for (const char* t : types) {
      if (it->second.type == t) return t;
    }
    std::string wanted;
    for (const char* t : types) wanted += (wanted.empty() ? "" : " or ") + std::string(t);
    fail("topic " + topic + " (" + option + ") carries " + it->second.type + ", not " + wanted);
  }
  msg::Nanoseconds stampOf(const ros::Time& header, const rosbag::MessageInstance& m) {
    if (header.isZero()) {
      ++result_.stamps_from_bag;
      return ros1::toNanoseconds(m.getTime());
    }
    return ros1::toNanoseconds(header);
  }

  std::filesystem::path path_;
  BagImportOptions o_;
  rosbag::Bag bag_;
  std::map<std::string, TopicInfo> topics_;
  BagImportResult result_;
};

BagImportResult Importer::run(const std::filesystem::path& partial, const std::function<void(std::int64_t, std::int64_t)>& progress) {
  try {
    checkBagStructure(path_);  // before rosbag, which allocates whatever a length field claims
  } catch (const BagStructureError& e) {
    throw BagImportError(path_.string() + ": not a readable ROS 1 bag (" + e.what() +
                         "): damaged or truncated? An unindexed bag (a recording that was killed) may be repaired with `rosbag reindex`");
  }
  bag_.open(path_.string(), rosbag::bagmode::Read);
  {
    rosbag::View all(bag_);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) topics_[c->topic].type = c->datatype;
    for (auto& [name, t] : topics_) t.count = static_cast<std::int64_t>(rosbag::View(bag_, rosbag::TopicQuery(name)).size());
  }
  for (const auto& [name, t] : topics_) result_.topics.push_back(name + " (" + t.type + ", " + std::to_string(t.count) + ")");
  result_.image_type = require("--image-topic", o_.image_topic, {kImage, kCompressed});
  require("--odom-topic", o_.odom_topic, {kOdometry});
  if (!o_.scan_topic.empty()) require("--scan-topic", o_.scan_topic, {kScan});
  if (!o_.cmd_topic.empty()) require("--cmd-topic", o_.cmd_topic, {kTwist});
  std::string info_topic = o_.camera_info_topic;
  if (info_topic.empty()) {
    const std::string guess = defaultCameraInfoTopic(o_.image_topic);
    if (topics_.count(guess) && topics_.at(guess).type == kCameraInfo) info_topic = guess;
  } else {
    require("--camera-info-topic", info_topic, {kCameraInfo});
  }
  if (topics_.at(o_.image_topic).count == 0) fail("topic " + o_.image_topic + " has no messages");

  // The odometry's time span, and the camera's intrinsics, before anything is written.
  msg::Nanoseconds odom_first = std::numeric_limits<msg::Nanoseconds>::max(), odom_last = std::numeric_limits<msg::Nanoseconds>::min();
  for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(o_.odom_topic))) {
    const auto odom = m.instantiate<nav_msgs::Odometry>();
    if (!odom) continue;
    const auto t = ros1::toNanoseconds(odom->header.stamp.isZero() ? m.getTime() : odom->header.stamp);
    odom_first = std::min(odom_first, t);
    odom_last = std::max(odom_last, t);
  }
  if (odom_first > odom_last) fail("topic " + o_.odom_topic + " has no odometry messages: a map needs odometry between keyframes");
  std::optional<msg::CameraIntrinsics> intrinsics;
  if (!info_topic.empty()) {
    for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(info_topic))) {
      const auto info = m.instantiate<sensor_msgs::CameraInfo>();
      if (!info) continue;
      try {
        intrinsics = ros1::intrinsicsFromRos(*info);
      } catch (const ros1::ConversionError& e) {
        fail("topic " + info_topic + ": " + e.what());
      }
      break;
    }
  }
  // Images the odometry does not cover.
  const auto tolerance = static_cast<msg::Nanoseconds>(o_.coverage_tolerance_s * 1e9);
  const auto covered = [&](msg::Nanoseconds t) { return t >= odom_first - tolerance && t <= odom_last + tolerance; };
  std::int64_t images = 0, uncovered = 0;
  msg::Nanoseconds image_first = std::numeric_limits<msg::Nanoseconds>::max(), image_last = std::numeric_limits<msg::Nanoseconds>::min();
  for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(o_.image_topic))) {
    ros::Time stamp;
    if (const auto im = m.instantiate<sensor_msgs::Image>()) stamp = im->header.stamp;
    else if (const auto cm = m.instantiate<sensor_msgs::CompressedImage>()) stamp = cm->header.stamp;
    const auto t = ros1::toNanoseconds(stamp.isZero() ? m.getTime() : stamp);
    ++images;
    if (!covered(t)) ++uncovered;
    image_first = std::min(image_first, t);
    image_last = std::max(image_last, t);
  }
  if (static_cast<double>(uncovered) > o_.max_uncovered_fraction * static_cast<double>(images)) {
    fail("odometry on " + o_.odom_topic + " covers " + seconds(static_cast<double>(odom_last - odom_first) / 1e9) + " s, the images on " +
         o_.image_topic + " span " + seconds(static_cast<double>(image_last - image_first) / 1e9) + " s: " + std::to_string(uncovered) + " of " +
         std::to_string(images) + " images have no odometry around them (stamps on different clocks, or odometry recorded for only part of the drive?)");
  }

  mapformat::SessionInfo info;
  info.driver = "rosbag";
  info.robot = o_.robot;
  info.camera = intrinsics;
  info.config_yaml = "import_bag:\n  bag: " + path_.string() + "\n  image_topic: " + o_.image_topic + "\n  odom_topic: " + o_.odom_topic +
                     "\n  scan_topic: " + (o_.scan_topic.empty() ? "~" : o_.scan_topic) + "\n  cmd_topic: " + (o_.cmd_topic.empty() ? "~" : o_.cmd_topic) +
                     "\n  camera_info_topic: " + (info_topic.empty() ? "~" : info_topic) + "\n  encoding: " + o_.encoding + "\n";
  mapformat::SessionWriterOptions wo;
  wo.overwrite = true;  // the .partial of an earlier failed import
  mapformat::SessionWriter writer(partial, info, wo);
  result_.intrinsics = intrinsics.has_value();

  std::vector<std::string> wanted{o_.image_topic, o_.odom_topic};
  if (!o_.scan_topic.empty()) wanted.push_back(o_.scan_topic);
  if (!o_.cmd_topic.empty()) wanted.push_back(o_.cmd_topic);
  rosbag::View view(bag_, rosbag::TopicQuery(wanted));
  const auto total = static_cast<std::int64_t>(view.size());
  std::int64_t done = 0;
  const bool jpeg = o_.encoding == "jpeg";
  const std::vector<int> params = jpeg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, o_.jpeg_quality} : std::vector<int>{};
  for (const rosbag::MessageInstance& m : view) {
    const std::string& topic = m.getTopic();
    if (topic == o_.image_topic) {
      mapformat::CameraFrame frame;
      try {
        if (const auto im = m.instantiate<sensor_msgs::Image>()) {
          frame.stamp_ns = stampOf(im->header.stamp, m);
          const cv::Mat image = ros1::imageFromRos(*im);
          cv::imencode(jpeg ? ".jpg" : ".png", image, frame.data, params);
          frame.encoding = jpeg ? "jpeg" : "png";
          frame.width = image.cols;
          frame.height = image.rows;
        } else if (const auto cm = m.instantiate<sensor_msgs::CompressedImage>()) {
          frame.stamp_ns = stampOf(cm->header.stamp, m);
          const cv::Mat image = ros1::imageFromRos(*cm);  // decoded once: checks the bytes and gives the size
          frame.encoding = ros1::compressedFormat(*cm);
          frame.data.assign(cm->data.begin(), cm->data.end());
          frame.width = image.cols;
          frame.height = image.rows;
        }
      } catch (const ros1::ConversionError& e) {
        fail("topic " + o_.image_topic + ", message " + std::to_string(result_.frames + result_.skipped_frames + 1) + ": " + e.what());
      }
      if (!covered(frame.stamp_ns)) {
        ++result_.skipped_frames;
      } else {
        writer.addFrame(frame);
        ++result_.frames;
      }
    } else if (topic == o_.odom_topic) {
      if (const auto odom = m.instantiate<nav_msgs::Odometry>()) {
        auto o = ros1::odometryFromRos(*odom);
        o.stamp_ns = stampOf(odom->header.stamp, m);
        writer.addOdometry(mapformat::toRow(o));
        ++result_.odometry;
      }
    } else if (topic == o_.scan_topic) {
      if (const auto scan = m.instantiate<sensor_msgs::LaserScan>()) {
        auto s = ros1::scanFromRos(*scan);
        s.stamp_ns = stampOf(scan->header.stamp, m);
        writer.addScan(mapformat::toRow(s));
        ++result_.scans;
      }
    } else if (topic == o_.cmd_topic) {
      if (const auto twist = m.instantiate<geometry_msgs::Twist>()) {
        const auto v = ros1::velocityFromRos(*twist);
        writer.addCommand({0, ros1::toNanoseconds(m.getTime()), v.v, v.omega, "ros:" + o_.cmd_topic});
        ++result_.commands;
      }
    }
    if (progress) progress(++done, total);
  }
  if (result_.frames == 0) fail("none of the images on " + o_.image_topic + " has odometry around it");
  writer.addEvent({0, image_last, mapformat::EventLevel::Info, "stop",
                   "imported from " + path_.filename().string() + ": " + std::to_string(result_.frames) + " frames"});
  writer.flush();
  result_.duration_s = static_cast<double>(image_last - image_first) / 1e9;
  return result_;
}

}  // namespace

BagImportResult importBag(const std::filesystem::path& bag, const std::filesystem::path& out, const BagImportOptions& options,
                          const std::function<void(std::int64_t, std::int64_t)>& progress) {
  if (options.image_topic.empty()) throw BagImportError("--image-topic is required (the bag's camera topic)");
  if (options.odom_topic.empty()) throw BagImportError("--odom-topic is required (the bag's nav_msgs/Odometry topic)");
  if (options.encoding != "png" && options.encoding != "jpeg") throw BagImportError("encoding '" + options.encoding + "': use png or jpeg");
  if (options.jpeg_quality < 1 || options.jpeg_quality > 100) throw BagImportError("jpeg quality " + std::to_string(options.jpeg_quality) + ": use 1..100");
  if (!(options.coverage_tolerance_s >= 0.0 && options.coverage_tolerance_s <= 10.0)) throw BagImportError("coverage tolerance must be 0..10 s");
  if (!(options.max_uncovered_fraction >= 0.0 && options.max_uncovered_fraction <= 1.0)) throw BagImportError("max uncovered fraction must be 0..1");
  if (!std::filesystem::is_regular_file(bag)) throw BagImportError(bag.string() + ": no such file");
  if (mapformat::sameFile(bag, out)) throw BagImportError(out.string() + ": is the bag being imported; the session must not replace it (choose another output path)");
  if (std::filesystem::exists(out) && !options.overwrite) {
    throw BagImportError(out.string() + " exists; choose another name or pass --force to replace it");
  }
  const std::filesystem::path partial = out.string() + ".partial";
  BagImportResult result;
  try {
    {
      Importer importer(bag, options);
      result = importer.run(partial, progress);
    }  // the writer and the bag are closed here
    std::filesystem::rename(partial, out);
  } catch (const BagImportError&) {
    removePartial(partial);
    throw;
  } catch (const rosbag::BagException& e) {
    removePartial(partial);
    throw BagImportError(bag.string() + ": not a readable ROS 1 bag (" + std::string(e.what()) +
                         "): damaged or truncated? An unindexed bag (a recording that was killed) may be repaired with `rosbag reindex`");
  } catch (const mapformat::MapFormatError& e) {
    removePartial(partial);
    throw BagImportError(std::string("writing ") + out.string() + ": " + e.what());
  } catch (const std::exception& e) {
    removePartial(partial);
    throw BagImportError(bag.string() + ": " + e.what());
  }
  return result;
}

}  // namespace ffi::toolkit
