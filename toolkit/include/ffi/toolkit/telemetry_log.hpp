#pragma once
// Reading ffi-repeat's telemetry (telemetry.jsonl, one JSON record per line; docs/telemetry.md) and
// summarising it: frames, tracking states, decisions, stops by reason, and per-stage timings.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace ffi::toolkit {

class TelemetryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TelemetryLog {
  std::filesystem::path file;
  std::vector<nlohmann::json> records;
  // A last line cut short (the writer was killed mid-record) is skipped and reported here; every
  // complete record before it is kept.
  std::vector<std::string> warnings;
};

// `path` is a telemetry.jsonl file or a folder holding one (ffi-repeat's output folder). Throws
// TelemetryError naming the file and line for a missing file, an empty one, or a bad line that is not
// the last.
TelemetryLog readTelemetryLog(const std::filesystem::path& path);

struct StageTiming {
  double p50_ms = 0.0, p95_ms = 0.0, mean_ms = 0.0, max_ms = 0.0;
};

struct TelemetrySummary {
  int records = 0;       // every record, frames and camera-timeout cycles
  int frames = 0;        // records of a processed camera frame
  double duration_s = 0.0;
  std::map<std::string, int> states;        // tracking / searching / lost, per frame
  std::map<std::string, int> decisions;     // drive / stop / arrived
  std::map<std::string, int> stop_reasons;  // the reason's kind ("camera stale", "tracking lost", ...)
  int relocalisations = 0;
  std::size_t first_tracked = 0, last_tracked = 0;
  double median_inliers = 0.0;              // of the tracked keyframe's match, per frame
  std::map<std::string, StageTiming> timings;  // per stage of timings_ms
  double decisions_per_s = 0.0;             // frames / sum of the per-frame total time (processing rate)
};

TelemetrySummary summarizeTelemetry(const std::vector<nlohmann::json>& records);
nlohmann::json toJson(const TelemetrySummary& summary);

}  // namespace ffi::toolkit
