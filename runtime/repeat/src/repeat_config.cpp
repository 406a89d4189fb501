#include "ffi/repeat/repeat_config.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include "ffi/config/field_table.hpp"
#include "ffi/config/yaml_section.hpp"

namespace ffi::repeat {

namespace {

using config::FieldTable;

const std::map<std::string, RepeatMethod> kMethods{{"ffi_vtr", RepeatMethod::FfiVtr}, {"odometry_replay", RepeatMethod::OdometryReplay},
                                                     {"bearnav", RepeatMethod::Bearnav},
                                                     {"published", RepeatMethod::Published}};

const FieldTable<RepeatConfig> kTop{
    {"method", config::enumMember(&RepeatConfig::method, kMethods), "", 0, 0,
     "`ffi_vtr` (default): the system; baselines for comparison (one segment only): `odometry_replay`, no vision, pure pursuit of the taught odometry path on wheel odometry; `bearnav`, the keyframe chosen by odometry distance along the route (no tracking by matching), the heading corrected by its feature flow (the histogram mode with `vision.flow.statistic: mode`); `published`, the authors' released behaviour on ffi-vtr's tracker (repeat.published)"},
    {"max_duration_s", &RepeatConfig::max_duration_s, "s", 1, 86400, "give up (route not completed) after this long"},
};

const FieldTable<TrackingConfig> kTracking{
    {"min_inliers", &TrackingConfig::min_inliers, "matches", 5, 10000, "fewer verified matches with K_l and K_l+1: local loop detection"},
    {"search_window", &TrackingConfig::search_window, "keyframes", 1, 100,
     "local loop detection searches at most 3 x this many keyframes on each side of l (the window is the position's uncertainty: relocalise_gate_sigmas)"},
    {"lost_after_frames", &TrackingConfig::lost_after_frames, "frames", 1, 1000,
     "consecutive failed frames before tracking counts as lost (the robot stops)"},
    {"relocalise_margin", &TrackingConfig::relocalise_margin, "", 1, 100,
     "a keyframe found by search needs this many times the median inliers of the other keyframes matched (its neighbours excepted)"},
    {"relocalise_confirm_frames", &TrackingConfig::relocalise_confirm_frames, "frames", 1, 100,
     "once lost, the widened search must find the same place (or the keyframe after it) on this many frames in a row; 1: the first find is taken"},
    {"relocalise_gate_sigmas", &TrackingConfig::relocalise_gate_sigmas, "sigmas", 0.5, 100,
     "local loop detection (searching or lost) reaches this many standard deviations of the filtered position (its uncertainty grows with odometry travel and frames since the last match), at least 2 and at most 3 x search_window keyframes: a robot standing still is not searched for far away"},
    {"search_back_reach_m", &TrackingConfig::search_back_reach_m, "m", 0, 1000,
     "searching (not yet lost, not going round an obstacle): keyframes behind the filtered position are searched only within this much taught travel plus the odometry's travel since the last match (a person in front of a robot that has stopped leaves look-alikes behind it, not a place it can have reached); 0: none behind; once lost the gate above alone applies"},
    {"stall_probe_keyframes", &TrackingConfig::stall_probe_keyframes, "keyframes", 0.5, 1000,
     "odometry moved this far with no advance of the tracked keyframe: the search_window keyframes ahead are matched once"},
    {"process_noise", &TrackingConfig::process_noise, "keyframes^2 per keyframe", 0.001, 100, "Kalman prediction noise of the odometry travel"},
    {"measurement_noise", &TrackingConfig::measurement_noise, "keyframes^2", 0.001, 100,
     "Kalman noise of a match with 100 inliers (scales with 100 / inliers)"},
    {"cell_tie_ratio", &TrackingConfig::cell_tie_ratio, "", 0.01, 1,
     "a neighbour of the best-matching keyframe with at least this x its inliers shares its cell (the cell position, for the taught turn ahead); 1: the best alone"},
    {"cell_reach_m", &TrackingConfig::cell_reach_m, "m", 0, 100,
     "a match places the robot no closer than this much taught travel to the keyframe (its cell reaches at least this far either side, and half an edge at least); the odometry places it within (the cell position, for the taught turn ahead and the heading at the robot's place); default 0.15 (with steering.heading_at_place; 0.25 was worse); 0: half an edge"},
    {"turn_lookahead_deg", &TrackingConfig::turn_lookahead_deg, "deg", 0, 90,
     "where the taught edge after K_l+1 turns by at least this much within 5 cm of travel (a turn on the spot, keyframes a few degrees apart), K_l+2 is matched too, so that the position can keep up with a robot passing more than one keyframe per frame; 0: only K_l and K_l+1"},
    {"window_at_cell", &TrackingConfig::window_at_cell, "", 0, 0,
     "true: where the cell position (the odometry within the last match's cell) is past K_l+1, the keyframes up to the first one ahead of it are matched too (3 more at most), so that where K_l and K_l+1 tie while the odometry has carried the robot past both (a corner's entry) the keyframes it is at can win; false (default): K_l and K_l+1"},
    {"place_by_heading", &TrackingConfig::place_by_heading, "", 0, 0,
     "true: in a tight turn (heading_place_curvature) a match places the robot where the taught heading is the one its flow measures (the heading turned from the keyframe's by -atan(flow / fx), fx from the camera's intrinsics or steering.fallback_hfov_deg), not at the keyframe: the filter's measurement and the centre of the match's cell (keyframe_tracker.hpp, heading_place.hpp); false: at the keyframe"},
    {"heading_place_curvature", &TrackingConfig::heading_place_curvature, "rad/m", 0.05, 100,
     "place_by_heading: the stretch from the keyframe to the place must turn at least this much per metre of taught travel (a heading error of e then moves the place by at most e / this); turn_ends_by_heading and cell_by_scale: an edge turning this much per metre of its length is a tight turn's (heading_place.hpp, isTightTurnEdge), whether place_by_heading is on or not"},
    {"heading_place_max_deg", &TrackingConfig::heading_place_max_deg, "deg", 1, 90,
     "place_by_heading: a match whose flow turns the robot further than this from its keyframe places nothing"},
    {"turn_ends_by_heading", &TrackingConfig::turn_ends_by_heading, "", 0, 0,
     "true: a best match inside a tight turn (heading_place_curvature per metre of each edge) whose flow says the robot's heading is short of the turn's start (or past its end) places the robot at that keyframe, not at the match's (its cell and the filter's measurement; heading_place.hpp, turnEndBeyond); false: at the match's keyframe"},
    {"cell_by_scale", &TrackingConfig::cell_by_scale, "", 0, 0,
     "true: on a straight (scale_max_turn_deg) a good match of the winner or the keyframe after it whose scale ratio (live inliers' spread over the keyframe's) is above 1 + scale_margin says the robot has passed that keyframe: the cell position is not behind it (the cell's front end stays the winner's, or for the keyframe after the winner that keyframe's; keyframe_tracker.hpp); false: the winner's cell"},
    {"scale_margin", &TrackingConfig::scale_margin, "", 0.001, 0.5, "cell_by_scale: a scale ratio up to 1 + this says nothing; default 0.04, above the ratio's p90 at a keyframe on campus path 2 (1.013) and the seasonal route (about 1.02); 0.01 ran the cell further ahead on campus path 2's straights"},
    {"scale_max_turn_deg", &TrackingConfig::scale_max_turn_deg, "deg", 0, 90,
     "cell_by_scale: a keyframe whose taught edges turn by more than this (or are both shorter than 0.1 m, or one is a tight turn's by heading_place_curvature) is not on a straight and its scale ratio is not used"},
    {"scale_max_pull_m", &TrackingConfig::scale_max_pull_m, "m", 0, 100,
     "cell_by_scale: a keyframe that the scale ratio says was passed, but that lies more than this much taught travel ahead of the cell position (the odometry within the last cell), says nothing (the ratio is no measure of a distance of metres)"},
    {"scale_two_sided", &TrackingConfig::scale_two_sided, "", 0, 0,
     "cell_by_scale: true: also a good match on a straight, of the winner or the keyframe before it, whose scale ratio is below 1 - scale_margin says the robot has not reached that keyframe: the cell position is not past it (not from further than scale_max_pull_m behind the cell position); false: only the passed side"},
    {"match_threads", &TrackingConfig::match_threads, "threads", 1, 16,
     "keyframes matched and verified at once (K_l and K_l+1 side by side, the search window spread over them); the results do not depend on it, only the cycle's time does; 1: one after another"},
};

const FieldTable<MotionProbabilityConfig> kProbability{
    {"sigma_px", &MotionProbabilityConfig::sigma_px, "px", 0.1, 1000, "the paper's sigma, for an image `reference_width_px` wide"},
    {"reference_width_px", &MotionProbabilityConfig::reference_width_px, "px", 16, 20000, "sigma scales with image width / this"},
    {"sigma_w", &MotionProbabilityConfig::sigma_w, "keyframes", 0.1, 100, "the paper's window weight spread"},
    {"expected_direction", &MotionProbabilityConfig::expected_direction, "", 0, 0,
     "true: goal direction = 45 deg x (p_left - p_right); false: the most probable event's goal (the paper)"},
};

const FieldTable<ObstacleGridConfig> kGrid{
    {"size_m", &ObstacleGridConfig::size_m, "m", 1, 100, "local grid side, centred on the robot"},
    {"cell_m", &ObstacleGridConfig::cell_m, "m", 0.01, 0.5, "grid cell"},
    {"max_range_m", &ObstacleGridConfig::max_range_m, "m", 0.5, 100, "LiDAR points further away are cropped"},
    {"self_filter_radius_m", &ObstacleGridConfig::self_filter_radius_m, "m", 0, 5,
     "hits this close to the robot's centre are its own parts the LiDAR sees (0: none); must stay inside the footprint: other hits within the footprint stop the robot"},
    {"voxel_m", &ObstacleGridConfig::voxel_m, "m", 0.005, 0.5, "PCL voxel-grid leaf"},
    {"outlier_neighbours", &ObstacleGridConfig::outlier_neighbours, "points", 1, 100, "PCL statistical outlier removal: neighbours"},
    {"outlier_stddev", &ObstacleGridConfig::outlier_stddev, "", 0.1, 100, "... and allowed spread in standard deviations"},
    {"contact_min_beams", &ObstacleGridConfig::contact_min_beams, "beams", 1, 1000,
     "this many neighbouring beams too close to measure (-inf) are something touching the sensor and go into the grid unfiltered; fewer are filtered like any return (a stray beam)"},
    {"robot_radius_m", &ObstacleGridConfig::robot_radius_m, "m", 0.05, 5,
     "footprint radius; inflation = robot radius + safety margin (the driver's robot geometry overrides it)"},
    {"safety_margin_m", &ObstacleGridConfig::safety_margin_m, "m", 0, 2, "clearance kept beyond the footprint"},
    {"lidar_x_m", &ObstacleGridConfig::lidar_x_m, "m", -10, 10, "LiDAR position in the robot frame, forward (the driver's geometry overrides it)"},
    {"lidar_y_m", &ObstacleGridConfig::lidar_y_m, "m", -10, 10, "LiDAR position in the robot frame, left"},
};

const FieldTable<MovingObstacleConfig> kMoving{
    {"enabled", &MovingObstacleConfig::enabled, "", 0, 0,
     "true (default): small objects standing in front of their surroundings in the LiDAR scan are tracked from scan to scan in the odometry frame and, when moving, predicted at constant "
     "velocity; candidates that meet one where the robot would be at that time are not taken, and with nothing usable a robot that braking "
     "would leave in its way moves out of it (runtime/repeat/moving_obstacles.hpp; the soak's collisions were people crossing while the robot braked); false: the grid alone"},
    {"segment_gap_m", &MovingObstacleConfig::segment_gap_m, "m", 0.02, 2, "neighbouring beams whose ranges differ by at most this belong to one object; an object must stand at least this much in front of the beams beside it"},
    {"max_object_radius_m", &MovingObstacleConfig::max_object_radius_m, "m", 0.05, 10,
     "objects wider than this (centre to farthest point) are background (walls, hedges) and are not tracked"},
    {"gate_m", &MovingObstacleConfig::gate_m, "m", 0.01, 5, "an object within this (plus max_speed x the time since) of a track's prediction continues the track"},
    {"max_speed", &MovingObstacleConfig::max_speed, "m/s", 0.1, 20, "faster apparent motion is not an object's (a wrong association): not predicted"},
    {"min_speed", &MovingObstacleConfig::min_speed, "m/s", 0.01, 5, "slower tracks count as standing (the grid holds them where they are)"},
    {"velocity_window_s", &MovingObstacleConfig::velocity_window_s, "s", 0.05, 10, "a track's velocity is the least-squares slope of its positions over this long"},
    {"min_observations", &MovingObstacleConfig::min_observations, "scans", 2, 100, "a track is predicted once seen on this many scans"},
    {"forget_after_s", &MovingObstacleConfig::forget_after_s, "s", 0.05, 10, "a track not seen for this long is dropped"},
    {"predict_s", &MovingObstacleConfig::predict_s, "s", 0.1, 20, "predicted at most this far ahead (and at most repeat.candidates.horizon_s)"},
    {"prediction_margin_m", &MovingObstacleConfig::prediction_margin_m, "m", 0, 2,
     "added to robot radius + safety margin + the object's radius (the centre of the arc a LiDAR sees lies short of the object's)"},
    {"dynamic_after_m", &MovingObstacleConfig::dynamic_after_m, "m", 0.05, 20,
     "a track that has moved this far from where it was first seen is dynamic (someone who has walked), also while standing: repeat.passive limits the speed near it"},
    {"dynamic_memory_s", &MovingObstacleConfig::dynamic_memory_s, "s", 0, 600, "a dynamic track that has stood still this long is no longer dynamic (someone who stays put)"},
};

const FieldTable<PassiveSafetyConfig> kPassive{
    {"enabled", &PassiveSafetyConfig::enabled, "", 0, 0,
     "true (default): near someone who has walked (repeat.moving's dynamic tracks) the speed is at most one from which the robot is at rest before they "
     "could reach it, were they to walk straight at it now (runtime/repeat/passive_safety.hpp; ISO/TS 15066's speed and separation monitoring); "
     "below the slowest candidate: stop (`person_near`); false: no such limit (the office soak then had 3 collisions in 17 runs)"},
    {"creep", &PassiveSafetyConfig::creep, "", 0, 0,
     "true (default): where that speed is below repeat.candidates.slow_speed, still pass at slow_speed if the robot is at rest before they could reach it "
     "without repeat.grid.safety_margin_m (the margin is given up at creep speed, never the stopping distance); false: stop there. "
     "slow_speed is a candidate set unless candidates.speed_levels is 1 with follow_taught_speed off: then there is no set that slow and the robot stops (person_near)"},
    {"reaction_s", &PassiveSafetyConfig::reaction_s, "s", 0, 5, "from someone's first step to the robot braking: the tracker's latency (min_observations scans) plus a cycle"},
    {"min_person_speed", &PassiveSafetyConfig::min_person_speed, "m/s", 0.01, 10,
     "someone who has walked may walk at least this fast (faster where they were tracked faster)"},
};

const FieldTable<CandidateConfig> kCandidates{
    {"speed", &CandidateConfig::speed, "m/s", 0.01, 5, "fastest of the fixed candidate sets (and the fast speed when not following the teach)"},
    {"follow_taught_speed", &CandidateConfig::follow_taught_speed, "", 0, 0,
     "true (default): the fast speed is the taught speed at the tracked keyframe (map odometry over capture times) x taught_speed_gain, at most max_speed, with a candidate set at the wanted speed; false: `speed`"},
    {"taught_speed_gain", &CandidateConfig::taught_speed_gain, "", 0.1, 3, "following the teach: this times the taught speed"},
    {"max_speed", &CandidateConfig::max_speed, "m/s", 0.01, 10,
     "following the teach: never faster (the driver's robot max_speed caps it); to repeat slower than the teach lower this or taught_speed_gain (`speed` shapes only the fixed sets)"},
    {"slow_speed", &CandidateConfig::slow_speed, "m/s", 0.01, 5,
     "slowest set; the commanded speed goes from slow to fast with p(straight) (full_speed_p_straight)"},
    {"full_speed_p_straight", &CandidateConfig::full_speed_p_straight, "", 0.01, 1,
     "the wanted speed is slow + (fast - slow) min(1, p(straight) / this): at and above it the fast (taught) speed; default exp(-1/2) = 0.607, "
     "p(straight) of flows one sigma_px off centre; 1: v = slow + (fast - slow) p(straight), as until 2026-12-24"},
    {"speed_levels", &CandidateConfig::speed_levels, "", 1, 20, "speed sets from speed down to slow_speed"},
    {"max_turn_rate", &CandidateConfig::max_turn_rate, "rad/s", 0.01, 10, "largest turn rate of a candidate"},
    {"turn_samples", &CandidateConfig::turn_samples, "", 1, 201, "turn rates per speed set, from -max to +max"},
    {"horizon_s", &CandidateConfig::horizon_s, "s", 0.1, 20, "how far ahead a candidate's swept points are checked"},
    {"min_lookahead_m", &CandidateConfig::min_lookahead_m, "m", 0, 10,
     "slower candidates are checked on until they cover this distance (or turned 90 deg), so the robot stops as far from an obstacle at any speed; 0 (default): off, because 0.8 m made the office's 1.2 m walkway look blocked; open outdoor routes with detours want about 0.8"},
    {"step_s", &CandidateConfig::step_s, "s", 0.01, 1, "sampling of the swept points"},
    {"min_turn_radius_m", &CandidateConfig::min_turn_radius_m, "m", 0, 100, "candidates turning tighter are not generated (0: any)"},
    {"corner_lookahead_m", &CandidateConfig::corner_lookahead_m, "m", 0, 20, "look this far ahead on the taught route (odometry)..."},
    {"corner_turn_deg", &CandidateConfig::corner_turn_deg, "deg", 0, 180, "...and drive at slow_speed where it turns by more than this"},
    {"corner_decel", &CandidateConfig::corner_decel, "m/s^2", 0, 10,
     "> 0: a braking profile before a corner or the route's end, at most sqrt(slow_speed^2 + 2 corner_decel d) at taught "
     "distance d from the corner's first turning keyframe (or the last keyframe); default 0.3: with the proportional steering the office "
     "repeat takes 1.13 times the teach instead of 1.50; 0: slow_speed over the whole look-ahead (the paper's rule; without turn_feedforward "
     "the braking profile overshot an office corner)"},
    {"max_goal_deviation_deg", &CandidateConfig::max_goal_deviation_deg, "deg", 1, 180,
     "a free candidate whose end point lies further than this from the goal direction is not taken; with none left the robot stops "
     "and waits (`no_candidate_towards_route`): a detour that turns the camera away from the route loses the keyframes"},
    {"compensate_latency", &CandidateConfig::compensate_latency, "", 0, 0,
     "true (default): the goal direction is taken less the turn the robot makes between the image's capture and the command (last turn rate x (robot clock - the image's capture stamp)), which damps the heading oscillation at low decision rates; false: the goal as measured (the paper). Applies with steering.proportional false; the proportional steering takes the same turn off its heading error itself"},
    {"turn_feedforward", &CandidateConfig::turn_feedforward, "", 0, 0,
     "true: the goal direction plus the taught route's turn from the tracked keyframe to the last keyframe within "
     "turn_feedforward_lookahead_m (map odometry), so a corner taught as a turn on the spot is turned at once instead of one "
     "keyframe's flow at a time (clamped to +-90 deg; default true, with the proportional steering; docs/telemetry.md); false: the flow alone (the paper)"},
    {"turn_feedforward_lookahead_m", &CandidateConfig::turn_feedforward_lookahead_m, "m", 0, 5,
     "taught distance ahead whose turn the feed-forward adds (keyframes of a turn on the spot count 0 m)"},
    {"turn_in_place", &CandidateConfig::turn_in_place, "", 0, 0,
     "true (default): with no moving candidate towards the goal, the goal at least turn_in_place_min_goal_deg to one side and the robot's own "
     "place free, turn on the spot towards the goal (a robot that overshot a corner next to a wall otherwise waits for ever); false: wait"},
    {"turn_in_place_min_goal_deg", &CandidateConfig::turn_in_place_min_goal_deg, "deg", 0, 180,
     "turn on the spot only for a goal at least this far to one side (a goal nearly ahead, a person in the way, means wait)"},
    {"turn_in_place_rate", &CandidateConfig::turn_in_place_rate, "rad/s", 0.01, 10, "turn rate on the spot (at most max_turn_rate)"},
    {"clearance_weight", &CandidateConfig::clearance_weight, "", 0, 10,
     "keeping clear: a free candidate whose swept points come within clearance_ref_m of anything (beyond the robot's radius) loses this "
     "times (1 - clearance / clearance_ref_m) of its score (the paper's score is 0 to 1), so the robot keeps to the middle of a narrow passage; 0: the paper's score alone"},
    {"clearance_ref_m", &CandidateConfig::clearance_ref_m, "m", 0.01, 5, "clearance beyond the robot's radius below which the keeping-clear term applies"},
    {"max_accel", &CandidateConfig::max_accel, "m/s^2", 0.01, 20,
     "acceleration limit: a command moves at most this times control_period_s from the current speed (the driver's geometry overrides it)"},
    {"max_turn_accel", &CandidateConfig::max_turn_accel, "rad/s^2", 0.01, 50, "turn acceleration limit, likewise"},
    {"control_period_s", &CandidateConfig::control_period_s, "s", 0.005, 1, "one control cycle, for the acceleration limits"},
};

const FieldTable<HeadingDamperConfig> kDamping{
    {"enabled", &HeadingDamperConfig::enabled, "", 0, 0,
     "true: when the goal direction swings from one side to the other (reversals_to_damp times within window_s), its gain is cut, and grows "
     "back while it stays calm (the loop's latency made the goal swing about once a second; runtime/repeat/heading_damper.hpp); false (default): the goal as guided"},
    {"min_goal_deg", &HeadingDamperConfig::min_goal_deg, "deg", 0.5, 90, "goals smaller than this either side do not count towards a swing"},
    {"reversals_to_damp", &HeadingDamperConfig::reversals_to_damp, "", 1, 100, "this many reversals of the goal's side..."},
    {"window_s", &HeadingDamperConfig::window_s, "s", 0.1, 60, "...within this long cut the gain"},
    {"cut_factor", &HeadingDamperConfig::cut_factor, "", 0.05, 0.99, "the goal's gain is multiplied by this at each cut"},
    {"min_gain", &HeadingDamperConfig::min_gain, "", 0.05, 1, "the gain never goes below this"},
    {"recover_s", &HeadingDamperConfig::recover_s, "s", 0.1, 600, "this long without a reversal raises the gain by 1 / cut_factor, up to 1"},
};

const FieldTable<SteeringConfig> kSteering{
    {"proportional", &SteeringConfig::proportional, "", 0, 0,
     "true (default): turn at a rate proportional to the heading error measured by the flow, with a gain capped by the loop's delay "
     "(runtime/repeat/heading_controller.hpp); false: the movement probability's goal (repeat.probability.expected_direction; the paper)"},
    {"gain_per_s", &SteeringConfig::gain_per_s, "1/s", 0.05, 20, "turn rate per heading error (rad/s per rad) when the loop is fast enough"},
    {"delay_margin", &SteeringConfig::delay_margin, "", 0.05, 1.0,
     "the gain times the loop's delay (image capture to command plus half the decision period) at most this: slower loops turn more gently (pi / 2 is the limit of stability)"},
    {"max_goal_deg", &SteeringConfig::max_goal_deg, "deg", 1, 90, "the goal direction's magnitude at most"},
    {"fallback_hfov_deg", &SteeringConfig::fallback_hfov_deg, "deg", 10, 170,
     "horizontal field of view taken for the flow-to-angle conversion when the camera reports no intrinsics"},
    {"sigma_w", &SteeringConfig::sigma_w, "keyframes", 0.1, 100, "weight spread over the flow window (the paper's sigma_w)"},
    {"heading_at_place", &SteeringConfig::heading_at_place, "", 0, 0,
     "true: each flow's heading error is taken against the taught heading at the robot's place between keyframes (the tracker's cell position; see tracking.cell_reach_m), K_l+n's plus the taught turn from K_l+n to there (default since 2026-12-24: seasonal tracking 96.0 against 91.3 % in 6 seeds); false: against K_l+n's own (runtime/repeat/heading_controller.hpp; measured in docs/telemetry.md)"},
    {"place_sigma_kf", &SteeringConfig::place_sigma_kf, "keyframes", 0, 100,
     "> 0: the window's weights are centred at the robot's place between K_l and K_l+1 (the tracker's cell position) with this spread, so the nearest keyframe's flow counts most (a flow to a keyframe metres away holds the view's expansion, which one-sided texture does not cancel); default 0.5 since 2026-12-25 (the 70 m straight's lateral RMSE 0.07 against 0.24 m, 3 seeds; docs/benchmarks.md); 0: centred at K_l with sigma_w (the paper) (runtime/repeat/heading_controller.hpp)"},
};

const FieldTable<DetourConfig> kDetour{
    {"enabled", &DetourConfig::enabled, "", 0, 0,
     "true: go round an obstacle that stays in the way; false (default): wait for the way to clear (in the office world's 1.2 m walkway a detour started at a corner and got stuck)"},
    {"wait_s", &DetourConfig::wait_s, "s", 0, 600,
     "the way towards the route blocked this long (people usually step aside first) before a detour starts"},
    {"max_deviation_deg", &DetourConfig::max_deviation_deg, "deg", 1, 180, "while detouring, candidates end at most this far from the route's direction (measured by odometry from where the detour began)"},
    {"max_lateral_m", &DetourConfig::max_lateral_m, "m", 0.1, 20,
     "a detour never takes the robot further than this sideways from the route (odometry from where it began); no way round within it: `no_passage`"},
    {"min_inliers", &DetourConfig::min_inliers, "matches", 5, 10000,
     "tracking counts as confident (a detour may start) with at least this many inliers on the tracked keyframe; a lost tracker suspends a detour under way"},
    {"confident_within_m", &DetourConfig::confident_within_m, "m", 0, 20,
     "a detour may also start while tracking is unsure but not lost, if it was confident within this much odometry travel (an obstacle close in front fills the camera's view); 0: only while confident"},
    {"done_lateral_m", &DetourConfig::done_lateral_m, "m", 0.01, 5, "back within this of the route with the way free: the detour is over"},
    {"max_speed", &DetourConfig::max_speed, "m/s", 0.01, 5, "speed cap while detouring"},
    {"lane_clear_m", &DetourConfig::lane_clear_m, "m", 0.1, 20,
     "while detouring the robot drives in the lane parallel to the route nearest to it (on the side it chose) that is free this far ahead in the inflated grid; once past the obstacle that lane is the route itself"},
    {"lane_aim_m", &DetourConfig::lane_aim_m, "m", 0.1, 10, "the detour's goal direction points at the lane this far ahead"},
    {"backoff_step_m", &DetourConfig::backoff_step_m, "m", 0.05, 5,
     "a back-off, once begun, goes on this far before the robot tries to go round again (going forward at once would meet the same corner)"},
    {"max_backoff_m", &DetourConfig::max_backoff_m, "m", 0, 5,
     "stopped too close to go round (no candidate towards the lane) while facing along the route: back off straight, the way behind checked free by the LiDAR, at most this far behind where the detour began; 0: never (a LiDAR that does not see behind)"},
};

const FieldTable<PassingConfig> kPassing{
    {"enabled", &PassingConfig::enabled, "", 0, 0,
     "true: a standing obstacle on the taught path within lookahead_m, with a lane beside the path free over it within max_offset_m, is passed in that lane, steered by odometry from where the pass began, and the robot returns onto the path after it (runtime/repeat/passing_lane.hpp; in a generated corridor with a person 0.65 m beside the path the robot otherwise waited 0.15 m from them in 3 of 4 seeds); false (default): the images steer along the path until its candidates are blocked, then the robot waits (under load a pass began at the office's corner and the run ended 0.35 m off: docs/benchmarks.md)"},
    {"lookahead_m", &PassingConfig::lookahead_m, "m", 0.3, 10,
     "the taught path, and a lane beside it, are checked in the inflated grid this far ahead of the robot (at most half repeat.grid.size_m: beyond the grid counts as free)"},
    {"max_offset_m", &PassingConfig::max_offset_m, "m", 0.05, 2,
     "lanes at most this far to a side of the taught path (larger: a detour's job, repeat.detour; the camera stays on the route)"},
    {"offset_step_m", &PassingConfig::offset_step_m, "m", 0.01, 0.5, "lanes are tried every this much to each side"},
    {"clearance_m", &PassingConfig::clearance_m, "m", 0, 2,
     "the lane is set this much further from the obstacle than the nearest free one, where the lanes beyond it are free (at most their middle; 0: the nearest, which passes with the safety margin and no more)"},
    {"aim_m", &PassingConfig::aim_m, "m", 0.2, 10, "while passing, the goal direction points at the lane this far ahead (pure pursuit)"},
    {"done_lateral_m", &PassingConfig::done_lateral_m, "m", 0.01, 2,
     "back within this of the taught path, with the path free ahead: the pass is over and the images steer again"},
    {"confirm_s", &PassingConfig::confirm_s, "s", 0, 10,
     "the taught path blocked, a lane free and nothing moving in the grid on every cycle for this long before a pass starts (someone walking into the path is tracked as moving only after a few scans; without the wait passes began on them)"},
    {"give_up_s", &PassingConfig::give_up_s, "s", 0.1, 60,
     "no free lane on the side the pass chose for this long: the pass ends (the images steer again; a new pass may take the other side)"},
    {"max_speed", &PassingConfig::max_speed, "m/s", 0.01, 5, "speed cap while passing"},
    {"max_distance_m", &PassingConfig::max_distance_m, "m", 0.5, 100, "a pass that has gone this far along the taught path ends (odometry drift; the images steer again)"},
};

const FieldTable<RecoveryConfig> kRecovery{
    {"enabled", &RecoveryConfig::enabled, "", 0, 0,
     "true (default): stuck (no progress for stuck_after_s, no moving candidate towards the goal, inside the margin or nothing free at all), "
     "back off straight, the way behind checked by the LiDAR (a robot that overshot a corner under load stood next to a desk for minutes); false: wait"},
    {"stuck_after_s", &RecoveryConfig::stuck_after_s, "s", 0.5, 600, "no progress for this long before backing off"},
    {"progress_m", &RecoveryConfig::progress_m, "m", 0.005, 1, "odometry travel since the last progress that counts as progress"},
    {"progress_turn_deg", &RecoveryConfig::progress_turn_deg, "deg", 1, 180,
     "net turn since the last progress that counts as progress (a taught turn on the spot; turning back and forth does not count)"},
    {"backoff_m", &RecoveryConfig::backoff_m, "m", 0.05, 2, "how far a back-off goes (odometry) before the robot tries again"},
    {"backoff_speed", &RecoveryConfig::backoff_speed, "m/s", 0.01, 1, "speed backwards"},
    {"cautious_m", &RecoveryConfig::cautious_m, "m", 0, 20, "after a back-off, drive at most at candidates.slow_speed for this far (0: no caution)"},
    {"rear_fov_deg", &RecoveryConfig::rear_fov_deg, "deg", 60, 360,
     "back off only when the scan covers this wide a sector straight behind the robot with 90 % of its beams valid (a LiDAR that does not see behind, or whose rear is masked, never backs off)"},
    {"max_backoffs", &RecoveryConfig::max_backoffs, "", 1, 100, "at most this many back-offs before the robot has got backoff_series_m from where the first began (in a dead end it then waits)"},
    {"backoff_series_m", &RecoveryConfig::backoff_series_m, "m", 0.1, 100, "distance from where a series of back-offs began that ends the series"},
};

const FieldTable<OdometryBridgeConfig> kBridge{
    {"enabled", &OdometryBridgeConfig::enabled, "", 0, 0,
     "true (default): where the images stop matching (searching or lost) after a confident match, drive on along the taught odometry path "
     "(pure pursuit on the robot's odometry, obstacle avoidance on) for at most max_distance_m, and arrive by odometry at the route's end "
     "(reported as such): winter snow left a summer route's last keyframes nothing to match; false: stop (the paper)"},
    {"max_distance_m", &OdometryBridgeConfig::max_distance_m, "m", 0, 50,
     "odometry path length since the last confident match at most; beyond it the robot stops as lost (wheel odometry drifts by about 1 to 5 % of this)"},
    {"max_speed", &OdometryBridgeConfig::max_speed, "m/s", 0.01, 5, "speed cap while bridging"},
    {"lookahead_m", &OdometryBridgeConfig::lookahead_m, "m", 0.05, 10, "pure-pursuit target this far along the taught path"},
    {"min_inliers", &OdometryBridgeConfig::min_inliers, "", 1, 10000, "a match with the tracked keyframe this good (tracking) anchors the bridge: more than tracking.min_inliers, because the weak last matches before the images stop matching place the robot late (with the other core busy, at 30 the winter repeat ended 0.45 to 0.95 m off, at 80 0.17 to 0.39 m)"},
    {"min_features", &OdometryBridgeConfig::min_features, "", 0, 100000, "fewer live features (a covered or black camera): no bridge"},
    {"end_tolerance_m", &OdometryBridgeConfig::end_tolerance_m, "m", 0.001, 1, "projected this close to the last keyframe counts as arrived"},
    {"max_odometry_age_s", &OdometryBridgeConfig::max_odometry_age_s, "s", 0.01, 5, "no odometry sample for this long: no bridge"},
};

const FieldTable<PublishedBehaviourConfig> kPublished{
    {"decision_every_frames", &PublishedBehaviourConfig::decision_every_frames, "frames", 1, 1000,
     "repeat.method published: one decision per this many camera frames; between them the last goal and speed are kept (planner and safety run every frame)"},
    {"ahead_keyframes", &PublishedBehaviourConfig::ahead_keyframes, "keyframes", 1, 50, "the steering flow is the one against K_g+this (K_g's when it has none)"},
    {"dead_band_px", &PublishedBehaviourConfig::dead_band_px, "px", 0, 1000, "a steering flow within +-this (at reference_width_px) is straight on; beyond it, turn_goal_deg to its side"},
    {"reference_width_px", &PublishedBehaviourConfig::reference_width_px, "px", 16, 20000, "the dead band scales with image width / this"},
    {"turn_goal_deg", &PublishedBehaviourConfig::turn_goal_deg, "deg", 1, 90, "goal direction of a left or right decision"},
    {"stop_keyframes_before_end", &PublishedBehaviourConfig::stop_keyframes_before_end, "keyframes", 0, 1000, "the run ends when the tracked keyframe is this many before the last"},
};

const FieldTable<SafetyConfig> kSafety{
    {"camera_timeout_s", &SafetyConfig::camera_timeout_s, "s", 0.01, 5, "no camera frame for this long: stop (`camera_stale`)"},
    {"lidar_timeout_s", &SafetyConfig::lidar_timeout_s, "s", 0.01, 5, "no LiDAR scan for this long: stop (`lidar_stale`)"},
    {"command_timeout_s", &SafetyConfig::command_timeout_s, "s", 0.05, 5,
     "base watchdog (own thread): no velocity command for this long stops the base, whatever the loop is doing"},
    {"min_valid_fraction", &SafetyConfig::min_valid_fraction, "", 0, 1,
     "a scan with fewer valid beams (a hit, or no return within range) is unknown, not free: stop (`scan_invalid`)"},
    {"use_lidar", &SafetyConfig::use_lidar, "", 0, 0,
     "false: no obstacle avoidance at all (also `ffi-repeat --no-lidar`); logged, and the speed is capped at no_lidar_max_speed"},
    {"no_lidar_max_speed", &SafetyConfig::no_lidar_max_speed, "m/s", 0.01, 1, "speed cap without a LiDAR"},
    {"searching_max_speed", &SafetyConfig::searching_max_speed, "m/s", 0.01, 5, "speed cap while tracking searches for the route (not yet lost)"},
};

const FieldTable<EndOfRouteConfig> kEnd{
    {"scale_ratio_reached", &EndOfRouteConfig::scale_ratio_reached, "", 0.5, 2,
     "at the last keyframe: arrived when spread(live) / spread(K_last) reaches this"},
    {"confirm_frames", &EndOfRouteConfig::confirm_frames, "frames", 1, 100, "... for this many consecutive frames"},
};

// Every section of `repeat:` with its struct and table, in file order.
template <class Config, class Visitor>
void forEachSection(Config& c, Visitor&& visit) {
  visit("", c, kTop);
  visit("tracking", c.tracking, kTracking);
  visit("probability", c.probability, kProbability);
  visit("grid", c.grid, kGrid);
  visit("moving", c.moving, kMoving);
  visit("passive", c.passive, kPassive);
  visit("candidates", c.candidates, kCandidates);
  visit("steering", c.steering, kSteering);
  visit("damping", c.damping, kDamping);
  visit("detour", c.detour, kDetour);
  visit("passing", c.passing, kPassing);
  visit("recovery", c.recovery, kRecovery);
  visit("bridge", c.bridge, kBridge);
  visit("published", c.published, kPublished);
  visit("safety", c.safety, kSafety);
  visit("end", c.end, kEnd);
}

std::string prefixed(const std::string& section) { return section.empty() ? "repeat" : "repeat." + section; }

}  // namespace

const char* toString(RepeatMethod method) {
  switch (method) {
    case RepeatMethod::FfiVtr: return "ffi_vtr";
    case RepeatMethod::OdometryReplay: return "odometry_replay";
    case RepeatMethod::Bearnav: return "bearnav";
    case RepeatMethod::Published: return "published";
  }
  return "?";
}

RepeatConfig repeatConfigFromYaml(const YAML::Node& root, const std::string& source) {
  config::refuseUnknownSections(root, source);
  RepeatConfig c;
  config::YamlSection r(root["repeat"], source + ": repeat");
  forEachSection(c, [&](const std::string& name, auto& part, const auto& table) {
    if (name.empty()) {
      config::readFields(r, part, table);
      return;
    }
    auto child = r.child(name);
    config::readFields(child, part, table);
    child.finish();
  });
  r.finish();
  c.vision = vision::visionConfigFromYaml(config::YamlSection(root["vision"], source + ": vision"));
  validate(c);  // a value outside its range is refused where it is read, naming the key
  return c;
}

YAML::Node toYaml(const RepeatConfig& c) {
  YAML::Node n;
  forEachSection(c, [&](const std::string& name, const auto& part, const auto& table) {
    config::writeFields(name.empty() ? n["repeat"] : n["repeat"][name], part, table);
  });
  n["vision"] = vision::toYaml(c.vision);
  return n;
}

constexpr double kMaxSweptPoints = 50000;

void validate(const RepeatConfig& c) {
  vision::validate(c.vision);
  forEachSection(c, [&](const std::string& name, const auto& part, const auto& table) { config::validateFields(part, table, prefixed(name)); });
  const auto refuse = [](const std::string& what) { throw config::ConfigError(what); };
  if (c.candidates.slow_speed > c.candidates.speed) {
    refuse("repeat.candidates.slow_speed = " + config::shortDecimal(c.candidates.slow_speed) + " is faster than repeat.candidates.speed = " +
           config::shortDecimal(c.candidates.speed) + "; slow_speed must not exceed speed");
  }
  if (c.candidates.step_s > c.candidates.horizon_s) {
    refuse("repeat.candidates.step_s = " + config::shortDecimal(c.candidates.step_s) + " is longer than repeat.candidates.horizon_s = " +
           config::shortDecimal(c.candidates.horizon_s));
  }
  // Speed caps below the slowest candidate set would leave nothing to drive with.
  const std::pair<const char*, double> caps[] = {{"repeat.safety.no_lidar_max_speed", c.safety.no_lidar_max_speed},
                                                 {"repeat.safety.searching_max_speed", c.safety.searching_max_speed},
                                                 {"repeat.detour.max_speed", c.detour.max_speed},
                                                 {"repeat.passing.max_speed", c.passing.max_speed}};
  for (const auto& [key, cap] : caps) {
    if (cap < c.candidates.slow_speed) {
      refuse(std::string(key) + " = " + config::shortDecimal(cap) + " is below repeat.candidates.slow_speed = " +
             config::shortDecimal(c.candidates.slow_speed) + ", the slowest candidate set; lower slow_speed or raise the cap");
    }
  }
  if (c.recovery.backoff_speed > c.candidates.slow_speed) {
    refuse("repeat.recovery.backoff_speed = " + config::shortDecimal(c.recovery.backoff_speed) + " is faster than repeat.candidates.slow_speed = " +
           config::shortDecimal(c.candidates.slow_speed) + ": backing off blind to the goal must not be faster than the slowest set");
  }
  if (c.grid.self_filter_radius_m >= c.grid.robot_radius_m) {
    refuse("repeat.grid.self_filter_radius_m = " + config::shortDecimal(c.grid.self_filter_radius_m) + " reaches the footprint's edge (repeat.grid.robot_radius_m = " +
           config::shortDecimal(c.grid.robot_radius_m) + "): a person touching the robot would be dropped as the robot itself; keep it to the parts the LiDAR sees");
  }
  if (c.passing.offset_step_m > c.passing.max_offset_m) {
    refuse("repeat.passing.offset_step_m = " + config::shortDecimal(c.passing.offset_step_m) + " is above repeat.passing.max_offset_m = " +
           config::shortDecimal(c.passing.max_offset_m) + ": no lane beside the path would be tried");
  }
  if (c.passing.done_lateral_m >= c.passing.max_offset_m) {
    refuse("repeat.passing.done_lateral_m = " + config::shortDecimal(c.passing.done_lateral_m) + " is not below repeat.passing.max_offset_m = " +
           config::shortDecimal(c.passing.max_offset_m) + ": the robot would count as back on the path in every lane");
  }
  if (c.passing.lookahead_m > 0.5 * c.grid.size_m) {
    refuse("repeat.passing.lookahead_m = " + config::shortDecimal(c.passing.lookahead_m) + " reaches beyond the local grid (half of repeat.grid.size_m = " +
           config::shortDecimal(c.grid.size_m) + "), where everything counts as free");
  }
  if (c.detour.done_lateral_m >= c.detour.max_lateral_m) {
    refuse("repeat.detour.done_lateral_m = " + config::shortDecimal(c.detour.done_lateral_m) + " is not below repeat.detour.max_lateral_m = " +
           config::shortDecimal(c.detour.max_lateral_m) + ": a detour could never end");
  }
  if (c.safety.command_timeout_s < 2.0 * c.candidates.control_period_s) {
    refuse("repeat.safety.command_timeout_s = " + config::shortDecimal(c.safety.command_timeout_s) + " is shorter than two control periods (" +
           "repeat.candidates.control_period_s = " + config::shortDecimal(c.candidates.control_period_s) + "): the watchdog would stop the base between commands");
  }
  // Each control cycle checks every candidate's swept points against the grid: bound their number (the
  // defaults sweep about 1 300; 20 speed sets x 201 turns x 2 000 steps would take seconds per cycle).
  const double swept = static_cast<double>(c.candidates.speed_levels) * c.candidates.turn_samples * std::ceil(c.candidates.horizon_s / c.candidates.step_s);
  if (swept > kMaxSweptPoints) {
    refuse("repeat.candidates.speed_levels x repeat.candidates.turn_samples x (repeat.candidates.horizon_s / repeat.candidates.step_s) = " +
           config::shortDecimal(swept) + " swept points per control cycle, more than " + config::shortDecimal(kMaxSweptPoints) +
           ": fewer speed sets or turn samples, a shorter horizon or a longer step");
  }
  if (c.grid.cell_m * 4 > c.grid.size_m) {
    refuse("repeat.grid.cell_m = " + config::shortDecimal(c.grid.cell_m) + " leaves fewer than 4 cells across repeat.grid.size_m = " +
           config::shortDecimal(c.grid.size_m));
  }
}

std::string repeatConfigMarkdown() {
  const RepeatConfig defaults;
  std::ostringstream out;
  forEachSection(defaults, [&](const std::string& name, const auto& part, const auto& table) { out << config::markdownRows(part, table, prefixed(name)); });
  return out.str();
}

}  // namespace ffi::repeat
