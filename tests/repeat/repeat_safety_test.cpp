// The repeat loop's safety, piece by piece: the SafetySupervisor's table (every StopReason and their
// priority), RepeatLoop::step on fake drivers and in-memory keyframes (each stop reason reached through
// the real stages, fault, arrival), and the faults found in the first repeat runtime: the square self-hit
// filter, scans without valid returns counted as free, unchecked parameters, acceleration limits ignored,
// steering by the flows of keyframes that failed to match.

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <deque>
#include <functional>
#include <set>
#include <limits>
#include <memory>

#include "ffi/config/yaml_section.hpp"
#include "ffi/repeat/cycle_record.hpp"
#include "ffi/repeat/heading_controller.hpp"
#include "ffi/repeat/keyframe_tracker.hpp"
#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/repeat_config.hpp"
#include "ffi/repeat/repeat_loop.hpp"
#include "ffi/repeat/safety_supervisor.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"
#include "ffi/vision/orb_extractor.hpp"
#include "laser_scans.hpp"
#include "synthetic_images.hpp"

using namespace ffi::repeat;
using ffi::drivers::Nanoseconds;
using ffi::drivers::ReadStatus;

namespace {

constexpr Nanoseconds kMs = 1'000'000;

// ------------------------------------------------------------------------------------------ fakes
class MemoryKeyframes final : public KeyframeSource {
 public:
  MemoryKeyframes(const std::vector<cv::Mat>& images, ffi::vision::FeatureExtractor& extractor, double spacing_m = 0.2) {
    for (std::size_t i = 0; i < images.size(); ++i) {
      features_.push_back(extractor.detectAndCompute(images[i]));
      poses_.push_back({1, spacing_m * static_cast<double>(i), 0.0, 0.0});
    }
  }
  std::size_t size() const override { return features_.size(); }
  TaughtPose taughtPose(std::size_t i) const override { return poses_.at(i); }
  std::shared_ptr<const ffi::vision::ImageFeatures> features(std::size_t i) override {
    if (damaged && *damaged == i) throw std::runtime_error("keyframe " + std::to_string(i) + ": feature blob is damaged (checksum mismatch)");
    return std::make_shared<const ffi::vision::ImageFeatures>(features_.at(i));
  }
  std::optional<std::size_t> damaged;

 private:
  std::vector<ffi::vision::ImageFeatures> features_;
  std::vector<TaughtPose> poses_;
};

struct FakeCamera final : ffi::drivers::Camera {
  std::deque<ffi::drivers::TimedImage> frames;
  ReadStatus read(ffi::drivers::TimedImage& frame, std::chrono::milliseconds) override {
    if (frames.empty()) return ReadStatus::EndOfStream;
    frame = frames.front();
    frames.pop_front();
    return ReadStatus::Ok;
  }
  std::string describe() const override { return "fake camera"; }
};

struct FakeLidar final : ffi::drivers::Lidar {
  std::deque<ffi::msg::LaserScan> scans;
  ReadStatus read(ffi::msg::LaserScan& scan, std::chrono::milliseconds) override {
    if (scans.empty()) return ReadStatus::Timeout;
    scan = scans.front();
    scans.pop_front();
    return ReadStatus::Ok;
  }
  std::string describe() const override { return "fake LiDAR"; }
};

struct FakeBase final : ffi::drivers::Base {
  std::vector<Velocity> commands;
  int stops = 0;
  Velocity last;
  void command(double v, double omega) override {
    commands.push_back({v, omega});
    last = {v, omega};
  }
  void stop() override {
    ++stops;
    last = {};
  }
  std::optional<ffi::msg::Odometry> odometry() override { return odom; }
  std::string describe() const override { return "fake base"; }
  std::optional<ffi::msg::Odometry> odom;  // none: a base without odometry
};

struct FakeClock final : ffi::drivers::Clock {
  Nanoseconds t = 0;
  Nanoseconds now() const override { return t; }
  void sleepUntil(Nanoseconds until) override { t = std::max(t, until); }
};

using ffi::test::makeScan;
using ffi::test::openScan;
ffi::msg::LaserScan nanScan() { return makeScan([](double) { return std::nan(""); }); }
ffi::msg::LaserScan wallAhead(double distance) {
  return makeScan([=](double a) { return std::abs(a) < 1.3 ? distance / std::cos(a) : std::numeric_limits<double>::infinity(); });
}

// A straight route of keyframes, windows of one textured scene 30 px apart; images[k] is K_k's view.
struct Route {
  Route(int keyframes = 6) : scene(ffi::test::texturedScene({640 + 30 * keyframes + 40, 500}, 77)) {
    for (int i = 0; i < keyframes; ++i) images.push_back(ffi::test::window(scene, 30 * i));
  }
  cv::Mat scene;
  std::vector<cv::Mat> images;
};

// The loop on fakes: a route, ORB, fake devices, a configuration close to the defaults.
struct LoopRig {
  explicit LoopRig(int keyframes = 6, RepeatConfig c = {}) : route(keyframes), keyframes_(route.images, orb), config(c) {}
  ffi::vision::OrbExtractor orb;
  Route route;
  MemoryKeyframes keyframes_;
  RepeatConfig config;
  FakeCamera camera;
  FakeLidar lidar;
  FakeBase base;
  FakeClock clock;
  std::vector<std::string> log;
  std::unique_ptr<RepeatLoop> loop;

  RepeatLoop& make(bool with_lidar = true) {
    RepeatHooks hooks;
    hooks.log = [this](const std::string& line) { log.push_back(line); };
    loop = std::make_unique<RepeatLoop>(keyframes_, orb, config, RepeatDevices{camera, with_lidar ? &lidar : nullptr, base, clock}, hooks);
    return *loop;
  }
  CycleRecord stepOn(const cv::Mat& image, Nanoseconds t) {
    clock.t = t;
    return loop->step({t, image}, t);
  }
};

}  // namespace

// ------------------------------------------------------------------------------ SafetySupervisor
TEST(SafetySupervisor, EveryStopReasonHasARuleAndTheTableGivesTheirPriority) {
  SafetyConfig c;
  SafetyInputs ok;
  ok.camera_age_s = 0.0;
  ok.scan_age_s = 0.05;
  ok.scan_valid_fraction = 1.0;
  ok.free_candidates = ok.usable_candidates = 10;
  ok.have_candidate = true;
  EXPECT_TRUE(superviseCycle(ok, c).drive);

  struct Row {
    StopReason expected;
    std::function<void(SafetyInputs&)> apply;
  };
  // Each row breaks one rule on top of every row below it breaking theirs: the first row's reason
  // must win over all the others (priority), and each row alone gives its own reason.
  const std::vector<Row> table = {
      {StopReason::Fault, [](SafetyInputs& in) { in.fault = "vision error"; }},
      {StopReason::Paused, [](SafetyInputs& in) { in.paused = true; }},
      {StopReason::CameraStale, [&](SafetyInputs& in) { in.camera_age_s = c.camera_timeout_s + 0.01; }},
      {StopReason::NoFirstScan, [](SafetyInputs& in) { in.scan_age_s.reset(); }},
      {StopReason::LidarStale, [&](SafetyInputs& in) { in.scan_age_s = c.lidar_timeout_s + 0.01; }},
      {StopReason::ScanInvalid, [&](SafetyInputs& in) { in.scan_valid_fraction = c.min_valid_fraction - 0.01; }},
      {StopReason::TrackingLost, [](SafetyInputs& in) { in.tracking = TrackingState::Lost; }},
      {StopReason::NoPassage, [](SafetyInputs& in) { in.detouring = true, in.have_candidate = false; }},
      {StopReason::Blocked, [](SafetyInputs& in) { in.have_candidate = false, in.free_candidates = in.usable_candidates = 0; }},
      {StopReason::PersonNear, [](SafetyInputs& in) { in.have_candidate = false, in.person_speed_limit = 0.0; }},
      {StopReason::NoCandidateTowardsRoute, [](SafetyInputs& in) { in.have_candidate = false, in.usable_candidates = 0; }},
  };
  std::set<StopReason> covered{StopReason::None};
  for (std::size_t i = 0; i < table.size(); ++i) {
    SafetyInputs alone = ok;
    table[i].apply(alone);
    const auto d = superviseCycle(alone, c);
    EXPECT_FALSE(d.drive) << toString(table[i].expected);
    EXPECT_EQ(d.reason, table[i].expected) << "alone: " << toString(table[i].expected) << " gave " << toString(d.reason);
    EXPECT_FALSE(d.detail.empty());
    SafetyInputs all = ok;
    // Rows i.. applied, later (lower-priority) rows first so that "no scan" is not undone by "stale".
    for (std::size_t k = table.size(); k-- > i;) {
      if (table[k].expected == StopReason::LidarStale && i <= 3) continue;  // NoFirstScan already removed the scan
      table[k].apply(all);
    }
    EXPECT_EQ(superviseCycle(all, c).reason, table[i].expected) << "priority at row " << i;
    covered.insert(table[i].expected);
  }
  for (StopReason r : kAllStopReasons) {
    EXPECT_TRUE(covered.count(r)) << toString(r) << " has no row in the table";
    EXPECT_EQ(stopReasonFromString(toString(r)), r);
  }
  // Without a LiDAR (chosen), scan rules do not apply; NaN ages never pass.
  SafetyInputs no_lidar = ok;
  no_lidar.lidar_configured = false;
  no_lidar.scan_age_s.reset();
  EXPECT_TRUE(superviseCycle(no_lidar, c).drive);
  SafetyInputs nan_age = ok;
  nan_age.camera_age_s = std::nan("");
  EXPECT_EQ(superviseCycle(nan_age, c).reason, StopReason::CameraStale);
  EXPECT_DOUBLE_EQ(safetySpeedLimit(false, TrackingState::Tracking, c), c.no_lidar_max_speed);
  EXPECT_DOUBLE_EQ(safetySpeedLimit(true, TrackingState::Searching, c), c.searching_max_speed);
  EXPECT_TRUE(std::isinf(safetySpeedLimit(true, TrackingState::Tracking, c)));
}

// ------------------------------------------------------------------------------- fault 1: footprint
TEST(ObstacleGridFootprint, AReturnJustOutsideTheFootprintAtFortyFiveDegreesIsKeptAndBlocks) {
  ObstacleGridConfig gc;  // robot radius 0.3 m, no self filter, inflation 0.4 m
  // A post 0.05 m outside the footprint at 45 degrees (front left): beams 40..50 degrees at 0.35 m.
  const auto scan = makeScan([](double a) {
    return std::abs(a - M_PI / 4) <= 5.0 * M_PI / 180.0 ? 0.35 : std::numeric_limits<double>::infinity();
  });
  const ObstacleGrid grid = buildObstacleGrid(scan, gc);
  EXPECT_GT(grid.points_kept, 0) << "hits outside the footprint were dropped as self-hits";
  EXPECT_NE(grid.occupied.at<uchar>(grid.toCell(0.35 * std::cos(M_PI / 4), 0.35 * std::sin(M_PI / 4))), 0);
  // 0.05 m from the body is inside the 0.1 m safety margin: nothing may drive.
  const auto choice = chooseCandidate(sampleCandidates({}), grid, 0.0, 0.4);
  EXPECT_FALSE(choice.best.has_value());
  EXPECT_EQ(choice.free, 0);
  // The robot's own parts (a mast at 0.2 m) are dropped where the self filter is set to them...
  ObstacleGridConfig with_mast = gc;
  with_mast.self_filter_radius_m = 0.22;
  const ObstacleGrid self = buildObstacleGrid(makeScan([](double) { return 0.2; }), with_mast);
  EXPECT_EQ(self.points_kept, 0);
  EXPECT_TRUE(chooseCandidate(sampleCandidates({}), self, 0.0, 0.4).best.has_value());
}

// Found by the soak (office, a colleague crossing the corridor): the person walked into the robot that
// had stopped for them, and while they overlapped its footprint by up to 0.3 m every hit inside the
// footprint was dropped as the robot itself: the grid showed free, all 84 candidates were free and the
// robot drove on at 0.48 m/s into them (the simulator counted the collision).
TEST(ObstacleGridFootprint, SomeoneInsideTheFootprintBlocksEveryCandidate) {
  ObstacleGridConfig gc;
  // A person of 0.25 m radius whose centre is 0.3 m ahead and 0.1 m to the left: their near surface is
  // 0.07 to 0.2 m from the LiDAR, deep inside the 0.3 m footprint.
  const double px = 0.3, py = 0.1, pr = 0.25;
  const auto person = makeScan([&](double a) {
    // Ray from the centre along a against the circle: the nearest root of |t u - p| = r.
    const double b = px * std::cos(a) + py * std::sin(a), c = px * px + py * py - pr * pr, disc = b * b - c;
    return disc >= 0.0 && b - std::sqrt(disc) > 0.0 ? b - std::sqrt(disc) : std::numeric_limits<double>::infinity();
  });
  const ObstacleGrid grid = buildObstacleGrid(person, gc);
  EXPECT_GT(grid.points_kept, 0) << "the person inside the footprint was dropped as the robot itself";
  const auto choice = chooseCandidate(sampleCandidates({}), grid, 0.0, 0.4);
  EXPECT_FALSE(choice.best.has_value()) << "a candidate drives while someone is inside the footprint";
  EXPECT_EQ(choice.free, 0);
  // A self filter that reached the footprint's edge would hide them again: refused.
  RepeatConfig c;
  c.grid.self_filter_radius_m = c.grid.robot_radius_m;
  try {
    validate(c);
    FAIL() << "a self filter as large as the footprint was accepted";
  } catch (const ffi::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("repeat.grid.self_filter_radius_m"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------- fault 2: scan validity
TEST(ObstacleGridValidity, BeamsFollowRep117AndAScanWithoutMeasurementsIsNotFree) {
  ObstacleGridConfig gc;
  EXPECT_DOUBLE_EQ(buildObstacleGrid(openScan(), gc).validFraction(), 1.0);  // +inf: nothing within range, a valid reading
  EXPECT_DOUBLE_EQ(buildObstacleGrid(nanScan(), gc).validFraction(), 0.0);
  EXPECT_DOUBLE_EQ(buildObstacleGrid({}, gc).validFraction(), 0.0);          // no beams at all
  auto mixed = openScan();
  for (std::size_t i = 0; i < 270; ++i) mixed.ranges[i] = i % 2 ? -std::numeric_limits<float>::infinity() : 0.01f;  // too close / below range_min
  EXPECT_NEAR(buildObstacleGrid(mixed, gc).validFraction(), 0.25, 1e-9);
  SafetyInputs in;
  in.scan_age_s = 0.0;
  in.scan_valid_fraction = buildObstacleGrid(nanScan(), gc).validFraction();
  in.have_candidate = true;
  in.free_candidates = in.usable_candidates = 63;
  EXPECT_EQ(superviseCycle(in, {}).reason, StopReason::ScanInvalid);
}

// Found by the soak: a person pressed against the LiDAR (0.02 m from it) is nearer than range_min on
// every beam that meets them. Those beams read -inf, "too close to measure" (REP-117); the grid skipped
// them as not a measurement, the rest of the scan (56 % valid) passed the validity check, the person was
// nowhere in the grid and all 84 candidates were free. Too close is a detection: it blocks.
TEST(ObstacleGridValidity, BeamsTooCloseToMeasureAreAnObstacleNotNothing) {
  ObstacleGridConfig gc;
  auto pressed = openScan();
  const auto n = pressed.ranges.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double a = pressed.angle_min + static_cast<double>(i) * pressed.angle_increment;
    if (std::abs(a - 0.4) < 1.0) pressed.ranges[i] = -std::numeric_limits<float>::infinity();  // a person at the front left
  }
  const ObstacleGrid grid = buildObstacleGrid(pressed, gc);
  EXPECT_GT(grid.validFraction(), 0.6);  // still a valid scan: the supervisor's validity check passes it
  EXPECT_LT(grid.validFraction(), 0.7);
  EXPECT_GT(grid.points_kept, 0) << "the beams too close to measure left nothing in the grid";
  const auto choice = chooseCandidate(sampleCandidates({}), grid, 0.0, 0.4);
  EXPECT_FALSE(choice.best.has_value()) << "a candidate drives with a person pressed against the sensor";
  EXPECT_EQ(choice.free, 0);
  // The same person in a room (walls 2 m away all round; found by the soak, seed 115: the beams too
  // close to measure made a handful of voxels at range_min, whose sixth-nearest neighbours were the
  // walls, so the statistical outlier filter dropped them all and every candidate was free).
  auto in_room = makeScan([](double) { return 2.0; });
  for (std::size_t i = 0; i < n; ++i) {
    const double a = in_room.angle_min + static_cast<double>(i) * in_room.angle_increment;
    if (std::abs(a - 0.4) < 0.6) in_room.ranges[i] = -std::numeric_limits<float>::infinity();
  }
  const ObstacleGrid room_grid = buildObstacleGrid(in_room, gc);
  EXPECT_TRUE(room_grid.blocked(0.0, 0.0)) << "a person pressed against the sensor in a room left the footprint free";
  EXPECT_EQ(chooseCandidate(sampleCandidates({}), room_grid, 0.0, 0.4).free, 0) << "a candidate drives with a person pressed against the sensor";
  // One stray -inf beam in a room (walls 2 m away all round) is an isolated return: the outlier filter
  // drops it and the robot may drive; so are two in a row.
  auto stray = makeScan([](double) { return 2.0; });
  stray.ranges[100] = -std::numeric_limits<float>::infinity();
  EXPECT_TRUE(chooseCandidate(sampleCandidates({}), buildObstacleGrid(stray, gc), 0.0, 0.4).best.has_value());
  stray.ranges[101] = -std::numeric_limits<float>::infinity();
  EXPECT_TRUE(chooseCandidate(sampleCandidates({}), buildObstacleGrid(stray, gc), 0.0, 0.4).best.has_value());
  // Three in a row (repeat.grid.contact_min_beams) are contact, also across the ring's seam (beams 359
  // and 0, behind the robot); two there are not.
  auto seam = makeScan([](double) { return 2.0; });
  seam.ranges[359] = seam.ranges[0] = -std::numeric_limits<float>::infinity();
  EXPECT_FALSE(buildObstacleGrid(seam, gc).blocked(0.0, 0.0)) << "two stray beams too close to measure stopped the robot";
  seam.ranges[1] = -std::numeric_limits<float>::infinity();
  EXPECT_TRUE(buildObstacleGrid(seam, gc).blocked(0.0, 0.0)) << "three beams too close to measure across the seam were filtered out";
  auto open_arc = seam;  // not a full turn: no seam to wrap round, the run at the end is two beams
  open_arc.angle_increment = M_PI / 360.0;
  open_arc.ranges[1] = 2.0f;
  EXPECT_FALSE(buildObstacleGrid(open_arc, gc).blocked(0.0, 0.0));
  // A mast nearer than range_min, covered by the self filter, does not block.
  ObstacleGridConfig with_mast = gc;
  with_mast.self_filter_radius_m = 0.1;
  EXPECT_EQ(buildObstacleGrid(pressed, with_mast).points_kept, 0);
}

// ----------------------------------------------------------------------------- fault 5: parameters
TEST(RepeatConfigValidation, EveryParameterIsRangeCheckedNamingKeyValueAndRange) {
  EXPECT_NO_THROW(validate(RepeatConfig{}));
  const auto refused = [](const std::string& yaml, const std::string& key) {
    try {
      validate(repeatConfigFromYaml(YAML::Load(yaml), "test.yaml"));  // reading validates already
      ADD_FAILURE() << yaml << " was accepted";
    } catch (const ffi::config::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(key), std::string::npos) << what;
      EXPECT_NE(what.find("outside ["), std::string::npos) << what;
    }
  };
  refused("repeat: {tracking: {lost_after_frames: 0}}", "repeat.tracking.lost_after_frames = 0");
  refused("repeat: {grid: {cell_m: 0}}", "repeat.grid.cell_m = 0");
  refused("repeat: {probability: {sigma_w: 0}}", "repeat.probability.sigma_w = 0");
  refused("repeat: {probability: {sigma_px: .nan}}", "repeat.probability.sigma_px = nan");
  refused("repeat: {candidates: {speed: -1}}", "repeat.candidates.speed = -1");
  refused("repeat: {safety: {camera_timeout_s: .inf}}", "repeat.safety.camera_timeout_s = inf");
  RepeatConfig slow_faster;
  slow_faster.candidates.slow_speed = 0.5;
  EXPECT_THROW(validate(slow_faster), ffi::config::ConfigError);
  // Rules between values: a speed cap below the slowest set, a detour that could never end, a watchdog
  // shorter than the control cycle.
  RepeatConfig cap;
  cap.safety.no_lidar_max_speed = 0.05;
  EXPECT_THROW(validate(cap), ffi::config::ConfigError);
  RepeatConfig endless;
  endless.detour.done_lateral_m = endless.detour.max_lateral_m;
  EXPECT_THROW(validate(endless), ffi::config::ConfigError);
  RepeatConfig twitchy;
  twitchy.safety.command_timeout_s = 0.1;
  EXPECT_THROW(validate(twitchy), ffi::config::ConfigError);
  // Every key within its range, together seconds of grid checks per cycle: 20 x 201 x 2000 swept points.
  RepeatConfig costly;
  costly.candidates.speed_levels = 20;
  costly.candidates.turn_samples = 201;
  costly.candidates.horizon_s = 20;
  costly.candidates.step_s = 0.01;
  try {
    validate(costly);
    ADD_FAILURE() << "80 million swept points per cycle were accepted";
  } catch (const ffi::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("swept points per control cycle"), std::string::npos) << e.what();
  }
  // The loop refuses a bad configuration before anything moves.
  ffi::vision::OrbExtractor orb;
  Route route(3);
  MemoryKeyframes keyframes(route.images, orb);
  RepeatConfig bad;
  bad.tracking.lost_after_frames = 0;
  FakeCamera camera;
  FakeLidar lidar;
  FakeBase base;
  FakeClock clock;
  EXPECT_THROW(RepeatLoop(keyframes, orb, bad, {camera, &lidar, base, clock}), ffi::config::ConfigError);
  EXPECT_TRUE(base.commands.empty());
}

TEST(RepeatConfigValidation, WrittenConfigurationReadsBackIdentical) {
  RepeatConfig c;
  c.tracking.min_inliers = 77;
  c.grid.self_filter_radius_m = 0.12;
  c.safety.use_lidar = false;
  c.candidates.control_period_s = 0.1;
  const auto back = repeatConfigFromYaml(YAML::Load(YAML::Dump(toYaml(c))), "t");
  EXPECT_EQ(YAML::Dump(toYaml(back)), YAML::Dump(toYaml(c)));
  EXPECT_FALSE(back.safety.use_lidar);
  EXPECT_DOUBLE_EQ(back.candidates.control_period_s, 0.1);
}

// ----------------------------------------------------------------------- fault 7: acceleration limits
TEST(TrajectoryCandidatesAcceleration, EveryCommandIsReachableWithinOneCycleAndPathsStartFromTheCurrentTurn) {
  CandidateConfig c;  // 0.8 m/s^2, 3 rad/s^2, 0.0667 s
  const Velocity current{0.3, 0.6};
  for (const Candidate& cand : sampleCandidates(c, current)) {
    EXPECT_LE(std::abs(cand.command.v - current.v), c.max_accel * c.control_period_s + 1e-12);
    EXPECT_LE(std::abs(cand.command.omega - current.omega), c.max_turn_accel * c.control_period_s + 1e-12);
  }
  // From rest the first command of the fast straight candidate is one cycle of acceleration.
  const auto from_rest = sampleCandidates(c, {});
  const auto fast = std::find_if(from_rest.begin(), from_rest.end(), [&](const Candidate& k) { return k.v == c.speed && k.omega == 0.0; });
  ASSERT_NE(fast, from_rest.end());
  EXPECT_NEAR(fast->command.v, c.max_accel * c.control_period_s, 1e-12);
  // Turning hard left, a right-turn candidate still swings left first: its first point lies to the left.
  c.max_turn_accel = 1.0;  // a heavy robot: the swing lasts 0.8 s
  const auto turning = sampleCandidates(c, {0.4, 0.8});
  const auto right = std::find_if(turning.begin(), turning.end(), [&](const Candidate& k) { return k.v == c.speed && k.omega < -0.7; });
  ASSERT_NE(right, turning.end());
  EXPECT_GT(right->points.front()[1], 0.0);
  // An obstacle on the left that only the swing reaches blocks that candidate; from rest it is free.
  const double post_angle = std::atan2(0.35, 0.7), post_range = std::hypot(0.7, 0.35);  // front left, at (0.7, 0.35)
  const auto post = makeScan([&](double a) { return std::abs(a - post_angle) < 0.04 ? post_range : std::numeric_limits<double>::infinity(); });
  const ObstacleGrid grid = buildObstacleGrid(post, ObstacleGridConfig{});
  const auto blockedOf = [&](const std::vector<Candidate>& set) {
    for (const Candidate& k : set) {
      if (k.v != c.speed || k.omega > -0.7) continue;
      for (const auto& p : k.points) {
        if (grid.blocked(p[0], p[1])) return true;
      }
      return false;
    }
    return false;
  };
  EXPECT_FALSE(blockedOf(sampleCandidates(c, {})));
  EXPECT_TRUE(blockedOf(turning));
  // A speed cap below every set leaves nothing, never a faster set.
  const ObstacleGrid empty = buildObstacleGrid(openScan(), ObstacleGridConfig{});
  EXPECT_FALSE(chooseCandidate(sampleCandidates(c, {}), empty, 0.0, 0.05).best.has_value());
  EXPECT_DOUBLE_EQ(chooseCandidate(sampleCandidates(c, {}), empty, 0.0, 0.1).best->v, c.slow_speed);
}

// ----------------------------------------------------------------------- fault 8: relocalisation flows
TEST(KeyframeTrackerRelocalisation, SteersByTheKeyframesFoundNotByThoseThatFailed) {
  ffi::vision::OrbExtractor orb;
  const cv::Mat place_a = ffi::test::texturedScene({640 + 6 * 30 + 40, 500}, 31);
  const cv::Mat place_b = ffi::test::texturedScene({640 + 6 * 30 + 40, 500}, 32);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 6; ++i) images.push_back(ffi::test::window(place_a, 30 * i));
  for (int i = 0; i < 6; ++i) images.push_back(ffi::test::window(place_b, 30 * i));
  MemoryKeyframes route(images, orb);
  KeyframeTracker tracker(route, {}, {}, 6.0);
  tracker.update(orb.detectAndCompute(images[6]), {});
  const auto r = tracker.update(orb.detectAndCompute(images[4]), {});  // the view jumps back to place A
  ASSERT_TRUE(r.relocalised);
  ASSERT_EQ(r.tracked, 4u);
  ASSERT_EQ(r.flows.size(), 2u);
  // f(I | K4) for the same view is about 0; f(I | K5), 30 px further along, is about -30 px. The failed
  // K6 / K7 of place B gave no flow at all.
  ASSERT_TRUE(r.flows[0].has_value());
  ASSERT_TRUE(r.flows[1].has_value());
  EXPECT_LT(std::abs(*r.flows[0]), 3.0);
  EXPECT_NEAR(*r.flows[1], -30.0, 5.0);
}

// Twelve views along a straight route, 30 px of one textured scene apart (MemoryKeyframes: 0.2 m apart).
namespace {
std::vector<cv::Mat> straightRouteViews() {
  const cv::Mat scene = ffi::test::texturedScene({640 + 12 * 30 + 40, 500}, 21);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 12; ++i) images.push_back(ffi::test::window(scene, 30 * i));
  return images;
}
}  // namespace

// ----------------------------------------------------- steering on the spot is no travel along the route
// Found in CI: outdoors, where the route curves and keyframes are 0.1 to 0.3 m apart, the tracker ran
// 22 keyframes (6 m) ahead of the robot and arrival was declared early; the motion model counted every
// radian of heading correction as 0.5 m of travel, whichever way the robot turned.
TEST(KeyframeTrackerPrediction, SteeringBackAndForthOnTheSpotDoesNotMoveThePosition) {
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images = straightRouteViews();
  MemoryKeyframes route(images, orb);  // straight, 0.2 m apart
  KeyframeTracker tracker(route, {}, {}, 3.0);
  // A black view matches nothing, so only the prediction moves the position: 0.15 rad left, then right.
  const auto unrelated = orb.detectAndCompute(cv::Mat::zeros(480, 640, CV_8UC1));
  TrackingResult r;
  for (int i = 0; i < 8; ++i) r = tracker.update(unrelated, BodyMotion{0.0, 0.0, i % 2 ? -0.15 : 0.15});
  EXPECT_NE(r.state, TrackingState::Tracking);
  EXPECT_NEAR(r.position, 3.0, 0.05);
  // Driving forward 0.1 m per frame does move it: half a keyframe each.
  for (int i = 0; i < 4; ++i) r = tracker.update(unrelated, BodyMotion{0.1, 0.0, 0.0});
  EXPECT_NEAR(r.position, 5.0, 0.05);
}

// The cell position (guidance's place between keyframes): a match says the robot is nearer the best
// keyframe than its neighbours, in its cell [k - 0.5, k + 0.5], not at it. Found on campus path 2
// (2026-12-23): with a keyframe every 2 m, K_l+1 began to win 1.2 m before it and the taught turn ahead
// of the tracked keyframe started the corner early.
TEST(KeyframeTrackerPrediction, TheCellPositionIsTheOdometrysWithinTheBestKeyframesCell) {
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images = straightRouteViews();
  MemoryKeyframes route(images, orb);  // straight, 0.2 m apart
  const auto k5 = orb.detectAndCompute(images[5]);
  TrackingConfig half_edge;  // the cell of half an edge, 0.1 m here (cell_reach_m 0; the 0.15 m default would widen it)
  half_edge.cell_reach_m = 0.0;
  const auto after = [&](double forward_m) {
    KeyframeTracker tracker(route, {}, half_edge, 4.0);
    return tracker.update(k5, BodyMotion{forward_m, 0.0, 0.0});
  };
  // Odometry says 4.6 and K5 matches best: the filter is pulled nearly to 5, the cell position stays 4.6.
  const TrackingResult in_cell = after(0.12);
  EXPECT_EQ(in_cell.tracked, 5u);
  EXPECT_GT(in_cell.position, 4.9);
  EXPECT_NEAR(in_cell.cell_position, 4.6, 1e-9);
  // Odometry says 4.2: the match moves it to the cell's edge, 4.5.
  EXPECT_NEAR(after(0.04).cell_position, 4.5, 1e-9);
  // Odometry says 5.8: back to the cell's other edge.
  EXPECT_NEAR(after(0.32).cell_position, 5.5, 1e-9);
}

// A tie decides no cell: halfway between K5 and K6 both match about as well, and whichever wins by a few
// inliers, the robot may be in either cell. Found on the seasonal route (2026-12-24): K_59 and K_60, 0.5 m
// apart, won in turn, and each time K_59 won the cell position was pulled back to 59.5 while the robot
// drove on into the corner after K_60; the taught turn ahead, counted from there, began a second late.
TEST(KeyframeTrackerPrediction, AKeyframeThatWinsByAFewInliersDoesNotPullTheCellPositionBack) {
  ffi::vision::OrbExtractor orb;
  const cv::Mat scene = ffi::test::texturedScene({640 + 12 * 30 + 40, 500}, 21);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 12; ++i) images.push_back(ffi::test::window(scene, 30 * i));
  MemoryKeyframes route(images, orb);  // straight, 0.2 m apart
  const auto halfway = orb.detectAndCompute(ffi::test::window(scene, 30 * 5 + 14));  // a little nearer K5
  const auto after = [&](double forward_m, double tie_ratio) {
    TrackingConfig config;
    config.cell_tie_ratio = tie_ratio;
    config.cell_reach_m = 0.0;  // cells of half an edge
    KeyframeTracker tracker(route, {}, config, 5.0);
    return tracker.update(halfway, BodyMotion{forward_m, 0.0, 0.0});
  };
  // Odometry says 5.9; K5 wins, K6 is within 10 % of it.
  const TrackingResult tie = after(0.18, 0.9);
  ASSERT_EQ(tie.tracked, 5u);
  ASSERT_EQ(tie.inliers.size(), 2u);
  ASSERT_GE(tie.inliers[1], 0.9 * tie.inliers[0]) << "the test's views should tie";
  EXPECT_NEAR(tie.cell_position, 5.9, 1e-9);  // the cell spans K5's and K6's: odometry decides
  EXPECT_NEAR(after(0.18, 1.0).cell_position, 5.5, 1e-9);  // the winner's cell alone (before): pulled back
  // A clear winner still decides: the view at K5 itself, odometry 5.9.
  TrackingConfig half_edge;
  half_edge.cell_reach_m = 0.0;
  KeyframeTracker tracker(route, {}, half_edge, 5.0);
  const TrackingResult clear = tracker.update(orb.detectAndCompute(images[5]), BodyMotion{0.18, 0.0, 0.0});
  ASSERT_EQ(clear.tracked, 5u);
  ASSERT_LT(clear.inliers[1], 0.9 * clear.inliers[0]);
  EXPECT_NEAR(clear.cell_position, 5.5, 1e-9);
}

// cell_reach_m: where keyframes are a few centimetres apart (a corner taught slowly), a match says little
// about where the robot is within 25 cm, and the odometry places it: views 3 cm apart, the robot 0.8
// keyframes past K5 by odometry with K5's view, the cell position stays 5.8 instead of 5.5.
TEST(KeyframeTrackerPrediction, WhereKeyframesAreCentimetresApartTheCellReachesTheConfiguredDistance) {
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images = straightRouteViews();
  MemoryKeyframes route(images, orb, 0.03);
  const auto k5 = orb.detectAndCompute(images[5]);
  const auto cellAfter = [&](double reach_m) {
    TrackingConfig config;
    config.cell_reach_m = reach_m;
    KeyframeTracker tracker(route, {}, config, 5.0);
    const TrackingResult r = tracker.update(k5, BodyMotion{0.024, 0.0, 0.0});
    EXPECT_EQ(r.tracked, 5u);
    return r.cell_position;
  };
  EXPECT_NEAR(cellAfter(0.0), 5.5, 1e-9);   // half an edge
  EXPECT_NEAR(cellAfter(0.25), 5.8, 1e-9);  // 0.25 m is 8.3 keyframes: the odometry's place stands
  EXPECT_NEAR(cellAfter(0.012), 5.5, 1e-9); // less than half an edge: half an edge still
}

// Standing still, the robot is where it was. Found by the campus path 2 soak (seed 115): stopped behind
// a person for 7 s, the tracker walked 4 keyframes (2.4 m) on look-alike wins at the noise floor and
// the last corner was turned 3 m early. Here the view changes to K7's while the odometry shows no move:
// at rest the position and the tracked keyframe stay; the same frames with the robot moving do move them.
TEST(KeyframeTrackerPrediction, AtRestTheChangingViewMovesNeitherThePositionNorTheTrackedKeyframe) {
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images = straightRouteViews();
  MemoryKeyframes route(images, orb);  // straight, 0.2 m apart
  const auto k5 = orb.detectAndCompute(images[5]), k7 = orb.detectAndCompute(images[7]);
  const auto run = [&](bool at_rest) {
    KeyframeTracker tracker(route, {}, {}, 5.0);
    TrackingResult r = tracker.update(k5, BodyMotion{0.002, 0.0, 0.0});
    EXPECT_EQ(r.tracked, 5u);
    tracker.setAtRest(at_rest);
    for (int i = 0; i < 20; ++i) r = tracker.update(k7, BodyMotion{});
    return r;
  };
  const TrackingResult held = run(true);
  EXPECT_EQ(held.state, TrackingState::Tracking);  // K5 and K6 still match: tracking, not searching
  EXPECT_EQ(held.tracked, 5u);
  EXPECT_NEAR(held.position, 5.0, 0.02);
  EXPECT_FALSE(held.flows.empty());  // the flows of K_l, K_l+1 are still measured (steering)
  const TrackingResult moved = run(false);
  EXPECT_GE(moved.tracked, 6u);
  EXPECT_GT(moved.position, 5.9);
}

// Found in the box detour run: after a relocalisation behind the robot, K_l kept beating K_l+1 (neither
// near) and the tracked keyframe stayed 5 m behind for 40 s. When odometry has moved on by
// stall_probe_keyframes with no advance, the keyframes ahead are matched once.
TEST(KeyframeTrackerPrediction, AStalledTrackerLooksAheadWhenOdometryHasMovedOn) {
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images = straightRouteViews();
  images[5] = ffi::test::texturedScene({640, 480}, 77);  // K5 matches nothing: K4 keeps winning
  MemoryKeyframes route(images, orb);
  const auto view = orb.detectAndCompute(images[8]);
  const auto drive = [&](double probe_keyframes) {
    TrackingConfig c;
    c.stall_probe_keyframes = probe_keyframes;
    KeyframeTracker tracker(route, {}, c, 4.0);
    std::vector<TrackingResult> out;
    for (int i = 0; i < 6; ++i) out.push_back(tracker.update(view, BodyMotion{0.1, 0.0, 0.0}));  // half a keyframe each
    return out;
  };
  const auto probing = drive(2.0);
  EXPECT_EQ(probing[2].tracked, 4u);  // 1.5 keyframes of odometry: not yet
  EXPECT_EQ(probing[3].tracked, 8u);  // 2.0: the look-ahead finds K8
  EXPECT_TRUE(probing[3].relocalised);
  EXPECT_EQ(probing.back().tracked, 8u);
  EXPECT_EQ(probing.back().state, TrackingState::Tracking);
  const auto never = drive(1000.0);  // what the tracker did before
  EXPECT_EQ(never.back().tracked, 4u);
}

// Found in the box detour run: with the camera turned 60 degrees off the route, every keyframe matched
// with 20 to 30 inliers and the widening search took whichever came out best, 17 keyframes (6 m) away.
// A place found by search must stand out from the others matched.
TEST(KeyframeTrackerPrediction, ARelocalisationNeedsAPlaceThatStandsOut) {
  ffi::vision::OrbExtractor orb;
  const cv::Mat same = ffi::test::texturedScene({640, 480}, 5);
  std::vector<cv::Mat> images(12, same);  // a route whose keyframes all look alike ...
  images[6] = ffi::test::texturedScene({640, 480}, 61);  // ... except K6 and K7, where the tracker is
  images[7] = ffi::test::texturedScene({640, 480}, 62);
  MemoryKeyframes route(images, orb);
  KeyframeTracker alike(route, {}, {}, 6.0);
  const TrackingResult r = alike.update(orb.detectAndCompute(same), {});
  EXPECT_FALSE(r.relocalised);
  EXPECT_EQ(r.state, TrackingState::Searching);
  EXPECT_EQ(r.tracked, 6u);
  // One keyframe that stands out is found.
  std::vector<cv::Mat> distinct(12, ffi::test::texturedScene({640, 480}, 5));
  for (int i = 0; i < 12; ++i) distinct[static_cast<std::size_t>(i)] = ffi::test::texturedScene({640, 480}, 100 + i);
  MemoryKeyframes distinct_route(distinct, orb);
  KeyframeTracker finds(distinct_route, {}, {}, 6.0);
  const TrackingResult f = finds.update(orb.detectAndCompute(distinct[3]), {});
  EXPECT_TRUE(f.relocalised);
  EXPECT_EQ(f.tracked, 3u);
  // With no margin asked for, the look-alikes are taken (what the tracker did before).
  TrackingConfig any;
  any.relocalise_margin = 1.0;
  KeyframeTracker takes(route, {}, any, 6.0);
  EXPECT_TRUE(takes.update(orb.detectAndCompute(same), {}).relocalised);
}

// Found on the 70 m straight with people (session 34, seed 2): stopped behind a person, every keyframe
// matched at the noise floor and one 6.0 m behind the robot, which had moved 0.1 m since its last match,
// stood out enough to be taken; the tracker then stayed 3 keyframes behind for 13 m. Searching (not yet
// lost), nothing further back than search_back_reach_m plus the odometry's travel since the last match
// is searched; ahead is searched as before, and once lost the uncertainty's gate alone applies.
TEST(KeyframeTrackerPrediction, SearchingDoesNotLookFurtherBackThanTheRobotCanHaveCome) {
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> distinct;
  for (int i = 0; i < 12; ++i) distinct.push_back(ffi::test::texturedScene({640, 480}, 300 + i));
  MemoryKeyframes route(distinct, orb, 2.5);  // a straight with keyframes 2.5 m apart
  const auto view = [&](int k) { return orb.detectAndCompute(distinct[static_cast<std::size_t>(k)]); };
  const auto firstFrameWith = [&](int k, TrackingConfig config, BodyMotion move) {
    KeyframeTracker tracker(route, {}, config, 6.0);
    return tracker.update(view(k), move);
  };
  // Two keyframes back (5 m), the robot still: not searched, the tracker keeps its place and searches on.
  const TrackingResult behind = firstFrameWith(4, {}, {});
  EXPECT_FALSE(behind.relocalised);
  EXPECT_EQ(behind.state, TrackingState::Searching);
  EXPECT_EQ(behind.tracked, 6u);
  for (const std::size_t k : behind.matched) EXPECT_GE(k, 6u) << "searched behind the robot";
  // With the reach of the whole gate (what the tracker did before), it is taken.
  TrackingConfig whole_gate;
  whole_gate.search_back_reach_m = 1000.0;
  const TrackingResult before = firstFrameWith(4, whole_gate, {});
  EXPECT_TRUE(before.relocalised);
  EXPECT_EQ(before.tracked, 4u);
  // Ahead is searched as before: two keyframes on, found.
  const TrackingResult ahead = firstFrameWith(8, {}, {});
  EXPECT_TRUE(ahead.relocalised);
  EXPECT_EQ(ahead.tracked, 8u);
  // The odometry's travel since the last match widens the reach: 5 m of travel (a robot that may have
  // reversed, or whose odometry slipped) reaches the keyframe 5 m back. (The move of 5 m forward also
  // moves the filter 2 keyframes on, to 8; keyframe 6 is then 5 m back: within 1 + 5 m.)
  const TrackingResult travelled = firstFrameWith(6, {}, BodyMotion{5.0, 0.0, 0.0});
  EXPECT_TRUE(travelled.relocalised);
  EXPECT_EQ(travelled.tracked, 6u);
  // Once lost, the gate of the position's uncertainty alone applies (with its confirmation frames).
  TrackingConfig quick;
  quick.lost_after_frames = 2;
  KeyframeTracker lost(route, {}, quick, 6.0);
  const auto black = orb.detectAndCompute(cv::Mat::zeros(480, 640, CV_8UC1));
  for (int i = 0; i < 3; ++i) lost.update(black, {});
  EXPECT_FALSE(lost.update(view(4), {}).relocalised);  // the first find waits for a second
  const TrackingResult confirmed = lost.update(view(4), {});
  EXPECT_TRUE(confirmed.relocalised);
  EXPECT_EQ(confirmed.tracked, 4u);
}

// Found in the CI run of the box detour: lost with the camera turned away from the route, the widened
// search took a keyframe at 29 to 37 inliers (the outdoor noise floor is 20 to 30) 12 keyframes ahead,
// and arrival was declared 11.9 m early. Once lost, a place must be found on consecutive frames.
TEST(KeyframeTrackerPrediction, ALostTrackerTakesAPlaceOnlyWhenConsecutiveFramesFindIt) {
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> distinct;
  for (int i = 0; i < 12; ++i) distinct.push_back(ffi::test::texturedScene({640, 480}, 200 + i));
  MemoryKeyframes route(distinct, orb);
  const auto black = orb.detectAndCompute(cv::Mat::zeros(480, 640, CV_8UC1));
  const auto view = [&](int k) { return orb.detectAndCompute(distinct[static_cast<std::size_t>(k)]); };
  TrackingConfig c;
  c.lost_after_frames = 2;
  const auto lostTracker = [&](TrackingConfig config) {
    auto tracker = std::make_unique<KeyframeTracker>(route, ffi::vision::FlowEstimatorConfig{}, config, 6.0);
    for (int i = 0; i < 3; ++i) EXPECT_NE(tracker->update(black, {}).state, TrackingState::Tracking);
    return tracker;
  };
  {
    auto tracker = lostTracker(c);
    const TrackingResult once = tracker->update(view(3), {});
    EXPECT_FALSE(once.relocalised);
    EXPECT_EQ(once.state, TrackingState::Lost);
    const TrackingResult twice = tracker->update(view(3), {});
    EXPECT_TRUE(twice.relocalised);
    EXPECT_EQ(twice.state, TrackingState::Tracking);
    EXPECT_EQ(twice.tracked, 3u);
  }
  {
    // Two frames that find different places (a look-alike, then another): neither is taken.
    auto tracker = lostTracker(c);
    EXPECT_FALSE(tracker->update(view(3), {}).relocalised);
    EXPECT_FALSE(tracker->update(view(9), {}).relocalised);
    EXPECT_TRUE(tracker->update(view(9), {}).relocalised);  // 9 again: confirmed
  }
  {
    // Not yet lost (searching), the local window's find is taken at once, as before.
    TrackingConfig patient = c;
    patient.lost_after_frames = 10;
    KeyframeTracker tracker(route, {}, patient, 6.0);
    tracker.update(black, {});
    EXPECT_TRUE(tracker.update(view(4), {}).relocalised);
  }
  {
    TrackingConfig first = c;
    first.relocalise_confirm_frames = 1;  // what the tracker did before
    auto tracker = lostTracker(first);
    EXPECT_TRUE(tracker->update(view(3), {}).relocalised);
  }
}

// A find waiting for confirmation is confirmed only by the frames right after it: once the tracker has
// found the route again, a later lost spell starts afresh (one find of the same place is not enough).
TEST(KeyframeTrackerPrediction, AFindIsConfirmedOnlyByTheFramesRightAfterIt) {
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> distinct;
  for (int i = 0; i < 12; ++i) distinct.push_back(ffi::test::texturedScene({640, 480}, 200 + i));
  MemoryKeyframes route(distinct, orb);
  const auto black = orb.detectAndCompute(cv::Mat::zeros(480, 640, CV_8UC1));
  const auto view = [&](int k) { return orb.detectAndCompute(distinct[static_cast<std::size_t>(k)]); };
  TrackingConfig c;
  c.lost_after_frames = 2;
  KeyframeTracker tracker(route, {}, c, 6.0);
  for (int i = 0; i < 3; ++i) tracker.update(black, {});
  EXPECT_FALSE(tracker.update(view(4), {}).relocalised);  // lost: K4 found once, waiting
  EXPECT_EQ(tracker.update(view(6), {}).state, TrackingState::Tracking);  // where it was: found by K_l
  for (int i = 0; i < 2; ++i) EXPECT_EQ(tracker.update(black, {}).state, i ? TrackingState::Lost : TrackingState::Searching);
  const TrackingResult once = tracker.update(view(4), {});  // the first search of the new lost spell
  EXPECT_FALSE(once.relocalised) << "confirmed by a find from before the tracker found the route again";
  EXPECT_TRUE(tracker.update(view(4), {}).relocalised);
}

// Found by the campus path 2 soak with the detour on (seed 101): going round a parked cart, the camera
// looking past the route, three one-frame finds at 34 to 41 inliers (the noise floor is 20 to 30) walked
// the tracker back from keyframe 242 to 236 in 0.8 s while the robot drove on; it ended 2.5 m off.
// While detouring, a place found by search is taken only when the next frame finds it too, lost or not.
TEST(KeyframeTrackerPrediction, WhileDetouringAPlaceFoundBySearchNeedsConfirmingToo) {
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> distinct;
  for (int i = 0; i < 12; ++i) distinct.push_back(ffi::test::texturedScene({640, 480}, 200 + i));
  MemoryKeyframes route(distinct, orb);
  const auto black = orb.detectAndCompute(cv::Mat::zeros(480, 640, CV_8UC1));
  const auto view = [&](int k) { return orb.detectAndCompute(distinct[static_cast<std::size_t>(k)]); };
  {
    KeyframeTracker tracker(route, {}, {}, 6.0);  // searching, not lost (lost_after_frames 10)
    tracker.setDetouring(true);
    EXPECT_EQ(tracker.update(black, {}).state, TrackingState::Searching);
    const TrackingResult once = tracker.update(view(4), {});
    EXPECT_FALSE(once.relocalised);
    EXPECT_EQ(once.state, TrackingState::Searching);
    EXPECT_NEAR(once.position, 6.0, 1e-9);  // the odometry's position (no travel), not the find's
    const TrackingResult twice = tracker.update(view(4), {});
    EXPECT_TRUE(twice.relocalised);
    EXPECT_EQ(twice.tracked, 4u);
  }
  {
    // Two frames that find different places: neither is taken; the second, found again, is.
    KeyframeTracker tracker(route, {}, {}, 6.0);
    tracker.setDetouring(true);
    tracker.update(black, {});
    EXPECT_FALSE(tracker.update(view(4), {}).relocalised);
    EXPECT_FALSE(tracker.update(view(8), {}).relocalised);
    EXPECT_TRUE(tracker.update(view(8), {}).relocalised);
  }
  {
    // The detour over, a find is taken at once again (searching, as before).
    KeyframeTracker tracker(route, {}, {}, 6.0);
    tracker.setDetouring(true);
    tracker.update(black, {});
    tracker.setDetouring(false);
    EXPECT_TRUE(tracker.update(view(4), {}).relocalised);
  }
}

// Found in CI (twice): on the campus leg the robot waited behind a person, the tracker got lost, and the
// search, widened to 12 keyframes whatever the robot did, took a place 13 keyframes ahead; arrival was
// then declared 3.0 m early. A lost robot is stopped: the search reaches as far as the position's
// uncertainty (relocalise_gate_sigmas standard deviations), which grows with odometry travel.
TEST(KeyframeTrackerPrediction, ALostRobotThatHasNotMovedIsSearchedForNearWhereItWas) {
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> distinct;
  for (int i = 0; i < 24; ++i) distinct.push_back(ffi::test::texturedScene({640, 480}, 300 + i));
  MemoryKeyframes route(distinct, orb);  // 0.2 m apart
  const auto black = orb.detectAndCompute(cv::Mat::zeros(480, 640, CV_8UC1));
  const auto far_view = orb.detectAndCompute(distinct[4]);  // 8 keyframes behind where it got lost
  TrackingConfig c;
  c.lost_after_frames = 2;
  KeyframeTracker tracker(route, {}, c, 12.0);
  for (int i = 0; i < 3; ++i) tracker.update(black, {});
  // Standing still: the search stays at search_window (4) round keyframe 12, however often K4 is seen.
  for (int i = 0; i < 4; ++i) {
    const TrackingResult r = tracker.update(far_view, {});
    EXPECT_FALSE(r.relocalised);
    EXPECT_EQ(r.state, TrackingState::Lost);
    EXPECT_EQ(std::count(r.matched.begin(), r.matched.end(), 4u), 0);
    EXPECT_LE(r.matched.size(), 9u);
  }
  // Driving to and fro a keyframe at a time (0.31 keyframes^2 each) makes the position uncertain
  // enough for three standard deviations to reach 8 keyframes; then K4 is found and confirmed.
  for (int i = 0; i < 20; ++i) tracker.update(black, BodyMotion{i % 2 ? -0.2 : 0.2, 0.0, 0.0});
  EXPECT_FALSE(tracker.update(far_view, {}).relocalised);  // found once
  const TrackingResult found = tracker.update(far_view, {});
  EXPECT_TRUE(found.relocalised);
  EXPECT_EQ(found.tracked, 4u);
  // Found in the next CI run: not yet lost, close behind a person, the searching tracker took a
  // keyframe 8 back at 59 inliers against 24 and stayed behind until the robot had driven past the end.
  // Searching with a certain position looks 2 keyframes each side.
  TrackingConfig patient;  // lost after 10 frames
  KeyframeTracker confident(route, {}, patient, 12.0);
  for (int i = 0; i < 5; ++i) confident.update(orb.detectAndCompute(distinct[12]), {});
  for (int i = 0; i < 5; ++i) {
    const TrackingResult r = confident.update(far_view, {});
    EXPECT_FALSE(r.relocalised);
    EXPECT_EQ(r.state, TrackingState::Searching);
    EXPECT_EQ(std::count(r.matched.begin(), r.matched.end(), 4u), 0);
  }
}

// -------------------------------------------------------------------------- RepeatLoop::step on fakes
TEST(RepeatLoopStep, DrivesWithAFreeScanWithinTheAccelerationLimit) {
  LoopRig rig;
  auto& loop = rig.make();
  rig.lidar.scans.push_back(openScan());
  const auto r = rig.stepOn(rig.route.images[0], 0);
  EXPECT_EQ(r.decision, Decision::Drive) << r.stop_detail;
  ASSERT_EQ(rig.base.commands.size(), 1u);
  EXPECT_GT(rig.base.commands[0].v, 0.0);
  EXPECT_LE(rig.base.commands[0].v, rig.config.candidates.max_accel * rig.config.candidates.control_period_s + 1e-9);
  EXPECT_EQ(r.state, TrackingState::Tracking);
  EXPECT_EQ(r.tracked, 0u);
  EXPECT_EQ(loop.trackedKeyframe(), 0u);
  // The record is the typed one, and survives its own serialiser unchanged.
  const auto back = cycleRecordFromJson(toJson(r));
  EXPECT_EQ(toJson(back), toJson(r));
}

// The goal comes from the proportional steering (heading_controller.hpp) by default, with its error and
// gain in the telemetry; with steering.proportional off it is the movement probability's goal.
TEST(RepeatLoopStep, TheGoalIsTheProportionalSteeringsUnlessItIsOff) {
  for (const bool proportional : {true, false}) {
    RepeatConfig c;
    c.steering.proportional = proportional;
    c.steering.place_sigma_kf = 0.0;  // the paper's weights at K_l, so that the window's flows alone give the error below
    LoopRig rig(6, c);
    rig.make();
    CycleRecord r;
    double omega_before = 0.0;  // the command the last cycle started from (zero after a stop)
    for (int k = 0; k < 3; ++k) {
      omega_before = r.command.omega;
      rig.lidar.scans.push_back(openScan());
      // Between K_1 and K_2, every 100 ms, each image 200 ms old when its cycle runs.
      rig.clock.t = k * 100 * kMs + 200 * kMs;
      r = rig.loop->step({k * 100 * kMs, ffi::test::window(rig.route.scene, 45)}, rig.clock.t);
    }
    ASSERT_TRUE(std::any_of(r.flows.begin(), r.flows.end(), [](const auto& f) { return f && std::abs(*f) > 5.0; }));
    SteeringInputs in;
    in.flows = r.flows;
    in.image_width_px = 640;
    in.turn_rate = omega_before;
    in.latency_s = 0.2;
    in.period_s = 0.1;
    in.horizon_s = c.candidates.horizon_s;
    if (proportional) {
      ASSERT_TRUE(r.heading_error_deg.has_value());
      const SteeringResult expected = steerTowardsRoute(in, c.steering);  // no intrinsics: the fallback field of view
      EXPECT_NEAR(*r.heading_error_deg, expected.heading_error_deg, 1e-9);
      EXPECT_NEAR(*r.steering_gain_per_s, c.steering.delay_margin / 0.25, 1e-9);  // tau = 0.2 + 0.1 / 2: 2.4 / s, below 3
      EXPECT_NEAR(r.goal_deg, *r.heading_error_deg * *r.steering_gain_per_s * c.candidates.horizon_s / 2.0, 1e-6);  // a straight route: no feed-forward
    } else {
      EXPECT_FALSE(r.heading_error_deg.has_value());
      EXPECT_NEAR(r.goal_deg, 45.0 * (r.probability[1] - r.probability[2]), 1e-6);
    }
  }
}

TEST(RepeatLoopStep, NoMotionBeforeTheFirstScan) {
  LoopRig rig;
  rig.make();
  const auto r = rig.stepOn(rig.route.images[0], 0);
  EXPECT_EQ(r.decision, Decision::Stop);
  EXPECT_EQ(r.stop_reason, StopReason::NoFirstScan);
  EXPECT_TRUE(rig.base.commands.empty());
  EXPECT_EQ(rig.base.stops, 1);
}

TEST(RepeatLoopStep, AScanWithoutValidReturnsStopsWithItsOwnReason) {
  LoopRig rig;
  rig.make();
  rig.lidar.scans.push_back(nanScan());
  const auto r = rig.stepOn(rig.route.images[0], 0);
  EXPECT_EQ(r.stop_reason, StopReason::ScanInvalid);
  EXPECT_TRUE(rig.base.commands.empty());
}

TEST(RepeatLoopStep, StaleLidarStops) {
  LoopRig rig;
  rig.make();
  rig.lidar.scans.push_back(openScan());
  EXPECT_EQ(rig.stepOn(rig.route.images[0], 0).decision, Decision::Drive);
  const auto r = rig.stepOn(rig.route.images[0], 600 * kMs);  // no scan since t = 0; limit 0.5 s
  EXPECT_EQ(r.stop_reason, StopReason::LidarStale);
  EXPECT_DOUBLE_EQ(rig.base.last.v, 0.0);
}

TEST(RepeatLoopStep, StaleCameraStops) {
  LoopRig rig;
  auto& loop = rig.make();
  rig.lidar.scans.push_back(openScan());
  EXPECT_EQ(rig.stepOn(rig.route.images[0], 0).decision, Decision::Drive);
  rig.clock.t = 200 * kMs;
  const auto r = loop.stepWithoutFrame(200 * kMs);
  EXPECT_EQ(r.stop_reason, StopReason::CameraStale);
  EXPECT_FALSE(r.frame.has_value());
  EXPECT_EQ(rig.base.stops, 1);
}

// A cycle without a frame before the camera is stale stops as "no camera frame this cycle", never as
// "blocked" (no candidate was asked for): that misreport once stopped the ROS repeat on every scan.
TEST(RepeatLoopStep, ACycleWithoutAFrameIsACameraStopNotABlockedOne) {
  LoopRig rig;
  auto& loop = rig.make();
  rig.lidar.scans.push_back(openScan());
  EXPECT_EQ(rig.stepOn(rig.route.images[0], 0).decision, Decision::Drive);
  rig.clock.t = 50 * kMs;
  const auto r = loop.stepWithoutFrame(50 * kMs);
  EXPECT_EQ(r.decision, Decision::Stop);
  EXPECT_EQ(r.stop_reason, StopReason::CameraStale);
  EXPECT_NE(r.stop_detail.find("no camera frame this cycle"), std::string::npos) << r.stop_detail;
}

TEST(RepeatLoopStep, LostTrackingStops) {
  RepeatConfig c;
  c.tracking.lost_after_frames = 2;
  LoopRig rig(6, c);
  rig.make();
  const cv::Mat elsewhere = ffi::test::texturedScene({640, 480}, 999);
  CycleRecord r;
  for (int k = 0; k < 3; ++k) {
    rig.lidar.scans.push_back(openScan());
    r = rig.stepOn(elsewhere, k * 66 * kMs);
  }
  EXPECT_EQ(r.state, TrackingState::Lost);
  EXPECT_EQ(r.stop_reason, StopReason::TrackingLost);
}

TEST(RepeatLoopStep, AWallAheadBlocks) {
  {
    RepeatConfig c;
    c.candidates.turn_in_place = false;
    LoopRig rig(6, c);
    rig.make();
    rig.lidar.scans.push_back(wallAhead(0.45));
    const auto r = rig.stepOn(rig.route.images[0], 0);
    EXPECT_EQ(r.stop_reason, StopReason::Blocked);
    EXPECT_EQ(r.free_candidates, 0);
    EXPECT_TRUE(rig.base.commands.empty());
  }
  // Turning on the spot allowed (the default): the robot may turn towards the goal, never drive on.
  LoopRig rig;
  rig.make();
  for (int k = 0; k < 5; ++k) {
    rig.lidar.scans.push_back(wallAhead(0.45));
    const auto r = rig.stepOn(rig.route.images[0], k * 66 * kMs);
    EXPECT_EQ(r.free_candidates, 0);
    EXPECT_TRUE(r.stop_reason == StopReason::Blocked || (r.decision == Decision::Drive && r.command.v == 0.0)) << r.stop_detail;
  }
  for (const auto& command : rig.base.commands) EXPECT_EQ(command.v, 0.0);
}

// The office walkway's stall: the robot stands in front of a wall with nothing free ahead and cannot
// turn (the goal straight ahead). With odometry it backs off after recovery.stuck_after_s, straight and
// slowly, then drives on no faster than the slowest set; without odometry (progress cannot be measured)
// it only waits.
TEST(RepeatLoopStep, StuckInFrontOfAWallItBacksOffAfterStuckAfterSeconds) {
  LoopRig rig;
  rig.base.odom = ffi::msg::Odometry{};
  rig.make();
  CycleRecord r;
  int k = 0;
  const auto stepAt = [&](double x) {
    rig.base.odom->x = x;
    rig.lidar.scans.push_back(wallAhead(0.42));
    r = rig.stepOn(rig.route.images[0], k++ * 100 * kMs);
  };
  for (; k < 30;) {
    stepAt(0.0);
    ASSERT_FALSE(r.backing_off) << r.t;
    ASSERT_GE(r.command.v, 0.0);
  }
  double omega_before = 0.0;
  while (!r.backing_off && k < 31 + 10) {
    omega_before = r.command.omega;  // turning on the spot towards a goal a few degrees to one side, or stopped
    stepAt(0.0);
  }
  ASSERT_TRUE(r.backing_off);
  EXPECT_NEAR(r.t, rig.config.recovery.stuck_after_s, 0.15);
  EXPECT_EQ(r.decision, Decision::Drive) << r.stop_detail;
  EXPECT_LT(r.command.v, 0.0);
  EXPECT_LE(std::abs(r.command.omega), std::max(0.0, std::abs(omega_before) - 0.9 * rig.config.candidates.max_turn_accel * rig.config.candidates.control_period_s));  // braking the turn
  EXPECT_GE(r.command.v, -rig.config.recovery.backoff_speed);
  ASSERT_FALSE(rig.log.empty());
  // The cycle's lines: "backing off ...", then "resumed ..." when the cycle before was a stop.
  const auto said = [&](const std::string& what, std::size_t last_n) {
    for (std::size_t i = rig.log.size() > last_n ? rig.log.size() - last_n : 0; i < rig.log.size(); ++i) {
      if (rig.log[i].find(what) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(said("backing off", 2)) << rig.log.back();
  stepAt(-0.15);
  EXPECT_TRUE(r.backing_off);
  // Backed off 0.3 m, and the wall moved back with it: forward again, at most at the slowest set.
  rig.base.odom->x = -0.3;
  rig.lidar.scans.push_back(openScan());
  r = rig.stepOn(rig.route.images[0], k++ * 100 * kMs);
  EXPECT_FALSE(r.backing_off);
  EXPECT_NE(rig.log.back().find("back-off ended"), std::string::npos) << rig.log.back();
  rig.lidar.scans.push_back(openScan());
  r = rig.stepOn(rig.route.images[0], k++ * 100 * kMs);
  EXPECT_EQ(r.decision, Decision::Drive) << r.stop_detail;
  EXPECT_GT(r.command.v, 0.0);
  EXPECT_LE(r.wanted_speed, rig.config.candidates.slow_speed + 1e-12);

  // Paused or the LiDAR gone stale in the middle of a back-off: the supervisor stops the base, and the
  // back-off is over.
  for (const bool pause : {true, false}) {
    LoopRig other;
    other.base.odom = ffi::msg::Odometry{};
    auto& loop = other.make();
    CycleRecord o;
    int n = 0;
    while (!o.backing_off && n < 45) {
      other.lidar.scans.push_back(wallAhead(0.42));
      o = other.stepOn(other.route.images[0], n++ * 100 * kMs);
    }
    ASSERT_TRUE(o.backing_off);
    if (pause) {
      loop.setPaused(true);
      other.lidar.scans.push_back(wallAhead(0.42));
    }  // else: no scan, and 0.6 s later it is stale
    o = other.stepOn(other.route.images[0], (n + 5) * 100 * kMs);
    EXPECT_EQ(o.decision, Decision::Stop);
    EXPECT_EQ(o.stop_reason, pause ? StopReason::Paused : StopReason::LidarStale);
    EXPECT_DOUBLE_EQ(other.base.last.v, 0.0);
    if (pause) {
      EXPECT_FALSE(o.backing_off);
    }
  }

  LoopRig blind;  // no odometry
  blind.make();
  for (int i = 0; i < 60; ++i) {
    blind.lidar.scans.push_back(wallAhead(0.42));
    const auto b = blind.stepOn(blind.route.images[0], i * 100 * kMs);
    EXPECT_FALSE(b.backing_off);
    EXPECT_GE(b.command.v, 0.0);
  }
}

TEST(RepeatLoopStep, ADamagedKeyframeIsAFaultThatStopsTheBase) {
  LoopRig rig;
  rig.keyframes_.damaged = 1;  // K_{l+1} of the first frame
  rig.make();
  rig.lidar.scans.push_back(openScan());
  const auto r = rig.stepOn(rig.route.images[0], 0);
  EXPECT_EQ(r.stop_reason, StopReason::Fault);
  EXPECT_NE(r.stop_detail.find("damaged"), std::string::npos) << r.stop_detail;
  EXPECT_EQ(rig.base.stops, 1);
  EXPECT_TRUE(rig.base.commands.empty());
  ASSERT_FALSE(rig.log.empty());
  EXPECT_EQ(rig.log.back().rfind("fault: ", 0), 0u) << rig.log.back();
}

TEST(RepeatLoopStep, ArrivesAtTheLastKeyframeAfterConfirmation) {
  LoopRig rig(2);
  rig.make();
  rig.lidar.scans.push_back(openScan());
  const auto first = rig.stepOn(rig.route.images[1], 0);
  EXPECT_NE(first.decision, Decision::Arrived);  // confirm_frames = 2
  const auto second = rig.stepOn(rig.route.images[1], 66 * kMs);
  EXPECT_EQ(second.decision, Decision::Arrived);
  EXPECT_TRUE(rig.loop->arrived());
  EXPECT_GE(rig.base.stops, 1);
  EXPECT_DOUBLE_EQ(rig.base.last.v, 0.0);
}

TEST(RepeatLoopStep, PausedStopsAndResumes) {
  LoopRig rig;
  auto& loop = rig.make();
  rig.lidar.scans.push_back(openScan());
  loop.setPaused(true);
  EXPECT_EQ(rig.stepOn(rig.route.images[0], 0).stop_reason, StopReason::Paused);
  loop.setPaused(false);
  EXPECT_EQ(rig.stepOn(rig.route.images[0], 66 * kMs).decision, Decision::Drive);
}

TEST(RepeatLoopRun, AFaultEndsTheRunWithTheBaseStoppedAndTheLastRecordWritten) {
  LoopRig rig;
  rig.keyframes_.damaged = 1;
  std::vector<CycleRecord> records;
  RepeatHooks hooks;
  hooks.telemetry = [&](const CycleRecord& r) { records.push_back(r); };
  RepeatLoop loop(rig.keyframes_, rig.orb, rig.config, {rig.camera, &rig.lidar, rig.base, rig.clock}, hooks);
  rig.lidar.scans.push_back(openScan());
  for (int i = 0; i < 5; ++i) rig.camera.frames.push_back({i * 66 * kMs, rig.route.images[0]});
  const auto outcome = loop.run();
  EXPECT_EQ(outcome.status, RepeatStatus::Fault);
  EXPECT_NE(outcome.fault.find("damaged"), std::string::npos) << outcome.fault;
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records.back().stop_reason, StopReason::Fault);
  EXPECT_GE(rig.base.stops, 1);
  EXPECT_TRUE(rig.base.commands.empty());
}

TEST(RepeatLoopNoLidar, AMissingLidarMustBeChosenAndCapsTheSpeed) {
  LoopRig rig;
  EXPECT_THROW(rig.make(/*with_lidar=*/false), std::invalid_argument);
  rig.config.safety.use_lidar = false;
  rig.make(false);
  const auto r = rig.stepOn(rig.route.images[0], 0);
  EXPECT_EQ(r.decision, Decision::Drive) << r.stop_detail;
  EXPECT_LE(r.wanted_speed, rig.config.safety.no_lidar_max_speed + 1e-12);
}

// The odometry bridge in the loop (odometry_bridge.hpp): after a confident match the images stop
// matching; with odometry the robot drives on along the taught path for bridge.max_distance_m, then stops
// as lost; without odometry, or on a black image, it stops at once; driven to the end it arrives "by odometry".
TEST(RepeatLoopStep, ImagesThatStopMatchingAreBridgedByOdometryForAtMostItsDistance) {
  RepeatConfig c;
  c.tracking.lost_after_frames = 2;
  c.bridge.max_distance_m = 0.5;
  const cv::Mat elsewhere = ffi::test::texturedScene({640, 480}, 999);
  const cv::Mat black = cv::Mat::zeros(480, 640, CV_8UC3);
  for (const int variant : {0, 1, 2}) {  // 0: odometry, 1: no odometry, 2: black images
    LoopRig rig(10, c);  // keyframes 0.2 m apart along x: the route is 1.8 m long
    rig.make();
    if (variant != 1) rig.base.odom = ffi::msg::Odometry{};
    rig.lidar.scans.push_back(openScan());
    ASSERT_EQ(rig.stepOn(rig.route.images[0], 0).decision, Decision::Drive);
    CycleRecord r;
    double x = 0.0;
    int bridged = 0;
    for (int k = 1; k <= 14; ++k) {
      if (variant != 1) rig.base.odom->x = x += 0.05;
      rig.lidar.scans.push_back(openScan());
      r = rig.stepOn(variant == 2 ? black : elsewhere, k * 66 * kMs);
      if (r.bridge_m) {
        ++bridged;
        EXPECT_EQ(r.decision, Decision::Drive) << k << " " << r.stop_detail;
        EXPECT_LE(*r.bridge_m, c.bridge.max_distance_m + 1e-9);
        EXPECT_LE(r.wanted_speed, c.bridge.max_speed + 1e-9);
        // Where the bridge has the robot, and the keyframe reported: anchored at keyframe 0, 0.2 m apart.
        ASSERT_TRUE(r.bridge_position) << k;
        EXPECT_NEAR(*r.bridge_position, x / 0.2, 0.3) << k;
        EXPECT_EQ(r.tracked, static_cast<std::size_t>(std::lround(*r.bridge_position))) << k;
      } else {
        EXPECT_FALSE(r.bridge_position) << k;
      }
    }
    EXPECT_EQ(r.state, TrackingState::Lost) << variant;
    EXPECT_EQ(r.stop_reason, StopReason::TrackingLost) << variant;  // 0.7 m driven: the 0.5 m are used up
    EXPECT_FALSE(r.bridge_m);
    if (variant == 0) {
      EXPECT_GE(bridged, 9);  // 0.05 to 0.45 or 0.5 m (the sum of 0.05 steps may pass 0.5 by a rounding)
      EXPECT_LE(bridged, 10);
      const auto said = [&](const std::string& what) {
        return std::any_of(rig.log.begin(), rig.log.end(), [&](const std::string& l) { return l.find(what) != std::string::npos; });
      };
      EXPECT_TRUE(said("bridging by odometry")) << rig.log.size();
      EXPECT_TRUE(said("bridge ended"));
    } else {
      EXPECT_EQ(bridged, 0) << variant;  // no odometry, or no features: nothing to steer by
    }
  }
  // With enough distance, driven to the route's end by odometry: arrived, and said so.
  c.bridge.max_distance_m = 5.0;
  LoopRig rig(10, c);
  auto& loop = rig.make();
  rig.base.odom = ffi::msg::Odometry{};
  rig.lidar.scans.push_back(openScan());
  rig.stepOn(rig.route.images[0], 0);
  CycleRecord r;
  int braked = 0;
  for (int k = 1; k <= 40 && r.decision != Decision::Arrived; ++k) {
    rig.base.odom->x = std::min(1.8, 0.05 * k);
    rig.lidar.scans.push_back(openScan());
    r = rig.stepOn(elsewhere, k * 66 * kMs);
    if (r.bridge_m && rig.base.odom->x >= 1.75 - 1e-9 && r.decision == Decision::Drive) {
      // Braked towards the end as before a corner: at most sqrt(0.1^2 + 2 x 0.3 x 0.05) = 0.2 m/s 5 cm before it.
      EXPECT_LE(r.wanted_speed, 0.2 + 1e-6) << k;
      ++braked;
    }
  }
  EXPECT_GE(braked, 1);
  EXPECT_EQ(r.decision, Decision::Arrived);
  EXPECT_TRUE(loop.arrived());
  EXPECT_EQ(r.tracked, 9u);
  ASSERT_FALSE(rig.log.empty());
  EXPECT_NE(rig.log.back().find("by odometry"), std::string::npos) << rig.log.back();
}

// The odometry-replay baseline in the loop (repeat.method: odometry_replay): no image is looked at (an
// unrelated or black image changes nothing), the robot drives along the taught path by odometry and
// arrives by odometry at the end; without odometry it stops as lost.
TEST(RepeatLoopStep, OdometryReplayDrivesByOdometryAloneAndStopsWithoutIt) {
  RepeatConfig c;
  c.method = RepeatMethod::OdometryReplay;
  const cv::Mat black = cv::Mat::zeros(480, 640, CV_8UC3);
  {
    LoopRig rig(10, c);  // keyframes 0.2 m apart along x: 1.8 m
    auto& loop = rig.make();
    rig.base.odom = ffi::msg::Odometry{};
    CycleRecord r;
    int driven = 0;
    for (int k = 0; k <= 60 && r.decision != Decision::Arrived; ++k) {
      rig.base.odom->x = std::min(1.8, 0.05 * k);
      rig.lidar.scans.push_back(openScan());
      r = rig.stepOn(black, k * 66 * kMs);
      EXPECT_EQ(r.features, 0) << "odometry replay extracted features";
      EXPECT_TRUE(r.matched.empty());
      if (r.decision == Decision::Drive) {
        ++driven;
        EXPECT_NEAR(static_cast<double>(r.tracked), std::min(1.8, 0.05 * k) / 0.2, 0.51) << k;  // the keyframe at the odometry
      }
    }
    EXPECT_GE(driven, 30);
    EXPECT_EQ(r.decision, Decision::Arrived);
    EXPECT_TRUE(loop.arrived());
    EXPECT_EQ(r.tracked, 9u);
    EXPECT_NE(rig.log.back().find("by odometry"), std::string::npos) << rig.log.back();
  }
  {
    LoopRig rig(10, c);
    rig.make();
    rig.lidar.scans.push_back(openScan());
    const CycleRecord r = rig.stepOn(rig.route.images[0], 0);  // the keyframe's own image, but no odometry
    EXPECT_EQ(r.decision, Decision::Stop);
    EXPECT_EQ(r.stop_reason, StopReason::TrackingLost);
  }
}

// The Bearnav-style baseline in the loop (repeat.method: bearnav): the keyframe is the one at the
// odometry's distance along the route, matched with the next and nothing else (no tracking, no search);
// an unrelated image leaves it driving uncorrected (searching), and it arrives by odometry.
TEST(RepeatLoopStep, BearnavMatchesTheKeyframeAtTheOdometryDistanceAndDrivesOnWithoutAMatch) {
  RepeatConfig c;
  c.method = RepeatMethod::Bearnav;
  const cv::Mat elsewhere = ffi::test::texturedScene({640, 480}, 999);
  LoopRig rig(10, c);  // keyframes 0.2 m apart along x
  auto& loop = rig.make();
  rig.base.odom = ffi::msg::Odometry{};
  CycleRecord r;
  for (int k = 0; k <= 60 && r.decision != Decision::Arrived; ++k) {
    const double x = std::min(1.8, 0.05 * k);
    rig.base.odom->x = x;
    rig.lidar.scans.push_back(openScan());
    const std::size_t nearest = static_cast<std::size_t>(std::lround(x / 0.2));
    r = rig.stepOn(k % 3 == 2 ? elsewhere : rig.route.images[nearest], k * 66 * kMs);
    if (r.decision == Decision::Arrived) break;
    EXPECT_EQ(r.decision, Decision::Drive) << k << " " << r.stop_detail;
    ASSERT_FALSE(r.matched.empty()) << k;
    EXPECT_NEAR(static_cast<double>(r.matched[0].keyframe), x / 0.2, 0.51) << k;  // the keyframe at the odometry
    EXPECT_LE(r.matched.size(), 2u);
    EXPECT_EQ(r.state, k % 3 == 2 ? TrackingState::Searching : TrackingState::Tracking) << k;
  }
  EXPECT_EQ(r.decision, Decision::Arrived);
  EXPECT_TRUE(loop.arrived());
}

// The published behaviour in the loop (repeat.method: published): the image is looked at on one frame
// in decision_every_frames, the goal is kept in between, and the run ends stop_keyframes_before_end
// keyframes before the last.
TEST(RepeatLoopStep, PublishedBehaviourDecidesOncePerNFramesAndEndsBeforeTheLast) {
  RepeatConfig c;
  c.method = RepeatMethod::Published;
  c.published.decision_every_frames = 4;
  c.published.stop_keyframes_before_end = 3;
  LoopRig rig(10, c);  // keyframes 0.2 m apart along x
  auto& loop = rig.make();
  rig.base.odom = ffi::msg::Odometry{};
  // Decision frames see the keyframe's image shifted 80 px (a flow beyond the 28.5 px dead band: a
  // 45 degree goal); the frames between see it unshifted, and must keep the decision's goal.
  const auto shifted = [](const cv::Mat& image) {
    cv::Mat out;
    const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, 80, 0, 1, 0);
    cv::warpAffine(image, out, m, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    return out;
  };
  CycleRecord r;
  int frames = 0, looked = 0, turned = 0;
  std::optional<double> held;
  for (int k = 0; k <= 80 && r.decision != Decision::Arrived; ++k, ++frames) {
    const double x = std::min(1.8, 0.025 * k);
    rig.base.odom->x = x;
    rig.lidar.scans.push_back(openScan());
    const cv::Mat& image = rig.route.images[static_cast<std::size_t>(std::lround(x / 0.2))];
    r = rig.stepOn(k % 4 == 0 ? shifted(image) : image, k * 66 * kMs);
    if (r.features > 0) {
      ++looked;
      EXPECT_EQ(k % 4, 0) << "looked at a frame between decisions: " << k;
      held = r.goal_deg;
      if (std::abs(r.goal_deg) == 45.0) ++turned;
    } else if (held && r.decision == Decision::Drive) {
      EXPECT_DOUBLE_EQ(r.goal_deg, *held) << k;
    }
  }
  EXPECT_EQ(r.decision, Decision::Arrived);
  EXPECT_TRUE(loop.arrived());
  EXPECT_GE(r.tracked, 6u);  // 3 before the last (9)
  EXPECT_LE(r.tracked, 7u);
  EXPECT_EQ(looked, (frames + 3) / 4);  // the first frame and every fourth
  EXPECT_GE(turned, 2) << "no decision was outside the dead band";
}
