#pragma once
// Reading ffi-repeat's telemetry (telemetry.jsonl, one CycleRecord per line; docs/telemetry.md) and
// summarising it: frames, tracking states, decisions, stops by reason, frames dropped and per-stage
// timings. Records are parsed by the repeat runtime's own serialiser (ffi/repeat/cycle_record.hpp).

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "ffi/repeat/cycle_record.hpp"

namespace ffi::toolkit {

class TelemetryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TelemetryLog {
  std::filesystem::path file;
  std::vector<repeat::CycleRecord> records;
  // A last line cut short (the writer was killed mid-record) is skipped and reported here; every
  // complete record before it is kept.
  std::vector<std::string> warnings;
};

// `path` is a telemetry.jsonl file or a folder holding one (ffi-repeat's output folder). Throws
// TelemetryError naming the file and line for a missing file, an empty one, or a bad line that is not
// the last (not JSON, a missing or mistyped field, another telemetry version).
TelemetryLog readTelemetryLog(const std::filesystem::path& path);

struct StageTiming {
  double p50_ms = 0.0, p95_ms = 0.0, mean_ms = 0.0, max_ms = 0.0;
};

struct TelemetrySummary {
  int records = 0;       // every record, frames and camera-timeout cycles
  int frames = 0;        // records of a processed camera frame
  std::int64_t frames_dropped = 0;  // camera frames the loop was too busy to see
  double duration_s = 0.0;
  std::map<std::string, int> states;        // tracking / searching / lost, per frame
  std::map<std::string, int> decisions;     // drive / stop / arrived
  std::map<std::string, int> stop_reasons;  // StopReason names ("camera_stale", "tracking_lost", ...)
  int relocalisations = 0;
  std::size_t first_tracked = 0, last_tracked = 0;
  double median_inliers = 0.0;              // of the tracked keyframe's match, per frame
  std::map<std::string, StageTiming> timings;  // per stage
  double decisions_per_s = 0.0;             // frames / sum of the per-frame total time (processing rate)
  double frames_per_s = 0.0;                // frames / duration on the robot clock (what the robot saw)
  std::optional<double> min_clearance_m;    // ground truth, where the simulator recorded it
};

TelemetrySummary summarizeTelemetry(const std::vector<repeat::CycleRecord>& records);
nlohmann::json toJson(const TelemetrySummary& summary);

// Stage names in pipeline order, as the summary lists them.
inline const std::vector<std::string> kStageOrder = {"extract", "match", "verify", "track", "grid", "candidates", "total"};

}  // namespace ffi::toolkit
