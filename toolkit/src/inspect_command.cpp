#include "inspect_command.hpp"

#include <cmath>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "command_support.hpp"
#include "ffi/mapformat/file_kind.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "ffi/toolkit/map_review.hpp"

#include <opencv2/imgcodecs.hpp>

namespace ffi::toolkit {

namespace {

struct InspectOptions {
  std::string file, plot;
  bool keyframes = false, json = false;
};

nlohmann::json poseJson(const mapformat::Pose2D& p) { return {{"x", p.x}, {"y", p.y}, {"theta", p.theta}}; }

nlohmann::json describeMap(const mapformat::MapStore& map, bool with_keyframes) {
  const auto& info = map.info();
  nlohmann::json j;
  j["file"] = map.path().string();
  j["kind"] = "map";
  j["schema_version"] = info.schema_version;
  j["software_version"] = info.software_version;
  j["map_id"] = info.map_id;
  j["created_utc"] = info.created_utc;
  j["features"] = {{"backend", info.features.name},
                   {"model_sha256", info.features.model_sha256},
                   {"input_width", info.features.input_width},
                   {"input_height", info.features.input_height},
                   {"keypoint_budget", info.features.keypoint_budget}};
  j["source_sessions"] = info.source_sessions;
  j["keyframes"] = map.keyframeCount();
  j["segments"] = nlohmann::json::array();
  for (const auto& segment : map.segments()) {
    const auto headers = map.keyframeHeaders(segment.id);
    std::map<std::int64_t, mapformat::Edge> next;  // temporal edge leaving each keyframe
    for (const auto& e : map.edgesOfSegment(segment.id)) {
      if (e.kind == mapformat::EdgeKind::Temporal) next[e.from_keyframe] = e;
    }
    double length = 0.0, flow_sum = 0.0, inlier_sum = 0.0;
    int edges = 0;
    for (std::size_t i = 1; i < headers.size(); ++i) {
      length += std::hypot(headers[i].odom.x - headers[i - 1].odom.x, headers[i].odom.y - headers[i - 1].odom.y);
    }
    for (const auto& [from, e] : next) {
      flow_sum += std::abs(e.flow());
      inlier_sum += e.inliers;
      ++edges;
    }
    nlohmann::json s = {{"id", segment.id},
                        {"name", segment.name},
                        {"source_session", segment.source_session},
                        {"keyframes", headers.size()},
                        {"temporal_edges", edges},
                        {"length_m", length},
                        {"mean_abs_flow_px", edges ? flow_sum / edges : 0.0},
                        {"mean_inliers", edges ? inlier_sum / edges : 0.0}};
    if (with_keyframes) {
      s["keyframe_table"] = nlohmann::json::array();
      for (const auto& h : headers) {
        nlohmann::json k = {{"id", h.id},           {"seq", h.seq},     {"stamp_ns", h.stamp_ns},
                            {"features", h.feature_count}, {"odom", poseJson(h.odom)}};
        if (h.ground_truth) k["ground_truth"] = poseJson(*h.ground_truth);
        if (const auto it = next.find(h.id); it != next.end()) {
          k["next_flow_px"] = it->second.flow();
          k["next_flow_statistic"] = mapformat::toString(it->second.flow_statistic);
          k["next_inliers"] = it->second.inliers;
        }
        s["keyframe_table"].push_back(k);
      }
    }
    j["segments"].push_back(s);
  }
  j["routes"] = nlohmann::json::array();
  for (const auto& r : map.routes()) {
    nlohmann::json spans = nlohmann::json::array();
    for (const auto& span : r.spans) spans.push_back(span.segment_id);
    j["routes"].push_back({{"name", r.name}, {"segments", spans}});
  }
  j["edits"] = map.history().size();
  return j;
}

nlohmann::json describeSession(const mapformat::SessionReader& session) {
  const auto& info = session.info();
  const auto c = session.counts();
  nlohmann::json j = {{"file", session.path().string()},
                      {"kind", "session"},
                      {"schema_version", info.schema_version},
                      {"software_version", info.software_version},
                      {"session_id", info.session_id},
                      {"created_utc", info.created_utc},
                      {"robot", info.robot},
                      {"driver", info.driver},
                      {"frames", c.frames},
                      {"scans", c.scans},
                      {"odometry", c.odometry},
                      {"commands", c.commands},
                      {"ground_truth", c.ground_truth},
                      {"events", c.events},
                      {"duration_s", (c.last_stamp_ns - c.first_stamp_ns) / 1e9}};
  return j;
}

void printMap(const nlohmann::json& j, bool with_keyframes) {
  std::cout << "map " << j["file"].get<std::string>() << "\n"
            << "  schema " << j["schema_version"] << ", written by ffi-vtr " << j["software_version"].get<std::string>()
            << " on " << j["created_utc"].get<std::string>() << "\n"
            << "  features: " << j["features"]["backend"].get<std::string>() << ", budget "
            << j["features"]["keypoint_budget"] << "\n"
            << "  " << j["keyframes"] << " keyframes in " << j["segments"].size() << " segment(s), "
            << j["routes"].size() << " route(s), " << j["edits"] << " edit(s) in the history\n";
  std::printf("\n  %-4s %-24s %9s %9s %8s %10s %8s\n", "id", "segment", "keyframes", "length_m", "edges", "mean|f|px",
              "inliers");
  for (const auto& s : j["segments"]) {
    std::printf("  %-4lld %-24s %9d %9.2f %8d %10.1f %8.0f\n", static_cast<long long>(s["id"].get<std::int64_t>()),
                s["name"].get<std::string>().c_str(), s["keyframes"].get<int>(), s["length_m"].get<double>(),
                s["temporal_edges"].get<int>(), s["mean_abs_flow_px"].get<double>(), s["mean_inliers"].get<double>());
  }
  if (!with_keyframes) return;
  for (const auto& s : j["segments"]) {
    std::printf("\n  segment '%s'\n  %-6s %-5s %-14s %8s %8s %8s %7s %9s %7s\n", s["name"].get<std::string>().c_str(),
                "id", "seq", "t_s", "features", "x_m", "y_m", "th_deg", "flow_px", "inliers");
    const double t0 = s["keyframe_table"].empty() ? 0.0 : s["keyframe_table"][0]["stamp_ns"].get<double>();
    for (const auto& k : s["keyframe_table"]) {
      std::printf("  %-6lld %-5d %-14.3f %8d %8.2f %8.2f %7.1f", static_cast<long long>(k["id"].get<std::int64_t>()),
                  k["seq"].get<int>(), (k["stamp_ns"].get<double>() - t0) / 1e9, k["features"].get<int>(),
                  k["odom"]["x"].get<double>(), k["odom"]["y"].get<double>(), k["odom"]["theta"].get<double>() * 180 / M_PI);
      if (k.contains("next_flow_px")) {
        std::printf(" %9.1f %7d\n", k["next_flow_px"].get<double>(), k["next_inliers"].get<int>());
      } else {
        std::printf(" %9s %7s\n", "-", "-");
      }
    }
  }
}

int runInspect(const InspectOptions& o) {
  const auto probe = mapformat::probeFile(o.file);
  nlohmann::json j;
  if (probe.kind == mapformat::FileKind::Map) {
    const auto map = mapformat::MapStore::open(o.file);
    j = describeMap(map, o.keyframes);
    if (!o.plot.empty()) {
      if (!cv::imwrite(o.plot, drawMapOverview(map))) throw CommandFailure(kExitError, o.plot + ": cannot write the plot");
    }
  } else {
    j = describeSession(mapformat::SessionReader(o.file));
  }
  if (o.json) {
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else if (probe.kind == mapformat::FileKind::Map) {
    printMap(j, o.keyframes);
  } else {
    std::cout << "session " << j["file"].get<std::string>() << " (id " << j["session_id"].get<std::string>() << ", "
              << j["driver"].get<std::string>() << ")\n  " << j["frames"] << " frames, " << j["scans"] << " scans, "
              << j["odometry"] << " odometry samples, " << j["events"] << " events over " << j["duration_s"] << " s\n"
              << "  turn it into a map with: ffi-map build " << j["file"].get<std::string>() << " -o route.ffimap\n";
  }
  return kExitOk;
}

}  // namespace

void addInspectCommand(CLI::App& app) {
  auto o = std::make_shared<InspectOptions>();
  CLI::App* cmd = app.add_subcommand("inspect", "Summarise a map (segments, keyframes, routes) or a session");
  cmd->add_option("file", o->file, "map (.ffimap) or session (.ffisession)")->required();
  cmd->add_flag("--keyframes", o->keyframes, "list every keyframe with its pose and the flow to the next one");
  cmd->add_flag("--json", o->json, "print JSON (with --keyframes: the per-keyframe tables too)");
  cmd->add_option("--plot", o->plot, "write a PNG: flow and inliers per keyframe of each segment, keyframe positions from above");
  cmd->callback([o] { runInspect(*o); });
}

}  // namespace ffi::toolkit
