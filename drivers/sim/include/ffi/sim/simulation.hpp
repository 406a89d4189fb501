#pragma once
// The simulator as a driver: one world, one robot, simulated time. camera(), lidar(), base() and clock()
// implement the same interfaces as real hardware; time advances when the runtime waits for a sensor or
// sleeps, so a closed loop runs as fast as the computer allows and gives the same result every time
// for the same seed.
//
// Honest time (charge_compute_time): the wall time the runtime spends between two calls into the
// simulator (its computation) is charged to simulated time before the second call takes effect, plus
// extra_latency_s on every velocity command. The world moves on while the loop computes, the camera
// keeps only its newest frame (older ones are dropped and counted), and a command acts when the
// computation would have finished on this computer. Results then depend on the computer's speed and
// are no longer bit-for-bit repeatable; closed-loop tests, the demo and the benchmark run this way.
// compute_slowdown stands for a slower on-board computer: the measured compute time is charged that
// many times over (2: a computer half as fast as this one).

#include <memory>
#include <optional>
#include <random>

#include "ffi/drivers/sensor_interfaces.hpp"
#include "ffi/mapformat/session_records.hpp"
#include "ffi/sim/agent_motion.hpp"
#include "ffi/sim/base_simulator.hpp"
#include "ffi/sim/camera_renderer.hpp"
#include "ffi/sim/lidar_simulator.hpp"

namespace ffi::sim {

struct SimulationConfig {
  unsigned seed = 1;              // noise, slip, dropouts
  double physics_dt = 0.005;      // s
  std::optional<Pose> start;      // overrides the world's start pose (e.g. a start offset)
  std::optional<double> camera_stops_at_s;  // fault injection: the camera delivers nothing after this
  std::optional<double> lidar_stops_at_s;
  bool charge_compute_time = false;  // honest time (see above)
  double extra_latency_s = 0.0;      // honest time: added to every command's delay (s)
  double compute_slowdown = 1.0;     // honest time: compute time charged this many times over (>= 1)
  // Agents' timing: each agent starts walking up to this many seconds after its start trigger, the delay
  // drawn from the seed (0: every agent on the world file's schedule). Soak runs vary encounters with it.
  double agent_delay_max_s = 0.0;
};
// The start delay of agent `index` for a seed: uniform in [0, max_s], the same on every platform.
double agentStartDelay(unsigned seed, std::size_t index, double max_s);

class Simulation {
 public:
  explicit Simulation(World world, SimulationConfig config = {});
  ~Simulation();

  drivers::Camera& camera();
  drivers::Lidar& lidar();
  drivers::Base& base();
  drivers::Clock& clock();

  void advanceTo(double t);  // seconds of simulated time
  double time() const;
  Pose truePose() const;
  mapformat::GroundTruthPose groundTruth() const;
  int collisions() const;
  std::int64_t framesDropped() const;  // camera frames replaced by a newer one before being read
  double distanceTravelled() const;
  // Distance from the robot's footprint edge to the nearest surface (negative: overlapping).
  double clearance() const;

  const World& world() const;
  const Scene& scene() const;
  // Sensors at an arbitrary pose (for ffi-sim render and tests); agents where they are now.
  cv::Mat renderAt(const Pose& robot_pose, bool effects = true) const;
  msg::LaserScan scanAt(const Pose& robot_pose) const;
  std::vector<AgentState> agentStates() const;

  static Pose defaultStart(const World& world);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ffi::sim
