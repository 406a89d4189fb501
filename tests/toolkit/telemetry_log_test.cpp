// Reading and summarising ffi-repeat telemetry, and `ffi-map telemetry` on good, cut-short and bad logs.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <fstream>

#include "ffi/repeat/cycle_record.hpp"
#include "ffi/toolkit/telemetry_log.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

using ffi::test::runCommand;
using ffi::test::TempDir;
using namespace ffi::toolkit;

namespace {

// A run of `frames` frames at 10 Hz: tracking keyframes 0, 0, 1, 1, ...; frame k takes k+1 ms in total;
// frames 5 and 6 are a "tracking lost" stop and the log ends with a camera-stale cycle.
std::string telemetryText(int frames) {
  std::string text;
  for (int k = 0; k < frames; ++k) {
    ffi::repeat::CycleRecord r;
    r.t = 0.1 * k;
    r.frame = k;
    r.frames_dropped = k / 4;
    r.tracked = static_cast<std::size_t>(k / 2);
    r.state = k == 5 || k == 6 ? ffi::repeat::TrackingState::Lost : ffi::repeat::TrackingState::Tracking;
    r.matched = {{r.tracked, 100 + k, 1.0}, {r.tracked + 1, 10, std::nullopt}};
    r.event = k % 3;
    r.timings_ms.extract = 1.0;
    r.timings_ms.total = k + 1.0;
    if (k == 5 || k == 6) {
      r.decision = ffi::repeat::Decision::Stop;
      r.stop_reason = ffi::repeat::StopReason::TrackingLost;
      r.stop_detail = "no keyframe near the tracked position matches; searching";
    } else {
      r.decision = ffi::repeat::Decision::Drive;
    }
    text += ffi::repeat::toJson(r).dump() + "\n";
  }
  ffi::repeat::CycleRecord stale;
  stale.t = 0.1 * frames;
  stale.frames_dropped = frames / 4;
  stale.stop_reason = ffi::repeat::StopReason::CameraStale;
  text += ffi::repeat::toJson(stale).dump() + "\n";
  return text;
}

}  // namespace

TEST(TelemetryLog, SummaryCountsStatesStopsAndTimings) {
  TempDir dir;
  std::ofstream(dir / "telemetry.jsonl") << telemetryText(20);
  const auto log = readTelemetryLog(dir.path());  // the folder finds its telemetry.jsonl
  ASSERT_EQ(log.records.size(), 21u);
  EXPECT_TRUE(log.warnings.empty());
  const auto s = summarizeTelemetry(log.records);
  EXPECT_EQ(s.frames, 20);
  EXPECT_EQ(s.records, 21);
  EXPECT_NEAR(s.duration_s, 2.0, 1e-9);
  EXPECT_EQ(s.states.at("lost"), 2);
  EXPECT_EQ(s.states.at("tracking"), 18);
  EXPECT_EQ(s.decisions.at("stop"), 3);
  EXPECT_EQ(s.stop_reasons.at("tracking_lost"), 2);
  EXPECT_EQ(s.stop_reasons.at("camera_stale"), 1);
  EXPECT_EQ(s.frames_dropped, 5);
  EXPECT_EQ(s.last_tracked, 9u);
  EXPECT_NEAR(s.median_inliers, 110.0, 1.0);              // 100..119, of the tracked keyframe only
  EXPECT_NEAR(s.timings.at("total").p50_ms, 10.5, 0.6);    // 1..20 ms
  EXPECT_NEAR(s.timings.at("total").p95_ms, 19.0, 1.01);
  EXPECT_DOUBLE_EQ(s.timings.at("total").max_ms, 20.0);
  EXPECT_NEAR(s.decisions_per_s, 1000.0 * 20 / 210.0, 1e-9);  // 20 frames in 210 ms of processing
}

TEST(TelemetryLog, LastLineCutShortIsSkippedWithAWarning) {
  TempDir dir;
  const std::string text = telemetryText(10);
  std::ofstream(dir / "t.jsonl") << text << R"({"telemetry_version": 2, "t": 1.1, "frame": 11, "tra)";
  const auto log = readTelemetryLog(dir / "t.jsonl");
  EXPECT_EQ(log.records.size(), 11u);  // every complete record kept
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_NE(log.warnings[0].find("line 12"), std::string::npos) << log.warnings[0];
}

TEST(TelemetryLog, BadLineEmptyOrMissingFileIsAnErrorNamingTheFile) {
  TempDir dir;
  std::ofstream(dir / "bad.jsonl") << telemetryText(3) << "not json\n" << telemetryText(2);
  try {
    readTelemetryLog(dir / "bad.jsonl");
    FAIL() << "no error";
  } catch (const TelemetryError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.jsonl:5"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "empty.jsonl");
  EXPECT_THROW(readTelemetryLog(dir / "empty.jsonl"), TelemetryError);
  EXPECT_THROW(readTelemetryLog(dir / "missing.jsonl"), TelemetryError);
  std::ofstream(dir / "array.jsonl") << "[1, 2, 3]\n{\"t\": 1}\n";  // JSON, but not a record
  EXPECT_THROW(readTelemetryLog(dir / "array.jsonl"), TelemetryError);
  // A record of the first telemetry format (free-text stop reasons, no version) names the line and why.
  std::ofstream(dir / "v1.jsonl") << R"({"t": 0.5, "frame": 3, "decision": "stop", "stop_reason": "camera stale"})" << "\n" << telemetryText(1);
  try {
    readTelemetryLog(dir / "v1.jsonl");
    FAIL() << "no error";
  } catch (const TelemetryError& e) {
    EXPECT_NE(std::string(e.what()).find("v1.jsonl:1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("telemetry_version"), std::string::npos) << e.what();
  }
  // Found by fuzzing: an integer field holding 1e55 (or 2.5, or -1 for a keyframe index) was cast as it
  // was (undefined behaviour for 1e55); it is refused naming the field and the line.
  const std::string good = telemetryText(1);
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"\"features\":0", "\"features\":1e55"}, {"\"features\":0", "\"features\":2.5"}, {"\"tracked\":0", "\"tracked\":-1"}}) {
    std::string line = good;
    const auto at = line.find(from);
    ASSERT_NE(at, std::string::npos) << from << " in " << line;
    line.replace(at, from.size(), to);
    std::ofstream(dir / "range.jsonl") << line;
    try {
      readTelemetryLog(dir / "range.jsonl");
      ADD_FAILURE() << to << " was read";
    } catch (const TelemetryError& e) {
      const std::string field = from.substr(0, from.find(':'));
      EXPECT_NE(std::string(e.what()).find("range.jsonl:1"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

TEST(FfiMapTelemetry, PrintsJsonAndDrawsThePlot) {
  TempDir dir;
  std::ofstream(dir / "telemetry.jsonl") << telemetryText(30);
  const auto r = runCommand(std::string(FFI_MAP_EXE) + " telemetry " + dir.path().string() + " --json -o " + (dir / "plot.png").string(), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 30);
  EXPECT_EQ(j["stop_reasons"]["tracking_lost"], 2);
  EXPECT_EQ(j["frames_dropped"], 7);
  EXPECT_EQ(j["last_tracked"], 14);
  const cv::Mat plot = cv::imread((dir / "plot.png").string());
  ASSERT_FALSE(plot.empty());
  EXPECT_GT(plot.cols, 600);
  // Readable text output too, in pipeline order.
  const auto text = runCommand(std::string(FFI_MAP_EXE) + " telemetry " + (dir / "telemetry.jsonl").string(), dir.path());
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("stopped 2 cycle(s): tracking_lost"), std::string::npos) << text.out;
  EXPECT_LT(text.out.find("extract"), text.out.find("total"));
}

TEST(FfiMapTelemetry, BadInputExitsWithTwoAndSaysWhich) {
  TempDir dir;
  std::ofstream(dir / "bad.jsonl") << telemetryText(0) << "{oops\n" << telemetryText(0);
  const auto bad = runCommand(std::string(FFI_MAP_EXE) + " telemetry " + (dir / "bad.jsonl").string(), dir.path());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.jsonl:2"), std::string::npos) << bad.err;
  const auto missing = runCommand(std::string(FFI_MAP_EXE) + " telemetry " + (dir / "none").string(), dir.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("none"), std::string::npos) << missing.err;
  std::ofstream(dir / "ok.jsonl") << telemetryText(1);
  const auto unwritable = runCommand(std::string(FFI_MAP_EXE) + " telemetry " + (dir / "ok.jsonl").string() + " -o /nonexistent-dir/p.png", dir.path());
  EXPECT_EQ(unwritable.exit_code, 2);
  EXPECT_NE(unwritable.err.find("/nonexistent-dir/p.png"), std::string::npos) << unwritable.err;
}

TEST(FfiMapTelemetry, TrajectoryNeedsGroundTruthAndIsDrawnFromIt) {
  TempDir dir;
  std::ofstream(dir / "real.jsonl") << telemetryText(5);  // a robot's telemetry: no ground truth
  const auto none = runCommand(std::string(FFI_MAP_EXE) + " telemetry " + (dir / "real.jsonl").string() + " --trajectory " + (dir / "t.png").string(),
                               dir.path());
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no ground truth"), std::string::npos) << none.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "t.png"));
  std::string text;
  for (int k = 0; k < 20; ++k) {
    ffi::repeat::CycleRecord r;
    r.t = 0.1 * k;
    r.frame = k;
    r.ground_truth = ffi::repeat::GroundTruthSample{0.1 * k, 0.02 * k, 0.0, 0.5};
    text += ffi::repeat::toJson(r).dump() + "\n";
  }
  std::ofstream(dir / "sim.jsonl") << text;
  const auto drawn = runCommand(std::string(FFI_MAP_EXE) + " telemetry " + (dir / "sim.jsonl").string() + " --json --trajectory " + (dir / "t.png").string(),
                                dir.path());
  ASSERT_EQ(drawn.exit_code, 0) << drawn.err;
  EXPECT_FALSE(cv::imread((dir / "t.png").string()).empty());
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(drawn.out)["min_clearance_m"].get<double>(), 0.5);
}
