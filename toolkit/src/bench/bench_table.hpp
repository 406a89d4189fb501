#pragma once
// The benchmark's tables and figures, from the results file alone (issue 12): per cell (a column, in
// the matrix's order) and method (a row), over the seeds: end-point distance and lateral RMSE as
// mean +- sample standard deviation, runs arrived, collisions, duration over the teach's, and what the
// runs cost in wall time (issue 12 asks for the core table in at most 2 hours). Figures:
// the end-point distance of every run per cell and method, and per cell the taught path against one
// repeat of every method (the lowest seed).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bench_result.hpp"

namespace ffi::toolkit::bench {

// A run "reached" the end when it declared arrival and stopped within kReachedEndM of the taught end: a
// tracker that runs ahead declares arrival metres short (the published behaviour on the office route,
// once: "arrived" 9.5 m off).
inline constexpr double kReachedEndM = 1.0;

struct CellStats {
  int runs = 0, arrived = 0, reached = 0, collisions = 0;
  double end_mean = 0.0, end_std = 0.0;          // m, over all runs (arrived or not)
  double lateral_mean = 0.0, lateral_std = 0.0;  // m
  double duration_ratio_mean = 0.0;
  double decisions_per_s_mean = 0.0;
  double min_clearance_m = 0.0;                // the smallest over the runs (m)
  double wall_s = 0.0;                         // run time on the machine that ran them, summed over the runs (s)
  std::map<std::string, int> safety_stops;     // by reason, summed over the runs
};

// Mean and sample standard deviation (0 for one value).
CellStats cellStats(const std::vector<const RunResult*>& runs);

// Column and row order: the order of first appearance in `runs` unless given.
struct TableLayout {
  std::vector<std::string> cells, methods;
};
TableLayout layoutOf(const std::vector<RunResult>& runs, const TableLayout& preferred = {});

// Markdown: one table per metric (end-point distance, lateral RMSE, arrived, collisions, minimum
// clearance, duration ratio, safety stops by reason, run time with its totals per method and for the
// whole table), then every run that did not arrive with its reason.
std::string markdownTables(const std::vector<RunResult>& runs, const TableLayout& layout);

// PNG figures into `dir`: end_point_distance.png and one trajectories_<cell>.png per cell; returns the files.
std::vector<std::filesystem::path> drawFigures(const std::vector<RunResult>& runs, const TableLayout& layout, const std::filesystem::path& dir);

}  // namespace ffi::toolkit::bench
