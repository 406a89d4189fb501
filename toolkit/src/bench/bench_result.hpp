#pragma once
// One finished benchmark run as stored (issue 12): a JSON line of docs/benchmarks/results.jsonl, typed
// here and versioned, so that the table and the figures are regenerated from the file alone, across
// sessions. A run is identified by (cell, method, seed); ffi-bench does not rerun a finished one.

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ffi::toolkit::bench {

inline constexpr int kRunResultVersion = 1;

struct RunResult {
  int version = kRunResultVersion;
  std::string cell, method;
  unsigned seed = 1;
  std::string route, world, scenario;   // what the cell is (for people reading the file)
  std::optional<std::array<double, 2>> start_offset;  // lateral m, heading deg; absent: the taught start
  double agent_delay_max_s = 0.0;       // agents started up to this late (s), drawn from the seed
  std::string status;                   // ffi-repeat's: arrived, timed out, fault, ...
  bool arrived = false;
  std::string why_not;                  // not arrived: the status and the last stop reason
  std::string arrival;                  // arrived: "images" or "odometry"
  double end_point_distance_m = 0.0;
  double lateral_rmse_m = 0.0, lateral_max_m = 0.0;
  int collisions = 0;
  double min_clearance_m = 0.0;
  double duration_s = 0.0, taught_duration_s = 0.0, duration_ratio = 0.0;
  std::map<std::string, int> safety_stops_by_reason;
  double decisions_per_s = 0.0;
  long frames = 0, frames_dropped = 0;
  std::optional<double> tracking_within_2_keyframes;
  double wall_s = 0.0;                  // how long the run took on this machine
  std::string finished_at;              // UTC, ISO 8601
  std::string host_note;                // free text, e.g. "2 cores, idle"
  // Decimated true positions (about every 0.25 m): the taught path (keyframes' ground truth) and the repeat.
  std::vector<std::array<double, 2>> taught_path, trajectory;

  std::string key() const;
};

// "cell/method/seed": what identifies a run in a results file.
inline std::string runKey(const std::string& cell, const std::string& method, unsigned seed) {
  return cell + "/" + method + "/" + std::to_string(seed);
}
inline std::string RunResult::key() const { return runKey(cell, method, seed); }

nlohmann::json toJson(const RunResult& r);
// Throws std::runtime_error naming the field on a missing or mistyped field or another version.
RunResult runResultFromJson(const nlohmann::json& j);

struct ResultsFile {
  std::vector<RunResult> runs;
  std::vector<std::string> problems;  // damaged lines, "line N: why" (a run cut short leaves a partial last line)
};
// Reads a results file (absent: empty); never throws on a damaged line, reports it instead.
ResultsFile readResults(const std::filesystem::path& file);
// Appends one run as one line and flushes it to disk (fsync): a finished run is never lost.
void appendResult(const std::filesystem::path& file, const RunResult& r);

// Points of a polyline at least `step_m` apart (the first and last kept).
std::vector<std::array<double, 2>> decimate(const std::vector<std::array<double, 2>>& points, double step_m);

}  // namespace ffi::toolkit::bench
