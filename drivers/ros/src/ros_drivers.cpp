#include "ffi/ros/ros_drivers.hpp"

#include <ros/ros.h>

#include <stdexcept>
#include <thread>

#include "ffi/ros/cloud_to_scan.hpp"
#include "ffi/ros/message_conversions.hpp"

namespace ffi::ros1 {

// ----------------------------------------------------------------------------------------- node
RosNode::RosNode() = default;

RosNode::~RosNode() {
  if (spinner_) spinner_->stop();
}

RosNode& RosNode::start(const std::string& name, double master_timeout_s, const std::vector<std::pair<std::string, std::string>>& remappings) {
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  static RosNode* started = nullptr;
  if (started) return *started;
  ros::M_string remap;
  for (const auto& [from, to] : remappings) remap[from] = to;
  ros::init(remap, name, ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(master_timeout_s);
  while (!ros::master::check()) {
    if (std::chrono::steady_clock::now() > deadline) {
      throw std::runtime_error("no ROS master at " + ros::master::getURI() +
                               " (ROS_MASTER_URI): start roscore, or set ROS_MASTER_URI to the robot's master");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  // Made here, after ros::init, with the node handle that starts roscpp's singletons: statics are
  // destroyed in the reverse order of their construction, so at exit this node goes before them. Made
  // before them (a static declared first), it outlived them and its NodeHandle's destructor read
  // roscpp's freed state (AddressSanitizer: heap-use-after-free at exit, scripts/sanitize.sh).
  static const std::unique_ptr<RosNode> node = [] {
    std::unique_ptr<RosNode> made(new RosNode());
    made->handle_ = std::make_unique<ros::NodeHandle>();
    made->spinner_ = std::make_unique<ros::AsyncSpinner>(2);
    made->spinner_->start();
    return made;
  }();
  started = node.get();
  return *node;
}

ros::NodeHandle& RosNode::handle() { return *handle_; }

// --------------------------------------------------------------------------------------- camera
struct RosCamera::Impl {
  mutable std::mutex mutex;
  std::condition_variable arrived;
  std::optional<drivers::TimedImage> newest;
  std::int64_t dropped = 0;
  std::string error;
  std::optional<msg::CameraIntrinsics> intrinsics;
  ros::Subscriber image, info;

  void deliver(cv::Mat image_mat, const ros::Time& stamp) {
    std::lock_guard lock(mutex);
    if (newest) ++dropped;
    newest = drivers::TimedImage{toNanoseconds(stamp), std::move(image_mat)};
    arrived.notify_all();
  }
  void fail(const std::string& why) {
    std::lock_guard lock(mutex);
    error = why;
    arrived.notify_all();
  }
};

RosCamera::RosCamera(RosNode& node, const std::string& image_topic, const std::string& camera_info_topic)
    : impl_(std::make_unique<Impl>()), topic_(image_topic) {
  auto* impl = impl_.get();
  const std::string suffix = "/compressed";
  const bool compressed = image_topic.size() > suffix.size() && image_topic.compare(image_topic.size() - suffix.size(), suffix.size(), suffix) == 0;
  if (compressed) {
    impl->image = node.handle().subscribe<sensor_msgs::CompressedImage>(image_topic, 1, [impl](const sensor_msgs::CompressedImageConstPtr& m) {
      try {
        impl->deliver(imageFromRos(*m), m->header.stamp);
      } catch (const ConversionError& e) {
        impl->fail(e.what());
      }
    });
  } else {
    impl->image = node.handle().subscribe<sensor_msgs::Image>(image_topic, 1, [impl](const sensor_msgs::ImageConstPtr& m) {
      try {
        impl->deliver(imageFromRos(*m), m->header.stamp);
      } catch (const ConversionError& e) {
        impl->fail(e.what());
      }
    });
  }
  if (!camera_info_topic.empty()) {
    impl->info = node.handle().subscribe<sensor_msgs::CameraInfo>(camera_info_topic, 1, [impl](const sensor_msgs::CameraInfoConstPtr& m) {
      try {
        const auto k = intrinsicsFromRos(*m);
        std::lock_guard lock(impl->mutex);
        impl->intrinsics = k;
      } catch (const ConversionError& e) {
        impl->fail(std::string("camera_info: ") + e.what());
      }
    });
  }
}

RosCamera::~RosCamera() = default;

drivers::ReadStatus RosCamera::read(drivers::TimedImage& frame, std::chrono::milliseconds timeout) {
  std::unique_lock lock(impl_->mutex);
  impl_->arrived.wait_for(lock, timeout, [&] { return impl_->newest.has_value() || !impl_->error.empty(); });
  if (!impl_->error.empty()) return drivers::ReadStatus::Error;
  if (!impl_->newest) return drivers::ReadStatus::Timeout;
  frame = std::move(*impl_->newest);
  impl_->newest.reset();
  return drivers::ReadStatus::Ok;
}

std::optional<msg::CameraIntrinsics> RosCamera::intrinsics() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->intrinsics;
}

std::string RosCamera::lastError() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->error.empty() ? std::string() : topic_ + ": " + impl_->error;
}

std::int64_t RosCamera::framesDropped() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->dropped;
}

// ---------------------------------------------------------------------------------------- LiDAR
struct RosLidar::Impl {
  std::mutex mutex;
  std::condition_variable arrived;
  std::deque<msg::LaserScan> scans;  // a few, oldest first: the loop reads them all each cycle
  ros::Subscriber sub;
};

RosLidar::RosLidar(RosNode& node, const std::string& scan_topic) : impl_(std::make_unique<Impl>()), topic_(scan_topic) {
  auto* impl = impl_.get();
  impl->sub = node.handle().subscribe<sensor_msgs::LaserScan>(scan_topic, 5, [impl](const sensor_msgs::LaserScanConstPtr& m) {
    std::lock_guard lock(impl->mutex);
    impl->scans.push_back(scanFromRos(*m));
    while (impl->scans.size() > 5) impl->scans.pop_front();
    impl->arrived.notify_all();
  });
}

RosLidar::RosLidar(RosNode& node, const std::string& cloud_topic, CloudBand band)
    : impl_(std::make_unique<Impl>()), topic_(cloud_topic), cloud_(true) {
  auto* impl = impl_.get();
  impl->sub = node.handle().subscribe<sensor_msgs::PointCloud2>(cloud_topic, 2, [impl, band](const sensor_msgs::PointCloud2ConstPtr& m) {
    msg::LaserScan scan;
    try {
      scan = cloudToScan(*m, band);
    } catch (const std::exception& e) {
      // Not a usable cloud (or out of memory on a huge one): no scan, so the loop stops with lidar_stale;
      // said once. Nothing may escape into roscpp's spinner thread.
      ROS_ERROR_STREAM_ONCE("ffi-vtr: " << e.what());
      return;
    }
    std::lock_guard lock(impl->mutex);
    impl->scans.push_back(std::move(scan));
    while (impl->scans.size() > 5) impl->scans.pop_front();
    impl->arrived.notify_all();
  });
}

RosLidar::~RosLidar() = default;

drivers::ReadStatus RosLidar::read(msg::LaserScan& scan, std::chrono::milliseconds timeout) {
  std::unique_lock lock(impl_->mutex);
  impl_->arrived.wait_for(lock, timeout, [&] { return !impl_->scans.empty(); });
  if (impl_->scans.empty()) return drivers::ReadStatus::Timeout;
  scan = std::move(impl_->scans.front());
  impl_->scans.pop_front();
  return drivers::ReadStatus::Ok;
}

// ----------------------------------------------------------------------------------------- base
struct RosBase::Impl {
  std::mutex mutex;
  std::optional<msg::Odometry> newest;
  ros::Publisher cmd;
  ros::Subscriber odom;
};

RosBase::RosBase(RosNode& node, const std::string& cmd_topic, const std::string& odom_topic)
    : impl_(std::make_unique<Impl>()), cmd_topic_(cmd_topic), odom_topic_(odom_topic) {
  auto* impl = impl_.get();
  impl->cmd = node.handle().advertise<geometry_msgs::Twist>(cmd_topic, 1);
  impl->odom = node.handle().subscribe<nav_msgs::Odometry>(odom_topic, 5, [impl](const nav_msgs::OdometryConstPtr& m) {
    std::lock_guard lock(impl->mutex);
    impl->newest = odometryFromRos(*m);
  });
}

RosBase::~RosBase() {
  try {
    command(0.0, 0.0);
  } catch (...) {
  }
}

void RosBase::command(double v, double omega) { impl_->cmd.publish(velocityToRos({v, omega})); }

std::optional<msg::Odometry> RosBase::odometry() {
  std::lock_guard lock(impl_->mutex);
  auto out = impl_->newest;
  impl_->newest.reset();
  return out;
}

// ------------------------------------------------------------------------------ command listener
struct RosCommandListener::Impl {
  std::mutex mutex;
  std::vector<ReceivedCommand> received;
  ros::Subscriber sub;
};

RosCommandListener::RosCommandListener(RosNode& node, const std::string& cmd_topic) : impl_(std::make_unique<Impl>()) {
  auto* impl = impl_.get();
  impl->sub = node.handle().subscribe<geometry_msgs::Twist>(cmd_topic, 20, [impl](const geometry_msgs::TwistConstPtr& m) {
    const auto v = velocityFromRos(*m);
    const ros::Time now = ros::Time::now();
    if (now.isZero()) return;  // simulated time (/use_sim_time) before the first /clock: no time to stamp it with
    std::lock_guard lock(impl->mutex);
    impl->received.push_back({toNanoseconds(now), v.v, v.omega});
    if (impl->received.size() > 1000) impl->received.erase(impl->received.begin());  // nobody is taking them
  });
}

RosCommandListener::~RosCommandListener() = default;

std::vector<ReceivedCommand> RosCommandListener::take() {
  std::lock_guard lock(impl_->mutex);
  return std::exchange(impl_->received, {});
}

// ---------------------------------------------------------------------------------------- clock
drivers::Nanoseconds RosClock::now() const { return toNanoseconds(ros::Time::now()); }

void RosClock::sleepUntil(drivers::Nanoseconds t) {
  const auto d = t - now();
  if (d > 0) ros::Duration(static_cast<double>(d) / 1e9).sleep();
}

}  // namespace ffi::ros1
