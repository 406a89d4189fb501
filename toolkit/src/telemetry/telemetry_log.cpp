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

// "tracking lost: no keyframe near 8 matches; searching" -> "tracking lost"
std::string reasonKind(const std::string& reason) { return reason.substr(0, reason.find(':')); }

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
    auto record = nlohmann::json::parse(lines[i], nullptr, /*allow_exceptions=*/false);
    if (record.is_discarded() || !record.is_object() || !record.contains("t")) {
      if (i + 1 == lines.size()) {
        log.warnings.push_back("line " + std::to_string(i + 1) + " is cut short (the writer stopped mid-record); skipped");
        continue;
      }
      throw TelemetryError(log.file.string() + ":" + std::to_string(i + 1) + ": not a telemetry record (a JSON object with \"t\")");
    }
    log.records.push_back(std::move(record));
  }
  if (log.records.empty()) throw TelemetryError(log.file.string() + ": no telemetry records");
  return log;
}

TelemetrySummary summarizeTelemetry(const std::vector<nlohmann::json>& records) {
  TelemetrySummary s;
  s.records = static_cast<int>(records.size());
  if (records.empty()) return s;
  s.duration_s = records.back().value("t", 0.0) - records.front().value("t", 0.0);
  std::map<std::string, std::vector<double>> stage_ms;
  std::vector<double> inliers;
  bool first = true;
  for (const auto& r : records) {
    if (r.contains("decision")) ++s.decisions[r["decision"].get<std::string>()];
    if (r.contains("stop_reason")) ++s.stop_reasons[reasonKind(r["stop_reason"].get<std::string>())];
    if (!r.contains("frame")) continue;
    ++s.frames;
    if (r.contains("state")) ++s.states[r["state"].get<std::string>()];
    if (r.value("relocalised", false)) ++s.relocalisations;
    if (r.contains("tracked")) {
      const auto tracked = r["tracked"].get<std::size_t>();
      if (first) s.first_tracked = tracked;
      s.last_tracked = tracked;
      first = false;
      for (const auto& m : r.value("matched", nlohmann::json::array())) {
        if (m.value("keyframe", std::size_t{0}) == tracked) {
          inliers.push_back(m.value("inliers", 0));
          break;
        }
      }
    }
    if (r.contains("timings_ms")) {
      for (const auto& [stage, ms] : r["timings_ms"].items()) stage_ms[stage].push_back(ms.get<double>());
    }
  }
  s.median_inliers = percentile(inliers, 50);
  for (const auto& [stage, v] : stage_ms) {
    double sum = 0.0;
    for (double x : v) sum += x;
    s.timings[stage] = {percentile(v, 50), percentile(v, 95), sum / static_cast<double>(v.size()), *std::max_element(v.begin(), v.end())};
    if (stage == "total" && sum > 0) s.decisions_per_s = 1000.0 * static_cast<double>(v.size()) / sum;
  }
  return s;
}

nlohmann::json toJson(const TelemetrySummary& s) {
  nlohmann::json j = {{"records", s.records},
                      {"frames", s.frames},
                      {"duration_s", s.duration_s},
                      {"states", s.states},
                      {"decisions", s.decisions},
                      {"stop_reasons", s.stop_reasons},
                      {"relocalisations", s.relocalisations},
                      {"first_tracked", s.first_tracked},
                      {"last_tracked", s.last_tracked},
                      {"median_inliers", s.median_inliers},
                      {"decisions_per_s", s.decisions_per_s}};
  j["timings_ms"] = nlohmann::json::object();
  for (const auto& [stage, t] : s.timings) {
    j["timings_ms"][stage] = {{"p50", t.p50_ms}, {"p95", t.p95_ms}, {"mean", t.mean_ms}, {"max", t.max_ms}};
  }
  return j;
}

}  // namespace ffi::toolkit
