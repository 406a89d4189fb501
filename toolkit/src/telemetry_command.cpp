#include "telemetry_command.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "command_support.hpp"
#include "ffi/toolkit/telemetry_log.hpp"
#include "ffi/toolkit/telemetry_plot.hpp"

namespace ffi::toolkit {

namespace {

struct TelemetryOptions {
  std::string run;
  std::string plot;
  bool json = false;
};

void printSummary(const TelemetryLog& log, const TelemetrySummary& s) {
  std::cout << log.file.string() << ": " << s.frames << " frames (" << s.records << " records) over " << s.duration_s << " s\n";
  std::cout << "  tracked keyframe " << s.first_tracked << " -> " << s.last_tracked << ", median inliers " << s.median_inliers << ", "
            << s.relocalisations << " relocalisation(s)\n  states:";
  for (const auto& [state, n] : s.states) std::cout << " " << state << " " << n;
  std::cout << "\n  decisions:";
  for (const auto& [decision, n] : s.decisions) std::cout << " " << decision << " " << n;
  std::cout << "\n";
  for (const auto& [reason, n] : s.stop_reasons) std::cout << "  stopped " << n << " cycle(s): " << reason << "\n";
  if (!s.timings.empty()) {
    std::printf("  %-11s %8s %8s %8s %8s\n", "stage (ms)", "p50", "p95", "mean", "max");
    // Pipeline order first, then anything a newer ffi-repeat adds.
    std::vector<std::string> order = {"extract", "match", "verify", "track", "grid", "candidates", "total"};
    for (const auto& [stage, t] : s.timings) {
      if (std::find(order.begin(), order.end(), stage) == order.end()) order.push_back(stage);
    }
    for (const auto& stage : order) {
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
  if (o.json) {
    auto j = toJson(summary);
    j["file"] = log.file.string();
    j["warnings"] = log.warnings;
    if (!o.plot.empty()) j["plot"] = o.plot;
    std::cout << j.dump(2) << "\n";
  } else {
    printSummary(log, summary);
    if (!o.plot.empty()) std::cout << "wrote " << o.plot << " (tracked keyframe, direction and inliers over time)\n";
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
  cmd->add_flag("--json", o->json, "print the summary as JSON");
  cmd->callback([o] { runTelemetry(*o); });
}

}  // namespace ffi::toolkit
