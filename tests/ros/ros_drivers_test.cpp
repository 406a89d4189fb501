// The ROS drivers against a real ROS master (Debian's rosmaster on a free loopback port, one per test
// process): camera, LiDAR, base and the watchdog over topics, as a robot's driver nodes would publish
// them.

#include <gtest/gtest.h>

#include <sensor_msgs/PointCloud2.h>

#include <cstring>

#include <ros/ros.h>

#include <opencv2/imgcodecs.hpp>

#include <atomic>
#include <fstream>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "ffi/drivers/base_watchdog.hpp"
#include "ffi/ros/message_conversions.hpp"
#include "ffi/ros/ros_drivers.hpp"
#include "point_clouds.hpp"
#include "ros_master.hpp"
#include "synthetic_images.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

using namespace std::chrono_literals;

namespace {

ffi::test::TempDir& scratch() {
  static ffi::test::TempDir dir;
  return dir;
}

ffi::ros1::RosNode& node() {
  static ffi::test::RosMaster master(scratch() / "ros");
  return ffi::ros1::RosNode::start("ffi_ros_drivers_test");
}

// Waits until `pub` has `n` subscribers (the connection is made in the background).
template <class P>
void waitForSubscribers(const P& pub, unsigned n = 1) {
  for (int i = 0; i < 100 && pub.getNumSubscribers() < n; ++i) std::this_thread::sleep_for(50ms);
  ASSERT_GE(pub.getNumSubscribers(), n) << "the driver never subscribed to " << pub.getTopic();
}

// A small map (30 generated frames, ORB) in dir/m.ffimap, for ffi-repeat runs that never get far.
void buildSampleMap(const ffi::test::TempDir& dir) {
  auto r = ffi::test::runCommand(std::string(FFI_SAMPLE_SESSION_EXE) + " --frames 30 -o " + (dir / "s.ffisession").string(), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = ffi::test::runCommand(std::string(FFI_MAP_EXE) + " build " + (dir / "s.ffisession").string() + " -o " + (dir / "m.ffimap").string() +
                                " --features orb",
                            dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

sensor_msgs::Image frameAt(double t) {
  static const cv::Mat image = ffi::test::texturedScene({640, 480}, 3);
  return ffi::ros1::imageToRos(image, static_cast<ffi::msg::Nanoseconds>(t * 1e9), "camera");
}

}  // namespace

TEST(RosCamera, DeliversTheNewestFrameWithItsHeaderStampAndCountsTheOthersAsDropped) {
  auto& n = node();
  ffi::ros1::RosCamera camera(n, "/a/image_raw", "");
  ros::Publisher pub = n.handle().advertise<sensor_msgs::Image>("/a/image_raw", 5);
  waitForSubscribers(pub);
  // 100 ms apart: each reaches the driver (roscpp's own queue of 1 would drop frames published faster,
  // before the driver sees them).
  for (double t : {100.0, 100.1, 100.2}) {
    pub.publish(frameAt(t));
    std::this_thread::sleep_for(100ms);
  }
  std::this_thread::sleep_for(300ms);
  ffi::drivers::TimedImage frame;
  ASSERT_EQ(camera.read(frame, 1000ms), ffi::drivers::ReadStatus::Ok);
  EXPECT_EQ(frame.stamp_ns, 100'200'000'000);  // the newest, stamped by its header
  EXPECT_EQ(frame.image.cols, 640);
  EXPECT_EQ(frame.image.type(), CV_8UC3);
  EXPECT_EQ(camera.framesDropped(), 2);
  // The camera stops publishing: a timeout, not a hang and not the old frame again.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(camera.read(frame, 200ms), ffi::drivers::ReadStatus::Timeout);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
}

TEST(RosCamera, ReadsCompressedImagesAndTakesTheIntrinsicsFromCameraInfo) {
  auto& n = node();
  ffi::ros1::RosCamera camera(n, "/b/image_raw/compressed", "/b/camera_info");
  ros::Publisher pub = n.handle().advertise<sensor_msgs::CompressedImage>("/b/image_raw/compressed", 1);
  ros::Publisher info = n.handle().advertise<sensor_msgs::CameraInfo>("/b/camera_info", 1, /*latch=*/true);
  waitForSubscribers(pub);
  waitForSubscribers(info);
  sensor_msgs::CameraInfo k;
  k.width = 640;
  k.height = 480;
  k.K = {525.0, 0, 320, 0, 525.0, 240, 0, 0, 1};
  info.publish(k);
  sensor_msgs::CompressedImage m;
  m.header.stamp = ros::Time(200, 0);
  m.format = "jpeg";
  cv::imencode(".jpg", ffi::test::texturedScene({640, 480}, 4), m.data);
  pub.publish(m);
  ffi::drivers::TimedImage frame;
  ASSERT_EQ(camera.read(frame, 2000ms), ffi::drivers::ReadStatus::Ok) << camera.lastError();
  EXPECT_EQ(frame.stamp_ns, 200'000'000'000);
  EXPECT_EQ(frame.image.rows, 480);
  for (int i = 0; i < 40 && !camera.intrinsics(); ++i) std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(camera.intrinsics());
  EXPECT_DOUBLE_EQ(camera.intrinsics()->fx, 525.0);
}

TEST(RosCamera, AnUnsupportedEncodingIsAnErrorThatNamesIt) {
  auto& n = node();
  ffi::ros1::RosCamera camera(n, "/c/depth", "");
  ros::Publisher pub = n.handle().advertise<sensor_msgs::Image>("/c/depth", 1);
  waitForSubscribers(pub);
  sensor_msgs::Image depth = frameAt(1.0);
  depth.encoding = "16UC1";
  depth.step = depth.width * 2;
  depth.data.assign(static_cast<std::size_t>(depth.step) * depth.height, 0);
  pub.publish(depth);
  ffi::drivers::TimedImage frame;
  EXPECT_EQ(camera.read(frame, 2000ms), ffi::drivers::ReadStatus::Error);
  EXPECT_NE(camera.lastError().find("16UC1"), std::string::npos) << camera.lastError();
  EXPECT_NE(camera.lastError().find("/c/depth"), std::string::npos) << camera.lastError();
}

TEST(RosLidarAndBase, ScansArriveCommandsGoOutAndOdometryComesIn) {
  auto& n = node();
  ffi::ros1::RosLidar lidar(n, "/d/scan");
  ffi::ros1::RosBase base(n, "/d/cmd_vel", "/d/odom");
  std::mutex m;
  std::vector<geometry_msgs::Twist> sent;
  ros::Subscriber cmd = n.handle().subscribe<geometry_msgs::Twist>("/d/cmd_vel", 10, [&](const geometry_msgs::TwistConstPtr& t) {
    std::lock_guard lock(m);
    sent.push_back(*t);
  });
  ros::Publisher scan = n.handle().advertise<sensor_msgs::LaserScan>("/d/scan", 5);
  ros::Publisher odom = n.handle().advertise<nav_msgs::Odometry>("/d/odom", 5);
  waitForSubscribers(scan);
  waitForSubscribers(odom);
  ffi::msg::LaserScan s;
  s.stamp_ns = 300'000'000'000;
  s.angle_min = -1.0;
  s.angle_increment = 0.01;
  s.range_min = 0.1;
  s.range_max = 10.0;
  s.ranges = {1.0f, std::numeric_limits<float>::infinity(), 2.5f};
  scan.publish(ffi::ros1::scanToRos(s, "laser"));
  ffi::msg::LaserScan got;
  ASSERT_EQ(lidar.read(got, 2000ms), ffi::drivers::ReadStatus::Ok);
  EXPECT_EQ(got.stamp_ns, s.stamp_ns);
  ASSERT_EQ(got.ranges.size(), 3u);
  EXPECT_TRUE(std::isinf(got.ranges[1]));
  EXPECT_EQ(lidar.read(got, 100ms), ffi::drivers::ReadStatus::Timeout);

  for (int i = 0; i < 100 && cmd.getNumPublishers() == 0; ++i) std::this_thread::sleep_for(50ms);
  base.command(0.3, -0.2);
  ffi::msg::Odometry o;
  o.stamp_ns = 301'000'000'000;
  o.x = 1.5;
  o.theta = 0.5;
  o.v = 0.3;
  odom.publish(ffi::ros1::odometryToRos(o, "odom", "base_link"));
  std::optional<ffi::msg::Odometry> received;
  for (int i = 0; i < 40 && !received; ++i) {
    received = base.odometry();
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(received);
  EXPECT_NEAR(received->theta, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(received->x, 1.5);
  EXPECT_FALSE(base.odometry()) << "the same odometry sample was delivered twice";
  std::lock_guard lock(m);
  ASSERT_FALSE(sent.empty());
  EXPECT_DOUBLE_EQ(sent.front().linear.x, 0.3);
  EXPECT_DOUBLE_EQ(sent.front().angular.z, -0.2);
}

// The base watchdog over a ROS base: the loop hangs after one command; within the timeout (plus the
// watchdog's and the topic's latency) a zero Twist goes out.
// A 3D LiDAR: a PointCloud2 on the topic arrives as a scan of the height band, stamped as the cloud.
TEST(RosLidarAndBase, APointCloudArrivesAsAScanOfItsHeightBand) {
  auto& n = node();
  ffi::ros1::RosLidar lidar(n, "/g/points", ffi::ros1::CloudBand{0.1, 1.0, 180});
  ros::Publisher points = n.handle().advertise<sensor_msgs::PointCloud2>("/g/points", 2);
  waitForSubscribers(points);
  // A wall 2 m ahead; a ceiling point above the band.
  points.publish(ffi::test::cloudOf({{2.0f, 0.0f, 0.5f}, {1.0f, 0.0f, 3.0f}}, ros::Time(400, 0)));
  ffi::msg::LaserScan got;
  ASSERT_EQ(lidar.read(got, 2000ms), ffi::drivers::ReadStatus::Ok);
  EXPECT_EQ(got.stamp_ns, 400'000'000'000);
  ASSERT_EQ(got.ranges.size(), 180u);
  EXPECT_FLOAT_EQ(got.ranges[90], 2.0f);  // straight ahead: beam 90 of 180 from -pi
  EXPECT_EQ(lidar.describe(), "ROS PointCloud2 /g/points");
}

TEST(RosLidarAndBase, TheWatchdogStopsARosBaseWhenCommandsStop) {
  auto& n = node();
  ffi::ros1::RosBase ros_base(n, "/e/cmd_vel", "/e/odom");
  std::mutex m;
  std::vector<std::pair<std::chrono::steady_clock::time_point, geometry_msgs::Twist>> sent;
  ros::Subscriber cmd = n.handle().subscribe<geometry_msgs::Twist>("/e/cmd_vel", 10, [&](const geometry_msgs::TwistConstPtr& t) {
    std::lock_guard lock(m);
    sent.emplace_back(std::chrono::steady_clock::now(), *t);
  });
  for (int i = 0; i < 100 && cmd.getNumPublishers() == 0; ++i) std::this_thread::sleep_for(50ms);
  ffi::drivers::BaseWatchdog base(ros_base, 200ms);
  const auto t0 = std::chrono::steady_clock::now();
  base.command(0.4, 0.0);
  std::this_thread::sleep_for(1s);  // the loop hangs
  std::lock_guard lock(m);
  ASSERT_GE(sent.size(), 2u);
  EXPECT_DOUBLE_EQ(sent.front().second.linear.x, 0.4);
  EXPECT_DOUBLE_EQ(sent.back().second.linear.x, 0.0);
  EXPECT_LT(sent.back().first - t0, 200ms + 150ms) << "the stop came late";
  EXPECT_EQ(base.timesFired(), 1);
}

// ffi-repeat on a ROS robot whose camera publishes nothing: it never commands motion (every Twist on
// cmd_vel is zero), gives up after max_duration_s and says the camera was stale.
TEST(RosRepeat, ARobotWhoseCameraPublishesNothingIsNeverDriven) {
  auto& n = node();
  ffi::test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(buildSampleMap(dir));
  ffi::test::CommandResult r;
  std::mutex m;
  std::vector<geometry_msgs::Twist> sent;
  ros::Subscriber cmd = n.handle().subscribe<geometry_msgs::Twist>("/f/cmd_vel", 100, [&](const geometry_msgs::TwistConstPtr& t) {
    std::lock_guard lock(m);
    sent.push_back(*t);
  });
  std::ofstream(dir / "ros.yaml") << "ros: {image_topic: /f/image_raw, camera_info_topic: '', scan_topic: /f/scan, odom_topic: /f/odom, "
                                     "cmd_topic: /f/cmd_vel}\n";
  std::ofstream(dir / "repeat.yaml") << "repeat: {max_duration_s: 3}\n";
  r = ffi::test::runCommand(std::string(FFI_REPEAT_EXE) + " --map " + (dir / "m.ffimap").string() + " --ros --ros-config " +
                                (dir / "ros.yaml").string() + " --config " + (dir / "repeat.yaml").string() + " -o " + (dir / "out").string(),
                            dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;  // not arrived
  EXPECT_NE(r.err.find("camera_stale"), std::string::npos) << r.err;
  std::this_thread::sleep_for(300ms);
  std::lock_guard lock(m);
  for (const auto& t : sent) {
    EXPECT_EQ(t.linear.x, 0.0);
    EXPECT_EQ(t.angular.z, 0.0);
  }
}

// No master at ROS_MASTER_URI: a clear error naming it, exit 2, within the configured timeout.
TEST(RosRepeat, NoMasterIsAClearError) {
  ffi::test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(buildSampleMap(dir));
  ffi::test::CommandResult r;
  std::ofstream(dir / "ros.yaml") << "ros: {master_timeout_s: 1}\n";
  const int port = ffi::test::freeLoopbackPort();
  const auto t0 = std::chrono::steady_clock::now();
  r = ffi::test::runCommand("ROS_MASTER_URI=http://127.0.0.1:" + std::to_string(port) + " ROS_HOME=" + dir.path().string() + " " +
                                FFI_REPEAT_EXE + " --map " + (dir / "m.ffimap").string() + " --ros --ros-config " + (dir / "ros.yaml").string() +
                                " -o " + (dir / "out").string(),
                            dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("no ROS master at http://127.0.0.1:" + std::to_string(port)), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 20s);
}

// The launch files of samples/ros resolve with Debian's roslaunch against the package CMake assembles:
// each starts our executable with the robot file and passes the topic remappings on.
TEST(RosLaunch, TheSampleLaunchFilesStartOurExecutablesWithTheRemappings) {
  ffi::test::TempDir dir;
  const std::string env = std::string("ROS_PACKAGE_PATH=") + FFI_ROS_PACKAGE_PARENT + " ROS_HOME=" + dir.path().string() + " ";
  auto r = ffi::test::runCommand(env + "roslaunch --args ffi_teach ffi_vtr teach.launch session:=/data/t.ffisession image:=/front/image_raw", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ffi_vtr/bin/ffi-teach --ros --ros-config"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("-o /data/t.ffisession"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/camera/image_raw:=/front/image_raw"), std::string::npos) << r.out;
  r = ffi::test::runCommand(env + "roslaunch --args ffi_repeat ffi_vtr repeat.launch map:=/data/r.ffimap cmd_vel:=/base/cmd_vel", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ffi_vtr/bin/ffi-repeat --map /data/r.ffimap --ros"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/cmd_vel:=/base/cmd_vel"), std::string::npos) << r.out;
  r = ffi::test::runCommand(env + "roslaunch --args ffi_sim ffi_vtr sim.launch world:=/w.yaml", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ffi_vtr/bin/ffi-sim-ros --world /w.yaml"), std::string::npos) << r.out;
}

// ffi-teach and ffi-repeat take ROS remappings off their command line (CLI11 would refuse them) and
// ffi-teach without a master says so, exit 2.
TEST(RosLaunch, RemappingArgumentsAreAcceptedAndNoMasterIsAClearError) {
  ffi::test::TempDir dir;
  std::ofstream(dir / "ros.yaml") << "ros: {master_timeout_s: 1}\n";
  const int port = ffi::test::freeLoopbackPort();
  const auto r = ffi::test::runCommand("ROS_MASTER_URI=http://127.0.0.1:" + std::to_string(port) + " ROS_HOME=" + dir.path().string() + " " + FFI_TEACH_EXE +
                                           " --ros --ros-config " + (dir / "ros.yaml").string() + " -o " + (dir / "t.ffisession").string() +
                                           " /camera/image_raw:=/front/image_raw __name:=teach",
                                       dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("no ROS master at http://127.0.0.1:" + std::to_string(port)), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "t.ffisession"));
}
