// The repeat runtime's pure parts on hand-made input: movement probability, obstacle grid (PCL),
// trajectory candidates and the paper's score, keyframe tracking on a synthetic route.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ffi/repeat/keyframe_tracker.hpp"
#include "ffi/repeat/motion_probability.hpp"
#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/repeat_config.hpp"
#include "ffi/repeat/route_keyframes.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"
#include "ffi/vision/feature_set_codec.hpp"
#include "ffi/vision/orb_extractor.hpp"
#include "fixtures.hpp"
#include "synthetic_route_map.hpp"
#include "laser_scans.hpp"
#include "synthetic_images.hpp"
#include "temp_dir.hpp"

using namespace ffi::repeat;

TEST(MotionProbability, PaperFormulaWithSigma20AndWindowWeights) {
  // One flow of 0: certainly straight.
  auto d = motionProbability({0.0, 0.0}, 640);
  EXPECT_NEAR(d.probability[0], 1.0, 1e-12);
  EXPECT_EQ(d.event, MotionEvent::Straight);
  // f0 = 20 px (one sigma), f1 = 40 px: hand computation of the normalised sums.
  d = motionProbability({20.0, 40.0}, 640);
  const double w1 = std::exp(-1.0 / 8.0), g0 = std::exp(-0.5), g1 = std::exp(-2.0);
  const double p0 = g0 + w1 * g1, p1 = (1 - g0) + w1 * (1 - g1);
  EXPECT_NEAR(d.probability[0], p0 / (p0 + p1), 1e-12);
  EXPECT_NEAR(d.probability[1], p1 / (p0 + p1), 1e-12);
  EXPECT_EQ(d.probability[2], 0.0);
  EXPECT_EQ(d.event, MotionEvent::Left);  // f > 0: the keyframe's view lies to the left
  EXPECT_EQ(motionProbability({-60.0, -50.0}, 640).event, MotionEvent::Right);
  // Sigma scales with the image width: 40 px on a 1280 px image is one (scaled) sigma.
  EXPECT_NEAR(motionProbability({40.0}, 1280).probability[0], motionProbability({20.0}, 640).probability[0], 1e-12);
  // No valid flow: no decision.
  EXPECT_FALSE(motionProbability({std::nullopt, std::nullopt}, 640).valid);
  EXPECT_EQ(localGoal(MotionEvent::Left)[1], 1.0);
  MotionProbabilityConfig paper;
  paper.expected_direction = false;
  EXPECT_DOUBLE_EQ(goalDirectionDeg(motionProbability({80.0, 80.0}, 640), paper), 45.0);
  EXPECT_LT(std::abs(goalDirectionDeg(motionProbability({5.0, 5.0}, 640), {})), 2.0);
}

TEST(TrajectoryCandidates, PaperScoreAndObstacleRemoval) {
  EXPECT_DOUBLE_EQ(candidateScore(10.0, 10.0), 1.0);
  EXPECT_NEAR(candidateScore(45.0, 25.0), 1.0 - std::sqrt(std::sqrt(0.1)), 1e-12);
  const auto candidates = sampleCandidates({});
  EXPECT_EQ(candidates.size(), 3u * 21u);
  // Empty grid: the straight fast candidate for a straight goal.
  ObstacleGridConfig gc;
  const ObstacleGrid empty = buildObstacleGrid({}, gc);
  auto choice = chooseCandidate(candidates, empty, 0.0, 0.4);
  ASSERT_TRUE(choice.best);
  EXPECT_DOUBLE_EQ(choice.best->omega, 0.0);
  EXPECT_DOUBLE_EQ(choice.best->v, 0.4);
  choice = chooseCandidate(candidates, empty, 45.0, 0.1);
  EXPECT_GT(choice.best->omega, 0.5);
  EXPECT_NEAR(choice.best->end_direction_deg, 45.0, 5.0);  // its end point lies in the goal direction
  // With a minimum look-ahead the slow candidates sweep further: a gentler turn meets the same goal.
  CandidateConfig far;
  far.min_lookahead_m = 0.8;
  const auto longer = chooseCandidate(sampleCandidates(far), empty, 45.0, 0.1);
  ASSERT_TRUE(longer.best);
  EXPECT_LT(std::abs(longer.best->omega), std::abs(choice.best->omega));
  EXPECT_NEAR(longer.best->end_direction_deg, 45.0, 5.0);
  EXPECT_DOUBLE_EQ(choice.best->v, 0.1);
  // A wall 0.45 m ahead across the whole front: inflated by 0.4 m it leaves nothing free ahead.
  ffi::msg::LaserScan wall;
  wall.angle_min = -M_PI / 2;
  wall.angle_increment = M_PI / 180;
  wall.range_min = 0.05;
  wall.range_max = 10;
  for (int i = 0; i <= 180; ++i) {
    const double a = wall.angle_min + i * wall.angle_increment;
    wall.ranges.push_back(std::abs(std::cos(a)) > 0.2 ? static_cast<float>(0.45 / std::cos(a)) : std::nanf(""));
  }
  const ObstacleGrid blocked = buildObstacleGrid(wall, gc);
  EXPECT_GT(blocked.points_kept, 20);
  EXPECT_TRUE(blocked.blocked(0.45, 0.0));
  EXPECT_TRUE(blocked.blocked(0.1, 0.0));   // inflated by radius + margin
  EXPECT_FALSE(blocked.blocked(-0.5, 0.0)); // behind: free
  EXPECT_FALSE(chooseCandidate(candidates, blocked, 0.0, 0.4).best.has_value());
}

TEST(TrajectoryCandidates, DetoursFurtherThanTheDeviationLimitAreNotTaken) {
  const auto candidates = sampleCandidates({}, {0.4, 0.0});  // cruising at 0.4 m/s
  // A person 1.2 m straight ahead: the straight and gently turning candidates are blocked, the sharp
  // left and right turns stay free.
  ffi::msg::LaserScan person;
  person.angle_min = -M_PI;
  person.angle_increment = M_PI / 180;
  person.range_min = 0.05;
  person.range_max = 10;
  for (int i = 0; i < 360; ++i) {
    const double a = person.angle_min + i * person.angle_increment;
    person.ranges.push_back(std::abs(a) < 0.12 ? 1.2f : std::nanf(""));
  }
  ObstacleGridConfig gc;
  const ObstacleGrid grid = buildObstacleGrid(person, gc);
  const auto any = chooseCandidate(candidates, grid, 0.0, 0.4, 180.0);
  ASSERT_TRUE(any.best);  // without a limit: a sharp detour
  const double detour_deg = std::abs(any.best->end_direction_deg);
  EXPECT_GT(detour_deg, 5.0);
  const auto limited = chooseCandidate(candidates, grid, 0.0, 0.4, detour_deg - 1.0);
  EXPECT_GT(limited.free, 0);
  EXPECT_LT(limited.usable, limited.free);
  if (limited.best) {
    EXPECT_LE(std::abs(limited.best->end_direction_deg), detour_deg - 1.0);
  }
  EXPECT_EQ(limited.usable == 0, !limited.best.has_value());
  // A goal off to the left moves the window with it.
  const auto left = chooseCandidate(candidates, grid, 40.0, 0.4, 10.0);
  ASSERT_TRUE(left.best);
  EXPECT_NEAR(left.best->end_direction_deg, 40.0, 10.0);
}

// The keeping-clear term: a wall along the left, 0.62 m from the robot's centre (0.32 m beyond its
// radius), the goal 25 deg towards it, at 0.4 m/s. The paper's score turns towards the wall; with clearance_weight
// 0.5 (clearance_ref_m 0.3) the paths that would come within 0.3 m of it lose score: the paper's choice
// (0.24 rad/s, down to 0.15 m from the wall) gives way to a straighter one that keeps 0.3 m; both are free.
TEST(TrajectoryCandidates, TheKeepingClearTermPrefersPathsThatStayClear) {
  const ffi::msg::LaserScan wall = ffi::test::wallOnTheLeft(0.62);
  const ObstacleGrid grid = buildObstacleGrid(wall, {});
  ASSERT_FALSE(grid.blocked(0.0, 0.0));
  const CandidateConfig config;
  const auto candidates = sampleCandidates(config, {0.4, 0.0});
  const auto plain = chooseCandidate(candidates, grid, 25.0, 0.4, 30.0);
  ASSERT_TRUE(plain.best);
  EXPECT_GT(plain.best->omega, 0.0);
  const auto clear = chooseCandidate(candidates, grid, 25.0, 0.4, 30.0, {}, {0.5, 0.3});
  ASSERT_TRUE(clear.best);
  EXPECT_LT(clear.best->omega, plain.best->omega);
  EXPECT_GT(candidateClearance(*clear.best, grid), candidateClearance(*plain.best, grid));
  EXPECT_LT(candidateClearance(*plain.best, grid), 0.3);
  EXPECT_EQ(clear.free, plain.free);  // it ranks, it never blocks
  // Nothing near: the term costs nothing and the choice is the paper's.
  const ObstacleGrid empty = buildObstacleGrid(ffi::msg::LaserScan{}, {});
  const auto open = chooseCandidate(candidates, empty, 12.0, 0.1, 30.0, {}, {0.5, 0.3});
  const auto paper = chooseCandidate(candidates, empty, 12.0, 0.1, 30.0);
  ASSERT_TRUE(open.best && paper.best);
  EXPECT_DOUBLE_EQ(open.best->omega, paper.best->omega);
  EXPECT_DOUBLE_EQ(open.score, paper.score);
}

TEST(ObstacleGrid, FiltersNaNSelfHitsAndIsolatedReturns) {
  ffi::msg::LaserScan scan;
  scan.angle_min = 0.0;
  scan.angle_increment = 2 * M_PI / 360;
  scan.range_min = 0.05;
  scan.range_max = 20;
  scan.ranges.assign(360, std::numeric_limits<float>::quiet_NaN());  // nothing but NaN: no crash, no point, nothing valid
  ObstacleGridConfig config;
  EXPECT_EQ(buildObstacleGrid(scan, config).points_in, 0);
  EXPECT_EQ(buildObstacleGrid(scan, config).validFraction(), 0.0);
  for (int i = 0; i < 360; ++i) scan.ranges[static_cast<std::size_t>(i)] = 0.2f;  // hits on the robot's own parts
  scan.ranges[90] = std::numeric_limits<float>::infinity();
  scan.ranges[91] = -1.f;
  ObstacleGridConfig with_mast = config;
  with_mast.self_filter_radius_m = 0.22;
  const ObstacleGrid self = buildObstacleGrid(scan, with_mast);
  EXPECT_EQ(self.points_in, 358);
  EXPECT_EQ(cv::countNonZero(self.occupied), 0) << "hits on the robot itself were kept";
  // A wall segment 2 m ahead (beams -10..10 degrees) and one stray return 3 m to the left.
  for (int i = 0; i < 360; ++i) {
    const double a = i * scan.angle_increment;
    const double off = std::remainder(a, 2 * M_PI);
    scan.ranges[static_cast<std::size_t>(i)] = std::abs(off) < 10 * M_PI / 180 ? static_cast<float>(2.0 / std::cos(off)) : std::nanf("");
  }
  scan.ranges[90] = 3.0f;
  const ObstacleGrid g = buildObstacleGrid(scan, config);
  EXPECT_TRUE(g.blocked(2.0, 0.0));
  EXPECT_EQ(g.occupied.at<uchar>(g.toCell(0.0, 3.0)), 0) << "the stray return survived outlier removal";
}

using ffi::test::writeRouteMap;

// A turn taught on the spot: keyframes 3 degrees apart (views 30 px apart), the robot turning 1.5 keyframes
// per frame while its odometry reports half of that. With K_l and K_l+1 alone the measurement can never be
// ahead of l + 1 and the position falls behind by more than 2 keyframes; with K_l+2 in the window
// (turn_lookahead_deg) it keeps within 2, and the steering flows are those of the two keyframes matched
// last (K_l+1, K_l+2) whenever K_l+2 wins.
TEST(KeyframeTracker, KeepsUpThroughATurnTaughtOnTheSpotWithTheLookahead) {
  ffi::test::TempDir dir;
  const cv::Mat scene = ffi::test::texturedScene({640 + 16 * 30 + 40, 500}, 29);
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images;
  for (int i = 0; i < 16; ++i) images.push_back(ffi::test::window(scene, 30 * i));
  const double step = 3.0 * M_PI / 180.0;
  writeRouteMap(dir / "turn.ffimap", images, orb, {0.0, 0.0, step});
  const auto map = ffi::mapformat::MapStore::open(dir / "turn.ffimap");
  const auto worstLag = [&](double lookahead_deg) {
    RouteKeyframes route(map, "");
    TrackingConfig config;
    config.turn_lookahead_deg = lookahead_deg;
    KeyframeTracker tracker(route, {}, config);
    int worst = 0;
    for (int t = 0; t <= 9; ++t) {
      const double truth = 1.5 * t;  // keyframes
      const auto r = tracker.update(orb.detectAndCompute(ffi::test::window(scene, static_cast<int>(30 * truth))),
                                    BodyMotion{0.0, 0.0, t ? 0.75 * step : 0.0});  // odometry: half the turn
      EXPECT_EQ(r.state, TrackingState::Tracking) << t;
      worst = std::max(worst, static_cast<int>(std::lround(std::abs(truth - static_cast<double>(r.tracked)))));
      if (lookahead_deg > 0 && r.matched.size() == 3 && r.tracked == r.matched[2]) {
        EXPECT_EQ(r.flows.size(), 2u);
        if (r.flows.size() == 2 && r.flows[1]) {
          EXPECT_LT(std::abs(*r.flows[1]), 45.0) << "the flow of K_l+2, the keyframe the robot is at, steers";
        } else {
          ADD_FAILURE() << "no flow of K_l+2 at frame " << t;
        }
      }
    }
    return worst;
  };
  EXPECT_GT(worstLag(0.0), 2) << "without the lookahead the tracker kept up: the test shows nothing";
  EXPECT_LE(worstLag(2.0), 2);
}

// window_at_cell: where the odometry has carried the cell position past K_l+1 while the filter, pulled back
// by a match, still has l behind it, the keyframe ahead of the cell is matched too and wins when the robot
// is there (a corner's entry on the seasonal route: K_40 and K_41 tied while the robot had passed both).
// Keyframes 0.2 m apart on a straight, views 30 px apart; the live image is K_3's, the filter at 1.74.
TEST(KeyframeTracker, TheWindowReachesTheKeyframeAheadOfTheCellPosition) {
  ffi::test::TempDir dir;
  const cv::Mat scene = ffi::test::texturedScene({640 + 8 * 30 + 40, 500}, 31);
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images;
  for (int i = 0; i < 8; ++i) images.push_back(ffi::test::window(scene, 30 * i));
  writeRouteMap(dir / "straight.ffimap", images, orb);
  const auto map = ffi::mapformat::MapStore::open(dir / "straight.ffimap");
  const auto trackedAtThree = [&](bool window_at_cell) {
    RouteKeyframes route(map, "");
    TrackingConfig config;
    config.window_at_cell = window_at_cell;
    KeyframeTracker tracker(route, {}, config, 1.0);
    // K_1's view with the odometry at 1.4: the filter stays near 1, the cell keeps the odometry's 1.4.
    const auto first = tracker.update(orb.detectAndCompute(images[1]), BodyMotion{0.08, 0.0, 0.0});
    EXPECT_EQ(first.tracked, 1u);
    EXPECT_NEAR(first.cell_position, 1.4, 0.05);
    EXPECT_LT(first.position, 1.3);
    // 0.7 keyframes more by odometry (cell 2.1, filter about 1.75: l = 1); the robot is at K_3.
    const auto r = tracker.update(orb.detectAndCompute(images[3]), BodyMotion{0.14, 0.0, 0.0});
    EXPECT_EQ(r.state, TrackingState::Tracking);
    if (window_at_cell) {
      EXPECT_EQ(r.matched.size(), 3u) << "K_1, K_2 and K_3, the keyframe ahead of the cell";
      EXPECT_EQ(r.flows_from, 2u) << "the flows of the winner and the keyframe before it steer";
      EXPECT_EQ(r.flows.size(), 2u);
    } else {
      EXPECT_EQ(r.matched.size(), 2u);
    }
    return r.tracked;
  };
  EXPECT_EQ(trackedAtThree(false), 2u) << "K_1 and K_2 alone: the robot at K_3 is tracked one behind";
  EXPECT_EQ(trackedAtThree(true), 3u);
}

// cell_by_scale: on a straight the winner by inliers can be the keyframe behind a robot that has passed it
// (in winter K_k kept winning 0.1 to 0.5 m past it), and the cell, which begins half an edge before the
// winner, let the odometry's lag stand; a scale ratio above 1 says the robot has passed the keyframe.
// Keyframes 0.4 m apart are zooms of one scene by 1 + 0.1 i (driving towards it); K_3's view is half
// covered, so that K_2 wins. Lagging: the cell at K_1, the odometry moves 0.3 keyframes and the robot is
// at 2.7 (zoom 1.27: 1.06 x K_2's view): the cell is raised to K_2. Leading: the cell at K_2, the
// odometry moves 0.8 keyframes and the robot is at 2.8 (1.07 x K_2's view): "passed" says nothing of how
// far, the winner's cell still ends half an edge after it (session 31: releasing that end let a lead the
// odometry carried stand on campus path 2's straights).
TEST(KeyframeTracker, OnAStraightAScaleRatioAbove1RaisesTheCellToTheKeyframePassed) {
  ffi::test::TempDir dir;
  const cv::Mat scene = ffi::test::texturedScene({640, 480}, 43);
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images;
  for (int i = 0; i < 6; ++i) images.push_back(ffi::test::zoom(scene, 1.0 + 0.1 * i));
  cv::rectangle(images[3], cv::Rect(0, 0, 640, 300), cv::Scalar(128, 128, 128), cv::FILLED);
  writeRouteMap(dir / "straight.ffimap", images, orb, {0.4, 0.0, 0.0});
  const auto map = ffi::mapformat::MapStore::open(dir / "straight.ffimap");
  const auto cellAt = [&](bool cell_by_scale, std::size_t from, double zoom, double forward_m) {
    RouteKeyframes route(map, "");
    TrackingConfig config;
    config.cell_by_scale = cell_by_scale;
    KeyframeTracker tracker(route, {}, config, static_cast<double>(from));
    const auto first = tracker.update(orb.detectAndCompute(images[from]), BodyMotion{});
    EXPECT_EQ(first.tracked, from);
    const auto r = tracker.update(orb.detectAndCompute(ffi::test::zoom(scene, zoom)), BodyMotion{forward_m, 0.0, 0.0});
    EXPECT_EQ(r.state, TrackingState::Tracking);
    EXPECT_EQ(r.tracked, 2u) << "K_2 must win, or the test shows nothing";
    return r.cell_position;
  };
  EXPECT_NEAR(cellAt(false, 1, 1.27, 0.12), 1.5, 1e-9) << "lagging: the winner's cell begins half an edge before it";
  EXPECT_NEAR(cellAt(true, 1, 1.27, 0.12), 2.0, 1e-9) << "lagging: past K_2 (its ratio 1.06), the cell is raised to K_2";
  EXPECT_NEAR(cellAt(false, 2, 1.28, 0.32), 2.5, 1e-9) << "leading: the winner's cell ends half an edge after it";
  EXPECT_NEAR(cellAt(true, 2, 1.28, 0.32), 2.5, 1e-9) << "leading: passed K_2, but its cell's front end stays";
}

// cell_by_scale at a corner's ends: a keyframe with a taught edge of a tight turn (isTightTurnEdge,
// heading_place_curvature) is no straight's, and its scale ratio says nothing. On campus path 2 K_96, the
// first keyframe of a corner taught 8 cm and 3.6 degrees per edge after a 2 m straight edge, matched with
// a ratio above 1.01 with the robot 2.3 m before it, and the cell jumped onto the corner. Zooms of one
// scene; the live view is a zoom of 1.4 (1.08 x K_3's: "passed K_3"; K_4, whose zoom it is, half covered
// in case the window reaches it) with the odometry at about 2.6. Where every edge is straight the cell is
// pulled to K_3; where the edge after K_3 turns 4 degrees in 0.1 m (0.7 rad/m: K_3 begins a corner), or
// the edge before it 4 degrees in 0.2 m (0.35 rad/m: K_3 ends one), the odometry's place stands.
TEST(KeyframeTracker, AtACornersEndsTheScaleRatioSaysNothing) {
  ffi::test::TempDir dir;
  const cv::Mat scene = ffi::test::texturedScene({640, 480}, 43);
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images;
  for (int i = 0; i < 6; ++i) images.push_back(ffi::test::zoom(scene, 1.0 + 0.1 * i));
  cv::rectangle(images[4], cv::Rect(0, 0, 640, 300), cv::Scalar(128, 128, 128), cv::FILLED);
  const double turn = 4.0 * M_PI / 180.0, c = 0.4 * std::cos(turn), sn = 0.4 * std::sin(turn);
  const std::vector<cv::Vec3d> straight{{0, 0, 0}, {0.4, 0, 0}, {0.8, 0, 0}, {1.2, 0, 0}, {1.6, 0, 0}, {2.0, 0, 0}};
  const std::vector<cv::Vec3d> begins{{0, 0, 0}, {0.4, 0, 0}, {0.8, 0, 0}, {1.2, 0, 0}, {1.3, 0, turn}, {1.4, 0.007, 2 * turn}};
  const std::vector<cv::Vec3d> ends{{0, 0, 0}, {0.4, 0, 0}, {0.8, 0, 0}, {1.0, 0.007, turn}, {1.0 + c, 0.007 + sn, turn}, {1.0 + 2 * c, 0.007 + 2 * sn, turn}};
  const auto cellAt = [&](const std::vector<cv::Vec3d>& poses, const std::string& name, double forward_m) {
    ffi::test::writeRouteMapAt(dir / name, images, orb, poses);
    const auto map = ffi::mapformat::MapStore::open(dir / name);
    RouteKeyframes route(map, "");
    TrackingConfig config;
    config.cell_by_scale = true;
    KeyframeTracker tracker(route, {}, config, 2.0);
    EXPECT_EQ(tracker.update(orb.detectAndCompute(images[2]), BodyMotion{}).tracked, 2u);
    const auto r = tracker.update(orb.detectAndCompute(ffi::test::zoom(scene, 1.4)), BodyMotion{forward_m, 0.0, 0.0});
    EXPECT_EQ(r.state, TrackingState::Tracking);
    EXPECT_EQ(r.matched.size(), 2u) << "K_2 and K_3";
    return r.cell_position;
  };
  EXPECT_NEAR(cellAt(straight, "straight.ffimap", 0.24), 3.0, 1e-9) << "on a straight the ratio says passed K_3: the test shows something";
  EXPECT_NEAR(cellAt(begins, "begins.ffimap", 0.24), 2.6, 0.02) << "K_3 begins a tight turn: the odometry's place stands";
  EXPECT_NEAR(cellAt(ends, "ends.ffimap", 0.12), 2.6, 0.05) << "K_3 ends a tight turn (and K_2 begins it): the odometry's place stands";
}

// scale_two_sided: the winner by inliers can also be the keyframe ahead of a robot that has not reached it
// (on campus path 2 K_j+1 won 1.5 m before it while the odometry, from a cell already ahead, had the robot
// past it). A ratio below 1 - scale_margin says "not reached": the cell ends at j. Keyframes 0.4 m apart
// are zooms of one scene by 1 + 0.1 i; the robot is at 2.3 (zoom 1.23: 0.95 x K_3's view, K_3 wins over
// K_4), the odometry has it at 3.3. "Not reached" says nothing of how far before: with the odometry at
// 2.3 (K_2's view half covered so that K_3 wins over it) the winner's back end, 2.5, stays.
TEST(KeyframeTracker, BothSidesOfTheScaleRatioEndTheCellAtAKeyframeNotReached) {
  ffi::test::TempDir dir;
  const cv::Mat scene = ffi::test::texturedScene({640, 480}, 43);
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images;
  for (int i = 0; i < 6; ++i) images.push_back(ffi::test::zoom(scene, 1.0 + 0.1 * i));
  std::vector<cv::Mat> covered = images;  // K_2's view half covered
  covered[2] = images[2].clone();
  cv::rectangle(covered[2], cv::Rect(0, 0, 640, 300), cv::Scalar(128, 128, 128), cv::FILLED);
  writeRouteMap(dir / "plain.ffimap", images, orb, {0.4, 0.0, 0.0});
  writeRouteMap(dir / "covered.ffimap", covered, orb, {0.4, 0.0, 0.0});
  const auto cellAt = [&](const std::string& name, const std::vector<cv::Mat>& keyframes, bool two_sided, double forward_m) {
    const auto map = ffi::mapformat::MapStore::open(dir / name);
    RouteKeyframes route(map, "");
    TrackingConfig config;
    config.cell_by_scale = true;
    config.scale_two_sided = two_sided;
    KeyframeTracker tracker(route, {}, config, 2.0);
    EXPECT_EQ(tracker.update(orb.detectAndCompute(keyframes[2]), BodyMotion{}).tracked, 2u);
    const auto r = tracker.update(orb.detectAndCompute(ffi::test::zoom(scene, 1.23)), BodyMotion{forward_m, 0.0, 0.0});
    EXPECT_EQ(r.state, TrackingState::Tracking);
    EXPECT_EQ(r.tracked, 3u) << "K_3 must win, or the test shows nothing";
    return r.cell_position;
  };
  EXPECT_NEAR(cellAt("plain.ffimap", images, false, 0.52), 3.3, 0.02) << "the odometry's 3.3 is within K_3's cell";
  EXPECT_NEAR(cellAt("plain.ffimap", images, true, 0.52), 3.0, 1e-9) << "before K_3 (its ratio 0.95): the cell ends at K_3";
  EXPECT_NEAR(cellAt("covered.ffimap", covered, true, 0.12), 2.5, 1e-9) << "not reached K_3, but its cell's back end stays";
}

// cell_by_scale bounded by the odometry: the ratio grows about 0.12 per metre past a keyframe and scatters
// by 0.03 about its median, so it cannot say the robot passed a keyframe metres ahead of where the odometry
// has it. Zooms 2 m apart on a straight; the live view is a zoom of 1.38 ("passed" K_2 and K_3) with the
// odometry at 2.2, 1.6 m before K_3: beyond scale_max_pull_m (1 m) K_3 says nothing (the bound is per
// keyframe: K_2, passed and behind the odometry, still does when it is the winner); with a bound of
// 100 m the cell jumps to K_3.
TEST(KeyframeTracker, TheScaleRatioCannotPullTheCellFurtherAheadThanScaleMaxPull) {
  ffi::test::TempDir dir;
  const cv::Mat scene = ffi::test::texturedScene({640, 480}, 43);
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images;
  for (int i = 0; i < 6; ++i) images.push_back(ffi::test::zoom(scene, 1.0 + 0.1 * i));
  writeRouteMap(dir / "long.ffimap", images, orb, {2.0, 0.0, 0.0});
  const auto map = ffi::mapformat::MapStore::open(dir / "long.ffimap");
  const auto repeat = [&](double max_pull_m) {
    RouteKeyframes route(map, "");
    TrackingConfig config;
    config.cell_by_scale = true;
    config.scale_max_pull_m = max_pull_m;
    KeyframeTracker tracker(route, {}, config, 2.0);
    EXPECT_EQ(tracker.update(orb.detectAndCompute(images[2]), BodyMotion{}).tracked, 2u);
    const auto r = tracker.update(orb.detectAndCompute(ffi::test::zoom(scene, 1.38)), BodyMotion{0.4, 0.0, 0.0});
    EXPECT_EQ(r.state, TrackingState::Tracking);
    return r;
  };
  EXPECT_NEAR(repeat(100.0).cell_position, 3.0, 1e-9) << "unbounded, the ratio pulls the cell 1.6 m ahead: the test shows something";
  const auto bounded = repeat(1.0);
  // K_2 won: passed and 0 m ahead, its cell raised to [2, 2.5] keeps the odometry's 2.2; K_3 won: its cell's back end, 2.5.
  EXPECT_NEAR(bounded.cell_position, bounded.tracked == 2u ? 2.2 : 2.5, 1e-6) << "tracked K_" << bounded.tracked;
}

// Matching keyframes side by side changes the time, nothing else: the same walk along a route, with
// jumps that make the tracker search a window, gives the same matches, inliers, flows and positions on
// one thread as on three.
TEST(KeyframeTracker, MatchingOnSeveralThreadsGivesTheSameResultsAsOne) {
  ffi::test::TempDir dir;
  const cv::Mat scene = ffi::test::texturedScene({640 + 12 * 30 + 40, 500}, 23);
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images;
  for (int i = 0; i < 12; ++i) images.push_back(ffi::test::window(scene, 30 * i));
  writeRouteMap(dir / "r.ffimap", images, orb);
  const auto map = ffi::mapformat::MapStore::open(dir / "r.ffimap");
  RouteKeyframes route_one(map, ""), route_three(map, "");
  TrackingConfig one, three;
  one.match_threads = 1;
  three.match_threads = 3;
  KeyframeTracker sequential(route_one, {}, one), threaded(route_three, {}, three);
  const cv::Mat elsewhere = ffi::test::texturedScene({640, 480}, 998);
  int searched = 0;
  for (int step = 0; step <= 24; ++step) {
    // Every seventh frame shows another place (the window search runs); every fifth jumps 3 keyframes back.
    const cv::Mat image = step % 7 == 6 ? elsewhere : ffi::test::window(scene, 15 * (step % 5 == 4 ? std::max(0, step - 6) : step));
    const auto live = orb.detectAndCompute(image);
    const auto a = sequential.update(live, BodyMotion{step ? 0.1 : 0.0, 0.0, 0.0});
    const auto b = threaded.update(live, BodyMotion{step ? 0.1 : 0.0, 0.0, 0.0});
    ASSERT_EQ(a.matched, b.matched) << step;
    EXPECT_EQ(a.inliers, b.inliers) << step;
    EXPECT_EQ(a.flows, b.flows) << step;
    EXPECT_EQ(a.tracked, b.tracked) << step;
    EXPECT_EQ(a.state, b.state) << step;
    EXPECT_DOUBLE_EQ(a.position, b.position) << step;
    if (a.matched.size() > 2) ++searched;
  }
  EXPECT_GT(searched, 0) << "no frame searched a window: only the two-keyframe case was compared";
}

TEST(KeyframeTracker, FollowsASyntheticRouteAndRelocalisesInAWindow) {
  // A route of 12 keyframes: windows of one scene 30 px apart; the "live" images walk along it.
  ffi::test::TempDir dir;
  const cv::Mat scene = ffi::test::texturedScene({640 + 12 * 30 + 40, 500}, 21);
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images;
  for (int i = 0; i < 12; ++i) images.push_back(ffi::test::window(scene, 30 * i));
  writeRouteMap(dir / "r.ffimap", images, orb);
  const auto map = ffi::mapformat::MapStore::open(dir / "r.ffimap");
  RouteKeyframes route(map, "");
  ffi::vision::FlowEstimatorConfig estimator;
  KeyframeTracker tracker(route, estimator);
  for (int step = 0; step <= 22; ++step) {  // half a keyframe per step, odometry agrees
    const auto r = tracker.update(orb.detectAndCompute(ffi::test::window(scene, 15 * step)), BodyMotion{step ? 0.1 : 0.0, 0.0, 0.0});
    EXPECT_EQ(r.state, TrackingState::Tracking) << step;
    EXPECT_NEAR(static_cast<double>(r.tracked), step / 2.0, 0.6) << step;
    ASSERT_EQ(r.flows.size(), r.tracked + 1 < route.size() ? 2u : r.flows.size());
  }
  EXPECT_LT(route.featureLoads(), 30);  // features were loaded on demand, each about once
  // A route through two places (keyframes 0-5 in one, 6-11 in another). Tracking in the second place, the
  // view jumps back to the first while odometry says nothing moved: K_l and K_l+1 do not match, local
  // loop detection finds the keyframe in its window (2 keyframes each side while the position is certain).
  const cv::Mat place_a = ffi::test::texturedScene({640 + 6 * 30 + 40, 500}, 31);
  const cv::Mat place_b = ffi::test::texturedScene({640 + 6 * 30 + 40, 500}, 32);
  std::vector<cv::Mat> two;
  for (int i = 0; i < 6; ++i) two.push_back(ffi::test::window(place_a, 30 * i));
  for (int i = 0; i < 6; ++i) two.push_back(ffi::test::window(place_b, 30 * i));
  writeRouteMap(dir / "two.ffimap", two, orb);
  const auto two_map = ffi::mapformat::MapStore::open(dir / "two.ffimap");
  RouteKeyframes two_route(two_map, "");
  KeyframeTracker jumpy(two_route, estimator, {}, 6.0);
  EXPECT_EQ(jumpy.update(orb.detectAndCompute(two[6]), {}).tracked, 6u);
  const auto r = jumpy.update(orb.detectAndCompute(two[4]), {});
  EXPECT_TRUE(r.relocalised);
  EXPECT_EQ(r.tracked, 4u);
  // Images that match nothing: searching, then lost.
  TrackingResult last;
  const cv::Mat other = ffi::test::texturedScene({640, 480}, 999);
  for (int i = 0; i < 12; ++i) last = jumpy.update(orb.detectAndCompute(other), {});
  EXPECT_EQ(last.state, TrackingState::Lost);
}

TEST(RepeatConfig, RoundTripsAndRefusesUnknownKeys) {
  RepeatConfig c;
  c.tracking.min_inliers = 77;
  c.probability.expected_direction = false;
  const auto back = repeatConfigFromYaml(YAML::Load(YAML::Dump(toYaml(c))), "t");
  EXPECT_EQ(back.tracking.min_inliers, 77);
  EXPECT_FALSE(back.probability.expected_direction);
  EXPECT_THROW(repeatConfigFromYaml(YAML::Load("repeat: {tracking: {min_inlier: 3}}"), "t"), ffi::config::ConfigError);
}
