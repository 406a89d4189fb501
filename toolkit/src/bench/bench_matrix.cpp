#include "bench_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <cctype>
#include <cstdint>
#include <set>
#include <sstream>
#include <stdexcept>

#include "ffi/config/yaml_section.hpp"

namespace ffi::toolkit::bench {

namespace {

using config::ConfigError;
using config::YamlSection;

std::filesystem::path resolved(const std::filesystem::path& base, const std::string& path) {
  const std::filesystem::path p(path);
  return p.is_absolute() ? p : std::filesystem::weakly_canonical(base / p);
}

template <class T>
std::vector<T> listOf(const YAML::Node& node, const std::string& where) {
  std::vector<T> out;
  if (!node || node.IsNull()) return out;
  if (!node.IsSequence()) throw ConfigError(where + ": expected a list");
  for (const auto& item : node) {
    try {
      out.push_back(item.as<T>());
    } catch (const YAML::Exception&) {
      throw ConfigError(where + ": cannot read '" + YAML::Dump(item) + "' as the expected type");
    }
  }
  return out;
}

// Names become folder names in the work folder: letters, digits, '_', '-', '.', and not "." or "..".
void requireName(const std::string& name, const std::string& where) {
  const bool ok = !name.empty() && name != "." && name != ".." &&
                  std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'; });
  if (!ok) throw ConfigError(where + ": '" + name + "' is not a name (letters, digits, _ - . only; it becomes a folder name)");
}

template <class T>
void requireUnique(const std::vector<T>& values, const std::string& where) {
  std::set<T> seen;
  for (const auto& v : values) {
    if (!seen.insert(v).second) {
      std::ostringstream text;
      text << v;
      throw ConfigError(where + ": '" + text.str() + "' appears twice");
    }
  }
}

}  // namespace

std::optional<std::array<double, 2>> startOffsetOf(const CellSpec& cell, unsigned seed) {
  if (cell.start_offset) return cell.start_offset;
  if (!cell.start_offset_range) return std::nullopt;
  // Two uniform draws in [-1, 1) from splitmix64 of the seed: the same offsets on every platform. The
  // streams are salted apart from the simulator's own draws of the same seed (agentStartDelay), so that
  // the offset and the agents' delays are independent.
  const auto draw = [seed](std::uint64_t stream) {
    std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) + (stream << 24) + 0xD1B54A32D192ED03ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return 2.0 * static_cast<double>(z >> 11) / static_cast<double>(1ull << 53) - 1.0;
  };
  // Rounded to 1 mm and 0.01 degree, so that the command line and the stored run say the same.
  const auto round = [](double v, double step) { return std::round(v / step) * step; };
  return std::array<double, 2>{round(draw(1) * (*cell.start_offset_range)[0], 0.001), round(draw(2) * (*cell.start_offset_range)[1], 0.01)};
}

const RouteSpec& BenchMatrix::route(const std::string& name) const {
  for (const auto& r : routes) {
    if (r.name == name) return r;
  }
  throw std::invalid_argument("no route '" + name + "' in " + file.string());
}

BenchMatrix BenchMatrix::only(const std::vector<std::string>& cell_names, const std::vector<std::string>& method_names) const {
  for (const auto* names : {&cell_names, &method_names}) {
    std::set<std::string> seen;
    for (const auto& n : *names) {
      if (!seen.insert(n).second) throw std::invalid_argument("'" + n + "' is named twice");
    }
  }
  BenchMatrix m = *this;
  if (!cell_names.empty()) {
    m.cells.clear();
    for (const auto& n : cell_names) {
      const auto it = std::find_if(cells.begin(), cells.end(), [&](const CellSpec& c) { return c.name == n; });
      if (it == cells.end()) throw std::invalid_argument("no cell '" + n + "' in " + file.string());
      m.cells.push_back(*it);
    }
  }
  if (!method_names.empty()) {
    m.methods.clear();
    for (const auto& n : method_names) {
      const auto it = std::find_if(methods.begin(), methods.end(), [&](const MethodSpec& s) { return s.name == n; });
      if (it == methods.end()) throw std::invalid_argument("no method '" + n + "' in " + file.string());
      m.methods.push_back(*it);
    }
  }
  return m;
}

BenchMatrix BenchMatrix::quick() const {
  BenchMatrix m = only(quick_cells, quick_methods);
  if (!quick_seeds.empty()) m.seeds = quick_seeds;
  return m;
}

BenchMatrix loadBenchMatrix(const std::filesystem::path& file) {
  const std::string where = file.string();
  const YAML::Node root = config::loadYamlFile(where);
  const auto base = std::filesystem::absolute(file).parent_path();
  BenchMatrix m;
  m.file = file;
  YamlSection top(root, where);

  const YAML::Node routes = root["routes"];
  if (!routes || !routes.IsMap() || routes.size() == 0) throw ConfigError(where + ": routes: expected a mapping of route names to {world, ...}");
  for (const auto& entry : routes) {
    RouteSpec r;
    r.name = entry.first.as<std::string>();
    requireName(r.name, where + ": routes");
    YamlSection s(entry.second, where + ": routes." + r.name);
    std::string world;
    std::vector<int> part;
    s.read("world", world).read("teach_scenario", r.teach_scenario).read("camera_rate_hz", r.camera_rate_hz).read("teach_seed", r.teach_seed);
    part = listOf<int>(entry.second["path_part"], where + ": routes." + r.name + ".path_part");
    s.consumed("path_part");
    s.finish();
    if (world.empty()) throw ConfigError(where + ": routes." + r.name + ".world: missing");
    r.world = resolved(base, world);
    if (!std::filesystem::is_regular_file(r.world)) throw ConfigError(where + ": routes." + r.name + ".world: no file " + r.world.string());
    if (!part.empty()) {
      if (part.size() != 2 || part[0] < 0 || part[1] <= part[0]) throw ConfigError(where + ": routes." + r.name + ".path_part: expected [FIRST, LAST], 0 <= FIRST < LAST");
      r.path_part = std::array<int, 2>{part[0], part[1]};
    }
    if (!(r.camera_rate_hz >= 1.0 && r.camera_rate_hz <= 60.0)) throw ConfigError(where + ": routes." + r.name + ".camera_rate_hz: expected 1 to 60 Hz");
    m.routes.push_back(r);
  }

  const YAML::Node cells = root["cells"];
  if (!cells || !cells.IsSequence() || cells.size() == 0) throw ConfigError(where + ": cells: expected a list of {name, route, scenario}");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    CellSpec c;
    const std::string at = where + ": cells[" + std::to_string(i) + "]";
    YamlSection s(cells[i], at);
    s.read("name", c.name).read("route", c.route).read("scenario", c.scenario).read("max_duration_s", c.max_duration_s);
    s.read("agent_delay_max_s", c.agent_delay_max_s);
    requireName(c.name, at + ".name");
    const auto offset = listOf<double>(cells[i]["start_offset"], at + ".start_offset");
    const auto range = listOf<double>(cells[i]["start_offset_range"], at + ".start_offset_range");
    s.consumed("start_offset").consumed("start_offset_range");
    s.finish();
    if (std::none_of(m.routes.begin(), m.routes.end(), [&](const RouteSpec& r) { return r.name == c.route; })) {
      throw ConfigError(at + ".route: '" + c.route + "' is not one of the routes");
    }
    if (!offset.empty()) {
      if (offset.size() != 2 || !std::isfinite(offset[0]) || !std::isfinite(offset[1]) || std::abs(offset[0]) > 5.0 || std::abs(offset[1]) > 90.0) {
        throw ConfigError(at + ".start_offset: expected [LATERAL_M, HEADING_DEG] within 5 m and 90 degrees");
      }
      c.start_offset = std::array<double, 2>{offset[0], offset[1]};
    }
    if (!range.empty()) {
      if (!offset.empty()) throw ConfigError(at + ": give start_offset or start_offset_range, not both");
      if (range.size() != 2 || !(range[0] >= 0.0 && range[0] <= 5.0) || !(range[1] >= 0.0 && range[1] <= 90.0)) {
        throw ConfigError(at + ".start_offset_range: expected [MAX_LATERAL_M, MAX_HEADING_DEG], 0 to 5 m and 0 to 90 degrees");
      }
      c.start_offset_range = std::array<double, 2>{range[0], range[1]};
    }
    if (!(c.agent_delay_max_s >= 0.0 && c.agent_delay_max_s <= 3600.0)) throw ConfigError(at + ".agent_delay_max_s: expected 0 to 3600 s");
    if (!(c.max_duration_s >= 1.0 && c.max_duration_s <= 86400.0)) throw ConfigError(at + ".max_duration_s: expected 1 to 86400 s");
    m.cells.push_back(c);
  }

  const YAML::Node methods = root["methods"];
  if (!methods || !methods.IsSequence() || methods.size() == 0) throw ConfigError(where + ": methods: expected a list of {name, config}");
  for (std::size_t i = 0; i < methods.size(); ++i) {
    MethodSpec s;
    const std::string at = where + ": methods[" + std::to_string(i) + "]";
    YamlSection y(methods[i], at);
    std::string cfg;
    y.read("name", s.name).read("config", cfg);
    requireName(s.name, at + ".name");
    y.finish();
    if (!cfg.empty()) {
      s.config = resolved(base, cfg);
      if (!std::filesystem::is_regular_file(s.config)) throw ConfigError(at + ".config: no file " + s.config.string());
    }
    m.methods.push_back(s);
  }

  m.seeds = listOf<unsigned>(root["seeds"], where + ": seeds");
  if (m.seeds.empty()) throw ConfigError(where + ": seeds: expected a list of simulator seeds, e.g. [1, 2, 3]");
  requireUnique(m.seeds, where + ": seeds");
  for (const auto& r : m.routes) {
    if (std::find(m.seeds.begin(), m.seeds.end(), r.teach_seed) != m.seeds.end()) {
      throw ConfigError(where + ": routes." + r.name + ".teach_seed: " + std::to_string(r.teach_seed) +
                        " is also a repeat seed: teach and repeat would share their simulated noise (choose another)");
    }
  }
  const YAML::Node quick = root["quick"];
  if (quick) {
    YamlSection q(quick, where + ": quick");
    q.consumed("cells").consumed("methods").consumed("seeds");
    q.finish();
    m.quick_cells = listOf<std::string>(quick["cells"], where + ": quick.cells");
    m.quick_methods = listOf<std::string>(quick["methods"], where + ": quick.methods");
    m.quick_seeds = listOf<unsigned>(quick["seeds"], where + ": quick.seeds");
    requireUnique(m.quick_cells, where + ": quick.cells");
    requireUnique(m.quick_methods, where + ": quick.methods");
    requireUnique(m.quick_seeds, where + ": quick.seeds");
  }
  top.consumed("routes").consumed("cells").consumed("methods").consumed("seeds").consumed("quick");
  top.finish();

  std::vector<std::string> names;
  for (const auto& c : m.cells) names.push_back(c.name);
  requireUnique(names, where + ": cells");
  names.clear();
  for (const auto& s : m.methods) names.push_back(s.name);
  requireUnique(names, where + ": methods");
  try {
    (void)m.quick();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(where + ": quick: " + e.what());
  }
  return m;
}

}  // namespace ffi::toolkit::bench
