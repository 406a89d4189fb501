// The typed telemetry record and its one serialiser: round trip, and clear errors for records that are
// not this version's (missing or mistyped fields, unknown names, another telemetry_version).

#include <gtest/gtest.h>

#include "ffi/repeat/cycle_record.hpp"

using namespace ffi::repeat;

namespace {

CycleRecord sample() {
  CycleRecord r;
  r.t = 12.5;
  r.frame = 40;
  r.frames_dropped = 3;
  r.features = 812;
  r.state = TrackingState::Searching;
  r.tracked = 17;
  r.position = 17.4;
  r.matched = {{17, 44, 0.98}, {18, 12, std::nullopt}};
  r.flows = {4.5, std::nullopt};
  r.scale_ratio = 0.97;
  r.probability = {0.7, 0.2, 0.1};
  r.event = 1;
  r.goal_deg = 4.5;
  r.wanted_speed = 0.1;
  r.points_in = 300;
  r.points_kept = 120;
  r.scan_valid_fraction = 0.98;
  r.scan_age_s = 0.04;
  r.free_candidates = 40;
  r.usable_candidates = 12;
  r.candidates = 63;
  r.decision = Decision::Stop;
  r.stop_reason = StopReason::NoCandidateTowardsRoute;
  r.stop_detail = "40 free candidates, none towards the route";
  r.timings_ms = {40, 5, 2, 8, 1, 0.1, 55};
  r.ground_truth = GroundTruthSample{1, 2, 0.3, 0.4};
  r.backing_off = true;
  r.goal_gain = 0.6;
  r.heading_error_deg = -2.5;
  r.steering_gain_per_s = 1.5;
  r.bridge_m = 1.25;
  r.bridge_position = 41.5;
  r.cell_position = 40.75;
  r.heading_place = 43.9;
  return r;
}

std::string errorOf(const nlohmann::json& j) {
  try {
    cycleRecordFromJson(j);
  } catch (const TelemetryFormatError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CycleRecord, RoundTripsThroughItsSerialiser) {
  const CycleRecord r = sample();
  const auto j = toJson(r);
  EXPECT_EQ(j["telemetry_version"], kTelemetryVersion);
  EXPECT_EQ(j["stop_reason"], "no_candidate_towards_route");
  const CycleRecord back = cycleRecordFromJson(j);
  EXPECT_EQ(toJson(back), j);
  EXPECT_EQ(back.trackedInliers(), 44);
  EXPECT_EQ(back.bestInliers(), 44);
  EXPECT_FALSE(back.flows[1].has_value());
  EXPECT_TRUE(back.backing_off);
  EXPECT_DOUBLE_EQ(back.goal_gain, 0.6);
  EXPECT_DOUBLE_EQ(back.heading_error_deg.value_or(0.0), -2.5);
  EXPECT_DOUBLE_EQ(back.steering_gain_per_s.value_or(0.0), 1.5);
  EXPECT_DOUBLE_EQ(back.bridge_position.value_or(0.0), 41.5);
  EXPECT_DOUBLE_EQ(back.cell_position.value_or(0.0), 40.75);
  EXPECT_DOUBLE_EQ(back.heading_place.value_or(0.0), 43.9);
  EXPECT_DOUBLE_EQ(back.matched[0].scale_ratio.value_or(0.0), 0.98);
  EXPECT_FALSE(back.matched[1].scale_ratio.has_value());
  // Written before the back-off and the damper existed (same version): read as "not backing off", gain 1.
  auto older = j;
  older.erase("backing_off");
  older.erase("goal_gain");
  older.erase("steering");
  older.erase("bridge_position");
  older.erase("cell_position");
  older.erase("heading_place");
  for (auto& m : older["matched"]) m.erase("scale_ratio");
  EXPECT_FALSE(cycleRecordFromJson(older).cell_position.has_value());
  EXPECT_FALSE(cycleRecordFromJson(older).heading_place.has_value());
  EXPECT_FALSE(cycleRecordFromJson(older).matched[0].scale_ratio.has_value());
  EXPECT_FALSE(cycleRecordFromJson(older).bridge_position.has_value());
  EXPECT_FALSE(cycleRecordFromJson(older).heading_error_deg.has_value());
  EXPECT_FALSE(cycleRecordFromJson(older).backing_off);
  EXPECT_DOUBLE_EQ(cycleRecordFromJson(older).goal_gain, 1.0);
  // A cycle without a frame keeps its empty optionals.
  CycleRecord stale;
  stale.stop_reason = StopReason::CameraStale;
  const auto s = cycleRecordFromJson(toJson(stale));
  EXPECT_FALSE(s.frame.has_value());
  EXPECT_FALSE(s.state.has_value());
  EXPECT_FALSE(s.ground_truth.has_value());
  EXPECT_FALSE(s.heading_error_deg.has_value());
}

TEST(CycleRecord, ForeignOrDamagedRecordsAreRefusedNamingTheField) {
  auto j = toJson(sample());
  EXPECT_NE(errorOf(nlohmann::json::array()).find("object"), std::string::npos);
  auto missing = j;
  missing.erase("decision");
  EXPECT_NE(errorOf(missing).find("\"decision\""), std::string::npos) << errorOf(missing);
  auto wrong = j;
  wrong["tracked"] = "seventeen";
  EXPECT_NE(errorOf(wrong).find("\"tracked\""), std::string::npos) << errorOf(wrong);
  auto unknown = j;
  unknown["stop_reason"] = "tracking lost: no keyframe near 8 matches";  // version 1's free text
  EXPECT_NE(errorOf(unknown).find("stop_reason"), std::string::npos) << errorOf(unknown);
  auto old = j;
  old["telemetry_version"] = 1;
  EXPECT_NE(errorOf(old).find("version 1"), std::string::npos) << errorOf(old);
  auto no_version = j;
  no_version.erase("telemetry_version");
  EXPECT_NE(errorOf(no_version).find("telemetry_version"), std::string::npos);
  auto bad_flow = j;
  bad_flow["flows"] = {"x"};
  EXPECT_NE(errorOf(bad_flow).find("flows"), std::string::npos);
}
