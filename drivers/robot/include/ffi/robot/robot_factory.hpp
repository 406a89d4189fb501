#pragma once
// The one place that opens "the robot": from a description of where the robot is (the simulator, a
// recorded session, a camera on its own; the ROS bridge plugs in here), the camera, LiDAR, base and clock
// the runtimes drive, and the robot's geometry where the driver knows it. ffi-teach, ffi-repeat,
// repeat_benchmark and the closed-loop tests use it; no other code wires drivers together.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "ffi/drivers/sensor_interfaces.hpp"
#include "ffi/sim/simulation.hpp"

namespace ffi::robot {

// What the driver knows of the robot's body and limits (the simulator: its world file).
struct RobotGeometry {
  double radius_m = 0.3;                       // round footprint
  double lidar_x_m = 0.0, lidar_y_m = 0.0;     // LiDAR position in the robot frame
  double max_speed = 0.6, max_turn_rate = 1.2;            // m/s, rad/s
  double max_accel = 0.8, max_turn_accel = 3.0;           // m/s^2, rad/s^2
};

struct SimulatorRobot {
  std::filesystem::path world;
  std::string scenario;
  unsigned seed = 1;
  std::optional<sim::Pose> start;               // default: the world's start
  std::optional<double> camera_rate_hz;         // overrides the world's camera rate
  std::optional<std::pair<int, int>> path_part; // teach only waypoints FIRST..LAST of the teach path
  std::optional<double> camera_stops_at_s, lidar_stops_at_s;  // fault injection
  bool charge_compute_time = false;             // honest time (ffi/sim/simulation.hpp)
  double extra_latency_s = 0.0;
  double compute_slowdown = 1.0;                // honest time: a computer this many times slower
  double agent_delay_max_s = 0.0;               // agents start up to this late, drawn from the seed
};

struct ReplayRobot {
  std::filesystem::path session;
  double rate = 0.0;  // 1 recorded rate, 0 as fast as the consumer reads
};

struct CameraOnlyRobot {
  std::string source;  // device index, /dev/videoN, video file or image folder
};

// A ROS 1 robot: the topics (samples/ros/ros.yaml) and the body. Opening it needs a ROS master.
struct RosRobot {
  std::string node_name = "ffi_vtr";
  std::string image_topic = "/camera/image_raw";
  std::string camera_info_topic = "/camera/camera_info";
  std::string scan_topic = "/scan";  // sensor_msgs/LaserScan; empty: none
  // sensor_msgs/PointCloud2 (a 3D LiDAR) reduced to the scan plane: the points between cloud_min_z_m and
  // cloud_max_z_m in the cloud's own frame (z up), binned into cloud_beams directions. Empty: none. At most one
  // of scan_topic and cloud_topic is read (cloud_topic wins when both are given).
  std::string cloud_topic;
  double cloud_min_z_m = 0.05, cloud_max_z_m = 1.5;
  int cloud_beams = 360;
  std::string odom_topic = "/odom";
  std::string cmd_topic = "/cmd_vel";
  // What ffi-repeat publishes for operators and RViz, and where it listens for pause.
  std::string status_topic = "/ffi_vtr/status";  // diagnostic_msgs/DiagnosticArray
  std::string path_topic = "/ffi_vtr/path";      // nav_msgs/Path: the chosen candidate, in base_frame
  std::string pause_topic = "/ffi_vtr/pause";    // std_msgs/Bool: true pauses, false resumes
  std::string base_frame = "base_link";
  double master_timeout_s = 5.0;
  // ROS command-line remappings (from:=to, __name:=..., __ns:=...), as ros::init takes them.
  std::vector<std::pair<std::string, std::string>> remappings;
  RobotGeometry geometry;
};
// Takes the ROS remapping arguments (containing ":=") out of a command line, so that CLI11 sees only its
// own options and ROS gets the remappings the way `rosrun` users give them.
std::vector<std::pair<std::string, std::string>> takeRosRemappings(int& argc, char** argv);
// Reads a ROS robot file (sections ros: and robot:, every key optional); throws std::invalid_argument
// naming the file and key of an unknown key or a value out of range.
RosRobot loadRosRobot(const std::filesystem::path& file);
// The ROS 1 bridge (drivers/ros, built only with ROS) registers how a RosRobot is opened; programs that
// offer --ros call ffi::ros1::registerRosRobot() at start. Without it openRobot(RosRobot) throws.
class RobotConnection;
using RosOpener = std::function<std::unique_ptr<RobotConnection>(const RosRobot&)>;
void setRosOpener(RosOpener opener);
bool rosAvailable();

using RobotSpec = std::variant<SimulatorRobot, ReplayRobot, CameraOnlyRobot, RosRobot>;

class RobotConnection {
 public:
  virtual ~RobotConnection() = default;
  virtual drivers::Camera& camera() = 0;
  virtual drivers::Lidar* lidar() = 0;   // null: this robot has none
  virtual drivers::Base* base() = 0;     // null: nothing to drive (a camera on its own)
  virtual drivers::Clock& clock() = 0;
  virtual std::optional<RobotGeometry> geometry() const = 0;  // empty: take it from the configuration
  // False for a replay: commands go nowhere (shadow mode).
  virtual bool drivesABase() const = 0;
  // True where time is the wall clock (a real robot): a hung loop is then a real-time event, and the
  // base gets a watchdog thread. The simulator's base has its own watchdog in simulated time.
  virtual bool realTime() const = 0;
  virtual std::string describe() const = 0;   // "sim", "replay", "opencv"
  virtual std::string robotName() const = 0;  // for people and session metadata
  // The simulator behind this robot, for evaluation (ground truth) and the scripted operator; null elsewhere.
  virtual sim::Simulation* simulation() { return nullptr; }
};

// Throws std::runtime_error (or the driver's own error) naming what could not be opened.
std::unique_ptr<RobotConnection> openRobot(const RobotSpec& spec);

}  // namespace ffi::robot
