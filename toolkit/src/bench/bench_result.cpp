#include "bench_result.hpp"

#include "ffi/mapformat/json_value.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace ffi::toolkit::bench {

namespace {

nlohmann::json points(const std::vector<std::array<double, 2>>& p) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& q : p) out.push_back({std::round(q[0] * 1000.0) / 1000.0, std::round(q[1] * 1000.0) / 1000.0});
  return out;
}

template <class T>
T field(const nlohmann::json& j, const char* name) {
  if (!j.contains(name)) throw std::runtime_error(std::string("no field '") + name + "'");
  auto value = mapformat::jsonValueAs<T>(j.at(name));  // integers: whole and within range
  if (!value) throw std::runtime_error(std::string("field '") + name + "' has the wrong type or is out of range");
  return std::move(*value);
}

}  // namespace

nlohmann::json toJson(const RunResult& r) {
  nlohmann::json j{{"version", r.version},
                   {"cell", r.cell},
                   {"method", r.method},
                   {"seed", r.seed},
                   {"route", r.route},
                   {"world", r.world},
                   {"scenario", r.scenario},
                   {"status", r.status},
                   {"arrived", r.arrived},
                   {"why_not", r.why_not},
                   {"arrival", r.arrival},
                   {"end_point_distance_m", r.end_point_distance_m},
                   {"lateral_rmse_m", r.lateral_rmse_m},
                   {"lateral_max_m", r.lateral_max_m},
                   {"collisions", r.collisions},
                   {"min_clearance_m", r.min_clearance_m},
                   {"duration_s", r.duration_s},
                   {"taught_duration_s", r.taught_duration_s},
                   {"duration_ratio", r.duration_ratio},
                   {"safety_stops_by_reason", r.safety_stops_by_reason},
                   {"decisions_per_s", r.decisions_per_s},
                   {"frames", r.frames},
                   {"frames_dropped", r.frames_dropped},
                   {"wall_s", r.wall_s},
                   {"finished_at", r.finished_at},
                   {"host_note", r.host_note},
                   {"taught_path", points(r.taught_path)},
                   {"trajectory", points(r.trajectory)}};
  if (r.tracking_within_2_keyframes) j["tracking_within_2_keyframes"] = *r.tracking_within_2_keyframes;
  if (r.start_offset) j["start_offset"] = {(*r.start_offset)[0], (*r.start_offset)[1]};
  if (r.agent_delay_max_s > 0.0) j["agent_delay_max_s"] = r.agent_delay_max_s;
  return j;
}

RunResult runResultFromJson(const nlohmann::json& j) {
  if (!j.is_object()) throw std::runtime_error("not a JSON object");
  RunResult r;
  r.version = field<int>(j, "version");
  if (r.version != kRunResultVersion) {
    throw std::runtime_error("version " + std::to_string(r.version) + " (this ffi-bench reads version " + std::to_string(kRunResultVersion) + ")");
  }
  r.cell = field<std::string>(j, "cell");
  r.method = field<std::string>(j, "method");
  r.seed = field<unsigned>(j, "seed");
  r.route = field<std::string>(j, "route");
  r.world = field<std::string>(j, "world");
  r.scenario = field<std::string>(j, "scenario");
  r.status = field<std::string>(j, "status");
  r.arrived = field<bool>(j, "arrived");
  r.why_not = field<std::string>(j, "why_not");
  r.arrival = field<std::string>(j, "arrival");
  r.end_point_distance_m = field<double>(j, "end_point_distance_m");
  r.lateral_rmse_m = field<double>(j, "lateral_rmse_m");
  r.lateral_max_m = field<double>(j, "lateral_max_m");
  r.collisions = field<int>(j, "collisions");
  r.min_clearance_m = field<double>(j, "min_clearance_m");
  r.duration_s = field<double>(j, "duration_s");
  r.taught_duration_s = field<double>(j, "taught_duration_s");
  r.duration_ratio = field<double>(j, "duration_ratio");
  if (!j.contains("safety_stops_by_reason")) throw std::runtime_error("no field 'safety_stops_by_reason'");
  const auto stops = mapformat::jsonIntegerMap<int>(j.at("safety_stops_by_reason"));
  if (!stops) throw std::runtime_error("field 'safety_stops_by_reason' is not an object of whole numbers");
  r.safety_stops_by_reason = *stops;
  r.decisions_per_s = field<double>(j, "decisions_per_s");
  r.frames = field<long>(j, "frames");
  r.frames_dropped = field<long>(j, "frames_dropped");
  r.wall_s = field<double>(j, "wall_s");
  r.finished_at = field<std::string>(j, "finished_at");
  r.host_note = field<std::string>(j, "host_note");
  r.taught_path = field<std::vector<std::array<double, 2>>>(j, "taught_path");
  r.trajectory = field<std::vector<std::array<double, 2>>>(j, "trajectory");
  if (j.contains("tracking_within_2_keyframes")) r.tracking_within_2_keyframes = field<double>(j, "tracking_within_2_keyframes");
  // Optional since soak runs (absent in earlier lines: the taught start, agents on schedule).
  if (j.contains("start_offset")) r.start_offset = field<std::array<double, 2>>(j, "start_offset");
  if (j.contains("agent_delay_max_s")) r.agent_delay_max_s = field<double>(j, "agent_delay_max_s");
  return r;
}

ResultsFile readResults(const std::filesystem::path& file) {
  ResultsFile out;
  std::ifstream in(file);
  if (!in) return out;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.empty()) continue;
    try {
      out.runs.push_back(runResultFromJson(nlohmann::json::parse(line)));
    } catch (const std::exception& e) {
      out.problems.push_back("line " + std::to_string(n) + ": " + e.what());
    }
  }
  return out;
}

void appendResult(const std::filesystem::path& file, const RunResult& r) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::string line;
  {
    // A line cut short (a run killed mid-write) must not swallow this one: start a new line after it.
    std::ifstream in(file, std::ios::binary);
    if (in && in.seekg(0, std::ios::end) && in.tellg() > 0) {
      in.seekg(-1, std::ios::end);
      char last = '\n';
      in.get(last);
      if (last != '\n') line.push_back('\n');
    }
  }
  line += toJson(r).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  line.push_back('\n');
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + file.string() + " for appending");
  const bool ok = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size()) && ::fsync(fd) == 0;
  ::close(fd);
  if (!ok) throw std::runtime_error("cannot write to " + file.string() + " (disk full?)");
}

std::vector<std::array<double, 2>> decimate(const std::vector<std::array<double, 2>>& points, double step_m) {
  std::vector<std::array<double, 2>> out;
  for (const auto& p : points) {
    if (out.empty() || std::hypot(p[0] - out.back()[0], p[1] - out.back()[1]) >= step_m) out.push_back(p);
  }
  if (!points.empty() && out.back() != points.back()) out.push_back(points.back());
  return out;
}

}  // namespace ffi::toolkit::bench
