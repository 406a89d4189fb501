// The heading damper (heading_damper.hpp): a swinging goal loses gain, a steady one keeps it, the gain
// grows back while calm; on goal sequences like those of the office walkway through ROS.

#include <gtest/gtest.h>

#include <cmath>

#include "ffi/repeat/heading_damper.hpp"

using namespace ffi::repeat;

namespace {

HeadingDamperConfig on() {
  HeadingDamperConfig c;
  c.enabled = true;
  return c;
}

}  // namespace

TEST(HeadingDamper, ASwingOfTheGoalCutsItsGainByCutFactorPerThreeReversals) {
  HeadingDamper damper(on());
  // The ROS run's walkway: +22, -20, +23, -22, ... every 0.4 s at 5 decisions/s.
  const double goals[] = {22, 15, -20, -22, 23, 25, -24, -20, 16, 24, -22, -29, 20};
  double t = 0.0;
  std::vector<double> gains;
  for (double g : goals) {
    const double out = damper.update(t, g);
    EXPECT_NEAR(out, damper.gain() * g, 1e-12);
    gains.push_back(damper.gain());
    t += 0.2;
  }
  // Reversals at t = 0.4, 0.8, 1.2 (the third cuts to 0.6), then 1.6, 2.0, 2.4 (cut to 0.36).
  EXPECT_DOUBLE_EQ(gains[5], 1.0);
  EXPECT_DOUBLE_EQ(gains[6], 0.6);
  EXPECT_DOUBLE_EQ(gains[11], 0.6);
  EXPECT_NEAR(gains[12], 0.36, 1e-12);
  // Never below min_gain.
  for (int k = 0; k < 40; ++k, t += 0.2) damper.update(t, k % 2 ? 30.0 : -30.0);
  EXPECT_DOUBLE_EQ(damper.gain(), on().min_gain);
  // Calm: +1/cut_factor per recover_s (3 s) without a reversal, up to 1.
  const double calm_from = t;
  for (; t < calm_from + 3.05; t += 0.1) damper.update(t, 30.0);
  EXPECT_NEAR(damper.gain(), 0.3 / 0.6, 1e-12);
  for (; t < calm_from + 30.0; t += 0.1) damper.update(t, 2.0);
  EXPECT_DOUBLE_EQ(damper.gain(), 1.0);
}

TEST(HeadingDamper, ASteadyTurnSmallNoiseOrSlowReversalsKeepTheFullGain) {
  {  // A corner: 45 deg to the left for 10 s.
    HeadingDamper damper(on());
    for (double t = 0.0; t < 10.0; t += 0.1) EXPECT_DOUBLE_EQ(damper.update(t, 45.0), 45.0);
  }
  {  // Noise on a straight: +-6 deg (below min_goal_deg) every frame.
    HeadingDamper damper(on());
    int k = 0;
    for (double t = 0.0; t < 10.0; t += 0.1, ++k) damper.update(t, k % 2 ? 6.0 : -6.0);
    EXPECT_DOUBLE_EQ(damper.gain(), 1.0);
  }
  {  // A side change every 1.5 s (an S-bend): 2 reversals at most within 2 s.
    HeadingDamper damper(on());
    for (double t = 0.0; t < 20.0; t += 0.1) damper.update(t, std::fmod(t, 3.0) < 1.5 ? 20.0 : -20.0);
    EXPECT_DOUBLE_EQ(damper.gain(), 1.0);
  }
  {  // Off (the default): the goal passes unchanged, however it swings.
    HeadingDamper damper({});
    int k = 0;
    for (double t = 0.0; t < 5.0; t += 0.1, ++k) EXPECT_DOUBLE_EQ(damper.update(t, k % 2 ? 30.0 : -30.0), k % 2 ? 30.0 : -30.0);
  }
  HeadingDamper damper(on());
  EXPECT_TRUE(std::isnan(damper.update(0.0, std::nan(""))));  // guidance refuses a NaN goal; the damper does not hide it
}
