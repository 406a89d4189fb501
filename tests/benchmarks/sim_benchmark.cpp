// Simulator speed (docs/benchmarks.md): camera frames rendered per second on one core and on two (the
// renderer splits the image's columns over OpenCV's threads), LiDAR scans, and physics steps.
//   sim_benchmark [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "ffi/sim/simulation.hpp"
#include "ffi/sim/world_loader.hpp"

using namespace ffi::sim;

namespace {

std::string worldFile(const char* name) { return std::string(FFI_SOURCE_DIR) + "/samples/worlds/" + name; }

void RenderFrame(benchmark::State& state, const char* world_name, bool effects, int threads = 1) {
  cv::setNumThreads(threads);
  Simulation sim(loadWorld(worldFile(world_name)));
  Pose p = sim.truePose();
  for (auto _ : state) {
    p.theta += 0.001;  // a new view each time
    benchmark::DoNotOptimize(sim.renderAt(p, effects));
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void LidarScan(benchmark::State& state) {
  Simulation sim(loadWorld(worldFile("campus_path1.yaml")));
  for (auto _ : state) benchmark::DoNotOptimize(sim.scanAt(sim.truePose()));
}

void PhysicsSecond(benchmark::State& state) {
  Simulation sim(loadWorld(worldFile("campus_path1.yaml")));
  double t = 0.0;
  for (auto _ : state) {
    sim.base().command(0.5, 0.1);
    t += 1.0;
    sim.advanceTo(t);  // 200 steps of 5 ms, agents, 10 LiDAR scans
  }
}

}  // namespace

BENCHMARK_CAPTURE(RenderFrame, office, "office.yaml", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RenderFrame, office_no_effects, "office.yaml", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RenderFrame, campus_path1, "campus_path1.yaml", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RenderFrame, campus_path2, "campus_path2.yaml", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RenderFrame, office_2_threads, "office.yaml", true, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(RenderFrame, campus_path1_2_threads, "campus_path1.yaml", true, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(LidarScan)->Unit(benchmark::kMicrosecond);
BENCHMARK(PhysicsSecond)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
