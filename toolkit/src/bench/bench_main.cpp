// ffi-bench: the closed-loop benchmark of ffi-vtr against baselines (docs/benchmarks.md, issue 12).
//   ffi-bench run MATRIX.yaml [--quick] [--cells A,B] [--methods M,N] [--results FILE] [--work DIR]
//   ffi-bench table [--results FILE] [--matrix MATRIX.yaml] [-o DIR] [--json]
// `run` teaches, maps and repeats every cell x method x seed in the simulator through ffi-teach, ffi-map
// and ffi-repeat, appending one JSON line per finished run (resumable: finished runs are skipped);
// `table` writes the tables (markdown) and figures (PNG) from the results file alone.
// Exit status: 0 done, 2 bad input (matrix, results, options), 3 a tool failed.
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>

#include "bench_matrix.hpp"
#include "bench_result.hpp"
#include "bench_runner.hpp"
#include "bench_table.hpp"
#include "ffi/config/yaml_section.hpp"

namespace fs = std::filesystem;
using namespace ffi::toolkit::bench;

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitToolFailed = 3;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ffi-bench: closed-loop benchmark of ffi-vtr against baselines in the simulator (docs/benchmarks.md)"};
  app.require_subcommand(1);

  std::string matrix_file, results = "docs/benchmarks/results.jsonl", work = "bench-work", features, note, tools_dir;
  std::vector<std::string> cells, methods;
  bool quick = false;
  auto* run = app.add_subcommand("run", "teach, map and repeat every cell x method x seed; one JSON line per finished run (finished runs are skipped)");
  run->add_option("matrix", matrix_file, "matrix file (samples/bench/core.yaml)")->required()->check(CLI::ExistingFile);
  run->add_flag("--quick", quick, "only the matrix's quick: subset");
  run->add_option("--cells", cells, "only these cells (comma-separated)")->delimiter(',');
  run->add_option("--methods", methods, "only these methods (comma-separated)")->delimiter(',');
  run->add_option("--results", results, "results file (appended)")->capture_default_str();
  run->add_option("--work", work, "work folder: teach sessions, maps, per-run telemetry")->capture_default_str();
  run->add_option("--features", features, "ffi-map build --features (default: XFeat where its model is found)");
  run->add_option("--note", note, "free text stored with every run, e.g. \"2 cores, idle\"");
  run->add_option("--tools-dir", tools_dir, "folder with ffi-teach, ffi-map, ffi-repeat (default: beside ffi-bench, else the build tree)");

  std::string table_results = "docs/benchmarks/results.jsonl", table_matrix, out_dir = "docs/benchmarks";
  bool json = false;
  auto* table = app.add_subcommand("table", "tables (markdown) and figures (PNG) from a results file");
  table->add_option("--results", table_results, "results file")->capture_default_str();
  table->add_option("--matrix", table_matrix, "matrix file: its cell and method order for the columns and rows")->check(CLI::ExistingFile);
  table->add_option("-o,--out", out_dir, "folder for table.md and the figures")->capture_default_str();
  table->add_flag("--json", json, "print the statistics per cell and method as JSON instead of markdown");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  if (run->parsed()) {
    BenchMatrix matrix;
    BenchTools tools;
    try {
      matrix = loadBenchMatrix(matrix_file);
      if (quick) matrix = matrix.quick();
      matrix = matrix.only(cells, methods);
      tools = BenchTools::find(tools_dir);
    } catch (const std::exception& e) {
      std::cerr << "ffi-bench: " << e.what() << "\n";
      return kExitBadInput;
    }
    RunnerOptions options;
    options.work_dir = work;
    options.results = results;
    options.features = features;
    options.host_note = note;
    std::cout << "ffi-bench: " << matrix.cells.size() << " cells x " << matrix.methods.size() << " methods x " << matrix.seeds.size()
              << " seeds; results in " << results << ", work in " << work << "\n";
    try {
      const auto s = runMatrix(matrix, tools, options, [](const std::string& line) { std::cout << line << "\n" << std::flush; });
      std::cout << "ffi-bench: " << s.ran << " runs done, " << s.skipped << " already in " << results << " (of " << s.planned
                << "); tables: ffi-bench table --results " << results << " --matrix " << matrix_file << "\n";
    } catch (const ffi::config::ConfigError& e) {
      std::cerr << "ffi-bench: " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "ffi-bench: " << e.what() << "\n";
      return kExitToolFailed;
    }
    return 0;
  }

  const ResultsFile file = readResults(table_results);
  for (const auto& p : file.problems) std::cerr << "ffi-bench: warning: " << table_results << ": " << p << " (skipped)\n";
  if (file.runs.empty()) {
    std::cerr << "ffi-bench: no runs in " << table_results << ": run `ffi-bench run MATRIX` first\n";
    return kExitBadInput;
  }
  TableLayout preferred;
  if (!table_matrix.empty()) {
    try {
      const auto matrix = loadBenchMatrix(table_matrix);
      for (const auto& c : matrix.cells) preferred.cells.push_back(c.name);
      for (const auto& m : matrix.methods) preferred.methods.push_back(m.name);
    } catch (const std::exception& e) {
      std::cerr << "ffi-bench: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  const TableLayout layout = layoutOf(file.runs, preferred);
  if (json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& c : layout.cells) {
      for (const auto& m : layout.methods) {
        std::vector<const RunResult*> sel;
        for (const auto& r : file.runs) {
          if (r.cell == c && r.method == m) sel.push_back(&r);
        }
        if (sel.empty()) continue;
        const CellStats s = cellStats(sel);
        out.push_back({{"cell", c}, {"method", m}, {"runs", s.runs}, {"arrived", s.arrived}, {"reached", s.reached}, {"collisions", s.collisions},
                       {"end_point_distance_m", {{"mean", s.end_mean}, {"std", s.end_std}}},
                       {"lateral_rmse_m", {{"mean", s.lateral_mean}, {"std", s.lateral_std}}},
                       {"duration_ratio_mean", s.duration_ratio_mean}, {"decisions_per_s_mean", s.decisions_per_s_mean},
                       {"wall_s", s.wall_s}});
      }
    }
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  }
  const std::string md = markdownTables(file.runs, layout);
  try {
    fs::create_directories(out_dir);
    std::ofstream(fs::path(out_dir) / "table.md") << md;
    const auto figures = drawFigures(file.runs, layout, out_dir);
    std::cout << md;
    std::cerr << "wrote " << (fs::path(out_dir) / "table.md").string();
    for (const auto& f : figures) std::cerr << ", " << f.filename().string();
    std::cerr << "\n";
  } catch (const std::exception& e) {
    std::cerr << "ffi-bench: " << e.what() << "\n";
    return kExitBadInput;
  }
  return 0;
}
