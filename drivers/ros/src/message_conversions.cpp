#include "ffi/ros/message_conversions.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace ffi::ros1 {

msg::Nanoseconds toNanoseconds(const ros::Time& t) { return static_cast<msg::Nanoseconds>(t.toNSec()); }

ros::Time toRosTime(msg::Nanoseconds ns) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(std::max<msg::Nanoseconds>(0, ns)));
  return t;
}

const char* supportedImageEncodings() { return "mono8, bgr8, rgb8, bgra8"; }

cv::Mat imageFromRos(const sensor_msgs::Image& m) {
  int type = 0, code = -1;
  if (m.encoding == "mono8") {
    type = CV_8UC1;
  } else if (m.encoding == "bgr8") {
    type = CV_8UC3;
  } else if (m.encoding == "rgb8") {
    type = CV_8UC3;
    code = cv::COLOR_RGB2BGR;
  } else if (m.encoding == "bgra8") {
    type = CV_8UC4;
    code = cv::COLOR_BGRA2BGR;
  } else {
    throw ConversionError("image encoding '" + m.encoding + "' is not supported (supported: " + supportedImageEncodings() +
                          "); publish a colour or grey 8-bit image, not depth or raw Bayer");
  }
  if (m.width == 0 || m.height == 0) throw ConversionError("image of size " + std::to_string(m.width) + "x" + std::to_string(m.height));
  const std::size_t row = static_cast<std::size_t>(m.width) * static_cast<std::size_t>(CV_ELEM_SIZE(type));
  if (m.step < row || m.data.size() < static_cast<std::size_t>(m.step) * m.height) {
    throw ConversionError("image data too short: " + std::to_string(m.data.size()) + " bytes for " + std::to_string(m.width) + "x" +
                          std::to_string(m.height) + " " + m.encoding + " with step " + std::to_string(m.step));
  }
  if (m.is_bigendian && CV_ELEM_SIZE1(type) > 1) throw ConversionError("big-endian multi-byte images are not supported");
  const cv::Mat view(static_cast<int>(m.height), static_cast<int>(m.width), type, const_cast<std::uint8_t*>(m.data.data()), m.step);
  cv::Mat out;
  if (code >= 0) {
    cv::cvtColor(view, out, code);
  } else {
    out = view.clone();
  }
  return out;
}

std::string compressedFormat(const sensor_msgs::CompressedImage& m) {
  const auto& d = m.data;
  if (d.size() >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF) return "jpeg";
  if (d.size() >= 8 && d[0] == 0x89 && d[1] == 'P' && d[2] == 'N' && d[3] == 'G') return "png";
  return "";
}

cv::Mat imageFromRos(const sensor_msgs::CompressedImage& m) {
  if (compressedFormat(m).empty()) {
    throw ConversionError("compressed image (format '" + m.format + "', " + std::to_string(m.data.size()) + " bytes) is neither JPEG nor PNG");
  }
  cv::Mat out = cv::imdecode(m.data, cv::IMREAD_UNCHANGED);
  if (out.empty()) throw ConversionError("compressed image (format '" + m.format + "') does not decode: damaged data");
  if (out.depth() != CV_8U) throw ConversionError("compressed image is not 8-bit (format '" + m.format + "')");
  if (out.channels() == 4) cv::cvtColor(out, out, cv::COLOR_BGRA2BGR);
  return out;
}

sensor_msgs::Image imageToRos(const cv::Mat& image, msg::Nanoseconds stamp, const std::string& frame_id) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw ConversionError("only 8-bit grey or BGR images are published");
  }
  sensor_msgs::Image m;
  m.header.stamp = toRosTime(stamp);
  m.header.frame_id = frame_id;
  m.width = static_cast<std::uint32_t>(image.cols);
  m.height = static_cast<std::uint32_t>(image.rows);
  m.encoding = image.channels() == 1 ? "mono8" : "bgr8";
  m.step = static_cast<std::uint32_t>(image.cols * image.channels());
  m.data.resize(static_cast<std::size_t>(m.step) * m.height);
  for (int r = 0; r < image.rows; ++r) std::copy_n(image.ptr<std::uint8_t>(r), m.step, m.data.begin() + static_cast<long>(r) * m.step);
  return m;
}

sensor_msgs::CompressedImage compressedImageToRos(const cv::Mat& image, msg::Nanoseconds stamp, const std::string& frame_id, int jpeg_quality) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw ConversionError("only 8-bit grey or BGR images are published");
  }
  sensor_msgs::CompressedImage m;
  m.header.stamp = toRosTime(stamp);
  m.header.frame_id = frame_id;
  m.format = image.channels() == 1 ? "mono8; jpeg compressed mono8" : "bgr8; jpeg compressed bgr8";  // image_transport's wording
  cv::imencode(".jpg", image, m.data, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality});
  return m;
}

sensor_msgs::CameraInfo intrinsicsToRos(const msg::CameraIntrinsics& c, msg::Nanoseconds stamp, const std::string& frame_id) {
  sensor_msgs::CameraInfo m;
  m.header.stamp = toRosTime(stamp);
  m.header.frame_id = frame_id;
  m.width = static_cast<std::uint32_t>(c.width);
  m.height = static_cast<std::uint32_t>(c.height);
  m.distortion_model = c.distortion.size() > 5 ? "rational_polynomial" : "plumb_bob";
  m.D.assign(c.distortion.begin(), c.distortion.end());
  if (m.D.empty()) m.D.assign(5, 0.0);
  m.K = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  m.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.P = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  return m;
}

msg::CameraIntrinsics intrinsicsFromRos(const sensor_msgs::CameraInfo& info) {
  msg::CameraIntrinsics c;
  c.width = static_cast<int>(info.width);
  c.height = static_cast<int>(info.height);
  c.fx = info.K[0];
  c.fy = info.K[4];
  c.cx = info.K[2];
  c.cy = info.K[5];
  const auto bad = [](double f) { return !std::isfinite(f) || f <= 0.0; };
  if (bad(c.fx) || bad(c.fy)) {
    throw ConversionError("CameraInfo has focal length fx = " + std::to_string(c.fx) + ", fy = " + std::to_string(c.fy) +
                          " (K[0], K[4]): the camera is not calibrated; calibrate it (camera_calibration) or leave the camera_info topic out");
  }
  if (c.width <= 0 || c.height <= 0) throw ConversionError("CameraInfo has image size " + std::to_string(c.width) + "x" + std::to_string(c.height));
  if (!std::isfinite(c.cx) || !std::isfinite(c.cy)) throw ConversionError("CameraInfo has a non-finite principal point");
  for (double d : info.D) {
    if (!std::isfinite(d)) throw ConversionError("CameraInfo has a non-finite distortion coefficient");
  }
  c.distortion.assign(info.D.begin(), info.D.end());
  return c;
}

msg::Odometry odometryFromRos(const nav_msgs::Odometry& m) {
  msg::Odometry o;
  o.stamp_ns = toNanoseconds(m.header.stamp);
  o.x = m.pose.pose.position.x;
  o.y = m.pose.pose.position.y;
  const auto& q = m.pose.pose.orientation;
  o.theta = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  o.v = m.twist.twist.linear.x;
  o.omega = m.twist.twist.angular.z;
  return o;
}

nav_msgs::Odometry odometryToRos(const msg::Odometry& o, const std::string& odom_frame, const std::string& base_frame) {
  nav_msgs::Odometry m;
  m.header.stamp = toRosTime(o.stamp_ns);
  m.header.frame_id = odom_frame;
  m.child_frame_id = base_frame;
  m.pose.pose.position.x = o.x;
  m.pose.pose.position.y = o.y;
  m.pose.pose.orientation.z = std::sin(o.theta / 2.0);
  m.pose.pose.orientation.w = std::cos(o.theta / 2.0);
  m.twist.twist.linear.x = o.v;
  m.twist.twist.angular.z = o.omega;
  return m;
}

msg::LaserScan scanFromRos(const sensor_msgs::LaserScan& m) {
  msg::LaserScan s;
  s.stamp_ns = toNanoseconds(m.header.stamp);
  s.angle_min = m.angle_min;
  s.angle_increment = m.angle_increment;
  s.range_min = m.range_min;
  s.range_max = m.range_max;
  s.ranges.assign(m.ranges.begin(), m.ranges.end());
  return s;
}

sensor_msgs::LaserScan scanToRos(const msg::LaserScan& s, const std::string& frame_id) {
  sensor_msgs::LaserScan m;
  m.header.stamp = toRosTime(s.stamp_ns);
  m.header.frame_id = frame_id;
  m.angle_min = static_cast<float>(s.angle_min);
  m.angle_increment = static_cast<float>(s.angle_increment);
  m.angle_max = static_cast<float>(s.angle_min + s.angle_increment * (static_cast<double>(s.ranges.size()) - 1.0));
  m.range_min = static_cast<float>(s.range_min);
  m.range_max = static_cast<float>(s.range_max);
  m.ranges.assign(s.ranges.begin(), s.ranges.end());
  return m;
}

msg::Velocity velocityFromRos(const geometry_msgs::Twist& t) { return {t.linear.x, t.angular.z}; }

geometry_msgs::Twist velocityToRos(const msg::Velocity& v) {
  geometry_msgs::Twist t;
  t.linear.x = v.v;
  t.angular.z = v.omega;
  return t;
}

}  // namespace ffi::ros1
