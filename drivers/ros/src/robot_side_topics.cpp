#include "ffi/ros/robot_side_topics.hpp"

#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include "ffi/ros/message_conversions.hpp"

namespace ffi::ros1 {

struct RobotSideTopics::Impl {
  RobotSideTopicNames names;
  ros::Publisher image, compressed, info, scan, odom, cmd, clock;
};

RobotSideTopics::RobotSideTopics(RosNode& node, const RobotSideTopicNames& names) : impl_(std::make_unique<Impl>()) {
  impl_->names = names;
  auto& h = node.handle();
  impl_->image = h.advertise<sensor_msgs::Image>(names.image_topic, 2);
  impl_->compressed = h.advertise<sensor_msgs::CompressedImage>(names.image_topic + "/compressed", 2);
  if (!names.camera_info_topic.empty()) impl_->info = h.advertise<sensor_msgs::CameraInfo>(names.camera_info_topic, 2);
  if (!names.scan_topic.empty()) impl_->scan = h.advertise<sensor_msgs::LaserScan>(names.scan_topic, 5);
  impl_->odom = h.advertise<nav_msgs::Odometry>(names.odom_topic, 10);
  impl_->cmd = h.advertise<geometry_msgs::Twist>(names.cmd_topic, 5);
}

RobotSideTopics::~RobotSideTopics() = default;

void RobotSideTopics::publishImage(const msg::TimedImage& frame) {
  if (impl_->image.getNumSubscribers() > 0) impl_->image.publish(imageToRos(frame.image, frame.stamp_ns, impl_->names.camera_frame));
  if (impl_->compressed.getNumSubscribers() > 0) {
    impl_->compressed.publish(compressedImageToRos(frame.image, frame.stamp_ns, impl_->names.camera_frame));
  }
}

void RobotSideTopics::publishCameraInfo(const msg::CameraIntrinsics& intrinsics, msg::Nanoseconds stamp) {
  if (impl_->info) impl_->info.publish(intrinsicsToRos(intrinsics, stamp, impl_->names.camera_frame));
}

void RobotSideTopics::publishScan(const msg::LaserScan& scan) {
  if (impl_->scan) impl_->scan.publish(scanToRos(scan, impl_->names.laser_frame));
}

void RobotSideTopics::publishOdometry(const msg::Odometry& odometry) {
  impl_->odom.publish(odometryToRos(odometry, impl_->names.odom_frame, impl_->names.base_frame));
}

void RobotSideTopics::publishClock(msg::Nanoseconds now) {
  if (!impl_->clock) impl_->clock = ros::NodeHandle().advertise<rosgraph_msgs::Clock>("/clock", 10);
  rosgraph_msgs::Clock c;
  c.clock = toRosTime(now);
  impl_->clock.publish(c);
}

void RobotSideTopics::publishOperatorCommand(double v, double omega) { impl_->cmd.publish(velocityToRos({v, omega})); }

int RobotSideTopics::imageSubscribers() const {
  return static_cast<int>(impl_->image.getNumSubscribers() + impl_->compressed.getNumSubscribers());
}

msg::Nanoseconds RobotSideTopics::rosNow() const { return toNanoseconds(ros::Time::now()); }

}  // namespace ffi::ros1
