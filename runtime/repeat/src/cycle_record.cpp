#include "ffi/repeat/cycle_record.hpp"

#include "ffi/mapformat/json_value.hpp"

#include <algorithm>

namespace ffi::repeat {

const char* toString(Decision decision) {
  switch (decision) {
    case Decision::Drive: return "drive";
    case Decision::Stop: return "stop";
    case Decision::Arrived: return "arrived";
  }
  return "?";
}

int CycleRecord::bestInliers() const {
  int best = 0;
  for (const auto& m : matched) best = std::max(best, m.inliers);
  return best;
}

std::optional<int> CycleRecord::trackedInliers() const {
  for (const auto& m : matched) {
    if (m.keyframe == tracked) return m.inliers;
  }
  return std::nullopt;
}

namespace {

using nlohmann::json;

template <class T>
json optionalJson(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

// Typed access with errors that name the field.
class Reader {
 public:
  explicit Reader(const json& j) : j_(j) {
    if (!j_.is_object()) throw TelemetryFormatError("a telemetry record must be a JSON object");
  }
  template <class T>
  T get(const char* key) const {
    const auto it = j_.find(key);
    if (it == j_.end()) throw TelemetryFormatError(std::string("missing field \"") + key + "\"");
    auto value = mapformat::jsonValueAs<T>(*it);  // integers: whole and within range (never a raw cast)
    if (!value) throw TelemetryFormatError(std::string("field \"") + key + "\" has the wrong type or is out of range: " + it->dump());
    return std::move(*value);
  }
  template <class T>
  std::optional<T> optional(const char* key) const {
    const auto it = j_.find(key);
    if (it == j_.end() || it->is_null()) return std::nullopt;
    return get<T>(key);
  }
  const json& at(const char* key) const {
    const auto it = j_.find(key);
    if (it == j_.end()) throw TelemetryFormatError(std::string("missing field \"") + key + "\"");
    return *it;
  }

 private:
  const json& j_;
};

template <class E, std::size_t N>
E enumFrom(const std::string& text, const E (&values)[N], const char* field) {
  for (E v : values) {
    if (text == toString(v)) return v;
  }
  throw TelemetryFormatError(std::string("field \"") + field + "\": unknown value \"" + text + "\"");
}

constexpr TrackingState kStates[] = {TrackingState::Tracking, TrackingState::Searching, TrackingState::Lost};
constexpr Decision kDecisions[] = {Decision::Drive, Decision::Stop, Decision::Arrived};

}  // namespace

json toJson(const CycleRecord& r) {
  json j;
  j["telemetry_version"] = r.telemetry_version;
  j["t"] = r.t;
  j["frame"] = optionalJson(r.frame);
  j["frames_dropped"] = r.frames_dropped;
  j["features"] = r.features;
  j["state"] = r.state ? json(toString(*r.state)) : json(nullptr);
  j["tracked"] = r.tracked;
  j["position"] = r.position;
  j["cell_position"] = optionalJson(r.cell_position);
  j["heading_place"] = optionalJson(r.heading_place);
  j["relocalised"] = r.relocalised;
  json matched = json::array();
  for (const auto& m : r.matched) matched.push_back({{"keyframe", m.keyframe}, {"inliers", m.inliers}, {"scale_ratio", optionalJson(m.scale_ratio)}});
  j["matched"] = matched;
  json flows = json::array();
  for (const auto& f : r.flows) flows.push_back(optionalJson(f));
  j["flows"] = flows;
  j["scale_ratio"] = optionalJson(r.scale_ratio);
  j["probability"] = r.probability;
  j["event"] = r.event;
  j["goal_deg"] = r.goal_deg;
  j["wanted_speed"] = r.wanted_speed;
  j["obstacles"] = {{"points_in", r.points_in},
                    {"points_kept", r.points_kept},
                    {"scan_valid_fraction", r.scan_valid_fraction},
                    {"scan_age_s", optionalJson(r.scan_age_s)},
                    {"free_candidates", r.free_candidates},
                    {"usable_candidates", r.usable_candidates},
                    {"candidates", r.candidates},
                    {"moving", r.moving_obstacles},
                    {"evading", r.evading},
                    {"person_speed_limit", optionalJson(r.person_speed_limit)}};
  j["detour"] = {{"active", r.detouring}, {"lateral_m", r.detour_lateral_m}};
  j["passing"] = {{"active", r.passing}, {"lane_m", optionalJson(r.passing_lane_m)}, {"lateral_m", optionalJson(r.passing_lateral_m)}};
  j["backing_off"] = r.backing_off;
  j["goal_gain"] = r.goal_gain;
  j["steering"] = {{"heading_error_deg", optionalJson(r.heading_error_deg)}, {"gain_per_s", optionalJson(r.steering_gain_per_s)}};
  j["bridge_m"] = optionalJson(r.bridge_m);
  j["bridge_position"] = optionalJson(r.bridge_position);
  j["decision"] = toString(r.decision);
  j["stop_reason"] = toString(r.stop_reason);
  j["stop_detail"] = r.stop_detail;
  j["command"] = {{"v", r.command.v}, {"omega", r.command.omega}};
  const auto& t = r.timings_ms;
  j["timings_ms"] = {{"extract", t.extract}, {"match", t.match}, {"verify", t.verify}, {"track", t.track},
                     {"grid", t.grid},       {"candidates", t.candidates}, {"total", t.total}};
  if (r.ground_truth) {
    const auto& g = *r.ground_truth;
    j["ground_truth"] = {{"x", g.x}, {"y", g.y}, {"theta", g.theta}, {"clearance_m", g.clearance_m}};
  }
  return j;
}

CycleRecord cycleRecordFromJson(const json& j) {
  const Reader in(j);
  CycleRecord r;
  r.telemetry_version = in.get<int>("telemetry_version");
  if (r.telemetry_version != kTelemetryVersion) {
    throw TelemetryFormatError("telemetry version " + std::to_string(r.telemetry_version) + ", this build reads version " +
                               std::to_string(kTelemetryVersion) + " (run the ffi-map that matches the ffi-repeat that wrote it)");
  }
  r.t = in.get<double>("t");
  r.frame = in.optional<int>("frame");
  r.frames_dropped = in.get<std::int64_t>("frames_dropped");
  r.features = in.get<int>("features");
  if (const auto state = in.optional<std::string>("state")) r.state = enumFrom(*state, kStates, "state");
  r.tracked = in.get<std::size_t>("tracked");
  r.position = in.get<double>("position");
  r.cell_position = in.optional<double>("cell_position");  // added within version 2 (2026-12-24)
  r.heading_place = in.optional<double>("heading_place");  // added within version 2 (2026-12-24)
  r.relocalised = in.get<bool>("relocalised");
  for (const auto& m : in.at("matched")) {
    const Reader mi(m);
    r.matched.push_back({mi.get<std::size_t>("keyframe"), mi.get<int>("inliers"), mi.optional<double>("scale_ratio")});  // scale_ratio added within version 2
  }
  for (const auto& f : in.at("flows")) {
    if (!f.is_null() && !f.is_number()) throw TelemetryFormatError("field \"flows\" holds a non-number: " + f.dump());
    r.flows.push_back(f.is_null() ? std::nullopt : std::optional<double>(f.get<double>()));
  }
  r.scale_ratio = in.optional<double>("scale_ratio");
  r.probability = in.get<std::array<double, 3>>("probability");
  r.event = in.get<int>("event");
  r.goal_deg = in.get<double>("goal_deg");
  r.wanted_speed = in.get<double>("wanted_speed");
  const Reader o(in.at("obstacles"));
  r.points_in = o.get<int>("points_in");
  r.points_kept = o.get<int>("points_kept");
  r.scan_valid_fraction = o.get<double>("scan_valid_fraction");
  r.scan_age_s = o.optional<double>("scan_age_s");
  r.free_candidates = o.get<int>("free_candidates");
  r.usable_candidates = o.get<int>("usable_candidates");
  r.candidates = o.get<int>("candidates");
  r.moving_obstacles = o.optional<int>("moving").value_or(0);  // added within version 2
  r.evading = o.optional<bool>("evading").value_or(false);
  r.person_speed_limit = o.optional<double>("person_speed_limit");
  const Reader d(in.at("detour"));
  r.detouring = d.get<bool>("active");
  r.detour_lateral_m = d.get<double>("lateral_m");
  if (j.contains("passing")) {  // added within version 2 (2026-12-25)
    const Reader pass(in.at("passing"));
    r.passing = pass.get<bool>("active");
    r.passing_lane_m = pass.optional<double>("lane_m");
    r.passing_lateral_m = pass.optional<double>("lateral_m");
  }
  r.backing_off = in.optional<bool>("backing_off").value_or(false);  // added within version 2: older files have none
  r.goal_gain = in.optional<double>("goal_gain").value_or(1.0);
  if (j.contains("steering")) {  // added within version 2
    const Reader st(in.at("steering"));
    r.heading_error_deg = st.optional<double>("heading_error_deg");
    r.steering_gain_per_s = st.optional<double>("gain_per_s");
  }
  r.bridge_m = in.optional<double>("bridge_m");  // added within version 2
  r.bridge_position = in.optional<double>("bridge_position");  // added within version 2 (2026-12-24)
  r.decision = enumFrom(in.get<std::string>("decision"), kDecisions, "decision");
  r.stop_reason = enumFrom(in.get<std::string>("stop_reason"), kAllStopReasons, "stop_reason");
  r.stop_detail = in.get<std::string>("stop_detail");
  const Reader c(in.at("command"));
  r.command = {c.get<double>("v"), c.get<double>("omega")};
  const Reader t(in.at("timings_ms"));
  r.timings_ms = {t.get<double>("extract"), t.get<double>("match"), t.get<double>("verify"), t.get<double>("track"),
                  t.get<double>("grid"),    t.get<double>("candidates"), t.get<double>("total")};
  if (j.contains("ground_truth")) {
    const Reader g(in.at("ground_truth"));
    r.ground_truth = GroundTruthSample{g.get<double>("x"), g.get<double>("y"), g.get<double>("theta"), g.get<double>("clearance_m")};
  }
  return r;
}

}  // namespace ffi::repeat
