// The ROS robot file (samples/ros/ros.yaml): the sample loads as the defaults, every key is optional,
// and an unknown key, a bad number or an empty topic is refused naming the file and the key. Needs no ROS.

#include <gtest/gtest.h>

#include <fstream>

#include "ffi/robot/robot_factory.hpp"
#include "temp_dir.hpp"

using ffi::robot::loadRosRobot;

namespace {

std::string refusal(const std::string& yaml) {
  ffi::test::TempDir dir;
  const auto file = dir / "ros.yaml";
  std::ofstream(file) << yaml;
  try {
    loadRosRobot(file);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RosRobotFile, TheSampleIsTheDefaultsAndKeysOverrideThem) {
  const auto sample = loadRosRobot(std::string(FFI_SOURCE_DIR) + "/samples/ros/ros.yaml");
  const ffi::robot::RosRobot defaults;
  EXPECT_EQ(sample.image_topic, defaults.image_topic);
  EXPECT_EQ(sample.scan_topic, defaults.scan_topic);
  EXPECT_EQ(sample.cmd_topic, defaults.cmd_topic);
  EXPECT_DOUBLE_EQ(sample.geometry.radius_m, defaults.geometry.radius_m);
  EXPECT_DOUBLE_EQ(sample.geometry.max_turn_accel, defaults.geometry.max_turn_accel);
  ffi::test::TempDir dir;
  std::ofstream(dir / "r.yaml") << "ros: {scan_topic: '', image_topic: /front/image_raw/compressed}\nrobot: {radius_m: 0.45}\n";
  const auto r = loadRosRobot(dir / "r.yaml");
  EXPECT_TRUE(r.scan_topic.empty());
  EXPECT_EQ(r.image_topic, "/front/image_raw/compressed");
  EXPECT_DOUBLE_EQ(r.geometry.radius_m, 0.45);
  EXPECT_DOUBLE_EQ(r.geometry.max_speed, defaults.geometry.max_speed);
}

TEST(RosRobotFile, BadKeysAndValuesAreRefusedByName) {
  EXPECT_NE(refusal("ros: {imgae_topic: /x}\n").find("ros.imgae_topic: unknown key"), std::string::npos);
  EXPECT_NE(refusal("robto: {}\n").find("robto: unknown section"), std::string::npos);
  EXPECT_NE(refusal("robot: {radius_m: 0}\n").find("robot.radius_m = 0"), std::string::npos);
  EXPECT_NE(refusal("robot: {max_speed: .nan}\n").find("robot.max_speed"), std::string::npos);
  EXPECT_NE(refusal("robot: {max_accel: fast}\n").find("robot.max_accel: not a number"), std::string::npos);
  EXPECT_NE(refusal("ros: {cmd_topic: ''}\n").find("ros.cmd_topic: must not be empty"), std::string::npos);
  EXPECT_NE(refusal("ros: {master_timeout_s: -1}\n").find("ros.master_timeout_s"), std::string::npos);
  EXPECT_NE(refusal("ros: [1, 2]\n").find("ros must be a mapping"), std::string::npos);
}
