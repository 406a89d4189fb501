// Every numeric key of every configuration section (build:, vision:, repeat:), set in a YAML file to 0,
// -1, NaN, +-infinity and 1e12, is refused where the file is read, with a message that names the key;
// or, where the value lies inside the key's documented range, accepted. The keys and their ranges come
// from the field tables' own rows (the rows of docs/configuration.md), so a key added later is swept too,
// and the range is the list of deliberate acceptances. Then the same through the executables: exit 2,
// the key in the message, nothing written.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "ffi/repeat/repeat_config.hpp"
#include "ffi/toolkit/map_build_config.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

namespace {

struct NumericKey {
  std::string key;  // "repeat.grid.size_m"
  double min = 0, max = 0;
};

// The numeric rows of the generated tables: | `key` | default | unit | [min, max] | meaning |.
std::vector<NumericKey> numericKeys() {
  std::istringstream rows(ffi::toolkit::buildConfigMarkdown() + ffi::vision::visionConfigMarkdown() + ffi::repeat::repeatConfigMarkdown());
  std::vector<NumericKey> keys;
  for (std::string line; std::getline(rows, line);) {
    const auto key_end = line.find('`', 3);
    std::vector<std::string> cells;
    std::istringstream split(line);
    for (std::string cell; std::getline(split, cell, '|');) cells.push_back(cell);
    // cells: "", key, default, unit, range, meaning...
    if (cells.size() < 5) continue;
    const std::string range = cells[4];
    const auto open = range.find('['), comma = range.find(','), close = range.find(']');
    if (open == std::string::npos || comma == std::string::npos || close == std::string::npos) continue;  // an enum, a flag or a path
    keys.push_back({line.substr(3, key_end - 3), std::stod(range.substr(open + 1, comma - open - 1)), std::stod(range.substr(comma + 1, close - comma - 1))});
  }
  return keys;
}

// "repeat.grid.size_m", ".nan" -> "repeat: {grid: {size_m: .nan}}"
std::string nestedYaml(const std::string& key, const std::string& value) {
  std::vector<std::string> parts;
  std::istringstream split(key);
  for (std::string part; std::getline(split, part, '.');) parts.push_back(part);
  std::string yaml = value;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) yaml = "{" + *it + ": " + yaml + "}";
  return yaml.substr(1, yaml.size() - 2);  // the outermost braces: a block mapping at the top
}

struct Probe {
  std::string yaml;
  double value;
};

const std::vector<Probe> kProbes{{"0", 0.0}, {"-1", -1.0}, {".nan", std::nan("")}, {".inf", HUGE_VAL}, {"-.inf", -HUGE_VAL}, {"1e12", 1e12}};

// What the loader of `key`'s command said: "" when accepted, else the message. Anything but a
// ConfigError is a failure of the test (a library's exception leaking through).
std::string load(const std::string& key, const std::string& yaml) {
  const YAML::Node root = YAML::Load(yaml);
  try {
    if (key.rfind("repeat.", 0) == 0) {
      ffi::repeat::repeatConfigFromYaml(root, "sweep.yaml");
    } else {
      ffi::toolkit::mapBuildConfigFromYaml(root, "sweep.yaml");
      if (key.rfind("vision.", 0) == 0) ffi::repeat::repeatConfigFromYaml(root, "sweep.yaml");  // ffi-repeat reads vision: too
    }
  } catch (const ffi::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ConfigSweep, EveryNumericKeyRefusesValuesOutsideItsRangeNamingTheKey) {
  const auto keys = numericKeys();
  ASSERT_GT(keys.size(), 100u) << "the sweep found too few keys: has the row format changed?";
  int refused = 0, accepted = 0;
  for (const NumericKey& k : keys) {
    for (const Probe& p : kProbes) {
      const std::string yaml = nestedYaml(k.key, p.yaml);
      std::string said;
      ASSERT_NO_THROW(said = load(k.key, yaml)) << yaml;
      const bool inside = std::isfinite(p.value) && p.value >= k.min && p.value <= k.max;
      if (inside) {
        // Inside the range: accepted, or refused by a rule between keys, which names this key too.
        if (!said.empty()) {
          EXPECT_NE(said.find(k.key), std::string::npos) << yaml << " was refused without naming the key: " << said;
        }
        ++accepted;
      } else {
        EXPECT_FALSE(said.empty()) << yaml << " (outside [" << k.min << ", " << k.max << "]) was accepted";
        EXPECT_NE(said.find(k.key), std::string::npos) << yaml << ": the refusal does not name the key: " << said;
        ++refused;
      }
    }
  }
  std::printf("[ info ] %zu numeric keys x %zu values: %d refused, %d inside their range\n", keys.size(), kProbes.size(), refused, accepted);
}

// The values the hostile probe of issue 14 found unsafe in ffi-repeat (heap corruption, NaN sent to the
// base, endless candidate sampling, obstacle avoidance off, false arrivals), each refused at load.
TEST(ConfigSweep, TheValuesThatMadeTheRepeatUnsafeAreRefused) {
  const std::vector<std::pair<std::string, std::string>> unsafe{
      {"repeat.candidates.speed", ".nan"},          {"repeat.candidates.max_turn_rate", ".nan"}, {"repeat.candidates.step_s", "0"},
      {"repeat.candidates.horizon_s", "1e12"},      {"repeat.safety.camera_timeout_s", ".nan"},  {"repeat.grid.cell_m", "0"},
      {"repeat.grid.max_range_m", "0"},             {"repeat.grid.size_m", "0"},                 {"repeat.grid.size_m", "-1"},
      {"repeat.grid.size_m", "1e12"},               {"repeat.grid.safety_margin_m", ".nan"},     {"repeat.end.scale_ratio_reached", ".nan"},
      {"repeat.end.confirm_frames", "0"},           {"repeat.end.confirm_frames", "-3"},         {"repeat.tracking.process_noise", "-0.1"},
      {"repeat.tracking.measurement_noise", "-0.1"}, {"repeat.tracking.lost_after_frames", "0"}, {"repeat.candidates.speed", "1e12"},
  };
  for (const auto& [key, value] : unsafe) {
    const std::string said = load(key, nestedYaml(key, value));
    EXPECT_NE(said.find(key), std::string::npos) << key << " = " << value << ": " << (said.empty() ? "accepted" : said);
  }
}

TEST(ConfigSweep, AMisspelledSectionOrAFileThatIsNotAMappingIsRefused) {
  for (const std::string yaml : {"repaet: {speed: 0.3}", "vison: {backend: orb}", "build: {}\nrepeat: {}\nextra: 1", "- a\n- b", "just text"}) {
    const std::string said = load("repeat.x", yaml), said_build = load("build.x", yaml);
    EXPECT_FALSE(said.empty()) << yaml;
    EXPECT_FALSE(said_build.empty()) << yaml;
    EXPECT_NE(said.find("sweep.yaml"), std::string::npos) << said;
  }
  EXPECT_NE(load("repeat.x", "repaet: {speed: 0.3}").find("repaet"), std::string::npos);
  EXPECT_EQ(load("repeat.x", "build: {workers: 1}\nvision: {backend: orb}\nrepeat: {max_duration_s: 10}"), "");  // one file may serve every command
}

// Through the executables: a bad value is a usage error (exit 2) naming the key, before anything is
// opened, moved or written.
TEST(ConfigSweep, TheExecutablesRefuseABadValueWithExit2AndWriteNothing) {
  ffi::test::TempDir dir;
  struct Case {
    std::string yaml, key, command;
  };
  const std::string world = std::string(FFI_SOURCE_DIR) + "/samples/worlds/office.yaml";
  const std::vector<Case> cases{
      {"repeat: {tracking: {lost_after_frames: 0}}", "repeat.tracking.lost_after_frames",
       std::string(FFI_REPEAT_EXE) + " --map " + (dir / "none.ffimap").string() + " --world " + world},
      {"repeat: {candidates: {speed: .nan}}", "repeat.candidates.speed",
       std::string(FFI_REPEAT_EXE) + " --map " + (dir / "none.ffimap").string() + " --world " + world},
      {"repaet: {candidates: {speed: 0.3}}", "repaet", std::string(FFI_REPEAT_EXE) + " --map " + (dir / "none.ffimap").string() + " --world " + world},
      {"build: {keyframes: {max_flow_px: .nan}}", "build.keyframes.max_flow_px",
       std::string(FFI_MAP_EXE) + " build " + (dir / "none.ffisession").string() + " -o " + (dir / "m.ffimap").string()},
      {"vision: {xfeat: {top_k: -5}}", "vision.xfeat.top_k",
       std::string(FFI_MAP_EXE) + " build " + (dir / "none.ffisession").string() + " -o " + (dir / "m.ffimap").string()},
      {"vision: {xfeat: {threads: 0}}", "vision.xfeat.threads",
       std::string(FFI_MAP_EXE) + " build " + (dir / "none.ffisession").string() + " -o " + (dir / "m.ffimap").string()},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto config = dir / ("bad" + std::to_string(i) + ".yaml");
    std::ofstream(config) << cases[i].yaml << "\n";
    const auto out = dir / ("out" + std::to_string(i));
    const auto r = ffi::test::runCommand(cases[i].command + " --config " + config.string() + (cases[i].command.find("ffi-repeat") != std::string::npos ? " -o " + out.string() : ""),
                                         dir.path());
    EXPECT_EQ(r.exit_code, 2) << cases[i].yaml << ": " << r.err;
    EXPECT_NE(r.err.find(cases[i].key), std::string::npos) << cases[i].yaml << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << "ffi-repeat wrote " << out << " for a refused configuration";
    EXPECT_FALSE(std::filesystem::exists(dir / "m.ffimap")) << "ffi-map build wrote a map for a refused configuration";
  }
}
