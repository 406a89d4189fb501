#include "telemetry_command.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "command_support.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "ffi/toolkit/telemetry_log.hpp"
#include "ffi/toolkit/telemetry_plot.hpp"

namespace ffi::toolkit {

namespace {

struct TelemetryOptions {
  std::string run;
  std::string plot;
  std::string trajectory;
  std::string map;
  bool json = false;
};

// Keyframe positions of the map's ground truth (simulator-taught maps), in segment order.
std::vector<std::array<double, 2>> taughtPositions(const std::string& map_file) {
  std::vector<std::array<double, 2>> out;
  if (map_file.empty()) return out;
  const auto map = mapformat::MapStore::open(map_file);
  for (const auto& segment : map.segments()) {
    for (const auto& h : map.keyframeHeaders(segment.id)) {
      if (h.ground_truth) out.push_back({h.ground_truth->x, h.ground_truth->y});
    }
  }
  return out;
}

void printSummary(const TelemetryLog& log, const TelemetrySummary& s) {
  std::cout << log.file.string() << ": " << s.frames << " frames (" << s.records << " records) over " << s.duration_s << " s, "
            << s.frames_dropped << " camera frames dropped while busy, " << static_cast<int>(s.frames_per_s * 10) / 10.0 << " frames/s seen\n";
  std::cout << "  tracked keyframe " << s.first_tracked << " -> " << s.last_tracked << ", median inliers " << s.median_inliers << ", "
            << s.relocalisations << " relocalisation(s)\n  states:";
  for (const auto& [state, n] : s.states) std::cout << " " << state << " " << n;
  std::cout << "\n  decisions:";
  for (const auto& [decision, n] : s.decisions) std::cout << " " << decision << " " << n;
  std::cout << "\n";
  for (const auto& [reason, n] : s.stop_reasons) std::cout << "  stopped " << n << " cycle(s): " << reason << "\n";
  if (!s.timings.empty()) {
    std::printf("  %-11s %8s %8s %8s %8s\n", "stage (ms)", "p50", "p95", "mean", "max");
    for (const auto& stage : kStageOrder) {
      const auto it = s.timings.find(stage);
      if (it == s.timings.end()) continue;
      const auto& t = it->second;
      std::printf("  %-11s %8.2f %8.2f %8.2f %8.2f\n", stage.c_str(), t.p50_ms, t.p95_ms, t.mean_ms, t.max_ms);
    }
    std::printf("  decisions per second (processing): %.1f\n", s.decisions_per_s);
  }
}

int runTelemetry(const TelemetryOptions& o) {
  TelemetryLog log;
  try {
    log = readTelemetryLog(o.run);
  } catch (const TelemetryError& e) {
    throw CommandFailure(kExitError, e.what());
  }
  for (const auto& w : log.warnings) std::cerr << "ffi-map: warning: " << log.file.string() << ": " << w << "\n";
  const auto summary = summarizeTelemetry(log.records);
  if (!o.plot.empty()) {
    if (!cv::imwrite(o.plot, drawTelemetry(log.records))) throw CommandFailure(kExitError, o.plot + ": cannot write the plot (is the folder there, is it .png?)");
  }
  if (!o.trajectory.empty()) {
    const bool any = std::any_of(log.records.begin(), log.records.end(), [](const auto& r) { return r.ground_truth.has_value(); });
    if (!any) throw CommandFailure(kExitError, log.file.string() + ": no ground truth in this telemetry (only simulator runs have it); no trajectory to draw");
    std::vector<std::array<double, 2>> taught;
    try {
      taught = taughtPositions(o.map);
    } catch (const std::exception& e) {
      throw CommandFailure(kExitError, e.what());
    }
    if (!cv::imwrite(o.trajectory, drawTrajectory(log.records, taught))) {
      throw CommandFailure(kExitError, o.trajectory + ": cannot write the picture (is the folder there, is it .png?)");
    }
  }
  if (o.json) {
    auto j = toJson(summary);
    j["file"] = log.file.string();
    j["warnings"] = log.warnings;
    if (!o.plot.empty()) j["plot"] = o.plot;
    if (!o.trajectory.empty()) j["trajectory"] = o.trajectory;
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    printSummary(log, summary);
    if (!o.plot.empty()) std::cout << "wrote " << o.plot << " (tracked keyframe, direction and inliers over time)\n";
    if (!o.trajectory.empty()) std::cout << "wrote " << o.trajectory << " (taught keyframes against the repeated path, from above)\n";
  }
  return kExitOk;
}

}  // namespace

void addTelemetryCommand(CLI::App& app) {
  auto o = std::make_shared<TelemetryOptions>();
  CLI::App* cmd = app.add_subcommand("telemetry",
                                     "Summarise ffi-repeat telemetry (states, stops, stage timings) and plot tracked keyframe, direction and inliers over time");
  cmd->add_option("run", o->run, "telemetry.jsonl, or the ffi-repeat output folder holding it")->required();
  cmd->add_option("-o,--plot", o->plot, "PNG to draw the plot into (default: no plot)");
  cmd->add_option("--trajectory", o->trajectory, "PNG of the repeated path from above (simulator runs: their telemetry has ground truth)");
  cmd->add_option("--map", o->map, "the map that was repeated: its keyframes' ground truth is drawn as the taught path")->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "print the summary as JSON");
  cmd->callback([o] { runTelemetry(*o); });
}

}  // namespace ffi::toolkit
