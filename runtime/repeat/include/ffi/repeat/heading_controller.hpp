#pragma once
// A proportional heading law with a delay-aware gain (not in the paper; the default since 2026-12-17).
//
// The paper turns the flow into a goal direction through the movement probability: 45 degrees to the
// side of the more probable turn (or, here by default before, 45 x (p_left - p_right)). That goal is a
// saturating function of the flow whose slope is 9 to 11 degrees of goal per degree of heading error
// between 2 and 6 degrees (sigma 20 px, fx 500 px), and the candidates turn the robot at about
// goal / (horizon_s / 2): a loop gain of about 10 per second. Any loop whose delay tau (image capture to
// command, plus half the wait for the next decision) exceeds about 0.15 s is then unstable, and the heading
// swings by +-10 degrees about once every 3 s (measured in the office, docs/telemetry.md); in the 1.2 m
// walkway that swing put the robot against a desk.
//
// This law measures the heading error itself and turns at a rate proportional to it:
//   f_w      = sum_n w_n f_n / sum_n w_n          (the window's flows, the paper's weights w_n)
//   theta_e  = atan(f_w / fx)                     (fx from the camera's intrinsics, or from fallback_hfov_deg)
//   theta_e  += sum_n w_n dtheta_n / sum_n w_n    (heading_at_place: dtheta_n the taught turn from K_l+n to
//                                                 the robot's place between keyframes; see below)
//   theta_e' = theta_e - omega * latency          (the turn made since the image was captured)
//   K        = min(gain_per_s, delay_margin / tau)
//   omega*   = K theta_e' + v dtheta_taught / L    (the feed-forward: the taught route's turn dtheta_taught
//                                                 over the L metres after the tracked keyframe, driven at
//                                                 the robot's speed v, i.e. the teach's curvature)
//   goal     = clamp(omega* horizon_s / 2, +-max_goal_deg)
// The last line uses the candidates' geometry: an arc at constant (v, omega) ends at omega T / 2 from
// straight ahead after T seconds, so the candidate whose end lies nearest the goal turns at about omega*.
// tau = latency + period / 2: the image's age when the command goes out, plus half the time the command
// is held until the next decision (a zero-order hold acts on average half a period late).
// K tau <= delay_margin (0.6 by default; about 55 degrees of phase margin for an integrator with a
// delay) keeps the loop stable whatever the computer's load, at the price of slower corrections on a
// slow computer. The movement probability still sets the speed (p(straight)).
//
// heading_at_place (not in the paper; 2026-12-23): f_n measures the robot's heading against K_l+n's, but
// the robot is not at K_l+n: between keyframes, or in a corner taught with a keyframe every few degrees
// and centimetres, where the images place the robot by its heading and the keyframe they choose lags
// its place. The heading the teach had at the robot's place (the tracker's cell position) is K_l+n's
// plus the taught turn from K_l+n to there, dtheta_n, so that is added to each flow's error. Without it,
// the error against the window said "turned too far" all through a corner's entry and took 0.15 to
// 0.35 rad/s off the taught turn (docs/telemetry.md, 2026-12-23). With tracking.cell_reach_m 0.15 (which
// lets the odometry place the robot within a corner) and at the speed the straights were taught at
// (candidates.full_speed_p_straight), the default since 2026-12-24: on the seasonal repeat, 6 seeds,
// tracking 96.0 % on average (88.4 to 98.9) against 91.3 % without, lateral RMSE 0.118 against 0.187 m,
// the end-point distance 0.26 against 0.13 m (the last 3.3 m are driven on odometry either way; 0.16 m
// once the bridge was anchored at the cell position, odometry_bridge.hpp).
//
// Weights at the robot's place (place_sigma_kf > 0; not in the paper; 2026-12-25). The paper's weights
// w_n = exp(-n^2 / (2 sigma_w^2)) are centred at K_l whatever the robot's place between K_l and K_l+1;
// with sigma_w = 2 keyframes, K_l+1's flow gets 47 % of the weight even where the robot stands at K_l. A
// flow against a keyframe d metres ahead or behind also holds the view's expansion (a feature at image
// column u moves by about (u - cx) d / Z), which cancels between the two sides of the image only where
// their textures are alike: on the 70 m straight (posters to the left, bricks to the right) the flow to
// the keyframe 2.4 m ahead read 6.6 px (0.75 degrees) to the right of the heading's at every seed, the
// one to K_l 0.25 px, and the robot settled 0.35 m to the right where its offset's parallax cancelled
// the weighted 3 px (docs/benchmarks.md). Centred at the place p (keyframes from K_l, the tracker's cell
// position), w_n = exp(-(n - p)^2 / (2 place_sigma_kf^2)): a small spread weighs the keyframes about as
// a linear interpolation does ((1 - p) and p, under which expansions proportional to the distance
// cancel to first order), the nearest keyframe's flow most. The default (0.5) since 2026-12-25: on the
// straight lateral RMSE 0.059 to 0.083 m against 0.237 to 0.252 m, lower on every other outdoor route
// too, the office's within a standard deviation (3 seeds each; docs/benchmarks.md).
//
// Pure: the flows, the camera's focal length, the last turn rate and the loop's delay in; the goal out.

#include <optional>
#include <vector>

namespace ffi::repeat {

struct SteeringConfig {
  bool proportional = true;       // false: the movement probability's goal (motion_probability.hpp, the paper)
  double gain_per_s = 3.0;        // 1/s: turn rate per heading error (rad/s per rad), before the delay cap
  double delay_margin = 0.6;      // K x tau at most this (tau: the loop's delay, s)
  double max_goal_deg = 45.0;     // deg: the goal's magnitude at most
  double fallback_hfov_deg = 60.0;  // deg: horizontal field of view when the camera gives no intrinsics
  double sigma_w = 2.0;           // keyframes: the window's weight spread (the paper's sigma_w)
  bool heading_at_place = true;  // the error against the taught heading at the robot's place (see above)
  double place_sigma_kf = 0.5;    // keyframes; > 0: the weights centred at the robot's place (see above); 0: at K_l (the paper)
};

struct SteeringInputs {
  std::vector<std::optional<double>> flows;  // f(I_t | K_{l+n}), px; nullopt where not computed
  int image_width_px = 640;
  std::optional<double> fx_px;               // the camera's focal length, px (none, 0, NaN or inf: fallback_hfov_deg)
  double turn_rate = 0.0;                    // rad/s, the last command's omega
  double latency_s = 0.0;                    // robot clock now minus the image's capture stamp
  double period_s = 0.0;                     // since the last decision (the command is held that long)
  double horizon_s = 2.0;                    // the candidates' horizon (CandidateConfig::horizon_s)
  // Feed-forward (CandidateConfig::turn_feedforward): the taught turn over the next `taught_turn_over_m`
  // metres (rad, left positive; 0: none) and the robot's speed (m/s, the last command's v).
  double taught_turn_rad = 0.0;
  double taught_turn_over_m = 0.0;
  double speed = 0.0;
  // heading_at_place: per flow, the taught turn from K_{l+n} to the robot's place (rad, left positive); empty: none.
  std::vector<double> turn_to_place_rad{};
  // place_sigma_kf: the robot's place in keyframes from K_l (the tracker's cell position minus l); none: K_l.
  std::optional<double> place_from_l_kf{};
};

struct SteeringResult {
  bool valid = false;            // false: no flow of the window was valid (the goal is the feed-forward's alone)
  double heading_error_deg = 0.0;  // theta_e' (left positive)
  double gain_per_s = 0.0;       // K used
  double feedforward_rad_s = 0.0;  // v dtheta_taught / L
  double goal_deg = 0.0;         // left positive
};

SteeringResult steerTowardsRoute(const SteeringInputs& in, const SteeringConfig& config);

// fx of a camera with horizontal field of view hfov_deg and image width width_px.
double focalFromFov(int width_px, double hfov_deg);

}  // namespace ffi::repeat
