#include "ffi/ros/ros_robot.hpp"

#include "ffi/robot/robot_factory.hpp"
#include "ffi/ros/ros_drivers.hpp"

namespace ffi::ros1 {

namespace {

class RosConnection final : public robot::RobotConnection {
 public:
  explicit RosConnection(const robot::RosRobot& spec)
      : spec_(spec), node_(RosNode::start(spec.node_name, spec.master_timeout_s, spec.remappings)),
        camera_(node_, spec.image_topic, spec.camera_info_topic), base_(node_, spec.cmd_topic, spec.odom_topic) {
    if (!spec.cloud_topic.empty()) {
      lidar_ = std::make_unique<RosLidar>(node_, spec.cloud_topic, CloudBand{spec.cloud_min_z_m, spec.cloud_max_z_m, spec.cloud_beams});
    } else if (!spec.scan_topic.empty()) {
      lidar_ = std::make_unique<RosLidar>(node_, spec.scan_topic);
    }
  }
  drivers::Camera& camera() override { return camera_; }
  drivers::Lidar* lidar() override { return lidar_.get(); }
  drivers::Base* base() override { return &base_; }
  drivers::Clock& clock() override { return clock_; }
  std::optional<robot::RobotGeometry> geometry() const override { return spec_.geometry; }
  bool drivesABase() const override { return true; }
  bool realTime() const override { return true; }
  std::string describe() const override { return "ros"; }
  std::string robotName() const override { return "ROS robot (" + spec_.image_topic + ", " + spec_.cmd_topic + ")"; }

 private:
  robot::RosRobot spec_;
  RosNode& node_;
  RosCamera camera_;
  RosBase base_;
  std::unique_ptr<RosLidar> lidar_;
  RosClock clock_;
};

}  // namespace

void registerRosRobot() {
  robot::setRosOpener([](const robot::RosRobot& spec) -> std::unique_ptr<robot::RobotConnection> { return std::make_unique<RosConnection>(spec); });
}

}  // namespace ffi::ros1
