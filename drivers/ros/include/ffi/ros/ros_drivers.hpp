#pragma once
// The driver interfaces (ffi/drivers/sensor_interfaces.hpp) over ROS 1 topics. One node per process
// (RosNode), spun by a background thread; each driver subscribes or advertises on its topic:
//   RosCamera - sensor_msgs/Image (mono8, bgr8, rgb8, bgra8) or sensor_msgs/CompressedImage (a topic
//               ending in /compressed), queue of 1: only the newest frame is kept, the others are
//               counted as dropped; its header stamp is the frame time; intrinsics from CameraInfo;
//   RosLidar  - sensor_msgs/LaserScan;
//   RosBase   - geometry_msgs/Twist out, nav_msgs/Odometry in (wrap it in a BaseWatchdog);
//   RosClock  - ROS time (simulated time when /use_sim_time is set).
// C++17 (ROS 1's message headers), like everything in drivers/ros.

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "ffi/drivers/sensor_interfaces.hpp"

namespace ros {
class NodeHandle;
class Subscriber;
class Publisher;
class AsyncSpinner;
}  // namespace ros

namespace ffi::ros1 {

// The process's node: ros::init (no SIGINT handler of its own: ffi-teach and ffi-repeat handle signals)
// and a spinner thread. Throws std::runtime_error naming ROS_MASTER_URI when no master answers within
// `master_timeout_s`.
class RosNode {
 public:
  static RosNode& start(const std::string& name, double master_timeout_s = 5.0);
  ros::NodeHandle& handle();
  ~RosNode();

 private:
  RosNode();
  std::unique_ptr<ros::NodeHandle> handle_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
};

class RosCamera final : public drivers::Camera {
 public:
  // camera_info_topic empty: no intrinsics.
  RosCamera(RosNode& node, const std::string& image_topic, const std::string& camera_info_topic);
  ~RosCamera() override;
  drivers::ReadStatus read(drivers::TimedImage& frame, std::chrono::milliseconds timeout) override;
  std::optional<msg::CameraIntrinsics> intrinsics() const override;
  std::string describe() const override { return "ROS camera " + topic_; }
  std::string lastError() const override;
  std::int64_t framesDropped() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string topic_;
};

class RosLidar final : public drivers::Lidar {
 public:
  RosLidar(RosNode& node, const std::string& scan_topic);
  ~RosLidar() override;
  drivers::ReadStatus read(msg::LaserScan& scan, std::chrono::milliseconds timeout) override;
  std::string describe() const override { return "ROS LaserScan " + topic_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string topic_;
};

class RosBase final : public drivers::Base {
 public:
  RosBase(RosNode& node, const std::string& cmd_topic, const std::string& odom_topic);
  ~RosBase() override;
  void command(double v, double omega) override;
  std::optional<msg::Odometry> odometry() override;
  std::string describe() const override { return "ROS base (" + cmd_topic_ + " out, " + odom_topic_ + " in)"; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string cmd_topic_, odom_topic_;
};

class RosClock final : public drivers::Clock {
 public:
  drivers::Nanoseconds now() const override;
  void sleepUntil(drivers::Nanoseconds t) override;
};

}  // namespace ffi::ros1
