#include "bench_runner.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "../progress_bar.hpp"
#include "ffi/config/yaml_section.hpp"
#include "ffi/mapformat/json_value.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "ffi/repeat/cycle_record.hpp"
#include "ffi/repeat/route_keyframes.hpp"
#include "ffi/toolkit/telemetry_log.hpp"

namespace fs = std::filesystem;

namespace ffi::toolkit::bench {

namespace {

std::string quoted(const fs::path& p) {
  std::string out = "'";
  for (const char c : p.string()) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs `command` with stdout and stderr into `log`; returns the exit code (128 + signal when killed).
int runLogged(const std::string& command, const fs::path& log) {
  const int status = std::system((command + " > " + quoted(log) + " 2>&1").c_str());
  if (status == -1) throw std::runtime_error("cannot start: " + command);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string lastLines(const fs::path& file, int n) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::string out;
  for (std::size_t i = lines.size() > static_cast<std::size_t>(n) ? lines.size() - n : 0; i < lines.size(); ++i) out += lines[i] + "\n";
  return out;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return text;
}

std::string clockText(double seconds) {
  const long s = std::lround(seconds);
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

fs::path selfDir() {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

// The route's map, taught and built once in the work folder (the map is written to .partial and renamed
// by ffi-map, so its presence means it is whole).
fs::path routeMap(const RouteSpec& route, const BenchTools& tools, const RunnerOptions& options, const std::function<void(const std::string&)>& progress) {
  const fs::path dir = options.work_dir / "routes" / route.name;
  const fs::path map = dir / "map.ffimap";
  // What the map was made from: a route of the same name defined otherwise (another matrix) must not
  // reuse it.
  const nlohmann::json made_from{{"world", route.world.string()}, {"teach_scenario", route.teach_scenario}, {"teach_seed", route.teach_seed},
                                 {"camera_rate_hz", route.camera_rate_hz}, {"features", options.features},
                                 {"path_part", route.path_part ? nlohmann::json(*route.path_part) : nlohmann::json()}};
  const fs::path made_from_file = dir / "route.json";
  if (fs::exists(map)) {
    std::ifstream in(made_from_file);
    nlohmann::json stored;
    if (in) stored = nlohmann::json::parse(in, nullptr, false);
    if (stored == made_from) return map;
    throw std::runtime_error("the map of route " + route.name + " in " + dir.string() + " was made from another definition (" +
                             (stored.is_discarded() || stored.is_null() ? std::string("unknown") : stored.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)) + ", now " + made_from.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
                             "): rename the route or remove that folder");
  }
  fs::create_directories(dir);
  std::ofstream(made_from_file) << made_from.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  std::ostringstream teach;
  teach << quoted(tools.teach) << " --world " << quoted(route.world) << " --scenario " << quoted(route.teach_scenario) << " --seed " << route.teach_seed
        << " --camera-rate " << route.camera_rate_hz << " --force -o " << quoted(dir / "teach.ffisession");
  if (route.path_part) teach << " --path-part " << (*route.path_part)[0] << " " << (*route.path_part)[1];
  progress("teaching route " + route.name + " (" + route.world.filename().string() + ", " + route.teach_scenario + ")");
  if (const int code = runLogged(teach.str(), dir / "teach.log"); code != 0) {
    throw std::runtime_error("ffi-teach failed (exit " + std::to_string(code) + ") for route " + route.name + ":\n" + lastLines(dir / "teach.log", 8));
  }
  std::ostringstream build;
  build << quoted(tools.map) << " build " << quoted(dir / "teach.ffisession") << " -o " << quoted(map);
  if (!options.features.empty()) build << " --features " << quoted(options.features);
  progress("building the map of route " + route.name);
  if (const int code = runLogged(build.str(), dir / "build.log"); code != 0) {
    throw std::runtime_error("ffi-map build failed (exit " + std::to_string(code) + ") for route " + route.name + ":\n" + lastLines(dir / "build.log", 8));
  }
  return map;
}

std::vector<std::array<double, 2>> taughtPath(const fs::path& map_file) {
  const auto map = mapformat::MapStore::open(map_file);
  repeat::RouteKeyframes keyframes(map, "");
  std::vector<std::array<double, 2>> out;
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    if (const auto& g = keyframes.header(i).ground_truth) out.push_back({g->x, g->y});
  }
  return out;
}

// One field of ffi-repeat's summary.json, read as carefully as a results line (integers whole and in
// range): an absent field takes `fallback`, a present one of the wrong type is named with the file.
template <class T>
T summaryField(const nlohmann::json& s, const char* name, T fallback, const fs::path& file) {
  if (!s.contains(name)) return fallback;
  auto value = mapformat::jsonValueAs<T>(s.at(name));
  if (!value) throw std::runtime_error(file.string() + ": field '" + name + "' has the wrong type or is out of range (was ffi-repeat's output edited?)");
  return std::move(*value);
}

}  // namespace

RunResult readRepeatRun(const fs::path& dir) {
  const fs::path file = dir / "summary.json";
  std::ifstream in(file);
  if (!in) throw std::runtime_error("ffi-repeat wrote no summary.json in " + dir.string());
  const auto s = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!s.is_object()) throw std::runtime_error(file.string() + " is not a JSON object: ffi-repeat's summary is damaged; run this cell again");
  RunResult r;
  r.status = summaryField<std::string>(s, "status", "", file);
  r.arrived = r.status == "arrived";
  r.arrival = summaryField<std::string>(s, "arrival", "", file);
  // A run that could not be measured is not scored as a perfect one.
  for (const char* needed : {"end_point_distance_m", "min_clearance_m"}) {
    if (!s.contains(needed)) throw std::runtime_error(file.string() + " has no " + needed + ": the run was not measured and cannot be scored");
  }
  r.end_point_distance_m = summaryField(s, "end_point_distance_m", 0.0, file);
  r.lateral_rmse_m = summaryField(s, "lateral_rmse_m", 0.0, file);
  r.lateral_max_m = summaryField(s, "lateral_max_m", 0.0, file);
  r.collisions = summaryField(s, "collisions", 0, file);
  r.min_clearance_m = summaryField(s, "min_clearance_m", 0.0, file);
  r.duration_s = summaryField(s, "duration_s", 0.0, file);
  r.taught_duration_s = summaryField(s, "taught_duration_s", 0.0, file);
  r.duration_ratio = summaryField(s, "duration_ratio", 0.0, file);
  if (s.contains("safety_stops_by_reason")) {
    auto stops = mapformat::jsonIntegerMap<int>(s.at("safety_stops_by_reason"));
    if (!stops) throw std::runtime_error(file.string() + ": field 'safety_stops_by_reason' is not an object of counts");
    r.safety_stops_by_reason = std::move(*stops);
  }
  r.decisions_per_s = summaryField(s, "decisions_per_s", 0.0, file);
  r.frames = summaryField(s, "frames", 0L, file);
  r.frames_dropped = summaryField(s, "frames_dropped", 0L, file);
  if (s.contains("tracking_within_2_keyframes")) r.tracking_within_2_keyframes = summaryField(s, "tracking_within_2_keyframes", 0.0, file);
  // The true trajectory and the last stop from the telemetry (its reader names a bad file and line).
  std::vector<std::array<double, 2>> path;
  std::string last_stop;
  // A run that faulted before its first cycle has an empty telemetry file: no trajectory then.
  const fs::path telemetry = dir / "telemetry.jsonl";
  std::error_code ec;
  const bool has_records = fs::exists(telemetry) && fs::file_size(telemetry, ec) > 0 && !ec;
  for (const auto& record : has_records ? readTelemetryLog(telemetry).records : std::vector<repeat::CycleRecord>{}) {
    if (record.ground_truth) path.push_back({record.ground_truth->x, record.ground_truth->y});
    if (record.decision == repeat::Decision::Stop) last_stop = std::string(repeat::toString(record.stop_reason)) + ": " + record.stop_detail;
  }
  r.trajectory = decimate(path, 0.25);
  if (!r.arrived) {
    const auto fault = summaryField<std::string>(s, "fault", "", file);
    r.why_not = r.status + (!fault.empty() ? " (" + fault + ")" : last_stop.empty() ? "" : "; last stop " + last_stop);
  }
  return r;
}

BenchTools BenchTools::find(const fs::path& tools_dir) {
  const auto pick = [&](const std::string& name, const char* built) {
    std::vector<fs::path> candidates;
    if (!tools_dir.empty()) candidates.push_back(tools_dir / name);
    if (const auto self = selfDir(); !self.empty()) candidates.push_back(self / name);
    candidates.push_back(built);
    for (const auto& c : candidates) {
      if (fs::is_regular_file(c) && ::access(c.c_str(), X_OK) == 0) return c;
    }
    throw std::runtime_error("cannot find " + name + (tools_dir.empty() ? std::string() : " in " + tools_dir.string()) + " nor beside ffi-bench nor at " +
                             built + ": build it (cmake --build build) or give --tools-dir");
  };
  return {pick("ffi-teach", FFI_BENCH_TEACH_EXE), pick("ffi-map", FFI_BENCH_MAP_EXE), pick("ffi-repeat", FFI_BENCH_REPEAT_EXE)};
}

std::string cellChange(const RunResult& recorded, const CellSpec& cell, const RouteSpec& route) {
  const auto offsetText = [](const std::optional<std::array<double, 2>>& o) {
    if (!o) return std::string("none");
    std::ostringstream out;
    out << "[" << (*o)[0] << " m, " << (*o)[1] << " deg]";
    return out.str();
  };
  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); };
  std::vector<std::string> changes;
  if (recorded.route != route.name) changes.push_back("route " + recorded.route + " -> " + route.name);
  if (recorded.world != route.world.filename().string()) changes.push_back("world " + recorded.world + " -> " + route.world.filename().string());
  if (recorded.scenario != cell.scenario) changes.push_back("scenario " + recorded.scenario + " -> " + cell.scenario);
  const auto offset = startOffsetOf(cell, recorded.seed);
  if (offset.has_value() != recorded.start_offset.has_value() ||
      (offset && !(near((*offset)[0], (*recorded.start_offset)[0]) && near((*offset)[1], (*recorded.start_offset)[1])))) {
    changes.push_back("start offset " + offsetText(recorded.start_offset) + " -> " + offsetText(offset));
  }
  if (!near(recorded.agent_delay_max_s, cell.agent_delay_max_s)) {
    std::ostringstream d;
    d << "agent delay " << recorded.agent_delay_max_s << " s -> " << cell.agent_delay_max_s << " s";
    changes.push_back(d.str());
  }
  std::string out;
  for (const auto& c : changes) out += (out.empty() ? "" : ", ") + c;
  return out;
}

RunnerSummary runMatrix(const BenchMatrix& matrix, const BenchTools& tools, const RunnerOptions& options,
                        const std::function<void(const std::string&)>& progress) {
  RunnerSummary summary;
  const ResultsFile existing = readResults(options.results);
  for (const auto& p : existing.problems) progress("warning: " + options.results.string() + ": " + p + " (that run will be run again)");
  std::map<std::string, RunResult> done;
  for (const auto& r : existing.runs) done.emplace(r.key(), r);
  // Before anything runs: no recorded run of a cell that has been edited since.
  for (const auto& cell : matrix.cells) {
    for (const auto& method : matrix.methods) {
      for (const unsigned seed : matrix.seeds) {
        const auto found = done.find(runKey(cell.name, method.name, seed));
        if (found == done.end()) continue;
        if (const std::string change = cellChange(found->second, cell, matrix.route(cell.route)); !change.empty()) {
          throw config::ConfigError(options.results.string() + ": " + found->first + " was recorded before cell " + cell.name + " changed (" + change +
                                    "): give the changed cell a new name, or remove its lines from the results file, and run again");
        }
      }
    }
  }
  summary.planned = static_cast<int>(matrix.cells.size() * matrix.methods.size() * matrix.seeds.size());
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  ProgressBar bar;
  int index = 0;
  for (const auto& cell : matrix.cells) {
    const RouteSpec& route = matrix.route(cell.route);
    std::optional<fs::path> map;
    std::vector<std::array<double, 2>> taught;
    for (const auto& method : matrix.methods) {
      for (const unsigned seed : matrix.seeds) {
        ++index;
        RunResult r;
        r.cell = cell.name;
        r.method = method.name;
        r.seed = seed;
        if (done.count(r.key())) {
          ++summary.skipped;
          continue;
        }
        bar.done();
        if (!map) {
          map = routeMap(route, tools, options, progress);
          taught = decimate(taughtPath(*map), 0.25);
        }
        const fs::path dir = options.work_dir / "runs" / cell.name / method.name / ("seed" + std::to_string(seed));
        fs::remove_all(dir);
        fs::create_directories(dir);
        // The method's configuration with the cell's time limit.
        YAML::Node config = method.config.empty() ? YAML::Node(YAML::NodeType::Map) : config::loadYamlFile(method.config.string());
        config["repeat"]["max_duration_s"] = cell.max_duration_s;
        std::ofstream(dir / "bench-config.yaml") << "# " << method.name << " for cell " << cell.name << " (ffi-bench)\n" << YAML::Dump(config) << "\n";
        std::ostringstream cmd;
        cmd << quoted(tools.repeat) << " --map " << quoted(*map) << " --world " << quoted(route.world) << " --scenario " << quoted(cell.scenario) << " --seed "
            << seed << " --config " << quoted(dir / "bench-config.yaml") << " -o " << quoted(dir);
        const auto offset = startOffsetOf(cell, seed);
        if (offset) cmd << " --start-offset " << (*offset)[0] << " " << (*offset)[1];
        if (cell.agent_delay_max_s > 0.0) cmd << " --agent-delay " << cell.agent_delay_max_s;
        const std::string what = cell.name + " / " + method.name + " / seed " + std::to_string(seed);
        bar.update("ffi-bench", index - 1, summary.planned, what + ", elapsed " + clockText(elapsed()));
        const auto t0 = std::chrono::steady_clock::now();
        const int code = runLogged(cmd.str(), dir / "ffi-repeat.log");
        bar.done();
        if (code != 0 && code != 1 && code != 3) {  // 2: bad input (the matrix or a method's configuration), or a crash
          throw std::runtime_error("ffi-repeat exit " + std::to_string(code) + " on " + what + " (" + (dir / "ffi-repeat.log").string() + "):\n" +
                                   lastLines(dir / "ffi-repeat.log", 8));
        }
        RunResult run = readRepeatRun(dir);
        if (run.status == "interrupted") {  // Ctrl-C or SIGTERM reached ffi-repeat: not a result; stop here
          throw std::runtime_error("interrupted during " + what + " (not recorded; run again to resume)");
        }
        run.cell = cell.name;
        run.method = method.name;
        run.seed = seed;
        run.route = route.name;
        run.world = route.world.filename().string();
        run.scenario = cell.scenario;
        run.start_offset = offset;
        run.agent_delay_max_s = cell.agent_delay_max_s;
        run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        run.finished_at = utcNow();
        run.host_note = options.host_note;
        run.taught_path = taught;
        appendResult(options.results, run);
        done.emplace(run.key(), run);
        ++summary.ran;
        char line[320];
        std::snprintf(line, sizeof line, "[%d/%d] %s: %s, end %.3f m, lateral RMSE %.3f m, %d collisions, %.1f s (%.2f x the teach), wall %.0f s, elapsed %s",
                      index, summary.planned, what.c_str(), run.arrived ? "arrived" : ("NOT arrived (" + run.why_not + ")").c_str(), run.end_point_distance_m,
                      run.lateral_rmse_m, run.collisions, run.duration_s, run.duration_ratio, run.wall_s, clockText(elapsed()).c_str());
        progress(line);
      }
    }
  }
  return summary;
}

}  // namespace ffi::toolkit::bench
