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
#include <utility>
#include <vector>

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
// `master_timeout_s`. `remappings` are ROS command-line remappings (from:=to), as rosrun passes them.
// The first call decides the node's name; later calls return the same node.
class RosNode {
 public:
  static RosNode& start(const std::string& name, double master_timeout_s = 5.0,
                        const std::vector<std::pair<std::string, std::string>>& remappings = {});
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

// How a sensor_msgs/PointCloud2 becomes a scan (cloud_to_scan.hpp).
struct CloudBand {
  double min_z_m = 0.05, max_z_m = 1.5;
  int beams = 360;
};

class RosLidar final : public drivers::Lidar {
 public:
  RosLidar(RosNode& node, const std::string& scan_topic);
  // A 3D LiDAR: sensor_msgs/PointCloud2 reduced to the scan plane (PCL pass-through on z, then the
  // nearest point per direction).
  RosLidar(RosNode& node, const std::string& cloud_topic, CloudBand band);
  ~RosLidar() override;
  drivers::ReadStatus read(msg::LaserScan& scan, std::chrono::milliseconds timeout) override;
  std::string describe() const override { return (cloud_ ? "ROS PointCloud2 " : "ROS LaserScan ") + topic_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string topic_;
  bool cloud_ = false;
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

// Velocity commands someone else publishes (an operator's joystick or teleop node driving the base
// directly: ffi-teach --ros records them; the simulator bridge drives its base with them). Every Twist
// since the last take(), oldest first, stamped on arrival with ROS time (a Twist has no header).
struct ReceivedCommand {
  drivers::Nanoseconds stamp_ns = 0;
  double v = 0.0, omega = 0.0;
};
class RosCommandListener {
 public:
  RosCommandListener(RosNode& node, const std::string& cmd_topic);
  ~RosCommandListener();
  std::vector<ReceivedCommand> take();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class RosClock final : public drivers::Clock {
 public:
  drivers::Nanoseconds now() const override;
  void sleepUntil(drivers::Nanoseconds t) override;
};

}  // namespace ffi::ros1
