// ffi-bench's parts without running anything: the matrix file (every mistake named by file and key),
// the results file (typed, versioned, a damaged line reported and skipped, never fatal) and the tables
// (mean and sample standard deviation against hand computation).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "bench_matrix.hpp"
#include "bench_result.hpp"
#include "bench_runner.hpp"
#include "bench_table.hpp"
#include "ffi/repeat/cycle_record.hpp"
#include "ffi/config/yaml_section.hpp"
#include "temp_dir.hpp"

using namespace ffi::toolkit::bench;

namespace {

const std::string kWorld = std::string(FFI_SOURCE_DIR) + "/samples/worlds/office.yaml";

std::filesystem::path writeMatrix(const ffi::test::TempDir& dir, const std::string& text) {
  const auto file = dir.path() / "matrix.yaml";
  std::ofstream(file) << text;
  return file;
}

std::string goodMatrix() {
  return "routes:\n  office: {world: " + kWorld + ", path_part: [0, 1]}\n"
         "cells:\n  - {name: a, route: office, scenario: static}\n  - {name: b, route: office, scenario: people, start_offset: [0.5, 10]}\n"
         "methods:\n  - {name: ffi_vtr}\n  - {name: other}\n"
         "seeds: [1, 2, 3]\nquick: {cells: [b], methods: [other], seeds: [2]}\n";
}

std::string loadError(const ffi::test::TempDir& dir, const std::string& text) {
  try {
    loadBenchMatrix(writeMatrix(dir, text));
  } catch (const ffi::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

RunResult run(const std::string& cell, const std::string& method, unsigned seed, double end, double lateral, bool arrived = true) {
  RunResult r;
  r.cell = cell;
  r.method = method;
  r.seed = seed;
  r.route = "office";
  r.world = "office.yaml";
  r.scenario = "static";
  r.status = arrived ? "arrived" : "timed out";
  r.arrived = arrived;
  if (!arrived) r.why_not = "no time left";
  r.min_clearance_m = end / 10.0;
  r.end_point_distance_m = end;
  r.lateral_rmse_m = lateral;
  r.duration_ratio = 1.1;
  r.safety_stops_by_reason = {{"blocked", 2}};
  r.taught_path = {{0, 0}, {1, 0}};
  r.trajectory = {{0, 0}, {1, 0.1}};
  r.wall_s = 60.0 * seed;  // seed 1: one minute, seed 2: two
  return r;
}

}  // namespace

TEST(BenchMatrix, AGoodMatrixLoadsWithItsQuickSubsetAndFilters) {
  ffi::test::TempDir dir;
  const auto m = loadBenchMatrix(writeMatrix(dir, goodMatrix()));
  ASSERT_EQ(m.cells.size(), 2u);
  EXPECT_EQ(m.cells[1].scenario, "people");
  ASSERT_TRUE(m.cells[1].start_offset);
  EXPECT_DOUBLE_EQ((*m.cells[1].start_offset)[1], 10.0);
  ASSERT_TRUE(m.route("office").path_part);
  EXPECT_EQ(m.route("office").teach_seed, 1000u);  // not a repeat seed
  EXPECT_EQ(m.seeds, (std::vector<unsigned>{1, 2, 3}));
  const auto q = m.quick();
  ASSERT_EQ(q.cells.size(), 1u);
  EXPECT_EQ(q.cells[0].name, "b");
  ASSERT_EQ(q.methods.size(), 1u);
  EXPECT_EQ(q.methods[0].name, "other");
  EXPECT_EQ(q.seeds, (std::vector<unsigned>{2}));
  EXPECT_EQ(m.only({"a"}, {}).cells.size(), 1u);
  EXPECT_THROW(m.only({"nope"}, {}), std::invalid_argument);
}

TEST(BenchMatrix, EveryMistakeIsRefusedNamingTheKey) {
  ffi::test::TempDir dir;
  const auto mutate = [&](const std::string& from, const std::string& to) {
    std::string text = goodMatrix();
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  EXPECT_NE(loadError(dir, mutate("seeds: [1, 2, 3]", "seeds: [1, 2, 3]\nsedes: [4]")).find("sedes"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("route: office, scenario: static", "route: offce, scenario: static")).find("cells[0].route"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("path_part: [0, 1]", "path_part: [0, 1], teach_seed: 2")).find("teach_seed"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate(kWorld, "/no/such/world.yaml")).find("routes.office.world"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("{name: other}", "{name: other, config: missing.yaml}")).find("methods[1].config"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("{name: other}", "{name: ffi_vtr}")).find("appears twice"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("seeds: [1, 2, 3]", "seeds: []")).find("seeds"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("start_offset: [0.5, 10]", "start_offset: [0.5, .nan]")).find("start_offset"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("cells: [b]", "cells: [c]")).find("quick"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("path_part: [0, 1]", "path_part: [3, 1]")).find("path_part"), std::string::npos);
  // Seeds twice would run and record the same run twice; names become folder names.
  EXPECT_NE(loadError(dir, mutate("seeds: [1, 2, 3]", "seeds: [1, 2, 2]")).find("'2' appears twice"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("seeds: [2]}", "seeds: [2, 2]}")).find("quick.seeds"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("{name: other}", "{name: ../other}")).find("not a name"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("{name: a,", "{name: /tmp/a,")).find("cells[0].name"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("start_offset: [0.5, 10]", "start_offset: [0.5, 10], start_offset_range: [0.3, 8]")).find("not both"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("start_offset: [0.5, 10]", "start_offset_range: [-0.3, 8]")).find("cells[1].start_offset_range"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("start_offset: [0.5, 10]", "start_offset_range: [0.3, .nan]")).find("start_offset_range"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("start_offset: [0.5, 10]", "agent_delay_max_s: .inf")).find("cells[1].agent_delay_max_s"), std::string::npos);
  EXPECT_NE(loadError(dir, mutate("start_offset: [0.5, 10]", "agent_delay_max_s: -1")).find("agent_delay_max_s"), std::string::npos);
  const auto m = loadBenchMatrix(writeMatrix(dir, goodMatrix()));
  EXPECT_THROW(m.only({"a", "a"}, {}), std::invalid_argument);
}

// Soak cells draw a start offset per seed: within the range, rounded, the same for the same seed, and
// different across seeds; a fixed start_offset is used as given, and a cell with neither has none.
TEST(BenchMatrix, ASoakCellDrawsItsStartOffsetFromTheSeed) {
  ffi::test::TempDir dir;
  std::string text = goodMatrix();
  text.replace(text.find("start_offset: [0.5, 10]"), 23, "start_offset_range: [0.3, 8], agent_delay_max_s: 8");
  const auto m = loadBenchMatrix(writeMatrix(dir, text));
  const CellSpec& soak = m.cells[1];
  EXPECT_DOUBLE_EQ(soak.agent_delay_max_s, 8.0);
  EXPECT_FALSE(startOffsetOf(m.cells[0], 1));
  std::set<double> laterals;
  bool both_signs[2] = {false, false};
  for (unsigned seed = 1; seed <= 50; ++seed) {
    const auto o = startOffsetOf(soak, seed);
    ASSERT_TRUE(o);
    ASSERT_LE(std::abs((*o)[0]), 0.3);
    ASSERT_LE(std::abs((*o)[1]), 8.0);
    EXPECT_NEAR((*o)[0] * 1000.0, std::round((*o)[0] * 1000.0), 1e-6);  // whole millimetres
    laterals.insert((*o)[0]);
    both_signs[(*o)[1] > 0] = true;
    EXPECT_EQ(*o, *startOffsetOf(soak, seed));
  }
  EXPECT_GT(laterals.size(), 40u);
  EXPECT_TRUE(both_signs[0] && both_signs[1]);
  CellSpec fixed;
  fixed.start_offset = std::array<double, 2>{0.5, 10};
  EXPECT_EQ(*startOffsetOf(fixed, 3), (std::array<double, 2>{0.5, 10}));
}

// A resumed benchmark must not mix runs of a cell as it was with runs of the cell as edited: the soak's
// cells draw their start offsets from the seed, so an edited range changes every run's start.
TEST(BenchRunner, ACellEditedSinceItsRunsWereRecordedIsNamedWithWhatChanged) {
  ffi::test::TempDir dir;
  std::string text = goodMatrix();
  text.replace(text.find("start_offset: [0.5, 10]"), 23, "start_offset_range: [0.3, 8], agent_delay_max_s: 8");
  const auto m = loadBenchMatrix(writeMatrix(dir, text));
  const RouteSpec& route = m.route("office");
  RunResult recorded = run("b", "ffi_vtr", 2, 0.1, 0.05);
  recorded.scenario = "people";
  recorded.start_offset = startOffsetOf(m.cells[1], 2);
  recorded.agent_delay_max_s = 8.0;
  EXPECT_EQ(cellChange(recorded, m.cells[1], route), "");
  // Each change is named with the recorded value and the matrix's.
  CellSpec wider = m.cells[1];
  wider.start_offset_range = std::array<double, 2>{0.5, 8};
  EXPECT_NE(cellChange(recorded, wider, route).find("start offset ["), std::string::npos) << cellChange(recorded, wider, route);
  CellSpec fixed = m.cells[1];
  fixed.start_offset_range.reset();
  EXPECT_NE(cellChange(recorded, fixed, route).find("-> none"), std::string::npos) << cellChange(recorded, fixed, route);
  CellSpec later = m.cells[1];
  later.agent_delay_max_s = 20.0;
  EXPECT_EQ(cellChange(recorded, later, route), "agent delay 8 s -> 20 s");
  CellSpec other_scenario = m.cells[1];
  other_scenario.scenario = "static";
  EXPECT_EQ(cellChange(recorded, other_scenario, route), "scenario people -> static");
  RouteSpec other_world = route;
  other_world.world = "/elsewhere/campus_path1.yaml";
  EXPECT_EQ(cellChange(recorded, m.cells[1], other_world), "world office.yaml -> campus_path1.yaml");
  // A run recorded without an offset (an older line, or a cell that had none) against one that has one.
  recorded.start_offset.reset();
  EXPECT_NE(cellChange(recorded, m.cells[1], route).find("start offset none -> ["), std::string::npos);
  EXPECT_EQ(cellChange(run("a", "ffi_vtr", 1, 0.1, 0.05), m.cells[0], route), "");
  // ffi-bench run refuses to resume such a file before it runs anything, cell a's runs included (the
  // tools here do not exist: running would fail otherwise).
  RunResult stale = run("b", "ffi_vtr", 1, 0.1, 0.05);
  stale.scenario = "people";
  stale.start_offset = std::array<double, 2>{0.1, 1.0};
  stale.agent_delay_max_s = 8.0;
  const auto results = dir.path() / "results.jsonl";
  appendResult(results, stale);
  RunnerOptions options;
  options.results = results;
  options.work_dir = dir.path() / "work";
  try {
    runMatrix(m, BenchTools{"/nonexistent/ffi-teach", "/nonexistent/ffi-map", "/nonexistent/ffi-repeat"}, options,
              [](const std::string&) {});
    ADD_FAILURE() << "resumed a cell edited since";
  } catch (const ffi::config::ConfigError& e) {  // bad input: ffi-bench exits 2
    EXPECT_NE(std::string(e.what()).find("b/ffi_vtr/1 was recorded before cell b changed (start offset [0.1 m, 1 deg] -> ["), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("new name"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(options.work_dir)) << "ran something before refusing";
}

TEST(BenchResults, RoundTripAndADamagedOrForeignLineIsReportedNotFatal) {
  ffi::test::TempDir dir;
  const auto file = dir.path() / "sub" / "results.jsonl";
  EXPECT_TRUE(readResults(file).runs.empty());  // absent: empty
  appendResult(file, run("a", "ffi_vtr", 1, 0.2, 0.05));
  appendResult(file, run("a", "ffi_vtr", 2, 0.4, 0.07));
  {
    std::ofstream out(file, std::ios::app);
    out << "{\"version\": 99, \"cell\": \"a\"}\n";
    out << "{\"version\": 1, \"cell\": \"a\", \"meth";  // a run cut short mid-line
  }
  const auto read = readResults(file);
  ASSERT_EQ(read.runs.size(), 2u);
  EXPECT_EQ(read.runs[1].key(), "a/ffi_vtr/2");
  EXPECT_DOUBLE_EQ(read.runs[1].end_point_distance_m, 0.4);
  EXPECT_EQ(read.runs[1].safety_stops_by_reason.at("blocked"), 2);
  ASSERT_EQ(read.problems.size(), 2u);
  EXPECT_NE(read.problems[0].find("line 3: version 99"), std::string::npos) << read.problems[0];
  EXPECT_NE(read.problems[1].find("line 4"), std::string::npos) << read.problems[1];
  // The next run appended after the cut-short line starts a line of its own and is read back.
  appendResult(file, run("a", "ffi_vtr", 3, 0.6, 0.09));
  const auto after = readResults(file);
  ASSERT_EQ(after.runs.size(), 3u);
  EXPECT_EQ(after.runs[2].key(), "a/ffi_vtr/3");
  EXPECT_EQ(after.problems.size(), 2u);
  // A soak run's start offset and agent delay are stored; lines without them (earlier runs) still read.
  RunResult soak = run("s", "m", 4, 0.1, 0.1);
  soak.start_offset = std::array<double, 2>{-0.123, 4.5};
  soak.agent_delay_max_s = 8.0;
  const auto back = runResultFromJson(toJson(soak));
  ASSERT_TRUE(back.start_offset);
  EXPECT_EQ(*back.start_offset, (std::array<double, 2>{-0.123, 4.5}));
  EXPECT_DOUBLE_EQ(back.agent_delay_max_s, 8.0);
  EXPECT_FALSE(toJson(run("a", "m", 1, 0.1, 0.1)).contains("start_offset"));
  auto j = toJson(run("a", "m", 1, 0.1, 0.1));
  j.erase("lateral_rmse_m");
  try {
    runResultFromJson(j);
    FAIL() << "a line without lateral_rmse_m was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lateral_rmse_m"), std::string::npos);
  }
}

TEST(BenchResults, DecimateKeepsPointsAStepApartAndBothEnds) {
  const auto d = decimate({{0, 0}, {0.1, 0}, {0.3, 0}, {0.35, 0}, {0.6, 0}, {0.62, 0}}, 0.25);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_DOUBLE_EQ(d[1][0], 0.3);
  EXPECT_DOUBLE_EQ(d[2][0], 0.6);
  EXPECT_DOUBLE_EQ(d[3][0], 0.62);
  EXPECT_TRUE(decimate({}, 0.25).empty());
}

TEST(BenchTable, MeanAndSampleStandardDeviationOverSeedsInTheMatrixOrder) {
  std::vector<RunResult> runs{run("b", "ffi_vtr", 1, 0.1, 0.02), run("a", "ffi_vtr", 1, 0.2, 0.05), run("a", "ffi_vtr", 2, 0.4, 0.07),
                              run("a", "replay", 1, 3.0, 0.5, false)};
  // a / ffi_vtr: mean 0.3, sample std sqrt(((0.1)^2 + (0.1)^2) / 1) = 0.1414.
  std::vector<const RunResult*> sel{&runs[1], &runs[2]};
  const CellStats s = cellStats(sel);
  EXPECT_EQ(s.runs, 2);
  EXPECT_EQ(s.arrived, 2);
  EXPECT_EQ(s.reached, 2);
  EXPECT_NEAR(s.end_mean, 0.3, 1e-12);
  EXPECT_NEAR(s.end_std, std::sqrt(0.02), 1e-12);
  EXPECT_NEAR(s.lateral_mean, 0.06, 1e-12);
  EXPECT_NEAR(s.min_clearance_m, 0.02, 1e-12);
  EXPECT_EQ(s.safety_stops.at("blocked"), 4);
  const auto layout = layoutOf(runs, {{"a", "b"}, {"replay", "ffi_vtr"}});
  EXPECT_EQ(layout.cells, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(layout.methods, (std::vector<std::string>{"replay", "ffi_vtr"}));
  const std::string md = markdownTables(runs, layout);
  EXPECT_NE(md.find("| ffi_vtr | 0.30 +- 0.14 | 0.10 +- 0.00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| replay | 3.00 +- 0.00 (0/1 arrived) | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| ffi_vtr | 2/2 (2) | 1/1 (1) |"), std::string::npos) << md;
  // Safety stops summed by reason, the smallest clearance, and the run that did not arrive with its reason.
  EXPECT_NE(md.find("| ffi_vtr | blocked 4 | blocked 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("**Runs that did not arrive** (1 of 4)"), std::string::npos) << md;
  // What the runs cost: minutes per cell, per method and for the table (a: 1 + 2 min, b: 1, replay: 1).
  EXPECT_NEAR(s.wall_s, 180.0, 1e-9);
  EXPECT_NE(md.find("| ffi_vtr | 3.0 | 1.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("Run time per method (all cells): replay 1.0 min, ffi_vtr 4.0 min; all 4 runs: 5.0 min (0.08 h)."), std::string::npos) << md;
  EXPECT_NE(md.find("- a / replay / seed 1: no time left; stopped 3.00 m from the end"), std::string::npos) << md;
  // A declared arrival 3 m off is arrived, not reached.
  std::vector<RunResult> far{run("a", "m", 1, 3.0, 0.5, true)};
  EXPECT_EQ(cellStats({&far[0]}).reached, 0);
  ffi::test::TempDir dir;
  const auto figures = drawFigures(runs, layout, dir.path());
  ASSERT_EQ(figures.size(), 3u);  // the end-point figure and one trajectory figure per cell
  for (const auto& f : figures) EXPECT_GT(std::filesystem::file_size(f), 1000u) << f;
}

// What ffi-bench reads of one ffi-repeat run: summary.json with typed fields, the trajectory and the last
// stop from telemetry.jsonl; a damaged or edited summary names the file and the field.
TEST(BenchResults, ARepeatRunIsReadTypedAndADamagedSummaryIsNamed) {
  ffi::test::TempDir dir;
  const auto write = [&](const nlohmann::json& summary) { std::ofstream(dir.path() / "summary.json") << summary.dump(); };
  nlohmann::json summary{{"status", "stopped"}, {"end_point_distance_m", 1.25}, {"min_clearance_m", 0.4}, {"lateral_rmse_m", 0.1},
                         {"collisions", 0}, {"frames", 120}, {"frames_dropped", 3}, {"safety_stops_by_reason", {{"blocked", 2}}},
                         {"tracking_within_2_keyframes", 0.97}};
  write(summary);
  {
    std::ofstream telemetry(dir.path() / "telemetry.jsonl");
    for (int i = 0; i < 3; ++i) {
      ffi::repeat::CycleRecord record;
      record.t = i * 0.1;
      record.frame = i;
      record.decision = i == 2 ? ffi::repeat::Decision::Stop : ffi::repeat::Decision::Drive;
      if (i == 2) {
        record.stop_reason = ffi::repeat::StopReason::Blocked;
        record.stop_detail = "a person ahead";
      }
      record.ground_truth = ffi::repeat::GroundTruthSample{};
      record.ground_truth->x = i * 0.5;
      telemetry << ffi::repeat::toJson(record).dump() << "\n";
    }
  }
  const auto r = readRepeatRun(dir.path());
  EXPECT_FALSE(r.arrived);
  EXPECT_DOUBLE_EQ(r.end_point_distance_m, 1.25);
  EXPECT_EQ(r.frames, 120);
  EXPECT_EQ(r.frames_dropped, 3);
  EXPECT_EQ(r.safety_stops_by_reason.at("blocked"), 2);
  ASSERT_TRUE(r.tracking_within_2_keyframes);
  EXPECT_DOUBLE_EQ(*r.tracking_within_2_keyframes, 0.97);
  EXPECT_EQ(r.trajectory.size(), 3u);
  EXPECT_NE(r.why_not.find("last stop blocked: a person ahead"), std::string::npos) << r.why_not;

  const auto errorOf = [&](const nlohmann::json& bad) -> std::string {
    write(bad);
    try {
      readRepeatRun(dir.path());
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  };
  for (const auto& [field, value] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"collisions", 2.5}, {"frames", 1e55}, {"frames_dropped", -1.5}, {"end_point_distance_m", "far"}, {"safety_stops_by_reason", {{"blocked", 0.5}}}}) {
    auto bad = summary;
    bad[field] = value;
    const auto error = errorOf(bad);
    EXPECT_NE(error.find(field), std::string::npos) << field << ": " << error;
    EXPECT_NE(error.find("summary.json"), std::string::npos) << error;
  }
  auto unmeasured = summary;
  unmeasured.erase("min_clearance_m");
  EXPECT_NE(errorOf(unmeasured).find("min_clearance_m"), std::string::npos);
  std::ofstream(dir.path() / "summary.json") << "{\"status\": \"arr";  // cut short
  try {
    readRepeatRun(dir.path());
    FAIL() << "a cut-short summary was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos) << e.what();
  }
}
