#pragma once
// The robot's side of the ROS interface: what a robot's own drivers publish (camera Image and its JPEG
// CompressedImage on <image_topic>/compressed, CameraInfo, LaserScan, Odometry) and the operator's
// joystick (Twist on the command topic). ffi-sim-ros puts the simulator behind these, so that
// ffi-teach --ros and ffi-repeat --ros drive it exactly as they drive a robot. The header includes no ROS
// header (C++20 code uses it); the source is C++17.

#include <memory>
#include <string>

#include "ffi/messages/camera_intrinsics.hpp"
#include "ffi/messages/laser_scan.hpp"
#include "ffi/messages/odometry.hpp"
#include "ffi/messages/timed_image.hpp"
#include "ffi/ros/ros_drivers.hpp"

namespace ffi::ros1 {

struct RobotSideTopicNames {
  std::string image_topic = "/camera/image_raw";  // also <image_topic>/compressed (JPEG)
  std::string camera_info_topic = "/camera/camera_info";
  std::string scan_topic = "/scan";
  std::string odom_topic = "/odom";
  std::string cmd_topic = "/cmd_vel";
  std::string camera_frame = "camera", laser_frame = "laser", odom_frame = "odom", base_frame = "base_link";
};

class RobotSideTopics {
 public:
  RobotSideTopics(RosNode& node, const RobotSideTopicNames& names);
  ~RobotSideTopics();
  // Stamps are ROS times in nanoseconds (the caller maps its clock onto ROS time).
  void publishImage(const msg::TimedImage& frame);  // the JPEG only when someone subscribes to it
  void publishCameraInfo(const msg::CameraIntrinsics& intrinsics, msg::Nanoseconds stamp);
  void publishScan(const msg::LaserScan& scan);
  void publishOdometry(const msg::Odometry& odometry);
  void publishOperatorCommand(double v, double omega);  // the joystick: Twist on cmd_topic
  // Simulated time for nodes with /use_sim_time: rosgraph_msgs/Clock on /clock.
  void publishClock(msg::Nanoseconds now);
  int imageSubscribers() const;                       // of the raw and the compressed topic together
  msg::Nanoseconds rosNow() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ffi::ros1
