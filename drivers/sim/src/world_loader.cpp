#include "ffi/sim/world_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "ffi/sim/geometry.hpp"

namespace ffi::sim {

namespace {

// root[key] when present, else an empty node (yaml-cpp throws on queries of a missing key's node).
YAML::Node section(const YAML::Node& root, const std::string& key) {
  if (root.IsMap() && root[key]) return root[key];
  return YAML::Node();
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw WorldError(source_ + ": " + field + ": " + problem);
  }

  YAML::Node require(const YAML::Node& node, const std::string& key, const std::string& field) const {
    if (!node.IsMap() || !node[key]) fail(field + "." + key, "missing (required)");
    return node[key];
  }

  double number(const YAML::Node& node, const std::string& field) const {
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) fail(field, "must be a finite number");
      return v;
    } catch (const YAML::Exception&) {
      fail(field, "expected a number, got '" + YAML::Dump(node) + "'");
    }
  }

  double number(const YAML::Node& map, const std::string& key, double fallback, const std::string& field) const {
    if (!map.IsMap() || !map[key]) return fallback;
    return number(map[key], field + "." + key);
  }

  double positive(const YAML::Node& map, const std::string& key, double fallback, const std::string& field,
                  bool allow_zero = false) const {
    const double v = number(map, key, fallback, field);
    if (v < 0.0 || (!allow_zero && v == 0.0)) fail(field + "." + key, "must be " + std::string(allow_zero ? ">= 0" : "> 0") + ", got " + std::to_string(v));
    return v;
  }

  // A number within [lo, hi] (a camera of 100000 pixels or 1e9 LiDAR beams is a typo, not a sensor).
  double bounded(const YAML::Node& map, const std::string& key, double fallback, const std::string& field, double lo, double hi) const {
    const double v = number(map, key, fallback, field);
    if (v < lo || v > hi) fail(field + "." + key, "must be within [" + shortText(lo) + ", " + shortText(hi) + "], got " + shortText(v));
    return v;
  }

  int whole(const YAML::Node& map, const std::string& key, int fallback, const std::string& field, int lo, int hi) const {
    const double v = bounded(map, key, fallback, field, lo, hi);
    if (v != std::floor(v)) fail(field + "." + key, "must be a whole number, got " + shortText(v));
    return static_cast<int>(v);
  }

  // A seed: a whole number in [0, 2^32 - 1] (a larger one does not fit the generators' unsigned seed).
  unsigned seed(const YAML::Node& map, const std::string& key, const std::string& field) const {
    const double v = bounded(map, key, 1.0, field, 0.0, 4294967295.0);
    if (v != std::floor(v)) fail(field + "." + key, "must be a whole number, got " + shortText(v));
    return static_cast<unsigned>(v);
  }

  // Refuses the keys of mapping `node` that are not in `known`: a misspelled key (`widht`) would
  // otherwise be skipped and its default used without a word.
  void onlyKeys(const YAML::Node& node, std::initializer_list<const char*> known, const std::string& field) const {
    if (!node.IsMap()) return;
    for (const auto& entry : node) {
      const auto key = entry.first.as<std::string>();
      if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; })) {
        std::string list;
        for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        fail(field.empty() ? key : field + "." + key, "unknown key (known here: " + list + ")");
      }
    }
  }

  static std::string shortText(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
  }

  std::string text(const YAML::Node& map, const std::string& key, const std::string& fallback) const {
    if (!map.IsMap() || !map[key]) return fallback;
    return map[key].as<std::string>();
  }

  Vec2 vec2(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || node.size() != 2) fail(field, "expected [x, y]");
    return {number(node[0], field + "[0]"), number(node[1], field + "[1]")};
  }

  cv::Vec3b colour(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || node.size() != 3) fail(field, "expected [r, g, b] with values 0..255");
    cv::Vec3b bgr;
    for (int i = 0; i < 3; ++i) {
      const double v = number(node[static_cast<std::size_t>(i)], field);
      if (v < 0 || v > 255) fail(field, "colour values must be 0..255");
      bgr[2 - i] = static_cast<unsigned char>(v);
    }
    return bgr;
  }

  std::vector<Vec2> points(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence()) fail(field, "expected a list of [x, y] points");
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < node.size(); ++i) out.push_back(vec2(node[i], field + "[" + std::to_string(i) + "]"));
    return out;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

// A texture file "shared:PATH" lies in the shared data folder (models, datasets; never copied into the
// project): $FFI_SHARED_DIR, else the folder the build was configured with.
std::filesystem::path sharedDataFolder() {
  if (const char* dir = std::getenv("FFI_SHARED_DIR"); dir && *dir) return dir;
  return FFI_DEFAULT_SHARED_DIR;
}

TextureSpec readTexture(const Reader& r, const std::string& name, const YAML::Node& n, const std::string& field, const World& w) {
  static const std::set<std::string> kinds{"bricks", "posters", "foliage", "tiles", "stones", "plain", "file"};
  r.onlyKeys(n, {"kind", "file", "seed", "colour", "tile_m", "shift_px"}, field);
  TextureSpec t;
  t.name = name;
  t.file = r.text(n, "file", "");
  t.kind = r.text(n, "kind", t.file.empty() ? "" : "file");
  if (t.kind.empty()) r.fail(field + ".kind", "missing (one of bricks, posters, foliage, tiles, stones, plain, or give file:)");
  if (!kinds.count(t.kind)) r.fail(field + ".kind", "unknown texture kind '" + t.kind + "'");
  if (t.kind == "file") {
    if (t.file.empty()) r.fail(field + ".file", "missing");
    const std::string shared = "shared:";
    std::filesystem::path p(t.file);
    if (t.file.rfind(shared, 0) == 0) {
      p = sharedDataFolder() / t.file.substr(shared.size());
      if (!std::filesystem::is_regular_file(p)) {
        r.fail(field + ".file", p.string() + " not found: set FFI_SHARED_DIR to the shared data folder (the one holding datasets/ and models/)");
      }
    } else if (p.is_relative() && !w.file.empty()) {
      p = std::filesystem::path(w.file).parent_path() / p;
    }
    t.file = p.string();
  }
  t.seed = r.seed(n, "seed", field);
  if (n["colour"]) t.colour = r.colour(n["colour"], field + ".colour");
  t.tile_m = r.positive(n, "tile_m", 2.0, field);
  const double shift = r.number(n, "shift_px", 0.0, field);
  if (shift != std::floor(shift) || std::abs(shift) > 100000) r.fail(field + ".shift_px", "must be a whole number of pixels");
  if (shift != 0.0 && t.kind != "file") r.fail(field + ".shift_px", "only for kind: file");
  t.shift_px = static_cast<int>(shift);
  return t;
}

void readTextures(const Reader& r, const YAML::Node& node, World& w) {
  if (!node || node.IsNull()) return;
  if (!node.IsMap()) r.fail("textures", "expected a map of texture names");
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    w.textures.push_back(readTexture(r, name, entry.second, "textures." + name, w));
  }
}

// A scenario's appearance: textures of the world replaced by name (the same place in another season),
// the sky's colour, the floor's texture.
void readAppearanceOverrides(const Reader& r, const YAML::Node& s, const std::string& field, World& w) {
  if (const YAML::Node sky = s["sky"]) r.onlyKeys(sky, {"colour"}, field + ".sky");
  if (const YAML::Node floor = s["floor"]) r.onlyKeys(floor, {"texture"}, field + ".floor");
  if (const YAML::Node textures = s["textures"]) {
    if (!textures.IsMap()) r.fail(field + ".textures", "expected a map of texture names");
    for (const auto& entry : textures) {
      const std::string name = entry.first.as<std::string>();
      auto it = std::find_if(w.textures.begin(), w.textures.end(), [&](const TextureSpec& t) { return t.name == name; });
      if (it == w.textures.end()) r.fail(field + ".textures." + name, "no texture of that name in the world to replace");
      *it = readTexture(r, name, entry.second, field + ".textures." + name, w);
    }
  }
  if (const YAML::Node sky = s["sky"]) w.sky_colour = r.colour(r.require(sky, "colour", field + ".sky"), field + ".sky.colour");
  if (const YAML::Node floor = s["floor"]) w.floor_texture = r.require(floor, "texture", field + ".floor").as<std::string>();
}

void checkTexture(const Reader& r, const World& w, const std::string& name, const std::string& field) {
  for (const auto& t : w.textures) {
    if (t.name == name) return;
  }
  std::string known;
  for (const auto& t : w.textures) known += (known.empty() ? "" : ", ") + t.name;
  r.fail(field, "unknown texture '" + name + "' (defined: " + (known.empty() ? "none" : known) + ")");
}

// `added_by_scenario`: obstacles that were not there when the route was taught; they may stand on the
// teach path (a scenario for repeating), which the validation refuses for the world as taught.
void readBoxes(const Reader& r, const YAML::Node& boxes, const std::string& key, bool added_by_scenario, World& w) {
  if (!boxes.IsSequence()) r.fail(key, "expected a list");
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const std::string field = key + "[" + std::to_string(i) + "]";
    const YAML::Node& n = boxes[i];
    r.onlyKeys(n, {"centre", "size", "yaw_deg", "height", "texture"}, field);
    BoxSpec b;
    b.centre = r.vec2(r.require(n, "centre", field), field + ".centre");
    b.size = r.vec2(r.require(n, "size", field), field + ".size");
    if (b.size.x <= 0 || b.size.y <= 0) r.fail(field + ".size", "must be > 0");
    b.yaw = r.number(n, "yaw_deg", 0.0, field) * M_PI / 180.0;
    b.height = r.positive(n, "height", 1.0, field);
    b.texture = r.require(n, "texture", field).as<std::string>();
    b.added_by_scenario = added_by_scenario;
    checkTexture(r, w, b.texture, field + ".texture");
    w.boxes.push_back(b);
  }
}

void readGeometry(const Reader& r, const YAML::Node& root, World& w) {
  if (const YAML::Node walls = root["walls"]) {
    if (!walls.IsSequence()) r.fail("walls", "expected a list");
    for (std::size_t i = 0; i < walls.size(); ++i) {
      const std::string field = "walls[" + std::to_string(i) + "]";
      const YAML::Node& n = walls[i];
      r.onlyKeys(n, {"height", "texture", "polyline", "closed", "from", "to"}, field);
      const double height = r.positive(n, "height", 2.5, field);
      const std::string texture = r.require(n, "texture", field).as<std::string>();
      checkTexture(r, w, texture, field + ".texture");
      std::vector<Vec2> pts;
      if (n["polyline"]) {
        pts = r.points(n["polyline"], field + ".polyline");
        if (pts.size() < 2) r.fail(field + ".polyline", "needs at least 2 points");
        if (n["closed"] && n["closed"].as<bool>()) pts.push_back(pts.front());
      } else {
        pts = {r.vec2(r.require(n, "from", field), field + ".from"), r.vec2(r.require(n, "to", field), field + ".to")};
      }
      for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
        if (std::hypot(pts[k + 1].x - pts[k].x, pts[k + 1].y - pts[k].y) < 1e-6) r.fail(field, "has a zero-length segment");
        w.walls.push_back({pts[k], pts[k + 1], height, texture});
      }
    }
  }
  if (const YAML::Node boxes = root["boxes"]) readBoxes(r, boxes, "boxes", false, w);
  if (const YAML::Node pillars = root["pillars"]) {
    for (std::size_t i = 0; i < pillars.size(); ++i) {
      const std::string field = "pillars[" + std::to_string(i) + "]";
      const YAML::Node& n = pillars[i];
      r.onlyKeys(n, {"centre", "radius", "height", "texture"}, field);
      PillarSpec p;
      p.centre = r.vec2(r.require(n, "centre", field), field + ".centre");
      p.radius = r.positive(n, "radius", 0.2, field);
      p.height = r.positive(n, "height", 2.5, field);
      p.texture = r.require(n, "texture", field).as<std::string>();
      checkTexture(r, w, p.texture, field + ".texture");
      w.pillars.push_back(p);
    }
  }
}

void readAgents(const Reader& r, const YAML::Node& node, World& w) {
  if (!node || node.IsNull()) return;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string field = "agents[" + std::to_string(i) + "]";
    const YAML::Node& n = node[i];
    r.onlyKeys(n, {"name", "shape", "radius", "height", "texture", "waypoints", "speed", "loop", "start_when_robot_within", "pause_s"}, field);
    AgentSpec a;
    a.name = r.text(n, "name", "agent" + std::to_string(i));
    a.shape = r.text(n, "shape", "cylinder");
    if (a.shape != "cylinder" && a.shape != "box") r.fail(field + ".shape", "must be cylinder or box");
    a.radius = r.positive(n, "radius", 0.25, field);
    a.height = r.positive(n, "height", 1.7, field);
    a.texture = r.require(n, "texture", field).as<std::string>();
    checkTexture(r, w, a.texture, field + ".texture");
    a.waypoints = r.points(r.require(n, "waypoints", field), field + ".waypoints");
    if (a.waypoints.empty()) r.fail(field + ".waypoints", "needs at least one point");
    a.speed = r.positive(n, "speed", 1.0, field, true);
    a.loop = n["loop"] && n["loop"].as<bool>();
    a.start_when_robot_within = r.positive(n, "start_when_robot_within", 0.0, field, true);
    a.pause_s = r.positive(n, "pause_s", 0.0, field, true);
    w.agents.push_back(a);
  }
}

void readRobotAndSensors(const Reader& r, const YAML::Node& root, World& w) {
  const YAML::Node robot = section(root, "robot");
  r.onlyKeys(robot, {"radius", "max_speed", "max_turn_rate", "max_accel", "max_turn_accel", "start"}, "robot");
  w.robot.radius = r.positive(robot, "radius", w.robot.radius, "robot");
  if (w.robot.radius > 10.0) r.fail("robot.radius", "must be at most 10 m");
  w.robot.max_speed = r.positive(robot, "max_speed", w.robot.max_speed, "robot");
  if (w.robot.max_speed > 20.0) r.fail("robot.max_speed", "must be at most 20 m/s");
  w.robot.max_turn_rate = r.positive(robot, "max_turn_rate", w.robot.max_turn_rate, "robot");
  if (w.robot.max_turn_rate > 20.0) r.fail("robot.max_turn_rate", "must be at most 20 rad/s");
  w.robot.max_accel = r.positive(robot, "max_accel", w.robot.max_accel, "robot");
  w.robot.max_turn_accel = r.positive(robot, "max_turn_accel", w.robot.max_turn_accel, "robot");
  if (robot.IsMap() && robot["start"]) {
    const YAML::Node s = robot["start"];
    if (!s.IsSequence() || s.size() != 3) r.fail("robot.start", "expected [x, y, theta_deg]");
    w.robot.start = cv::Vec3d(r.number(s[0], "robot.start[0]"), r.number(s[1], "robot.start[1]"),
                              r.number(s[2], "robot.start[2]") * M_PI / 180.0);
  }
  const YAML::Node cam = section(root, "camera");
  r.onlyKeys(cam, {"width", "height", "fx", "fy", "cx", "cy", "rate_hz", "noise_sigma", "exposure_s", "exposure_jitter", "motion_blur", "mount"}, "camera");
  CameraSpec& c = w.camera;
  c.width = r.whole(cam, "width", c.width, "camera", 16, 4096);
  c.height = r.whole(cam, "height", c.height, "camera", 16, 4096);
  c.fx = r.positive(cam, "fx", c.width * 500.0 / 640.0, "camera");
  c.fy = r.positive(cam, "fy", c.fx, "camera");
  c.cx = r.number(cam, "cx", c.width / 2.0, "camera");
  c.cy = r.number(cam, "cy", c.height / 2.0, "camera");
  c.rate_hz = r.bounded(cam, "rate_hz", c.rate_hz, "camera", 0.1, 200.0);
  c.noise_sigma = r.positive(cam, "noise_sigma", c.noise_sigma, "camera", true);
  c.exposure_s = r.positive(cam, "exposure_s", c.exposure_s, "camera", true);
  c.exposure_jitter = r.positive(cam, "exposure_jitter", c.exposure_jitter, "camera", true);
  if (cam.IsMap() && cam["motion_blur"]) c.motion_blur = cam["motion_blur"].as<bool>();
  if (const YAML::Node m = section(cam, "mount")) {
    r.onlyKeys(m, {"x", "y", "z", "yaw_deg"}, "camera.mount");
    c.mount_x = r.number(m, "x", c.mount_x, "camera.mount");
    c.mount_y = r.number(m, "y", c.mount_y, "camera.mount");
    c.mount_z = r.positive(m, "z", c.mount_z, "camera.mount");
    c.mount_yaw = r.number(m, "yaw_deg", 0.0, "camera.mount") * M_PI / 180.0;
  }
  const YAML::Node lid = section(root, "lidar");
  r.onlyKeys(lid, {"beams", "fov_deg", "range_min", "range_max", "rate_hz", "noise_sigma", "dropout", "mount"}, "lidar");
  LidarSpec& l = w.lidar;
  l.beams = r.whole(lid, "beams", l.beams, "lidar", 1, 100000);
  l.fov = r.bounded(lid, "fov_deg", l.fov * 180.0 / M_PI, "lidar", 1.0, 360.0) * M_PI / 180.0;
  l.range_min = r.positive(lid, "range_min", l.range_min, "lidar", true);
  l.range_max = r.bounded(lid, "range_max", l.range_max, "lidar", 0.01, 1000.0);
  if (l.range_max <= l.range_min) r.fail("lidar.range_max", "must be larger than range_min");
  l.rate_hz = r.bounded(lid, "rate_hz", l.rate_hz, "lidar", 0.1, 200.0);
  l.noise_sigma = r.positive(lid, "noise_sigma", l.noise_sigma, "lidar", true);
  l.dropout = r.positive(lid, "dropout", l.dropout, "lidar", true);
  if (l.dropout > 1.0) r.fail("lidar.dropout", "is a probability, 0..1");
  if (const YAML::Node m = section(lid, "mount")) {
    r.onlyKeys(m, {"x", "y", "z"}, "lidar.mount");
    l.mount_x = r.number(m, "x", l.mount_x, "lidar.mount");
    l.mount_y = r.number(m, "y", l.mount_y, "lidar.mount");
    l.mount_z = r.positive(m, "z", l.mount_z, "lidar.mount");
  }
  const YAML::Node base = section(root, "base");
  r.onlyKeys(base, {"latency_s", "command_timeout_s", "slip_sigma", "odom_scale_error", "odom_heading_drift", "odom_noise_sigma"}, "base");
  BaseSpec& b = w.base;
  b.latency_s = r.positive(base, "latency_s", b.latency_s, "base", true);
  b.command_timeout_s = r.positive(base, "command_timeout_s", b.command_timeout_s, "base");
  b.slip_sigma = r.positive(base, "slip_sigma", b.slip_sigma, "base", true);
  b.odom_scale_error = r.number(base, "odom_scale_error", b.odom_scale_error, "base");
  b.odom_heading_drift = r.number(base, "odom_heading_drift", b.odom_heading_drift, "base");
  b.odom_noise_sigma = r.positive(base, "odom_noise_sigma", b.odom_noise_sigma, "base", true);
}

void readLighting(const Reader& r, const YAML::Node& node, Lighting& l, const std::string& field) {
  if (!node || node.IsNull()) return;
  r.onlyKeys(node, {"gain", "gamma"}, field);
  l.gain = r.positive(node, "gain", l.gain, field);
  l.gamma = r.positive(node, "gamma", l.gamma, field);
}

void validate(const Reader& r, World& w) {
  if (w.walls.empty() && w.boxes.empty() && w.pillars.empty()) r.fail("walls", "the plan is empty: give walls, boxes or pillars");
  if (w.teach_path.size() < 2) r.fail("teach_path", "needs at least 2 waypoints");
  for (std::size_t k = 0; k + 1 < w.teach_path.size(); ++k) {
    const Vec2 a = w.teach_path[k], b = w.teach_path[k + 1];
    for (std::size_t i = 0; i < w.walls.size(); ++i) {
      if (segmentsIntersect(a, b, w.walls[i].from, w.walls[i].to)) {
        r.fail("teach_path[" + std::to_string(k) + "]", "the path from this waypoint to the next crosses walls[" +
                                                            std::to_string(i) + "] (after polylines are split into segments)");
      }
    }
    for (std::size_t i = 0; i < w.boxes.size(); ++i) {
      if (w.boxes[i].added_by_scenario) continue;  // absent when taught
      for (const auto& [p, q] : boxEdges(w.boxes[i])) {
        if (segmentsIntersect(a, b, p, q)) {
          r.fail("teach_path[" + std::to_string(k) + "]", "the path from this waypoint to the next crosses boxes[" + std::to_string(i) + "]");
        }
      }
    }
  }
  for (std::size_t k = 0; k + 1 < w.teach_path.size(); ++k) {
    for (std::size_t i = 0; i < w.pillars.size(); ++i) {
      if (distanceToSegment(w.pillars[i].centre, w.teach_path[k], w.teach_path[k + 1]) < w.pillars[i].radius) {
        r.fail("teach_path[" + std::to_string(k) + "]", "the path from this waypoint to the next runs through pillars[" + std::to_string(i) + "]");
      }
    }
  }
  if (!w.floor_texture.empty()) checkTexture(r, w, w.floor_texture, "floor.texture");
  if (!w.ceiling_texture.empty()) checkTexture(r, w, w.ceiling_texture, "ceiling.texture");
}

World parse(const YAML::Node& root, const std::string& source, const std::string& file, const std::string& scenario) {
  Reader r(source);
  if (!root.IsMap()) r.fail("(top level)", "expected a map of keys");
  r.onlyKeys(root, {"name", "seed", "textures", "floor", "ceiling", "sky", "lighting", "walls", "boxes", "pillars", "agents", "teach_path", "robot",
                    "camera", "lidar", "base", "scenarios"},
             "");
  World w;
  w.file = file;
  w.name = r.text(root, "name", std::filesystem::path(source).stem().string());
  w.seed = r.seed(root, "seed", "(top level)");
  readTextures(r, section(root, "textures"), w);
  if (const YAML::Node floor = root["floor"]) r.onlyKeys(floor, {"texture"}, "floor");
  if (const YAML::Node ceiling = root["ceiling"]) r.onlyKeys(ceiling, {"texture", "height"}, "ceiling");
  if (const YAML::Node sky = root["sky"]) r.onlyKeys(sky, {"colour"}, "sky");
  if (const YAML::Node floor = root["floor"]) w.floor_texture = r.require(floor, "texture", "floor").as<std::string>();
  if (const YAML::Node ceiling = root["ceiling"]) {
    w.ceiling_texture = r.require(ceiling, "texture", "ceiling").as<std::string>();
    w.ceiling_height = r.positive(ceiling, "height", 2.8, "ceiling");
  }
  if (const YAML::Node sky = root["sky"]) w.sky_colour = r.colour(r.require(sky, "colour", "sky"), "sky.colour");
  readLighting(r, section(root, "lighting"), w.lighting, "lighting");
  readGeometry(r, root, w);
  readAgents(r, section(root, "agents"), w);
  w.teach_path = r.points(r.require(root, "teach_path", "(top level)"), "teach_path");
  readRobotAndSensors(r, root, w);
  if (!scenario.empty()) {
    const YAML::Node scenarios = root["scenarios"];
    if (!scenarios || !scenarios[scenario]) r.fail("scenarios", "no scenario named '" + scenario + "'");
    const YAML::Node s = scenarios[scenario];
    const std::string field = "scenarios." + scenario;
    r.onlyKeys(s, {"lighting", "agents", "camera_noise_sigma", "add_boxes", "textures", "sky", "floor"}, field);
    readLighting(r, section(s, "lighting"), w.lighting, field + ".lighting");
    if (s["agents"] && !s["agents"].as<bool>()) w.agents.clear();
    if (s["camera_noise_sigma"]) w.camera.noise_sigma = r.positive(s, "camera_noise_sigma", 0.0, field, true);
    if (s["add_boxes"]) readBoxes(r, s["add_boxes"], field + ".add_boxes", true, w);
    readAppearanceOverrides(r, s, field, w);
    w.scenario = scenario;
  }
  validate(r, w);
  return w;
}

}  // namespace

World loadWorld(const std::filesystem::path& file, const std::string& scenario) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw WorldError(file.string() + ": world file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw WorldError(file.string() + ": not valid YAML: " + e.what());
  }
  try {
    return parse(root, file.string(), file.string(), scenario);
  } catch (const YAML::Exception& e) {
    throw WorldError(file.string() + ": " + e.what());
  }
}

World loadWorldFromString(const std::string& yaml, const std::string& name, const std::string& scenario) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
    return parse(root, name, "", scenario);
  } catch (const YAML::Exception& e) {
    throw WorldError(name + ": " + e.what());
  }
}

std::vector<std::string> worldScenarios(const std::filesystem::path& file) {
  std::vector<std::string> names;
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    if (root["scenarios"]) {
      for (const auto& entry : root["scenarios"]) names.push_back(entry.first.as<std::string>());
    }
  } catch (const YAML::Exception& e) {
    throw WorldError(file.string() + ": " + e.what());
  }
  return names;
}

}  // namespace ffi::sim
