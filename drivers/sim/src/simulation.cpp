#include "ffi/sim/simulation.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "ffi/sim/geometry.hpp"

namespace ffi::sim {

using drivers::ReadStatus;

namespace {
msg::Nanoseconds toNs(double s) { return static_cast<msg::Nanoseconds>(std::llround(s * 1e9)); }
}  // namespace

struct Simulation::Impl {
  Impl(World w, SimulationConfig c)
      : world(std::move(w)), config(c), textures(world), scene(world, textures), renderer(world, textures),
        lidar_sim(world.lidar), base_sim(world.robot, world.base, c.start.value_or(defaultStart(world)), c.seed),
        rng(c.seed * 2654435761u + 1u), camera(*this), lidar(*this), base(*this), clock(*this) {
    for (std::size_t i = 0; i < world.agents.size(); ++i) agents.emplace_back(world.agents[i], agentStartDelay(c.seed, i, c.agent_delay_max_s));
    updateAgents();
  }

  std::vector<AgentState> agentStates() const {
    std::vector<AgentState> out;
    for (const AgentMotion& a : agents) {
      out.push_back({a.position(), a.heading(), a.spec().shape == "box", a.spec().radius, a.spec().height,
                     textures.index(a.spec().texture)});
    }
    return out;
  }

  void updateAgents() {
    if (agents.empty()) return;
    const Pose p = base_sim.truePose();
    for (AgentMotion& a : agents) a.update(base_sim.time(), {p.x, p.y});
    scene.setAgents(agentStates());
  }

  double clearanceAt(const Pose& p) const {
    double best = 1e9;
    const Vec2 c{p.x, p.y};
    for (const Surface& s : scene.surfaces()) {
      const double d = s.circle ? norm(c - s.a) - s.radius : distanceToSegment(c, s.a, s.b);
      best = std::min(best, d);
    }
    return best - world.robot.radius;
  }

  // Honest time: charge the wall time since the runtime last returned from the simulator.
  void charge() {
    if (!config.charge_compute_time || !wall_mark) return;
    const double busy = std::chrono::duration<double>(std::chrono::steady_clock::now() - *wall_mark).count();
    advanceTo(base_sim.time() + busy * config.compute_slowdown);
    wall_mark.reset();
  }
  void mark() {
    if (config.charge_compute_time) wall_mark = std::chrono::steady_clock::now();
  }

  // A frame is captured when it is due (pose, turn rate and agents of that moment) and rendered when read.
  struct Capture {
    double t = 0.0;
    Pose pose;
    double omega = 0.0;
    unsigned index = 0;
    std::vector<AgentState> agents;
  };
  drivers::TimedImage develop(const Capture& c) {
    if (!c.agents.empty()) scene.setAgents(c.agents);
    drivers::TimedImage frame{toNs(c.t), renderAt(c.pose, true, c.omega, c.index)};
    if (!c.agents.empty()) scene.setAgents(agentStates());
    return frame;
  }

  void captureFrameIfDue() {
    if (base_sim.time() + 1e-12 < next_frame_t) return;
    if (!config.camera_stops_at_s || next_frame_t < *config.camera_stops_at_s) {
      if (pending_frame) ++frames_dropped;  // the runtime was busy: only the newest frame is kept
      pending_frame = Capture{next_frame_t, base_sim.truePose(), base_sim.trueTurnRate(), frame_count++,
                              agents.empty() ? std::vector<AgentState>{} : agentStates()};
    }
    next_frame_t += 1.0 / world.camera.rate_hz;
  }

  void advanceTo(double t) {
    const double lidar_period = 1.0 / world.lidar.rate_hz;
    captureFrameIfDue();
    while (base_sim.time() < t - 1e-12) {
      const double dt = std::min(config.physics_dt, t - base_sim.time());
      base_sim.step(dt, [this](const Pose& next) { return clearanceAt(next) < 0.0 && clearanceAt(next) < clearanceAt(base_sim.truePose()); });
      updateAgents();
      if (base_sim.time() + 1e-12 >= next_scan_t) {
        if (!config.lidar_stops_at_s || base_sim.time() < *config.lidar_stops_at_s) {
          pending_scan = scanAt(base_sim.truePose());
          pending_scan->stamp_ns = toNs(base_sim.time());
        }
        next_scan_t += lidar_period;
      }
      captureFrameIfDue();
    }
  }

  CameraPose cameraPose(const Pose& p) const {
    const CameraSpec& c = world.camera;
    return {p.x + std::cos(p.theta) * c.mount_x - std::sin(p.theta) * c.mount_y,
            p.y + std::sin(p.theta) * c.mount_x + std::cos(p.theta) * c.mount_y, c.mount_z, p.theta + c.mount_yaw};
  }

  cv::Mat renderAt(const Pose& p, bool effects, double omega, unsigned frame) const {
    RenderEffects e;
    if (effects) {
      e.lighting = world.lighting;
      e.noise_sigma = world.camera.noise_sigma;
      e.noise_seed = config.seed * 7919u + frame;
      if (world.camera.exposure_jitter > 0.0) {
        // Deterministic per frame: a hash of the seed and the frame number in [-1, 1).
        const double u = static_cast<double>((e.noise_seed * 2246822519u) >> 8) / static_cast<double>(1u << 24) * 2.0 - 1.0;
        e.lighting.gain *= 1.0 + world.camera.exposure_jitter * u;
      }
      if (world.camera.motion_blur) e.blur_px = std::abs(omega) * world.camera.exposure_s * world.camera.fx;
    }
    return renderer.render(scene, cameraPose(p), e);
  }

  msg::LaserScan scanAt(const Pose& p) const {
    const LidarSpec& l = world.lidar;
    const LidarPose pose{p.x + std::cos(p.theta) * l.mount_x - std::sin(p.theta) * l.mount_y,
                         p.y + std::sin(p.theta) * l.mount_x + std::cos(p.theta) * l.mount_y, l.mount_z, p.theta};
    return lidar_sim.scan(scene, pose, rng);
  }

  // ----------------------------------------------------------------------------------- driver adapters
  struct SimCamera final : drivers::Camera {
    explicit SimCamera(Impl& i) : impl(i) {}
    ReadStatus read(drivers::TimedImage& frame, std::chrono::milliseconds timeout) override {
      impl.charge();
      if (!impl.pending_frame) {
        const double limit = impl.base_sim.time() + timeout.count() / 1000.0;
        const bool stopped = impl.config.camera_stops_at_s && impl.next_frame_t >= *impl.config.camera_stops_at_s;
        impl.advanceTo(stopped ? limit : std::min(limit, impl.next_frame_t));
      }
      if (!impl.pending_frame) {
        impl.mark();
        return ReadStatus::Timeout;
      }
      frame = impl.develop(*impl.pending_frame);
      impl.pending_frame.reset();
      impl.mark();
      return ReadStatus::Ok;
    }
    std::optional<msg::CameraIntrinsics> intrinsics() const override {
      const CameraSpec& c = impl.world.camera;
      return msg::CameraIntrinsics{c.width, c.height, c.fx, c.fy, c.cx, c.cy, {}};
    }
    std::string describe() const override { return "simulated camera in world '" + impl.world.name + "'"; }
    std::int64_t framesDropped() const override { return impl.frames_dropped; }
    Impl& impl;
  };

  struct SimLidar final : drivers::Lidar {
    explicit SimLidar(Impl& i) : impl(i) {}
    ReadStatus read(msg::LaserScan& scan, std::chrono::milliseconds timeout) override {
      impl.charge();
      if (!impl.pending_scan) {
        const double limit = impl.base_sim.time() + timeout.count() / 1000.0;
        const double due = impl.next_scan_t;
        impl.advanceTo(std::min(limit, due));
      }
      const bool ok = impl.pending_scan.has_value();
      if (ok) {
        scan = std::move(*impl.pending_scan);
        impl.pending_scan.reset();
      }
      impl.mark();
      return ok ? ReadStatus::Ok : ReadStatus::Timeout;
    }
    std::string describe() const override { return "simulated 2D LiDAR in world '" + impl.world.name + "'"; }
    Impl& impl;
  };

  struct SimBase final : drivers::Base {
    explicit SimBase(Impl& i) : impl(i) {}
    void command(double v, double omega) override {
      impl.charge();
      // Honest time: the command acts when the computation (and any extra latency) would have finished.
      if (impl.config.charge_compute_time && impl.config.extra_latency_s > 0.0) impl.advanceTo(impl.base_sim.time() + impl.config.extra_latency_s);
      impl.base_sim.command(impl.base_sim.time(), v, omega);
      impl.mark();
    }
    std::optional<msg::Odometry> odometry() override {
      impl.charge();
      auto sample = impl.base_sim.odometry();
      impl.mark();
      return sample;
    }
    std::string describe() const override { return "simulated differential-drive base"; }
    Impl& impl;
  };

  struct SimClock final : drivers::Clock {
    explicit SimClock(Impl& i) : impl(i) {}
    msg::Nanoseconds now() const override {
      impl.charge();
      const auto t = toNs(impl.base_sim.time());
      impl.mark();
      return t;
    }
    void sleepUntil(msg::Nanoseconds t) override {
      impl.charge();
      impl.advanceTo(static_cast<double>(t) / 1e9);
      impl.mark();
    }
    Impl& impl;
  };

  World world;
  SimulationConfig config;
  TextureBank textures;
  Scene scene;
  CameraRenderer renderer;
  LidarSimulator lidar_sim;
  BaseSimulator base_sim;
  mutable std::mt19937 rng;
  std::vector<AgentMotion> agents;
  std::optional<msg::LaserScan> pending_scan;
  double next_scan_t = 0.0;
  std::optional<Capture> pending_frame;
  double next_frame_t = 0.0;
  unsigned frame_count = 0;
  std::int64_t frames_dropped = 0;
  std::optional<std::chrono::steady_clock::time_point> wall_mark;
  SimCamera camera;
  SimLidar lidar;
  SimBase base;
  SimClock clock;
};

namespace {
SimulationConfig validated(SimulationConfig c) {
  if (!(c.compute_slowdown >= 1.0 && c.compute_slowdown <= 100.0)) {
    throw std::invalid_argument("simulation: compute_slowdown " + std::to_string(c.compute_slowdown) + " is outside [1, 100]");
  }
  if (!(c.extra_latency_s >= 0.0 && c.extra_latency_s <= 10.0)) {
    throw std::invalid_argument("simulation: extra_latency_s " + std::to_string(c.extra_latency_s) + " is outside [0, 10] s");
  }
  if (!(c.agent_delay_max_s >= 0.0 && c.agent_delay_max_s <= 3600.0)) {
    throw std::invalid_argument("simulation: agent_delay_max_s " + std::to_string(c.agent_delay_max_s) + " is outside [0, 3600] s");
  }
  return c;
}
}  // namespace

double agentStartDelay(unsigned seed, std::size_t index, double max_s) {
  if (!(max_s > 0.0)) return 0.0;
  // splitmix64 of (seed, index): the same draw with every compiler and standard library.
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) + index + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return max_s * static_cast<double>(z >> 11) / static_cast<double>(1ull << 53);
}

Simulation::Simulation(World world, SimulationConfig config) : impl_(std::make_unique<Impl>(std::move(world), validated(config))) {}
Simulation::~Simulation() = default;

drivers::Camera& Simulation::camera() { return impl_->camera; }
drivers::Lidar& Simulation::lidar() { return impl_->lidar; }
drivers::Base& Simulation::base() { return impl_->base; }
drivers::Clock& Simulation::clock() { return impl_->clock; }
void Simulation::advanceTo(double t) { impl_->advanceTo(t); }
double Simulation::time() const { return impl_->base_sim.time(); }
Pose Simulation::truePose() const { return impl_->base_sim.truePose(); }
mapformat::GroundTruthPose Simulation::groundTruth() const {
  const Pose p = truePose();
  return {0, toNs(time()), p.x, p.y, p.theta};
}
int Simulation::collisions() const { return impl_->base_sim.collisions(); }
std::int64_t Simulation::framesDropped() const { return impl_->frames_dropped; }
double Simulation::distanceTravelled() const { return impl_->base_sim.distanceTravelled(); }
double Simulation::clearance() const { return impl_->clearanceAt(truePose()); }
const World& Simulation::world() const { return impl_->world; }
const Scene& Simulation::scene() const { return impl_->scene; }
cv::Mat Simulation::renderAt(const Pose& p, bool effects) const { return impl_->renderAt(p, effects, 0.0, 0); }
msg::LaserScan Simulation::scanAt(const Pose& p) const { return impl_->scanAt(p); }
std::vector<AgentState> Simulation::agentStates() const { return impl_->agentStates(); }

Pose Simulation::defaultStart(const World& world) {
  if (world.robot.start) return {(*world.robot.start)[0], (*world.robot.start)[1], (*world.robot.start)[2]};
  const Vec2 a = world.teach_path[0], b = world.teach_path[1];
  return {a.x, a.y, std::atan2(b.y - a.y, b.x - a.x)};
}

}  // namespace ffi::sim
