// The place in a turn a match's flow points to (heading_place.hpp), against hand computation on taught
// poses, and the tracker with place_by_heading through a turn taught on the spot.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ffi/repeat/heading_place.hpp"
#include "ffi/repeat/keyframe_tracker.hpp"
#include "ffi/repeat/route_keyframes.hpp"
#include "ffi/vision/feature_set_codec.hpp"
#include "ffi/vision/orb_extractor.hpp"
#include "fixtures.hpp"
#include "synthetic_route_map.hpp"
#include "pose_only_keyframes.hpp"
#include "synthetic_images.hpp"
#include "temp_dir.hpp"

using namespace ffi::repeat;
using ffi::test::PoseOnlyKeyframes;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kCurvature = 0.5;  // rad/m (the default is 0.3)
constexpr double kMax = 45.0 * kDeg;

// Keyframes 0 to 4 on a straight 0.2 m apart along x; 5 to 15 a turn on the spot at x = 0.8 m, 3 degrees
// left per keyframe and 1 cm forward; 16 and 17 on the straight after it (heading 30 degrees).
PoseOnlyKeyframes straightThenTurnOnTheSpot() {
  std::vector<TaughtPose> poses;
  for (int i = 0; i <= 4; ++i) poses.push_back({1, 0.2 * i, 0.0, 0.0, 0});
  for (int i = 5; i <= 15; ++i) {
    const double theta = 3.0 * kDeg * (i - 5);
    poses.push_back({1, 0.8 + 0.01 * (i - 4) * std::cos(theta), 0.01 * (i - 4) * std::sin(theta), theta, 0});
  }
  const TaughtPose end = poses.back();
  for (int i = 1; i <= 2; ++i) poses.push_back({1, end.x + 0.3 * i * std::cos(end.theta), end.y + 0.3 * i * std::sin(end.theta), end.theta, 0});
  return PoseOnlyKeyframes(poses);
}

}  // namespace

TEST(HeadingPlace, TheFlowGivesTheHeadingFromTheKeyframe) {
  // The seasonal route's U corner: -95.7 px against K41 with fx 512 px: the robot 10.6 degrees left of K41.
  EXPECT_NEAR(headingOffsetFromFlow(-95.7, 512.0) / kDeg, std::atan(95.7 / 512.0) / kDeg, 1e-12);
  EXPECT_NEAR(headingOffsetFromFlow(-95.7, 512.0) / kDeg, 10.59, 0.01);
  EXPECT_NEAR(headingOffsetFromFlow(30.0, 572.4) / kDeg, -3.0, 0.01);
}

TEST(HeadingPlace, InATurnTheHeadingPlacesTheRobotBetweenTheKeyframes) {
  const auto route = straightThenTurnOnTheSpot();
  // From K5 (0 degrees), 10 degrees left: K8 is at 9, K9 at 12: a third of the edge 8 -> 9.
  const auto ahead = placeByHeading(route, 5, 10.0 * kDeg, kCurvature, kMax);
  ASSERT_TRUE(ahead.has_value());
  EXPECT_NEAR(*ahead, 8.0 + 1.0 / 3.0, 1e-9);
  // From K8 (9 degrees), 4 degrees right: back past K7 (6) to a third of the way from K7 to K6 (3).
  const auto back = placeByHeading(route, 8, -4.0 * kDeg, kCurvature, kMax);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(*back, 7.0 - 1.0 / 3.0, 1e-9);
  // No turn at all: the keyframe itself.
  EXPECT_DOUBLE_EQ(placeByHeading(route, 9, 0.0, kCurvature, kMax).value_or(-1.0), 9.0);
}

TEST(HeadingPlace, OnAStraightOrAGentleCurveTheHeadingIsSteeringNotPlace) {
  const auto route = straightThenTurnOnTheSpot();
  // K2 on the straight, 5 degrees either way: no edge within reach turns (0.2 m of travel already
  // needs 0.1 rad, more than 5 degrees, at 0.5 rad/m).
  EXPECT_FALSE(placeByHeading(route, 2, 5.0 * kDeg, kCurvature, kMax).has_value());
  EXPECT_FALSE(placeByHeading(route, 2, -5.0 * kDeg, kCurvature, kMax).has_value());
  // Turned right of K10 (15 degrees) by 20 degrees: back through the turn to K5 (0 degrees), then along
  // the straight before it, whose 0.66 m of travel with no turn bring the stretch's curvature under
  // 0.5 rad/m before the heading is reached: nothing.
  EXPECT_FALSE(placeByHeading(route, 10, -20.0 * kDeg, kCurvature, kMax).has_value());
  // A curve of 10 m radius, keyframes 1 m apart (5.7 degrees each): 3 degrees is 0.52 m of travel, a
  // curvature of 0.1 rad/m: steering, not place.
  std::vector<TaughtPose> curve;
  for (int i = 0; i < 8; ++i) {
    const double a = 0.1 * i;
    curve.push_back({1, 10.0 * std::sin(a), 10.0 * (1.0 - std::cos(a)), a, 0});
  }
  const PoseOnlyKeyframes gentle(curve);
  EXPECT_FALSE(placeByHeading(gentle, 3, 3.0 * kDeg, kCurvature, kMax).has_value());
  // The same at a curvature bound of 0.05 rad/m is a place: 3 / 5.73 of the edge 3 -> 4.
  const auto loose = placeByHeading(gentle, 3, 3.0 * kDeg, 0.05, kMax);
  ASSERT_TRUE(loose.has_value());
  EXPECT_NEAR(*loose, 3.0 + 3.0 * kDeg / 0.1, 1e-9);
}

TEST(HeadingPlace, ATurnThatTurnsBackASegmentsEndOrAnImplausibleFlowPlaceNothing) {
  // Left 3 degrees per keyframe on the spot for three edges, then right: 12 degrees from K0 is not in this turn.
  std::vector<TaughtPose> s_bend;
  const double thetas[] = {0, 3, 6, 9, 6, 3};
  for (int i = 0; i < 6; ++i) s_bend.push_back({1, 0.01 * i, 0.0, thetas[i] * kDeg, 0});
  const PoseOnlyKeyframes bend(s_bend);
  EXPECT_FALSE(placeByHeading(bend, 0, 12.0 * kDeg, kCurvature, kMax).has_value());
  EXPECT_NEAR(placeByHeading(bend, 0, 7.5 * kDeg, kCurvature, kMax).value_or(-1.0), 2.5, 1e-9);
  // The turn runs into another segment (another odometry frame): the walk stops there.
  // (Pose 2 goes on turning, so that only the segment stops the walk: in one segment 5 degrees would be 1.667.)
  std::vector<TaughtPose> two = {{1, 0.0, 0.0, 0.0, 0}, {1, 0.01, 0.0, 3 * kDeg, 0}, {2, 0.02, 0.0, 6 * kDeg, 0}, {2, 0.03, 0.0, 9 * kDeg, 0}};
  EXPECT_FALSE(placeByHeading(PoseOnlyKeyframes(two), 0, 5.0 * kDeg, kCurvature, kMax).has_value());
  two[2].segment_id = 1;
  EXPECT_NEAR(placeByHeading(PoseOnlyKeyframes(two), 0, 5.0 * kDeg, kCurvature, kMax).value_or(-1.0), 1.0 + 2.0 / 3.0, 1e-9);
  // A jitter of 0.1 degrees back within a turn (a pause in the teach) does not end it.
  const PoseOnlyKeyframes jitter({{1, 0.0, 0.0, 0.0, 0}, {1, 0.01, 0.0, 3 * kDeg, 0}, {1, 0.02, 0.0, 2.9 * kDeg, 0}, {1, 0.03, 0.0, 5.9 * kDeg, 0}});
  EXPECT_NEAR(placeByHeading(jitter, 0, 4.4 * kDeg, kCurvature, kMax).value_or(-1.0), 2.5, 1e-9);
  // Beyond the largest offset, NaN, infinity, or a keyframe not on the route: nothing.
  const auto route = straightThenTurnOnTheSpot();
  EXPECT_NEAR(placeByHeading(route, 5, 20.0 * kDeg, kCurvature, kMax).value_or(-1.0), 11.0 + 2.0 / 3.0, 1e-9);
  EXPECT_FALSE(placeByHeading(route, 5, 20.0 * kDeg, kCurvature, 15.0 * kDeg).has_value());
  EXPECT_FALSE(placeByHeading(route, 5, std::numeric_limits<double>::quiet_NaN(), kCurvature, kMax).has_value());
  EXPECT_FALSE(placeByHeading(route, 5, std::numeric_limits<double>::infinity(), kCurvature, kMax).has_value());
  EXPECT_FALSE(placeByHeading(route, 99, 5.0 * kDeg, kCurvature, kMax).has_value());
}

using ffi::test::writeRouteMap;

// A turn taught on the spot to the right, 3 degrees per keyframe; the views are windows of one scene
// 30 px apart, as a camera with fx = 30 / tan(3 deg) = 572 px sees them. The robot turns 1.5 keyframes
// per frame while its odometry reports half of that: with K_l and K_l+1 matched and the winner's index
// as the measurement, the position falls behind by more than 2 keyframes; with the winner's flow placing
// the robot in the turn it keeps within 2, and the place is the robot's heading's.
TEST(HeadingPlace, TheTrackerKeepsUpThroughATurnOnTheSpotWhenTheFlowPlacesTheRobot) {
  ffi::test::TempDir dir;
  const cv::Mat scene = ffi::test::texturedScene({640 + 16 * 30 + 40, 500}, 37);
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images;
  for (int i = 0; i < 16; ++i) images.push_back(ffi::test::window(scene, 30 * i));
  const double step = -3.0 * kDeg;  // the view moves right: the camera turns right
  writeRouteMap(dir / "turn.ffimap", images, orb, {0.0, 0.0, step});
  const auto map = ffi::mapformat::MapStore::open(dir / "turn.ffimap");
  const double fx = 30.0 / std::tan(3.0 * kDeg);
  const auto worstLag = [&](bool place_by_heading) {
    RouteKeyframes route(map, "");
    TrackingConfig config;
    config.place_by_heading = place_by_heading;
    KeyframeTracker tracker(route, {}, config);
    tracker.setFocalLength(fx);
    int worst = 0, placed = 0;
    for (int t = 0; t <= 9; ++t) {
      const double truth = 1.5 * t;  // keyframes
      const auto r = tracker.update(orb.detectAndCompute(ffi::test::window(scene, static_cast<int>(30 * truth))),
                                    BodyMotion{0.0, 0.0, t ? 0.75 * step : 0.0});  // odometry: half the turn
      EXPECT_EQ(r.state, TrackingState::Tracking) << t;
      worst = std::max(worst, static_cast<int>(std::lround(std::abs(truth - static_cast<double>(r.tracked)))));
      if (!place_by_heading) {
        EXPECT_FALSE(r.heading_place.has_value()) << t;
      }
      if (r.heading_place) {
        ++placed;
        EXPECT_NEAR(*r.heading_place, truth, 0.25) << "frame " << t << ": the place is where the taught heading is the robot's";
      }
    }
    if (place_by_heading) {
      EXPECT_GE(placed, 8) << "of 10 frames (at the route's ends a flow may point off it)";
    }
    return worst;
  };
  EXPECT_GT(worstLag(false), 2) << "the winner's index kept up: the test shows nothing";
  EXPECT_LE(worstLag(true), 2);
}

// Without the focal length (setFocalLength not called) the option places nothing; with it, the same frame
// is placed between the keyframes.
TEST(HeadingPlace, WithoutTheFocalLengthTheTrackerPlacesByTheKeyframe) {
  ffi::test::TempDir dir;
  const cv::Mat scene = ffi::test::texturedScene({640 + 6 * 30 + 40, 500}, 41);
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images;
  for (int i = 0; i < 6; ++i) images.push_back(ffi::test::window(scene, 30 * i));
  writeRouteMap(dir / "turn.ffimap", images, orb, {0.0, 0.0, -3.0 * kDeg});
  const auto map = ffi::mapformat::MapStore::open(dir / "turn.ffimap");
  TrackingConfig config;
  config.place_by_heading = true;
  const auto live = orb.detectAndCompute(ffi::test::window(scene, 15));  // half way from K0 to K1
  RouteKeyframes route(map, "");
  KeyframeTracker unknown(route, {}, config);
  const auto r = unknown.update(live, BodyMotion{});
  EXPECT_EQ(r.state, TrackingState::Tracking);
  EXPECT_FALSE(r.heading_place.has_value());
  RouteKeyframes route_known(map, "");
  KeyframeTracker known(route_known, {}, config);
  known.setFocalLength(30.0 / std::tan(3.0 * kDeg));
  const auto placed = known.update(live, BodyMotion{});
  ASSERT_TRUE(placed.heading_place.has_value());
  EXPECT_NEAR(*placed.heading_place, 0.5, 0.2);
}

// turnEndBeyond on the straight-then-turn route: K5 to K15 turn 3 degrees each on the spot, the edges
// before K5 and after K15 do not turn.
TEST(HeadingPlace, AHeadingShortOfTheTurnsStartPlacesTheRobotAtTheStart) {
  const auto route = straightThenTurnOnTheSpot();
  // K8 (9 degrees), the robot 12 degrees right of it: back through K7, K6, K5 turns 9 degrees, and the
  // edge K5 -> K4 does not turn: the robot is at K5 or before it.
  EXPECT_EQ(turnEndBeyond(route, 8, -12.0 * kDeg, kCurvature, kMax).value_or(99), 5u);
  // 8 degrees right of K8 is met within the turn (placeByHeading's case, 6 - 2/3): nothing beyond.
  EXPECT_FALSE(turnEndBeyond(route, 8, -8.0 * kDeg, kCurvature, kMax).has_value());
  EXPECT_NEAR(placeByHeading(route, 8, -8.0 * kDeg, kCurvature, kMax).value_or(-1.0), 5.0 + 1.0 / 3.0, 1e-9);
  // K12 (21 degrees), the robot 12 degrees left of it: ahead K13, K14, K15 turn 9 degrees, then the
  // straight: past the turn's end, at K15 or after it.
  EXPECT_EQ(turnEndBeyond(route, 12, 12.0 * kDeg, kCurvature, kMax).value_or(99), 15u);
}

TEST(HeadingPlace, OnAStraightAtATurnsEndOrWithAnImplausibleFlowNoTurnEndIsPlaced) {
  const auto route = straightThenTurnOnTheSpot();
  // On the straight (K2) a heading error is steering: no edge either way is a turn.
  EXPECT_FALSE(turnEndBeyond(route, 2, 5.0 * kDeg, kCurvature, kMax).has_value());
  EXPECT_FALSE(turnEndBeyond(route, 2, -5.0 * kDeg, kCurvature, kMax).has_value());
  // The winner is the turn's start itself: the match already says as much.
  EXPECT_FALSE(turnEndBeyond(route, 5, -5.0 * kDeg, kCurvature, kMax).has_value());
  // A heading error towards the turn's own direction at its start is met within it.
  EXPECT_FALSE(turnEndBeyond(route, 5, 5.0 * kDeg, kCurvature, kMax).has_value());
  // An S-bend: the turn turns back before the offset is reached.
  const PoseOnlyKeyframes bend({{1, 0.0, 0.0, 0.0, 0}, {1, 0.01, 0.0, 3 * kDeg, 0}, {1, 0.02, 0.0, 6 * kDeg, 0}, {1, 0.03, 0.0, 3 * kDeg, 0}});
  EXPECT_FALSE(turnEndBeyond(bend, 0, 10.0 * kDeg, kCurvature, kMax).has_value());
  // A turn that runs to the segment's end has nothing beyond it.
  const PoseOnlyKeyframes to_end({{1, 0.0, 0.0, 0.0, 0}, {1, 0.01, 0.0, 3 * kDeg, 0}, {1, 0.02, 0.0, 6 * kDeg, 0}});
  EXPECT_FALSE(turnEndBeyond(to_end, 0, 10.0 * kDeg, kCurvature, kMax).has_value());
  // A gentle curve (0.1 rad/m) is not a turn at 0.5 rad/m.
  std::vector<TaughtPose> curve;
  for (int i = 0; i < 8; ++i) curve.push_back({1, 10.0 * std::sin(0.1 * i), 10.0 * (1.0 - std::cos(0.1 * i)), 0.1 * i, 0});
  EXPECT_FALSE(turnEndBeyond(PoseOnlyKeyframes(curve), 4, -30.0 * kDeg, kCurvature, kMax).has_value());
  EXPECT_FALSE(turnEndBeyond(route, 8, -50.0 * kDeg, kCurvature, kMax).has_value());  // beyond 45 degrees
  EXPECT_FALSE(turnEndBeyond(route, 8, std::numeric_limits<double>::quiet_NaN(), kCurvature, kMax).has_value());
  EXPECT_FALSE(turnEndBeyond(route, 8, 0.0, kCurvature, kMax).has_value());
  EXPECT_FALSE(turnEndBeyond(route, 99, -12.0 * kDeg, kCurvature, kMax).has_value());
}

TEST(HeadingPlace, AStraightsDriftEndsTheTurnAndAnInflectionPlacesNothing) {
  // The straight before a right turn drifts 0.5 degrees to the right over its 2 m (odometry): walking
  // back it turns away from a robot left of the turn, but gently: not a turn edge that turns back, the
  // straight that ends the turn.
  const PoseOnlyKeyframes drift({{1, 0.0, 0.0, -0.5 * kDeg, 0}, {1, 2.0, 0.0, 0.0, 0}, {1, 2.01, 0.0, -3 * kDeg, 0}, {1, 2.02, 0.0, -6 * kDeg, 0}});
  // K3 (-6 degrees), the robot 8 degrees left of it: back over K2 and K1 6 degrees, then the straight: K1.
  EXPECT_EQ(turnEndBeyond(drift, 3, 8.0 * kDeg, kCurvature, kMax).value_or(99), 1u);
  // An inflection at K2: a left turn into it after a straight, a right turn after it. The robot 5 degrees
  // right of K2: back, the left turn ends at K1 (3 degrees) short of it; ahead, the right turn meets it
  // within two edges: a heading the route has, so nothing is beyond.
  const PoseOnlyKeyframes inflection({{1, -1.99, 0.0, -3 * kDeg, 0}, {1, 0.01, 0.0, -3 * kDeg, 0}, {1, 0.02, 0.0, 0.0, 0},
                                      {1, 0.03, 0.0, -3 * kDeg, 0}, {1, 0.04, 0.0, -6 * kDeg, 0}});
  EXPECT_FALSE(turnEndBeyond(inflection, 2, -5.0 * kDeg, kCurvature, kMax).has_value());
  EXPECT_NEAR(placeByHeading(inflection, 2, -5.0 * kDeg, kCurvature, kMax).value_or(-1.0), 3.0 + 2.0 / 3.0, 1e-9);
}

// K0 and K1 on a straight 2 m apart (their views of another scene: they match the robot's image badly,
// as far views on a straight do), then a turn on the spot to the right, 3 degrees and 2 cm per keyframe,
// whose views are windows of one scene 30 px apart (fx = 572 px). The filter has the robot at 1.2,
// between K1 and K2 (K1 and K2 are matched) with its view 15 px left of K1's place in the scene: K2 wins, its flow says 4.5
// degrees left of K2, more than the 3 degrees the turn has turned by K2. With turn_ends_by_heading the
// match places the robot at K1, the turn's start (the filter moves back towards it); without, at K2.
TEST(HeadingPlace, TheTrackerPlacesAWinnerInsideATurnAtItsStartWhenTheHeadingIsShortOfIt) {
  ffi::test::TempDir dir;
  const cv::Mat scene = ffi::test::texturedScene({640 + 10 * 30 + 80, 500}, 43);
  const cv::Mat other = ffi::test::texturedScene({700, 500}, 44);
  ffi::vision::OrbExtractor orb;
  std::vector<cv::Mat> images{ffi::test::window(other, 0), ffi::test::window(other, 40)};
  std::vector<cv::Vec3d> poses{{0.0, 0.0, 0.0}, {2.0, 0.0, 0.0}};
  for (int i = 1; i <= 8; ++i) {
    images.push_back(ffi::test::window(scene, 40 + 30 * i));
    poses.push_back({2.0 + 0.02 * i, 0.0, -3.0 * kDeg * i});
  }
  ffi::test::writeRouteMapAt(dir / "corner.ffimap", images, orb, poses);
  const auto map = ffi::mapformat::MapStore::open(dir / "corner.ffimap");
  const auto live = orb.detectAndCompute(ffi::test::window(scene, 40 + 30 - 45));
  const auto run = [&](bool turn_ends) {
    RouteKeyframes route(map, "");
    TrackingConfig config;
    config.turn_ends_by_heading = turn_ends;
    KeyframeTracker tracker(route, {}, config, 1.2);
    tracker.setFocalLength(30.0 / std::tan(3.0 * kDeg));
    return tracker.update(live, BodyMotion{});
  };
  const auto off = run(false);
  ASSERT_EQ(off.state, TrackingState::Tracking);
  EXPECT_EQ(off.tracked, 2u);
  EXPECT_FALSE(off.heading_place.has_value());
  EXPECT_GT(off.position, 1.2) << "the winner's index pulls the filter towards K2";
  const auto on = run(true);
  ASSERT_EQ(on.state, TrackingState::Tracking);
  EXPECT_EQ(on.tracked, 2u) << "the tracked keyframe (the flows' window) is the winner's";
  ASSERT_TRUE(on.heading_place.has_value());
  EXPECT_DOUBLE_EQ(*on.heading_place, 1.0);
  EXPECT_LT(on.position, 1.2) << "the turn's start pulls the filter back towards K1";
}
