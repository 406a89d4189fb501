#pragma once
// The movement probability of DESIGN.md section 8, step 4: over the flow window f_n = f(I_t | K_{l+n}),
//   p(E=0) = sum_n w_n exp(-f_n^2 / (2 sigma^2))                       straight
//   p(E=1) = sum_n w_n [f_n > 0] (1 - exp(-f_n^2 / (2 sigma^2)))       left
//   p(E=2) = sum_n w_n [f_n < 0] (1 - exp(-f_n^2 / (2 sigma^2)))       right
//   w_n = exp(-n^2 / (2 sigma_w^2)), then normalised.
// sigma = 20 px and sigma_w = 2 are the paper's values; sigma is given for a 640 px wide image and
// scaled with the image width.

#include <array>
#include <optional>
#include <vector>

namespace ffi::repeat {

struct MotionProbabilityConfig {
  double sigma_px = 20.0;          // at reference_width_px
  double reference_width_px = 640.0;
  double sigma_w = 2.0;            // window weight spread (keyframes)
  // most_probable: the goal of the most probable event (the paper); expected: the probability-weighted
  // mean of the three goal directions, a smoother steering command from the same probabilities.
  bool expected_direction = true;
};

enum class MotionEvent { Straight = 0, Left = 1, Right = 2 };

struct MotionDecision {
  std::array<double, 3> probability{1.0, 0.0, 0.0};  // straight, left, right
  MotionEvent event = MotionEvent::Straight;
  bool valid = false;  // false when no flow of the window was valid
};

// flows[n] = f(I_t | K_{l+n}); nullopt where that flow could not be computed.
MotionDecision motionProbability(const std::vector<std::optional<double>>& flows, double image_width_px,
                                 const MotionProbabilityConfig& config = {});

// The local goal of an event in the robot frame (x forward, y left): (1, 0), (1, 1), (1, -1).
std::array<double, 2> localGoal(MotionEvent event);
// The goal direction (degrees, left positive) the configuration asks for.
double goalDirectionDeg(const MotionDecision& decision, const MotionProbabilityConfig& config);

}  // namespace ffi::repeat
