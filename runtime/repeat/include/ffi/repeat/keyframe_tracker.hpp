#pragma once
// Keyframe tracking (DESIGN.md section 8, step 2): the along-route position s (in keyframes) is the
// state of a one-dimensional Kalman filter, predicted from the odometry move projected on the taught
// edge (odometry_travel.hpp) and corrected by matching the
// live image with K_l and K_{l+1}; the one with more inliers becomes the tracked keyframe. When the
// inliers fall below a threshold, local loop detection matches a window of keyframes around l (never the
// whole map) as wide as the position's uncertainty (relocalise_gate_sigmas standard deviations of the
// filter, which grows with odometry travel and frames since the last match; at least 2 keyframes, at
// most 3 x search_window); when that keeps failing the tracker is lost (the robot must stop) and keeps
// searching: a robot standing behind a person cannot be 13 keyframes further on, nor 8 back.
// Beside the filter, the cell position (TrackingResult::cell_position, for guidance; not in the paper): the
// best-matching keyframe k says the robot is nearer k than its neighbours, in k's cell [k - 0.5, k + 0.5],
// not at k; the cell position is the odometry's travel clamped into the cell of every match, so between
// keyframes it follows the robot instead of jumping to the next keyframe as K_l+1 begins to win (on a
// straight taught with a keyframe every 2 m, 1 m early; campus path 2, 2026-12-23). A match decides the
// cell only when it stands out: a neighbour of the winner matched this frame with at least cell_tie_ratio
// x its inliers is as likely the nearest (the count of a pair varies by 5 to 10 % from frame to frame),
// and the cell spans both, [min - 0.5, max + 0.5]. (Clamped into the winner's cell alone, a robot
// between two keyframes that win in turn was pulled back half a keyframe each time the one behind won:
// on the seasonal route's straight before the U, 0.5 m apart, the cell stayed 0.3 m behind the robot
// and the taught turn ahead, counted from it, began a second late.) And a match places the robot no
// closer than cell_reach_m of taught travel (the motion model's metric, odometry_travel.hpp) to the
// keyframe: in a corner taught with a keyframe every 3 cm and 3 degrees, half an edge is 2 cm, while the
// images there say where the robot looks rather than where it is; the cell then spans the keyframes
// within cell_reach_m either side and the odometry places the robot among them.
// At rest (setAtRest: the odometry shows no move and no speed) the robot is where it was, and whatever
// changes in the images is the scene's doing: while tracking (not lost), K_l and K_l+1 are matched for
// the flows and the state, but neither the position nor the tracked keyframe moves and nothing is
// searched. (Found by the campus path 2 soak, seed 115: stopped 7 s behind a person, with 23 to 40
// inliers, the position walked from keyframe 225 to 229, 2.4 m, in steps of one look-alike win; on the
// straight after it the tracker stayed 2 to 4 keyframes ahead, the last corner was turned 3 m early,
// the robot drove 4.8 m from the route and "arrived" 2.6 m from the end.)
// Searching before it is lost, the tracker does not look further back than the robot can have come
// since its last match (search_back_reach_m plus the odometry's travel since): on a straight with
// keyframes 2.5 m apart the gate of at least 2 keyframes reached 5 m behind a robot that had moved 0.1 m.
// (Found on the 70 m straight with people, session 34, seed 2: a person standing 1 m in front of the
// camera left 20 to 25 inliers with every keyframe; keyframe 11, 6.0 m behind the robot, had 32 and was
// taken. Keyframes behind match a forward camera better than those ahead (the view behind holds the
// live view), so K_11 then kept beating K_12 and the tracker stayed 3 keyframes behind for 13 m.)
// When odometry has moved on by stall_probe_keyframes while the tracked keyframe did not advance
// (outdoors K_l can keep beating K_l+1 with neither near), the keyframes ahead are matched once, and the best of them is taken if it beats K_l and K_l+1. Once lost,
// a place found by the widened search is taken only when relocalise_confirm_frames frames in a row find
// it (or the keyframe after it): at the noise floor a look-alike wins one frame, rarely two. The same
// holds while the robot goes round an obstacle (setDetouring): its camera then looks past the route, the
// keyframes match at the noise floor, and the position is the odometry's, not a one-frame look-alike's
// (found by the campus path 2 soak with the detour on, seed 101: three one-frame finds at 34 to 41
// inliers walked the tracker back from keyframe 242 to 236 in 0.8 s while the robot drove on; it
// came back 5 keyframes, 3 m, behind and turned the last corner 3 m late).
// place_by_heading (on by default with turn_ends_by_heading since session 29; docs/telemetry.md): in a tight turn the winner's flow, not its index, places the robot
// (heading_place.hpp): the measurement z is the place where the taught heading equals the robot's as
// the flow measures it, and the cell is centred there (a tie's neighbour does not widen it). The
// steering's flows stay those of K_l and K_l+1; with steering.heading_at_place their heading error is
// then the taught turn from the heading's place to the cell position (where the odometry has the robot
// within the cell): a turn made too early or too late against the odometry's travel, within the cell.
// turn_ends_by_heading (default): the same flow where it points outside the turn: a winner in a dense
// corner with the robot still on the straight before it (its heading short of the turn's start) places
// the robot at the corner's first keyframe, not 0.15 m before the winner (heading_place.hpp, turnEndBeyond).
// cell_by_scale (on by default since session 31): on a straight, which keyframe has the most inliers is a
// biased witness of where the robot is (in winter on the seasonal route's last straight K_k kept winning
// with the robot 0.1 to 0.5 m past it, and the cell, which begins half an edge before K_k, let the
// odometry's lag stand: the last metres were crossed on the odometry bridge from behind, and the robot
// stopped up to 0.52 m short), while the scale ratio of a match (the spread of the live image's inliers
// over the keyframe's; FeatureFlow::scale_ratio) crosses 1 at the keyframe and grows as the robot passes
// it: about 0.12 per metre on the seasonal route, 0.06 in the first half metre on campus path 2, with
// p10 and p90 within 0.03 of the median (ground truth; evaluation only). A good match of the winner or
// the keyframe after it with a ratio above 1 + scale_margin says the robot has passed that keyframe j:
// the cell's back end is raised to j (for the keyframe after the winner, the front end to j's cell's,
// cellReach ahead of j), where j is on a straight (onAStraight: its taught edges turn by at most
// scale_max_turn_deg and neither is a tight turn's: at campus path 2's K_96, a corner's first keyframe,
// the ratio read above 1.01 with the robot 2.3 m before it) and no more than scale_max_pull_m ahead of
// the cell position. It says nothing of how far past: the winner's front end stays. (Sessions 28 to 30
// made the cell [j, j + 1]; on campus path 2 that released the front end, a lead the odometry carried
// was no longer trimmed at the next keyframe, the cell ran 0.2 to 0.6 m ahead of the robot on the
// straights and the corners were turned early: lateral RMSE 0.12 to 0.13 m against 0.08 to 0.09.
// Raising the back end alone, session 31: campus path 2 static 0.083 to 0.090 m, the seasonal route's
// 12 seeds end 0.09 to 0.26 m from the taught end instead of 0.05 to 0.52; docs/telemetry.md.)
// Only this way by default: a ratio below 1 is a weaker proof of being before a keyframe (at the U
// corner's entry K_41 matched at 0.94 with the robot at its place); scale_two_sided (opt-in) lowers the
// front end to j where the winner or the keyframe before it reads below 1 - scale_margin.

#include <optional>
#include <utility>
#include <vector>

#include "ffi/repeat/keyframe_source.hpp"
#include "ffi/repeat/odometry_travel.hpp"
#include "ffi/vision/flow_estimator.hpp"

namespace ffi::repeat {

struct TrackingConfig {
  int min_inliers = 30;            // fewer verified matches with K_l and K_{l+1}: local loop detection
  int search_window = 4;           // local loop detection: at most 3 x this many keyframes on each side of l
  int lost_after_frames = 10;      // consecutive failed frames before the tracker is lost
  double relocalise_margin = 1.5;  // a place found by search: this x the median inliers of the others matched
  int relocalise_confirm_frames = 2;  // lost: the wide search must find the same place on this many frames in a row
  double relocalise_gate_sigmas = 3.0;  // the search reaches this many standard deviations of the position
  // Searching (not yet lost, not detouring): keyframes behind the position are searched only within this
  // much taught travel (m) plus the odometry's travel since the last match; 0: none behind.
  double search_back_reach_m = 1.0;
  double stall_probe_keyframes = 2.0;  // odometry moved this far (keyframes) with no advance: match ahead once
  double process_noise = 0.3;      // Kalman: keyframes^2 per keyframe of odometry travel
  double measurement_noise = 0.25; // Kalman: keyframes^2 of a match with 100 inliers (scales 100 / inliers)
  double cell_tie_ratio = 0.9;     // keyframes matched with at least this x the best's inliers share its cell; 1: the best alone
  double cell_reach_m = 0.15;      // m: a match's cell reaches at least this far either side of the keyframe (beyond half an edge); 0: half an edge (until 2026-12-24)
  int match_threads = 2;           // keyframes matched at once (K_l and K_l+1 side by side); 1: one after another
  // K_l+2 is matched too where the taught edge K_l+1 -> K_l+2 turns by at least this much (degrees) within
  // kMinSpacingM of travel (a turn on the spot: keyframes a few degrees apart); 0: never.
  double turn_lookahead_deg = 0.0;
  // Where the cell position is past K_l+1, the keyframes up to the first one ahead of it are matched too
  // (kMaxLookaheadKeyframes at most): the odometry says the robot may be there.
  bool window_at_cell = false;
  // In a tight turn a match places the robot where the taught heading is the one its flow measures
  // (heading_place.hpp), not at the keyframe: the filter's measurement and the centre of the match's cell.
  // Needs the camera's focal length (setFocalLength).
  bool place_by_heading = true;
  double heading_place_curvature = 0.3;  // rad/m: a stretch turning at least this much per metre of taught travel is a turn
  double heading_place_max_deg = 45.0;   // deg: a match whose flow turns the robot further from its keyframe places nothing
  // A winner inside a tight turn whose flow says the robot's heading is short of (or past) every heading
  // the turn was taught with places the robot at the turn's start (or end) keyframe instead of at itself
  // (heading_place.hpp, turnEndBeyond; heading_place_curvature says which edges are the turn's): the
  // filter's measurement and the match's cell are that keyframe's. Independent of place_by_heading.
  bool turn_ends_by_heading = true;
  // On a straight, a match's scale ratio above 1 + scale_margin says the robot has passed that keyframe
  // (its view is larger): the cell begins there (see above).
  bool cell_by_scale = true;
  double scale_margin = 0.04;         // a ratio up to 1 + this says nothing (above its p90 at a keyframe: 1.013 to about 1.02)
  double scale_max_turn_deg = 5.0;    // deg: a keyframe whose taught edges turn more than this is not on a straight
  // (nor is one with an edge of a tight turn, heading_place_curvature: a corner's first or last keyframe)
  double scale_max_pull_m = 1.0;      // m: a keyframe "passed" more than this taught travel ahead of the cell position says nothing
  // Also the other way: a good match on a straight, the winner or the keyframe before it, whose scale ratio
  // is below 1 - scale_margin says the robot has not reached that keyframe j: the cell ends there.
  bool scale_two_sided = false;
};

inline constexpr std::size_t kMaxLookaheadKeyframes = 3;  // matched beyond K_l+1 (TrackingConfig::window_at_cell)

enum class TrackingState { Tracking, Searching, Lost };
const char* toString(TrackingState state);

struct TrackingResult {
  TrackingState state = TrackingState::Tracking;
  std::size_t tracked = 0;                    // index of the tracked keyframe
  double position = 0.0;                      // filtered along-route position (keyframes)
  double cell_position = 0.0;                 // odometry travel clamped into the matched keyframe's cell, or a tie's two (keyframes)
  double variance = 0.0;
  // f(I_t | K_{l+n}), n = 0, 1: l is the keyframe predicted from odometry, or after a relocalisation the
  // keyframe found (steering never uses the flows of keyframes that failed to match).
  std::vector<std::optional<double>> flows;
  std::size_t flows_from = 0;                 // flows[n] is of keyframe flows_from + n
  std::vector<int> inliers;                   // per matched keyframe
  std::vector<std::optional<double>> scale_ratios;  // per matched keyframe: FeatureFlow::scale_ratio (none where the flow is not valid)
  std::vector<std::size_t> matched;           // which keyframes were matched this frame
  std::optional<vision::PairFlow> tracked_flow;  // the match with the tracked keyframe
  std::optional<double> heading_place;        // place_by_heading, turn_ends_by_heading: where the winner's flow places the robot (keyframes)
  bool relocalised = false;
  double match_ms = 0.0;   // descriptor matching, all matched keyframes
  double verify_ms = 0.0;  // geometric verification (RANSAC), all matched keyframes
};

class KeyframeTracker {
 public:
  KeyframeTracker(KeyframeSource& route, vision::FlowEstimatorConfig estimator, TrackingConfig config = {},
                  double start_position = 0.0);
  // `move`: the odometry change of pose since the previous frame, in the body frame.
  TrackingResult update(const vision::ImageFeatures& live, const BodyMotion& move);
  // While true, a place found by search is taken only when confirmed on consecutive frames, as when lost.
  void setDetouring(bool detouring) { detouring_ = detouring; }
  // The robot stands still (odometry): hold the position and the tracked keyframe (see above).
  void setAtRest(bool at_rest) { at_rest_ = at_rest; }
  // The live camera's focal length at the live image's width (px; 0 or less: unknown, and
  // place_by_heading places nothing).
  void setFocalLength(double fx_px) { fx_px_ = fx_px; }
  double position() const { return s_; }
  // f(live | K_index) with the tracker's estimator, nothing else changed (the Bearnav-style baseline).
  vision::PairFlow matchKeyframe(const vision::ImageFeatures& live, std::size_t index);
  // f(live | K_i) for every i of `indices`, in that order, on up to match_threads threads (matching and
  // verification are pure; the keyframes are loaded first, on the calling thread).
  std::vector<vision::PairFlow> matchKeyframes(const vision::ImageFeatures& live, const std::vector<std::size_t>& indices);

 private:
  using KeyframeMatches = std::vector<std::pair<std::size_t, vision::PairFlow>>;  // (keyframe index, its match with the live frame)

  bool isGood(const vision::PairFlow& m) const;  // a valid flow with at least min_inliers
  // The keyframes matched first this frame: K_l, K_l+1 and, where they apply, the turn lookahead and the
  // keyframes up to the cell position (window_at_cell).
  std::vector<std::size_t> matchWindow(std::size_t l, std::size_t next) const;
  // The cell [lo, hi] (fractional keyframes) of the winner matches[best] placed at z: its reach either side,
  // widened to a tie, then moved by the scale ratios (cellByScale) unless the winner was placed by heading.
  std::pair<double, double> matchCell(const KeyframeMatches& matches, std::size_t best, double z, bool placed_by_heading) const;
  // cell_by_scale: the cell [lo, hi] of winner keyframe w moved by the matches' scale ratios on a straight.
  std::pair<double, double> cellByScale(const KeyframeMatches& matches, std::size_t w, double lo, double hi) const;
  bool turnTaughtOnTheSpot(std::size_t i) const;  // the taught edge i -> i+1 (config_.turn_lookahead_deg)
  // How far (keyframes, >= 0.5 where there is an edge) the cell of keyframe k reaches towards `ahead` or back.
  double cellReach(std::size_t k, bool ahead) const;
  // cell_by_scale: the taught edges into and out of keyframe j turn by at most scale_max_turn_deg, neither is a
  // tight turn's (heading_place.hpp, isTightTurnEdge) and one is 0.1 m or more.
  bool onAStraight(std::size_t j) const;
  // The taught path length (m; positions only, turns not counted, unlike cellReach's motion metric) from the
  // fractional place `from` ahead to the fractional place `to`; 0 where `to` is not ahead; a junction counts kJunctionSpacingM.
  double taughtTravel(double from, double to) const;

  KeyframeSource& route_;
  vision::FlowEstimator estimator_;
  TrackingConfig config_;
  double s_, p_ = 1.0;
  double cell_s_;  // the cell position (see above)
  int failures_ = 0;
  std::size_t furthest_ = 0;    // the furthest keyframe tracked since the last relocalisation
  double since_advance_ = 0.0;  // odometry progress (keyframes) since furthest_ last advanced
  double since_found_m_ = 0.0;  // odometry travel (m) since the last frame that found the robot's place
  std::optional<std::size_t> pending_;  // lost: the place the search found, waiting for confirmation
  int pending_frames_ = 0;              // frames in a row that found it
  bool detouring_ = false;              // going round an obstacle: finds need confirming (setDetouring)
  bool at_rest_ = false;                // standing still: the position is held (setAtRest)
  double fx_px_ = 0.0;                  // the camera's focal length, px (setFocalLength)
  std::optional<std::size_t> tracked_;  // the keyframe tracked at the last confident match
};

}  // namespace ffi::repeat
