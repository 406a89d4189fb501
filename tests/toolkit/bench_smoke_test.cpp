// ffi-bench through the real executables on one tiny cell (the office's first 6.5 m leg, ORB, two
// methods, one seed): it teaches, maps and repeats, writes one JSON line per run with the metrics of
// the summary and the true trajectory, skips finished runs when run again, and draws the table.
#include <gtest/gtest.h>

#include <fstream>

#include "bench_result.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

TEST(BenchSmoke, OneTinyCellRunsResumesAndTabulates) {
  ffi::test::TempDir dir;
  const std::string source = FFI_SOURCE_DIR;
  std::ofstream(dir / "tiny.yaml") << "routes:\n  leg: {world: " << source << "/samples/worlds/office.yaml, path_part: [0, 1]}\n"
                                   << "cells:\n  - {name: leg_static, route: leg, scenario: static, max_duration_s: 120}\n"
                                   << "methods:\n  - {name: ffi_vtr}\n  - {name: odometry_replay, config: " << source
                                   << "/samples/bench/odometry_replay.yaml}\nseeds: [1]\n";
  const std::string bench = FFI_BENCH_EXE;
  const std::string run = bench + " run " + (dir / "tiny.yaml").string() + " --features orb --results " + (dir / "results.jsonl").string() +
                          " --work " + (dir / "work").string();
  const auto first = ffi::test::runCommand(run, dir.path());
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  std::printf("%s", first.out.c_str());
  const auto results = ffi::toolkit::bench::readResults(dir / "results.jsonl");
  EXPECT_TRUE(results.problems.empty());
  ASSERT_EQ(results.runs.size(), 2u);
  for (const auto& r : results.runs) {
    EXPECT_TRUE(r.arrived) << r.key() << ": " << r.why_not;
    EXPECT_EQ(r.collisions, 0) << r.key();
    EXPECT_LT(r.end_point_distance_m, 0.5) << r.key();
    EXPECT_LT(r.lateral_rmse_m, 0.3) << r.key();
    EXPECT_GT(r.duration_s, 5.0) << r.key();
    EXPECT_GE(r.taught_path.size(), 6u) << r.key();    // the keyframes of 6.5 m (one every 0.5 to 1 m)
    EXPECT_GT(r.trajectory.size(), 20u) << r.key();    // 6.5 m at 0.25 m steps
  }
  EXPECT_EQ(results.runs[1].arrival, "odometry");  // the replay arrives by odometry, and says so
  // Run again: nothing is rerun.
  const auto second = ffi::test::runCommand(run, dir.path());
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_NE(second.out.find("0 runs done, 2 already"), std::string::npos) << second.out;
  EXPECT_EQ(ffi::toolkit::bench::readResults(dir / "results.jsonl").runs.size(), 2u);
  // The table and the figures from the results alone.
  const auto table = ffi::test::runCommand(bench + " table --results " + (dir / "results.jsonl").string() + " --matrix " +
                                               (dir / "tiny.yaml").string() + " -o " + (dir / "table").string(),
                                           dir.path());
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("| odometry_replay |"), std::string::npos) << table.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "table" / "table.md"));
  EXPECT_TRUE(std::filesystem::exists(dir / "table" / "end_point_distance.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "table" / "trajectories_leg_static.png"));
  // A bad matrix is bad input (exit 2), naming the key.
  std::ofstream(dir / "bad.yaml") << "routes: {}\n";
  const auto bad = ffi::test::runCommand(bench + " run " + (dir / "bad.yaml").string(), dir.path());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("routes"), std::string::npos) << bad.err;
}
