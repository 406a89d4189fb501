#pragma once
// What ffi-bench runs (issue 12): a matrix file (YAML, samples/bench/core.yaml) names the routes (a world
// and how its route is taught), the cells (a route repeated in a scenario, optionally from an offset
// start), the methods (a name and a repeat configuration file) and the seeds; every cell is repeated
// with every method and every seed. `quick:` names the subset `ffi-bench run --quick` takes.
//
//   routes:
//     office: {world: ../worlds/office.yaml, teach_scenario: static, camera_rate_hz: 10}
//   cells:
//     - {name: office_static, route: office, scenario: static}
//     - {name: office_offset, route: office, scenario: static, start_offset: [0.5, 10]}
//     - {name: office_soak, route: office, scenario: people, start_offset_range: [0.3, 8], agent_delay_max_s: 20}
//   methods:
//     - {name: ffi_vtr}                                        # the defaults
//     - {name: odometry_replay, config: odometry_replay.yaml}  # relative to the matrix file
//   seeds: [1, 2, 3]
//   quick: {cells: [office_static], methods: [ffi_vtr], seeds: [1]}

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ffi::toolkit::bench {

struct RouteSpec {
  std::string name;
  std::filesystem::path world;       // absolute (resolved against the matrix file's folder)
  std::string teach_scenario = "static";
  std::optional<std::array<int, 2>> path_part;  // teach only waypoints FIRST..LAST (ffi-teach --path-part)
  double camera_rate_hz = 10.0;      // Hz: the teach's camera rate (ffi-teach --camera-rate)
  // The teach's simulator seed: never one of the repeat seeds (loadBenchMatrix refuses it), or teach and
  // repeat share their noise (odometry, slip, image noise) and odometry replay repeats the teach exactly.
  unsigned teach_seed = 1000;
};

struct CellSpec {
  std::string name;   // a column of the table, e.g. campus_path1_dynamic
  std::string route;  // a key of `routes`
  std::string scenario = "static";
  std::optional<std::array<double, 2>> start_offset;  // lateral m, heading deg (ffi-repeat --start-offset)
  // Soak runs: a start offset drawn for each seed, lateral uniform in [-R0, R0] m and heading in
  // [-R1, R1] degrees (instead of a fixed start_offset; the drawn offset is stored with the run).
  std::optional<std::array<double, 2>> start_offset_range;
  // s, 0 to 3600: every agent starts up to this late, drawn from the seed (ffi-repeat --agent-delay).
  double agent_delay_max_s = 0.0;
  double max_duration_s = 600.0;  // s: a repeat is given up after this long
};

// The start offset of one run of a cell: its start_offset, or the draw from start_offset_range for this
// seed (the same on every platform), or none.
std::optional<std::array<double, 2>> startOffsetOf(const CellSpec& cell, unsigned seed);

struct MethodSpec {
  std::string name;                 // a row of the table
  std::filesystem::path config;     // a repeat YAML (absolute), empty: ffi-repeat's defaults
};

struct BenchMatrix {
  std::filesystem::path file;
  std::vector<RouteSpec> routes;
  std::vector<CellSpec> cells;
  std::vector<MethodSpec> methods;
  std::vector<unsigned> seeds;
  std::vector<std::string> quick_cells, quick_methods;
  std::vector<unsigned> quick_seeds;

  const RouteSpec& route(const std::string& name) const;
  // The subset named by `quick:` (the whole matrix when it has none).
  BenchMatrix quick() const;
  // Only the named cells / methods (empty: all); throws std::invalid_argument for an unknown name.
  BenchMatrix only(const std::vector<std::string>& cells, const std::vector<std::string>& methods) const;
};

// Reads and checks a matrix file: unknown keys, missing fields, a cell naming an unknown route, a
// method config or world that does not exist, duplicate names or seeds, a name that is not a folder name
// (letters, digits, _ - .), no seeds are config::ConfigError naming the file and the key. A method's
// results are keyed by its name: after editing its configuration file, rename it (or remove its lines).
BenchMatrix loadBenchMatrix(const std::filesystem::path& file);

}  // namespace ffi::toolkit::bench
