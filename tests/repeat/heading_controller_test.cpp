// The proportional heading law (heading_controller.hpp) against hand computation: the window's weighted
// flow turned into an angle, the turn since the image, the gain capped by the loop's delay, the goal from
// the candidates' arc geometry; and a closed loop of the law against the movement probability's goal,
// on a robot with a delay, showing why the law exists.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ffi/repeat/heading_controller.hpp"
#include "ffi/repeat/motion_probability.hpp"

using namespace ffi::repeat;

namespace {

constexpr double kDeg = 180.0 / M_PI;

SteeringConfig unitGain() {
  SteeringConfig c;
  c.gain_per_s = 1.0;
  c.delay_margin = 0.5;
  return c;
}

SteeringInputs flows(std::vector<std::optional<double>> f, double fx = 500.0) {
  SteeringInputs in;
  in.flows = std::move(f);
  in.image_width_px = 640;
  in.fx_px = fx;
  return in;
}

}  // namespace

TEST(HeadingController, OneFlowIsTheHeadingErrorTimesTheGainTimesHalfTheHorizon) {
  const SteeringConfig c = unitGain();
  auto in = flows({50.0, std::nullopt});
  const SteeringResult s = steerTowardsRoute(in, c);
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(s.heading_error_deg, std::atan(50.0 / 500.0) * kDeg, 1e-9);  // 5.71 deg
  EXPECT_DOUBLE_EQ(s.gain_per_s, 1.0);
  EXPECT_NEAR(s.goal_deg, 5.7106, 1e-4);  // omega* = 0.0997 rad/s, ends at omega* x 2 s / 2
  in.horizon_s = 4.0;                       // a longer horizon: the same turn rate ends further round
  EXPECT_NEAR(steerTowardsRoute(in, c).goal_deg, 2 * 5.7106, 1e-3);
  in.horizon_s = 2.0;
  in.flows = {-50.0};                       // right is negative
  EXPECT_NEAR(steerTowardsRoute(in, c).goal_deg, -5.7106, 1e-4);
}

// heading_at_place: each flow's error is taken against the taught heading at the robot's place, K_l+n's
// plus the taught turn from K_l+n to there, weighted as the flows are: the place's taught heading is
// 0.2 rad on from K_l's and 0.1 rad short of K_l+1's, so 0.2 is added to f_0's error and -0.1 to f_1's.
TEST(HeadingController, TheErrorIsAgainstTheTaughtHeadingAtTheRobotsPlace) {
  SteeringConfig c = unitGain();
  c.heading_at_place = true;  // the default since 2026-12-24
  const double w1 = std::exp(-1.0 / 8.0);
  auto in = flows({50.0, -100.0});
  in.turn_to_place_rad = {0.2, -0.1};
  const double expected = std::atan((50.0 - w1 * 100.0) / (1.0 + w1) / 500.0) + (0.2 - w1 * 0.1) / (1.0 + w1);
  EXPECT_NEAR(steerTowardsRoute(in, c).heading_error_deg, expected * kDeg, 1e-9);
  // A missing flow drops its turn too.
  in.flows = {std::nullopt, -100.0};
  EXPECT_NEAR(steerTowardsRoute(in, c).heading_error_deg, (std::atan(-100.0 / 500.0) - 0.1) * kDeg, 1e-9);
  // Off (the default until 2026-12-24): the flows alone.
  c.heading_at_place = false;
  EXPECT_NEAR(steerTowardsRoute(in, c).heading_error_deg, std::atan(-100.0 / 500.0) * kDeg, 1e-9);
}

TEST(HeadingController, TheWindowIsWeightedLikeThePapersMovementProbability) {
  const SteeringConfig c = unitGain();  // sigma_w 2: w_1 = exp(-1/8)
  const double w1 = std::exp(-1.0 / 8.0);
  const double mean = (10.0 + w1 * 40.0) / (1.0 + w1);  // 24.06 px
  const SteeringResult s = steerTowardsRoute(flows({10.0, 40.0}), c);
  EXPECT_NEAR(s.heading_error_deg, std::atan(mean / 500.0) * kDeg, 1e-9);
  // A missing flow drops out of both sums; a NaN one too.
  EXPECT_NEAR(steerTowardsRoute(flows({std::nullopt, 40.0}), c).heading_error_deg, std::atan(40.0 / 500.0) * kDeg, 1e-9);
  EXPECT_NEAR(steerTowardsRoute(flows({std::nan(""), 40.0}), c).heading_error_deg, std::atan(40.0 / 500.0) * kDeg, 1e-9);
}

// place_sigma_kf: the weights centred at the robot's place p keyframes from K_l, not at K_l. At p = 0.25
// with a spread of 0.5: w_0 = exp(-0.0625 / 0.5) = 0.8825, w_1 = exp(-0.5625 / 0.5) = 0.3247. A flow to
// K_l+1 that carries an expansion of -8 px (and none to K_l, where the robot nearly is) then moves the
// error by 8 x 0.3247 / 1.2072 = 2.15 px instead of the paper's weights' 8 x 0.8825 / 1.8825 = 3.75 px.
TEST(HeadingController, TheWeightsCanBeCentredAtTheRobotsPlace) {
  SteeringConfig c = unitGain();
  c.place_sigma_kf = 0.5;
  auto in = flows({0.0, -8.0});
  in.place_from_l_kf = 0.25;
  const double w0 = std::exp(-0.0625 / 0.5), w1 = std::exp(-0.5625 / 0.5);
  EXPECT_NEAR(steerTowardsRoute(in, c).heading_error_deg, std::atan(-8.0 * w1 / (w0 + w1) / 500.0) * kDeg, 1e-9);
  // Half-way between the two keyframes both count the same: the two expansions, of opposite signs, cancel.
  in.flows = {6.0, -6.0};
  in.place_from_l_kf = 0.5;
  EXPECT_NEAR(steerTowardsRoute(in, c).heading_error_deg, 0.0, 1e-9);
  // No place (or NaN), or a spread of 0: the paper's weights at K_l.
  const double paper = std::atan(-6.0 * (std::exp(-1.0 / 8.0) - 1.0) / (1.0 + std::exp(-1.0 / 8.0)) / 500.0) * kDeg;
  in.place_from_l_kf = std::nullopt;
  EXPECT_NEAR(steerTowardsRoute(in, c).heading_error_deg, paper, 1e-9);
  in.place_from_l_kf = std::nan("");
  EXPECT_NEAR(steerTowardsRoute(in, c).heading_error_deg, paper, 1e-9);
  // A place so far from the window that every weight underflows to 0: the paper's weights, not "no flow".
  in.place_from_l_kf = 1000.0;
  ASSERT_TRUE(steerTowardsRoute(in, c).valid);
  EXPECT_NEAR(steerTowardsRoute(in, c).heading_error_deg, paper, 1e-9);
  in.place_from_l_kf = 0.5;
  c.place_sigma_kf = 0.0;
  EXPECT_NEAR(steerTowardsRoute(in, c).heading_error_deg, paper, 1e-9);
}

TEST(HeadingController, TheTurnSinceTheImageIsTakenOffTheError) {
  const SteeringConfig c = unitGain();
  auto in = flows({50.0});
  in.turn_rate = 0.5;   // rad/s, left
  in.latency_s = 0.1;   // 0.05 rad turned since the capture
  const SteeringResult s = steerTowardsRoute(in, c);
  EXPECT_NEAR(s.heading_error_deg, (std::atan(0.1) - 0.05) * kDeg, 1e-9);
}

TEST(HeadingController, TheGainIsCappedByTheLoopsDelay) {
  SteeringConfig c;
  c.gain_per_s = 3.0;
  c.delay_margin = 0.6;
  auto in = flows({50.0});
  in.latency_s = 0.3;
  in.period_s = 0.2;  // tau = 0.3 + 0.1
  EXPECT_NEAR(steerTowardsRoute(in, c).gain_per_s, 1.5, 1e-12);
  in.latency_s = 0.05;
  in.period_s = 0.1;  // tau = 0.1: 6 / s allowed, the configured 3 / s taken
  EXPECT_NEAR(steerTowardsRoute(in, c).gain_per_s, 3.0, 1e-12);
}

TEST(HeadingController, TheFeedForwardIsTheTaughtCurvatureAtTheRobotsSpeed) {
  const SteeringConfig c = unitGain();
  auto in = flows({0.0});
  in.taught_turn_rad = 0.3;  // the teach turned 0.3 rad left over the next 0.3 m: 1 rad/m
  in.taught_turn_over_m = 0.3;
  in.speed = 0.2;            // m/s: 0.2 rad/s
  SteeringResult s = steerTowardsRoute(in, c);
  EXPECT_NEAR(s.feedforward_rad_s, 0.2, 1e-12);
  EXPECT_NEAR(s.goal_deg, 0.2 * 1.0 * kDeg, 1e-9);  // omega* x 2 s / 2
  in.flows = {-50.0};        // and the flow's correction on top of it
  s = steerTowardsRoute(in, c);
  EXPECT_NEAR(s.goal_deg, (0.2 - std::atan(0.1)) * kDeg, 1e-9);
  in.speed = 0.0;            // standing: no turn from the feed-forward (the flow turns it on the spot)
  EXPECT_NEAR(steerTowardsRoute(in, c).feedforward_rad_s, 0.0, 1e-12);
  in.speed = 0.2;
  in.taught_turn_over_m = 0.0;  // no look-ahead: none
  EXPECT_NEAR(steerTowardsRoute(in, c).feedforward_rad_s, 0.0, 1e-12);
}

TEST(HeadingController, TheGoalIsClampedAndNoFlowGivesNoGoal) {
  SteeringConfig c;
  c.gain_per_s = 10.0;
  c.max_goal_deg = 30.0;
  EXPECT_DOUBLE_EQ(steerTowardsRoute(flows({200.0}), c).goal_deg, 30.0);
  EXPECT_DOUBLE_EQ(steerTowardsRoute(flows({-200.0}), c).goal_deg, -30.0);
  auto no_flow = flows({std::nullopt, std::nullopt});
  const SteeringResult none = steerTowardsRoute(no_flow, c);
  EXPECT_FALSE(none.valid);
  EXPECT_DOUBLE_EQ(none.goal_deg, 0.0);
  EXPECT_FALSE(steerTowardsRoute(flows({}), c).valid);
  // Without a flow the taught shape is still followed.
  no_flow.taught_turn_rad = -0.3;
  no_flow.taught_turn_over_m = 0.3;
  no_flow.speed = 0.1;
  EXPECT_NEAR(steerTowardsRoute(no_flow, c).goal_deg, -0.1 * kDeg, 1e-9);
}

TEST(HeadingController, WithoutIntrinsicsTheFallbackFieldOfViewGivesTheFocalLength) {
  EXPECT_NEAR(focalFromFov(640, 60.0), 320.0 / std::tan(M_PI / 6.0), 1e-9);  // 554.3 px
  const SteeringConfig c = unitGain();
  auto in = flows({55.4256}, 0.0);  // fx unknown (0 or none)
  EXPECT_NEAR(steerTowardsRoute(in, c).heading_error_deg, std::atan(0.1) * kDeg, 1e-4);
  in.fx_px.reset();
  EXPECT_NEAR(steerTowardsRoute(in, c).heading_error_deg, std::atan(0.1) * kDeg, 1e-4);
  for (double broken : {std::numeric_limits<double>::infinity(), std::nan(""), -500.0}) {  // a broken CameraInfo
    in.fx_px = broken;
    EXPECT_NEAR(steerTowardsRoute(in, c).heading_error_deg, std::atan(0.1) * kDeg, 1e-4) << broken;
  }
}

// A robot whose heading error e obeys de/dt = -omega, the command held for one decision period and
// acting `delay` seconds after the image: the movement probability's goal (45 x (p_left - p_right),
// sigma 20 px) swings for ever, the proportional law settles. Flow = fx tan(e).
namespace {

double swingAfter(bool proportional, double delay_s, double period_s) {
  const double fx = 500.0;
  SteeringConfig steering;
  MotionProbabilityConfig probability;
  double e = 8.0 / kDeg;
  const double dt = 0.005;
  std::vector<double> history;  // e at each step, for the delayed image
  double omega = 0.0, next_decision = 0.0, largest_late = 0.0;
  const auto delay_steps = static_cast<std::size_t>(delay_s / dt);
  for (int k = 0; k < static_cast<int>(30.0 / dt); ++k) {
    const double t = k * dt;
    history.push_back(e);
    if (t >= next_decision) {
      const double seen = history.size() > delay_steps ? history[history.size() - 1 - delay_steps] : history.front();
      const double flow = fx * std::tan(seen);
      double goal_deg = 0.0;
      if (proportional) {
        SteeringInputs in;
        in.flows = {flow};
        in.fx_px = fx;
        in.turn_rate = omega;
        in.latency_s = delay_s;
        in.period_s = period_s;
        goal_deg = steerTowardsRoute(in, steering).goal_deg;
      } else {
        goal_deg = goalDirectionDeg(motionProbability({flow}, 640.0, probability), probability);
      }
      omega = std::clamp(goal_deg / kDeg / 1.0, -0.8, 0.8);  // the candidate ending at the goal after 2 s
      next_decision += period_s;
    }
    e -= omega * dt;
    if (t > 20.0) largest_late = std::max(largest_late, std::abs(e) * kDeg);
  }
  return largest_late;
}

}  // namespace

TEST(HeadingController, WithADelayTheProbabilityGoalSwingsAndTheProportionalLawSettles) {
  // 0.3 s from capture to command, 5 decisions a second: a loaded computer or a ROS robot.
  EXPECT_GT(swingAfter(false, 0.3, 0.2), 3.0);   // degrees, still swinging after 20 s
  EXPECT_LT(swingAfter(true, 0.3, 0.2), 0.5);
}
