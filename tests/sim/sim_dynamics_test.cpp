// Base, odometry and agents behave as configured; the same seed gives the same run.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "ffi/sim/agent_motion.hpp"
#include "ffi/sim/scripted_operator.hpp"
#include "ffi/sim/simulation.hpp"
#include "ffi/sim/world_loader.hpp"

using namespace ffi::sim;

namespace {

const char* kOpenField = R"(
textures: {grey: {kind: bricks, colour: [128, 128, 128]}}
walls: [{polyline: [[-50, -50], [50, -50], [50, 50], [-50, 50]], closed: true, height: 3, texture: grey}]
teach_path: [[0, 0], [20, 0]]
robot: {max_speed: 1.0, max_accel: 1.0}
base: {latency_s: 0.1, slip_sigma: 0, odom_scale_error: 0.02, odom_heading_drift: 0.01, odom_noise_sigma: 0}
)";

// Drives straight at `v` for `seconds` of simulated time, commanding every 50 ms.
void driveStraight(Simulation& sim, double v, double seconds) {
  for (double t = sim.time(); t < seconds; t += 0.05) {
    sim.base().command(v, 0.0);
    sim.advanceTo(t + 0.05);
  }
}

}  // namespace

TEST(SimBase, OdometryHasTheConfiguredScaleErrorAndHeadingDrift) {
  Simulation sim(loadWorldFromString(kOpenField, "field"));
  driveStraight(sim, 1.0, 10.0);
  const Pose truth = sim.truePose();
  const auto odom = sim.base().odometry();
  ASSERT_TRUE(odom);
  const double true_distance = std::hypot(truth.x, truth.y);
  const double odom_distance = sim.distanceTravelled() * 1.02;
  EXPECT_NEAR(std::hypot(odom->x, odom->y) / true_distance, 1.02, 0.002);
  EXPECT_NEAR(odom->theta, 0.01 * odom_distance / 1.02, 1e-3);  // 0.01 rad per metre
  EXPECT_NEAR(truth.theta, 0.0, 1e-9);                             // the true heading does not drift
}

TEST(SimBase, HeadingRandomWalkHasTheConfiguredSpread) {
  std::vector<double> finals;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    auto world = loadWorldFromString(kOpenField, "field");
    world.base.odom_heading_drift = 0.0;
    world.base.odom_noise_sigma = 0.02;  // rad per sqrt(m)
    SimulationConfig config;
    config.seed = seed;
    Simulation sim(world, config);
    driveStraight(sim, 1.0, 10.0);
    finals.push_back(sim.base().odometry()->theta);
    EXPECT_GT(sim.distanceTravelled(), 9.0);
  }
  const double mean = std::accumulate(finals.begin(), finals.end(), 0.0) / finals.size();
  double var = 0.0;
  for (double f : finals) var += (f - mean) * (f - mean);
  const double sd = std::sqrt(var / (finals.size() - 1));
  const double expected = 0.02 * std::sqrt(9.4);  // ~9.4 m travelled (acceleration and latency)
  EXPECT_GT(sd, 0.6 * expected);
  EXPECT_LT(sd, 1.5 * expected);
}

TEST(SimBase, LimitsLatencyAndWatchdog) {
  Simulation sim(loadWorldFromString(kOpenField, "field"));
  sim.base().command(5.0, 0.0);  // above max_speed
  sim.advanceTo(0.09);
  EXPECT_DOUBLE_EQ(sim.truePose().x, 0.0);  // 0.1 s latency: nothing yet
  sim.advanceTo(0.6);
  EXPECT_NEAR(sim.base().odometry()->v, 0.5, 0.02);  // accelerating at 1 m/s^2 since 0.1 s
  driveStraight(sim, 5.0, 3.0);
  EXPECT_NEAR(sim.base().odometry()->v, 1.0, 1e-9);  // capped at max_speed
  sim.advanceTo(5.0);                                // no commands for 2 s: the watchdog stopped it
  EXPECT_NEAR(sim.base().odometry()->v, 0.0, 1e-9);
}

TEST(SimBase, CollisionsStopTheRobotAndAreCounted) {
  Simulation sim(loadWorldFromString(R"(
textures: {grey: {kind: plain}}
walls: [{from: [3, -5], to: [3, 5], height: 2, texture: grey}]
teach_path: [[0, 0], [2, 0]]
)", "wall"));
  driveStraight(sim, 0.6, 8.0);
  EXPECT_EQ(sim.collisions(), 1);
  EXPECT_NEAR(sim.truePose().x, 3.0 - sim.world().robot.radius, 0.02);
  EXPECT_GE(sim.clearance(), -1e-9);
}

TEST(SimAgents, MoveAlongWaypointsWithPausesAndTriggers) {
  AgentSpec spec;
  spec.waypoints = {{0, 0}, {4, 0}, {4, 2}};
  spec.speed = 2.0;
  spec.pause_s = 1.0;
  AgentMotion once(spec);
  EXPECT_NEAR(once.positionAfter(1.0).x, 2.0, 1e-12);
  EXPECT_NEAR(once.positionAfter(2.5).x, 4.0, 1e-12);  // pausing at (4, 0) from 2 s to 3 s
  EXPECT_NEAR(once.positionAfter(3.5).y, 1.0, 1e-12);
  EXPECT_NEAR(once.positionAfter(100).y, 2.0, 1e-12);  // stays at the end
  spec.loop = true;
  AgentMotion loop(spec);
  const double cycle = (4 + 2 + std::sqrt(20.0)) / 2.0 + 3 * 1.0;
  EXPECT_NEAR(loop.positionAfter(1.0 + cycle).x, 2.0, 1e-9);
  spec.loop = false;
  spec.start_when_robot_within = 3.0;
  AgentMotion triggered(spec);
  triggered.update(5.0, {10, 0});
  EXPECT_FALSE(triggered.started());
  EXPECT_NEAR(triggered.position().x, 0.0, 1e-12);
  triggered.update(6.0, {2.5, 0});
  EXPECT_TRUE(triggered.started());
  triggered.update(7.0, {2.5, 0});
  EXPECT_NEAR(triggered.position().x, 2.0, 1e-12);  // one second after the trigger
}

// Soak runs vary encounters by delaying each agent's start by a draw from the seed.
TEST(SimAgents, AStartDelayHoldsTheAgentAtItsFirstWaypoint) {
  AgentSpec spec;
  spec.waypoints = {{0, 0}, {4, 0}};
  spec.speed = 2.0;
  spec.start_when_robot_within = 3.0;
  AgentMotion delayed(spec, 1.5);
  delayed.update(6.0, {2.5, 0});  // triggered at 6 s: walks from 7.5 s
  delayed.update(7.0, {2.5, 0});
  EXPECT_NEAR(delayed.position().x, 0.0, 1e-12);
  delayed.update(8.0, {2.5, 0});
  EXPECT_NEAR(delayed.position().x, 1.0, 1e-12);
  // The draws: within [0, max], the same for the same seed and agent, different across seeds, 0 when off.
  EXPECT_EQ(agentStartDelay(7, 0, 0.0), 0.0);
  EXPECT_EQ(agentStartDelay(7, 1, 8.0), agentStartDelay(7, 1, 8.0));
  double lo = 8.0, hi = 0.0;
  for (unsigned seed = 1; seed <= 200; ++seed) {
    const double d = agentStartDelay(seed, 0, 8.0);
    ASSERT_GE(d, 0.0);
    ASSERT_LE(d, 8.0);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  EXPECT_LT(lo, 1.0);
  EXPECT_GT(hi, 7.0);
  EXPECT_NE(agentStartDelay(1, 0, 8.0), agentStartDelay(1, 1, 8.0));
  SimulationConfig bad;
  bad.agent_delay_max_s = std::nan("");
  EXPECT_THROW(Simulation(loadWorld(std::string(FFI_SOURCE_DIR) + "/samples/worlds/office.yaml"), bad), std::invalid_argument);
}

TEST(SimDeterminism, SameSeedSameImagesAndScans) {
  const auto world = loadWorld(std::string(FFI_SOURCE_DIR) + "/samples/worlds/office.yaml");
  const auto run = [&](unsigned seed) {
    SimulationConfig config;
    config.seed = seed;
    Simulation sim(world, config);
    ScriptedOperator op(world.teach_path);
    ffi::drivers::TimedImage frame;
    ffi::msg::LaserScan scan;
    std::vector<cv::Mat> frames;
    std::vector<float> ranges;
    for (int i = 0; i < 10; ++i) {
      const auto cmd = op.next(sim.truePose());
      sim.base().command(cmd.v, cmd.omega);
      EXPECT_EQ(sim.camera().read(frame, std::chrono::milliseconds(200)), ffi::drivers::ReadStatus::Ok);
      frames.push_back(frame.image);
      if (sim.lidar().read(scan, std::chrono::milliseconds(0)) == ffi::drivers::ReadStatus::Ok) {
        ranges.insert(ranges.end(), scan.ranges.begin(), scan.ranges.end());
      }
    }
    return std::pair{frames, ranges};
  };
  const auto [a, ra] = run(5);
  const auto [b, rb] = run(5);
  const auto [c, rc] = run(6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(cv::norm(a[i], b[i], cv::NORM_INF), 0.0);
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) {
    if (!(std::isnan(ra[i]) && std::isnan(rb[i]))) {
      EXPECT_EQ(ra[i], rb[i]);
    }
  }
  EXPECT_GT(cv::norm(a.back(), c.back(), cv::NORM_INF), 0.0);  // another seed, other noise
}

// Honest time: what the runtime spends computing between two calls is charged to simulated time; the
// camera then delivers only its newest frame and counts the ones it dropped.
TEST(SimHonestTime, ComputeTimeIsChargedAndFramesArrivingWhileBusyAreDropped) {
  const auto world = loadWorld(std::string(FFI_SOURCE_DIR) + "/samples/worlds/office.yaml");  // camera 15 Hz
  const auto busyFor = [](std::chrono::milliseconds d) {
    const auto until = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < until) {
    }
  };
  ffi::drivers::TimedImage frame;
  SimulationConfig frozen;
  Simulation still(world, frozen);
  ASSERT_EQ(still.camera().read(frame, std::chrono::milliseconds(200)), ffi::drivers::ReadStatus::Ok);
  busyFor(std::chrono::milliseconds(250));
  ASSERT_EQ(still.camera().read(frame, std::chrono::milliseconds(200)), ffi::drivers::ReadStatus::Ok);
  EXPECT_NEAR(still.time(), 1.0 / 15.0, 1e-6) << "frozen time: the computation took no simulated time";
  EXPECT_EQ(still.camera().framesDropped(), 0);

  SimulationConfig honest;
  honest.charge_compute_time = true;
  Simulation sim(world, honest);
  ASSERT_EQ(sim.camera().read(frame, std::chrono::milliseconds(200)), ffi::drivers::ReadStatus::Ok);
  const double t0 = sim.time();
  busyFor(std::chrono::milliseconds(250));  // about 3.75 frame periods
  sim.base().command(0.5, 0.0);             // takes effect after the computation
  EXPECT_GE(sim.time() - t0, 0.25);
  ASSERT_EQ(sim.camera().read(frame, std::chrono::milliseconds(200)), ffi::drivers::ReadStatus::Ok);
  EXPECT_GE(sim.camera().framesDropped(), 2);  // frames at 1/15, 2/15, 3/15 s arrived; only the newest is read
  EXPECT_LE(static_cast<double>(frame.stamp_ns) / 1e9, sim.time() + 1e-9);
  EXPECT_GE(static_cast<double>(frame.stamp_ns) / 1e9, sim.time() - 1.0 / 15.0 - 1e-9);  // the newest one
}
