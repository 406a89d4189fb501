#pragma once
// Test bags: synthetic ones with a chosen fault (Image or CompressedImage, CameraInfo, Odometry,
// LaserScan, Twist). C++17: ROS 1's message headers do not compile as C++20.

#include <rosbag/bag.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <string>

#include "ffi/mapformat/message_rows.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "ffi/ros/message_conversions.hpp"
#include "synthetic_images.hpp"

namespace ffi::test {

struct SyntheticBag {
  int frames = 40;
  double frame_period_s = 0.1;
  std::string encoding = "bgr8";       // of the Image messages; "jpeg"/"png": CompressedImage instead
  bool image_topic = true;             // false: the bag has no camera topic
  double focal_px = 500.0;             // of the CameraInfo (0: broken); negative: no CameraInfo
  double odometry_fraction = 1.0;      // odometry covers this first part of the drive
  bool scans = true, commands = true;
};

inline sensor_msgs::CameraInfo cameraInfo(double focal, int width, int height, ros::Time stamp) {
  sensor_msgs::CameraInfo info;
  info.header.stamp = stamp;
  info.header.frame_id = "camera";
  info.width = static_cast<std::uint32_t>(width);
  info.height = static_cast<std::uint32_t>(height);
  info.distortion_model = "plumb_bob";
  info.D = {0.01, -0.02, 0.0, 0.0, 0.0};
  info.K = {focal, 0, width / 2.0, 0, focal, height / 2.0, 0, 0, 1};
  return info;
}

// A drive along a textured wall: the view slides 8 px per frame; odometry at 20 Hz, scans and commands
// at 10 Hz (frames + 1 of each). Returns the first image as written (BGR).
inline cv::Mat writeSyntheticBag(const std::filesystem::path& path, const SyntheticBag& spec) {
  rosbag::Bag bag(path.string(), rosbag::bagmode::Write);
  const cv::Mat scene = texturedScene({640 + 8 * spec.frames + 8, 480}, 11);
  const msg::Nanoseconds t0 = 1'000'000'000'000;  // 1000 s
  const auto at = [&](double s) { return ros1::toRosTime(t0 + static_cast<msg::Nanoseconds>(s * 1e9)); };
  const double duration = spec.frames * spec.frame_period_s;
  const cv::Mat first = window(scene, 0);
  for (int i = 0; i < spec.frames && spec.image_topic; ++i) {
    const ros::Time stamp = at(i * spec.frame_period_s);
    cv::Mat image = window(scene, 8 * i);
    if (spec.encoding == "jpeg" || spec.encoding == "png") {
      sensor_msgs::CompressedImage m;
      m.header.stamp = stamp;
      m.format = spec.encoding == "jpeg" ? "bgr8; jpeg compressed bgr8" : "bgr8; png compressed bgr8";
      cv::imencode(spec.encoding == "jpeg" ? ".jpg" : ".png", image, m.data);
      bag.write("/camera/image_raw/compressed", stamp, m);
    } else {
      sensor_msgs::Image m = ros1::imageToRos(image, ros1::toNanoseconds(stamp), "camera");
      if (spec.encoding == "rgb8") {
        cv::Mat rgb;
        cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
        m = ros1::imageToRos(rgb, ros1::toNanoseconds(stamp), "camera");
        m.encoding = "rgb8";
      } else if (spec.encoding == "16UC1") {
        m.encoding = "16UC1";
        m.step = m.width * 2;
        m.data.assign(static_cast<std::size_t>(m.step) * m.height, 0);
      }
      bag.write("/camera/image_raw", stamp, m);
    }
    if (spec.focal_px >= 0.0) bag.write("/camera/camera_info", stamp, cameraInfo(spec.focal_px, 640, 480, stamp));
  }
  for (int i = 0; i * 0.05 <= duration * spec.odometry_fraction + 1e-9; ++i) {
    const double s = i * 0.05;
    msg::Odometry o;
    o.stamp_ns = ros1::toNanoseconds(at(s));
    o.x = 0.3 * s;
    o.v = 0.3;
    bag.write("/odom", at(s), ros1::odometryToRos(o, "odom", "base_link"));
  }
  for (int i = 0; i <= spec.frames && spec.scans; ++i) {
    const double s = i * 0.1;
    msg::LaserScan scan;
    scan.stamp_ns = ros1::toNanoseconds(at(s));
    scan.angle_min = -M_PI;
    scan.angle_increment = M_PI / 180.0;
    scan.range_min = 0.1;
    scan.range_max = 20.0;
    scan.ranges.assign(360, 3.0f);
    bag.write("/scan", at(s), ros1::scanToRos(scan, "laser"));
  }
  for (int i = 0; i <= spec.frames && spec.commands; ++i) bag.write("/cmd_vel", at(i * 0.1), ros1::velocityToRos({0.3, 0.0}));
  bag.close();
  return first;
}

}  // namespace ffi::test
