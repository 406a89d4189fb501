#pragma once
// ROS 1 messages <-> ffi-vtr's own messages (ffi/messages/), in one place, for the live bridge and for
// bag import. Axes follow REP-103 (x forward, y left, z up; yaw counter-clockwise), as ours do; times are
// ROS header stamps in integer nanoseconds. Pure: no node, no topics.
//
// Images: sensor_msgs/Image in mono8, bgr8, rgb8 or bgra8 becomes an 8-bit grey or BGR cv::Mat (a copy:
// the message may go); any other encoding (16UC1 depth, bayer, 32FC1, ...) is refused with a
// ConversionError naming it. sensor_msgs/CompressedImage (JPEG or PNG) is decoded with OpenCV.

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>

#include <opencv2/core.hpp>

#include <stdexcept>
#include <string>

#include "ffi/messages/camera_intrinsics.hpp"
#include "ffi/messages/laser_scan.hpp"
#include "ffi/messages/odometry.hpp"
#include "ffi/messages/time.hpp"
#include "ffi/messages/velocity.hpp"

namespace ffi::ros1 {

// A message that cannot become one of ours: the text says what and why.
class ConversionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

msg::Nanoseconds toNanoseconds(const ros::Time& t);
ros::Time toRosTime(msg::Nanoseconds ns);

// The encodings imageFromRos accepts, for messages: "mono8, bgr8, rgb8, bgra8".
const char* supportedImageEncodings();
cv::Mat imageFromRos(const sensor_msgs::Image& image);
cv::Mat imageFromRos(const sensor_msgs::CompressedImage& image);
// The image format of a CompressedImage's bytes ("jpeg" or "png", from their signature; empty: neither).
std::string compressedFormat(const sensor_msgs::CompressedImage& image);
sensor_msgs::Image imageToRos(const cv::Mat& image, msg::Nanoseconds stamp, const std::string& frame_id);
// JPEG, with image_transport's format string ("bgr8; jpeg compressed bgr8").
sensor_msgs::CompressedImage compressedImageToRos(const cv::Mat& image, msg::Nanoseconds stamp, const std::string& frame_id, int jpeg_quality = 90);
sensor_msgs::CameraInfo intrinsicsToRos(const msg::CameraIntrinsics& intrinsics, msg::Nanoseconds stamp, const std::string& frame_id);

// Pinhole intrinsics from K and D (plumb_bob / rational_polynomial distortion as OpenCV's vector). A
// zero, negative or non-finite focal length or a zero image size is refused.
msg::CameraIntrinsics intrinsicsFromRos(const sensor_msgs::CameraInfo& info);

msg::Odometry odometryFromRos(const nav_msgs::Odometry& odometry);  // yaw from the quaternion
nav_msgs::Odometry odometryToRos(const msg::Odometry& odometry, const std::string& odom_frame, const std::string& base_frame);
msg::LaserScan scanFromRos(const sensor_msgs::LaserScan& scan);      // ranges as they are (REP-117)
sensor_msgs::LaserScan scanToRos(const msg::LaserScan& scan, const std::string& frame_id);
msg::Velocity velocityFromRos(const geometry_msgs::Twist& twist);   // linear.x, angular.z
geometry_msgs::Twist velocityToRos(const msg::Velocity& velocity);

}  // namespace ffi::ros1
