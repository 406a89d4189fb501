#include "ffi/robot/robot_factory.hpp"

#include <cmath>
#include <stdexcept>

#include "ffi/drivers/opencv_camera.hpp"
#include "ffi/drivers/session_replay.hpp"
#include "ffi/sim/world_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <set>

namespace ffi::robot {

namespace {

class SimulatorConnection final : public RobotConnection {
 public:
  explicit SimulatorConnection(const SimulatorRobot& spec) : sim_(makeWorld(spec), makeConfig(spec)) {}
  drivers::Camera& camera() override { return sim_.camera(); }
  drivers::Lidar* lidar() override { return &sim_.lidar(); }
  drivers::Base* base() override { return &sim_.base(); }
  drivers::Clock& clock() override { return sim_.clock(); }
  std::optional<RobotGeometry> geometry() const override {
    const auto& w = sim_.world();
    return RobotGeometry{w.robot.radius, w.lidar.mount_x, w.lidar.mount_y, w.robot.max_speed, w.robot.max_turn_rate,
                         w.robot.max_accel, w.robot.max_turn_accel};
  }
  bool drivesABase() const override { return true; }
  bool realTime() const override { return false; }
  std::string describe() const override { return "sim"; }
  std::string robotName() const override {
    const auto& w = sim_.world();
    return "simulated robot in " + w.name + (w.scenario.empty() ? "" : " / " + w.scenario);
  }
  sim::Simulation* simulation() override { return &sim_; }

 private:
  static sim::World makeWorld(const SimulatorRobot& spec) {
    auto world = sim::loadWorld(spec.world.string(), spec.scenario);
    if (spec.camera_rate_hz) {
      if (!(*spec.camera_rate_hz > 0.0)) throw std::invalid_argument("camera rate must be positive");
      world.camera.rate_hz = *spec.camera_rate_hz;
    }
    if (spec.path_part) {
      const auto [first_i, last_i] = *spec.path_part;
      const int n = static_cast<int>(world.teach_path.size());
      if (first_i < 0 || last_i >= n || last_i <= first_i) {
        throw std::invalid_argument("path part " + std::to_string(first_i) + " " + std::to_string(last_i) + ": the teach path of " +
                                    spec.world.string() + " has waypoints 0.." + std::to_string(n - 1) + "; give FIRST < LAST in that range");
      }
      // A later part starts where the one before it ended, facing the way that one drove (as an operator
      // who carries on does): the turn onto the new leg is part of this segment.
      const auto& full = world.teach_path;
      const auto first = static_cast<std::size_t>(first_i);
      const sim::Vec2 from = full[first > 0 ? first - 1 : first], to = full[first > 0 ? first : first + 1];
      world.robot.start = cv::Vec3d(full[first].x, full[first].y, std::atan2(to.y - from.y, to.x - from.x));
      world.teach_path = std::vector<sim::Vec2>(full.begin() + first_i, full.begin() + last_i + 1);
    }
    return world;
  }
  static sim::SimulationConfig makeConfig(const SimulatorRobot& spec) {
    sim::SimulationConfig c;
    c.seed = spec.seed;
    c.start = spec.start;
    c.camera_stops_at_s = spec.camera_stops_at_s;
    c.lidar_stops_at_s = spec.lidar_stops_at_s;
    c.charge_compute_time = spec.charge_compute_time;
    c.extra_latency_s = spec.extra_latency_s;
    c.compute_slowdown = spec.compute_slowdown;
    c.agent_delay_max_s = spec.agent_delay_max_s;
    return c;
  }
  sim::Simulation sim_;
};

class ReplayConnection final : public RobotConnection {
 public:
  explicit ReplayConnection(const ReplayRobot& spec) : replay_(spec.session, {spec.rate}) {}
  drivers::Camera& camera() override { return replay_.camera(); }
  drivers::Lidar* lidar() override { return &replay_.lidar(); }
  drivers::Base* base() override { return &replay_.base(); }
  drivers::Clock& clock() override { return replay_.clock(); }
  std::optional<RobotGeometry> geometry() const override { return std::nullopt; }
  bool drivesABase() const override { return false; }
  bool realTime() const override { return false; }
  std::string describe() const override { return "replay"; }
  std::string robotName() const override { return "session replay"; }

 private:
  drivers::SessionReplay replay_;
};

class CameraOnlyConnection final : public RobotConnection {
 public:
  explicit CameraOnlyConnection(const CameraOnlyRobot& spec) {
    drivers::OpenCvCameraConfig config;
    config.source = spec.source;
    camera_ = drivers::openCamera(config, clock_);
  }
  drivers::Camera& camera() override { return *camera_; }
  drivers::Lidar* lidar() override { return nullptr; }
  drivers::Base* base() override { return nullptr; }
  drivers::Clock& clock() override { return *clock_; }
  std::optional<RobotGeometry> geometry() const override { return std::nullopt; }
  bool drivesABase() const override { return false; }
  bool realTime() const override { return true; }
  std::string describe() const override { return "opencv"; }
  std::string robotName() const override { return camera_->describe(); }

 private:
  std::shared_ptr<drivers::WallClock> clock_ = std::make_shared<drivers::WallClock>();
  std::unique_ptr<drivers::Camera> camera_;
};


}  // namespace

namespace {
RosOpener& rosOpener() {
  static RosOpener opener;
  return opener;
}
}  // namespace

void setRosOpener(RosOpener opener) { rosOpener() = std::move(opener); }
bool rosAvailable() { return static_cast<bool>(rosOpener()); }

std::vector<std::pair<std::string, std::string>> takeRosRemappings(int& argc, char** argv) {
  std::vector<std::pair<std::string, std::string>> out;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto at = arg.find(":=");
    if (at != std::string::npos && at > 0) {
      out.emplace_back(arg.substr(0, at), arg.substr(at + 2));
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  return out;
}

RosRobot loadRosRobot(const std::filesystem::path& file) {
  RosRobot r;
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const std::exception& e) {
    throw std::invalid_argument(file.string() + ": " + e.what());
  }
  const auto where = [&](const std::string& key) { return file.string() + ": " + key; };
  const auto known = [&](const YAML::Node& section, const std::string& name, const std::set<std::string>& keys) {
    if (!section) return;
    if (!section.IsMap()) throw std::invalid_argument(where(name) + " must be a mapping");
    for (const auto& kv : section) {
      const auto key = kv.first.as<std::string>();
      if (!keys.count(key)) throw std::invalid_argument(where(name + "." + key) + ": unknown key (samples/ros/ros.yaml lists them)");
    }
  };
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (key != "ros" && key != "robot") throw std::invalid_argument(where(key) + ": unknown section (ros:, robot:)");
  }
  const YAML::Node ros = root["ros"], robot = root["robot"];
  known(ros, "ros", {"node_name", "image_topic", "camera_info_topic", "scan_topic", "cloud_topic", "cloud_min_z_m", "cloud_max_z_m", "cloud_beams",
                     "odom_topic", "cmd_topic", "status_topic", "path_topic", "pause_topic", "base_frame", "master_timeout_s"});
  known(robot, "robot", {"radius_m", "lidar_x_m", "lidar_y_m", "max_speed", "max_turn_rate", "max_accel", "max_turn_accel"});
  const auto text = [&](const char* key, std::string& out, bool may_be_empty) {
    if (!ros || !ros[key]) return;
    out = ros[key].as<std::string>();
    if (!may_be_empty && out.empty()) throw std::invalid_argument(where(std::string("ros.") + key) + ": must not be empty");
  };
  text("node_name", r.node_name, false);
  text("image_topic", r.image_topic, false);
  text("camera_info_topic", r.camera_info_topic, true);
  text("scan_topic", r.scan_topic, true);
  text("odom_topic", r.odom_topic, false);
  text("cmd_topic", r.cmd_topic, false);
  text("cloud_topic", r.cloud_topic, true);
  text("status_topic", r.status_topic, false);
  text("path_topic", r.path_topic, false);
  text("pause_topic", r.pause_topic, false);
  text("base_frame", r.base_frame, false);
  const auto number = [&](const YAML::Node& section, const std::string& name, const char* key, double& out, double lo, double hi) {
    if (!section || !section[key]) return;
    double v = 0.0;
    try {
      v = section[key].as<double>();
    } catch (const std::exception&) {
      throw std::invalid_argument(where(name + "." + key) + ": not a number");
    }
    if (!(v >= lo && v <= hi)) {
      throw std::invalid_argument(where(name + "." + key) + " = " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "]");
    }
    out = v;
  };
  number(ros, "ros", "master_timeout_s", r.master_timeout_s, 0.1, 600);
  number(ros, "ros", "cloud_min_z_m", r.cloud_min_z_m, -10, 10);
  number(ros, "ros", "cloud_max_z_m", r.cloud_max_z_m, -10, 10);
  if (!(r.cloud_max_z_m > r.cloud_min_z_m)) throw std::invalid_argument(where("ros.cloud_max_z_m") + " must be above ros.cloud_min_z_m");
  double beams = r.cloud_beams;
  number(ros, "ros", "cloud_beams", beams, 8, 7200);
  if (beams != std::floor(beams)) throw std::invalid_argument(where("ros.cloud_beams") + ": must be a whole number");
  r.cloud_beams = static_cast<int>(beams);
  auto& g = r.geometry;
  number(robot, "robot", "radius_m", g.radius_m, 0.05, 5);
  number(robot, "robot", "lidar_x_m", g.lidar_x_m, -5, 5);
  number(robot, "robot", "lidar_y_m", g.lidar_y_m, -5, 5);
  number(robot, "robot", "max_speed", g.max_speed, 0.01, 10);
  number(robot, "robot", "max_turn_rate", g.max_turn_rate, 0.01, 10);
  number(robot, "robot", "max_accel", g.max_accel, 0.01, 20);
  number(robot, "robot", "max_turn_accel", g.max_turn_accel, 0.01, 50);
  return r;
}

std::unique_ptr<RobotConnection> openRobot(const RobotSpec& spec) {
  return std::visit(
      [](const auto& s) -> std::unique_ptr<RobotConnection> {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, SimulatorRobot>) {
          return std::make_unique<SimulatorConnection>(s);
        } else if constexpr (std::is_same_v<S, ReplayRobot>) {
          return std::make_unique<ReplayConnection>(s);
        } else if constexpr (std::is_same_v<S, CameraOnlyRobot>) {
          return std::make_unique<CameraOnlyConnection>(s);
        } else {
          if (!rosOpener()) {
            throw std::runtime_error("this program has no ROS 1 bridge: install Debian's ROS 1 packages (scripts/install-deps.sh) and rebuild");
          }
          return rosOpener()(s);
        }
      },
      spec);
}

}  // namespace ffi::robot
