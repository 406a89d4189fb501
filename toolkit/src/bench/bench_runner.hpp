#pragma once
// Runs a benchmark matrix (bench_matrix.hpp) through the real executables, as a user would: for each
// route ffi-teach records the teach in the simulator and ffi-map builds its map (once, kept in the work
// folder); for each cell, method and seed ffi-repeat repeats it in closed loop with the compute time
// charged, and the run's result (bench_result.hpp) is appended to the results file at once. A run
// already in the results file is not run again, so an interrupted benchmark resumes where it stopped; a
// cell edited since its runs were recorded (cellChange) is refused, not resumed.

#include <filesystem>
#include <functional>
#include <string>

#include "bench_matrix.hpp"
#include "bench_result.hpp"

namespace ffi::toolkit::bench {

// Where the executables are: beside ffi-bench (an installation), else the build tree it came from.
struct BenchTools {
  std::filesystem::path teach, map, repeat;
  static BenchTools find(const std::filesystem::path& tools_dir = {});  // throws std::runtime_error naming what is missing
};

struct RunnerOptions {
  std::filesystem::path work_dir = "bench-work";                   // teach sessions, maps, per-run outputs
  std::filesystem::path results = "docs/benchmarks/results.jsonl";  // one JSON line per finished run
  std::string features;  // ffi-map build --features ("": the default, XFeat where its model is found)
  std::string host_note;
};

struct RunnerSummary {
  int planned = 0, skipped = 0, ran = 0;
};

// One ffi-repeat output folder (summary.json, telemetry.jsonl) as a result, without the cell, method and
// seed (the caller knows them). Throws std::runtime_error naming the file and field when the summary is
// missing, damaged, of the wrong types, or lacks what scoring needs (end-point distance, clearance).
RunResult readRepeatRun(const std::filesystem::path& dir);

// What in a cell differs from how `recorded` (a run of that cell in the results file) was run: its route,
// world, scenario, start offset (the cell's for the run's seed) or agents' delay; empty when nothing
// does. A resumed benchmark refuses to mix the two (the table would average runs of different cells).
std::string cellChange(const RunResult& recorded, const CellSpec& cell, const RouteSpec& route);

// `progress` gets one line per event for people (teaching, building, each run's result).
RunnerSummary runMatrix(const BenchMatrix& matrix, const BenchTools& tools, const RunnerOptions& options,
                        const std::function<void(const std::string&)>& progress);

}  // namespace ffi::toolkit::bench
