#pragma once
// "The robot" over ROS 1 for the driver factory (ffi/robot/robot_factory.hpp): camera, LiDAR and base
// over topics (ros_drivers.hpp), ROS time, the geometry of the robot file. Programs that offer --ros call
// registerRosRobot() once at start; the factory then opens a RosRobot with it. No ROS header here.

namespace ffi::ros1 {

void registerRosRobot();

}  // namespace ffi::ros1
