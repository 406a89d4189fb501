#include "ffi/toolkit/telemetry_log.hpp"

#include <algorithm>
#include <fstream>

namespace ffi::toolkit {

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double at = p / 100.0 * static_cast<double>(v.size() - 1);
  return v[static_cast<std::size_t>(at + 0.5)];
}

}  // namespace

TelemetryLog readTelemetryLog(const std::filesystem::path& path) {
  TelemetryLog log;
  std::error_code ec;
  log.file = std::filesystem::is_directory(path, ec) ? path / "telemetry.jsonl" : path;
  std::ifstream in(log.file);
  if (!in) throw TelemetryError(log.file.string() + ": cannot open the telemetry (give ffi-repeat's telemetry.jsonl or its output folder)");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const std::string where = log.file.string() + ":" + std::to_string(i + 1);
    const auto json = nlohmann::json::parse(lines[i], nullptr, /*allow_exceptions=*/false);
    if (json.is_discarded()) {
      if (i + 1 == lines.size()) {
        log.warnings.push_back("line " + std::to_string(i + 1) + " is cut short (the writer stopped mid-record); skipped");
        continue;
      }
      throw TelemetryError(where + ": not JSON (a telemetry record per line is expected)");
    }
    try {
      log.records.push_back(repeat::cycleRecordFromJson(json));
    } catch (const repeat::TelemetryFormatError& e) {
      throw TelemetryError(where + ": not a telemetry record: " + e.what());
    }
  }
  if (log.records.empty()) throw TelemetryError(log.file.string() + ": no telemetry records");
  return log;
}

TelemetrySummary summarizeTelemetry(const std::vector<repeat::CycleRecord>& records) {
  TelemetrySummary s;
  s.records = static_cast<int>(records.size());
  if (records.empty()) return s;
  s.duration_s = records.back().t - records.front().t;
  s.frames_dropped = records.back().frames_dropped;
  std::map<std::string, std::vector<double>> stage_ms;
  std::vector<double> inliers;
  bool first = true;
  for (const auto& r : records) {
    ++s.decisions[repeat::toString(r.decision)];
    if (r.decision == repeat::Decision::Stop) ++s.stop_reasons[repeat::toString(r.stop_reason)];
    if (r.ground_truth) s.min_clearance_m = std::min(s.min_clearance_m.value_or(1e9), r.ground_truth->clearance_m);
    if (!r.frame) continue;
    ++s.frames;
    if (r.state) ++s.states[repeat::toString(*r.state)];
    if (r.relocalised) ++s.relocalisations;
    if (first) s.first_tracked = r.tracked;
    s.last_tracked = r.tracked;
    first = false;
    if (const auto n = r.trackedInliers()) inliers.push_back(*n);
    const auto& t = r.timings_ms;
    const double values[] = {t.extract, t.match, t.verify, t.track, t.grid, t.candidates, t.total};
    for (std::size_t k = 0; k < kStageOrder.size(); ++k) stage_ms[kStageOrder[k]].push_back(values[k]);
  }
  s.median_inliers = percentile(inliers, 50);
  for (const auto& [stage, v] : stage_ms) {
    double sum = 0.0;
    for (double x : v) sum += x;
    s.timings[stage] = {percentile(v, 50), percentile(v, 95), sum / static_cast<double>(v.size()), *std::max_element(v.begin(), v.end())};
    if (stage == "total" && sum > 0) s.decisions_per_s = 1000.0 * static_cast<double>(v.size()) / sum;
  }
  if (s.duration_s > 0) s.frames_per_s = s.frames / s.duration_s;
  return s;
}

nlohmann::json toJson(const TelemetrySummary& s) {
  nlohmann::json j = {{"records", s.records},
                      {"frames", s.frames},
                      {"frames_dropped", s.frames_dropped},
                      {"duration_s", s.duration_s},
                      {"states", s.states},
                      {"decisions", s.decisions},
                      {"stop_reasons", s.stop_reasons},
                      {"relocalisations", s.relocalisations},
                      {"first_tracked", s.first_tracked},
                      {"last_tracked", s.last_tracked},
                      {"median_inliers", s.median_inliers},
                      {"decisions_per_s", s.decisions_per_s},
                      {"frames_per_s", s.frames_per_s}};
  if (s.min_clearance_m) j["min_clearance_m"] = *s.min_clearance_m;
  j["timings_ms"] = nlohmann::json::object();
  for (const auto& [stage, t] : s.timings) {
    j["timings_ms"][stage] = {{"p50", t.p50_ms}, {"p95", t.p95_ms}, {"mean", t.mean_ms}, {"max", t.max_ms}};
  }
  return j;
}

}  // namespace ffi::toolkit
