// The simulator's sensors against analytic answers: camera rotation and forward motion, LiDAR ranges.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>

#include "ffi/sim/simulation.hpp"
#include "ffi/sim/world_loader.hpp"

using namespace ffi::sim;

namespace {

// A square room (walls at +-half), plain grey walls, and red pillars where asked.
std::string room(double half, const std::string& pillars) {
  return "textures:\n"
         "  grey: {kind: plain, colour: [128, 128, 128]}\n"
         "  red: {kind: plain, colour: [255, 0, 0]}\n"
         "walls:\n"
         "  - {polyline: [[-" + std::to_string(half) + ", -" + std::to_string(half) + "], [" + std::to_string(half) + ", -" +
         std::to_string(half) + "], [" + std::to_string(half) + ", " + std::to_string(half) + "], [-" + std::to_string(half) +
         ", " + std::to_string(half) + "]], closed: true, height: 3, texture: grey}\n"
         "pillars: [" + pillars + "]\n"
         "teach_path: [[0, 0], [1, 0]]\n"
         "camera: {noise_sigma: 0, motion_blur: false, mount: {x: 0, z: 1.0}}\n"
         "lidar: {noise_sigma: 0, dropout: 0, beams: 360, range_max: 30, mount: {x: 0, z: 0.3}}\n";
}

// Mean column of the pure red pixels on the middle row band.
double redColumn(const cv::Mat& image) {
  double sum = 0.0;
  int n = 0;
  for (int v = image.rows / 2 - 20; v < image.rows / 2 + 20; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const cv::Vec3b p = image.at<cv::Vec3b>(v, u);
      if (p[2] > 200 && p[1] < 60 && p[0] < 60) {
        sum += u + 0.5;
        ++n;
      }
    }
  }
  return n ? sum / n : -1.0;
}

}  // namespace

TEST(SimCamera, YawShiftsADistantFeatureByFxTanTheta) {
  Simulation sim(loadWorldFromString(room(40, "{centre: [30, 0], radius: 0.15, height: 3, texture: red}"), "room"));
  const double fx = sim.world().camera.fx, cx = sim.world().camera.cx;
  EXPECT_NEAR(redColumn(sim.renderAt({0, 0, 0}, false)), cx, 0.5);
  for (double deg : {-20.0, -8.0, 5.0, 15.0}) {
    const double theta = deg * M_PI / 180.0;
    // Turning left by theta moves the feature right in the image: u = cx + fx * tan(theta).
    const double u = redColumn(sim.renderAt({0, 0, theta}, false));
    EXPECT_NEAR(u, cx + fx * std::tan(theta), 1.0) << deg << " deg";
  }
}

TEST(SimCamera, ForwardMotionExpandsAboutThePrincipalPoint) {
  Simulation sim(loadWorldFromString(
      room(40, "{centre: [12, 2], radius: 0.1, height: 3, texture: red}, {centre: [12, -2], radius: 0.1, height: 3, texture: red}"),
      "room"));
  const double fx = sim.world().camera.fx, cx = sim.world().camera.cx;
  const auto columns = [&](double x) {
    const cv::Mat image = sim.renderAt({x, 0, 0}, false);
    cv::Mat left = image.colRange(0, image.cols / 2), right = image.colRange(image.cols / 2, image.cols);
    return std::pair{redColumn(left), redColumn(right) + image.cols / 2};
  };
  for (double x : {0.0, 2.0, 6.0}) {
    const auto [l, r] = columns(x);
    const double expected = fx * 2.0 / (12.0 - x);
    EXPECT_NEAR(cx - l, expected, 1.0) << "at x = " << x;
    EXPECT_NEAR(r - cx, expected, 1.0) << "at x = " << x;
  }
}

// The renderer splits the image's columns over OpenCV's threads: the pixels must not depend on how many
// there are (a run's images, and so its results, would differ between machines).
TEST(SimCamera, TheSameFrameOnOneThreadAndOnSeveral) {
  Simulation sim(loadWorld(std::string(FFI_SOURCE_DIR) + "/samples/worlds/campus_path1.yaml"));
  const int threads_before = cv::getNumThreads();
  cv::setNumThreads(1);
  const cv::Mat one = sim.renderAt({1.0, 0.2, 0.3}, true);
  cv::setNumThreads(4);
  const cv::Mat four = sim.renderAt({1.0, 0.2, 0.3}, true);
  cv::setNumThreads(threads_before);
  ASSERT_EQ(one.size(), four.size());
  EXPECT_EQ(cv::norm(one, four, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(one, cv::NORM_L1), 0.0);  // a real frame, not a blank one
}

TEST(SimLidar, RangesMatchAnalyticDistances) {
  Simulation sim(loadWorldFromString(room(5, "{centre: [0, 3], radius: 0.5, height: 1, texture: red}"), "room"));
  const auto scan = sim.scanAt({1.0, 0.0, 0.0});
  ASSERT_EQ(scan.ranges.size(), 360u);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    if (std::abs(a) < M_PI / 5) {  // towards the wall at x = 5, from x = 1
      EXPECT_NEAR(scan.ranges[i], 4.0 / std::cos(a), 1e-6) << "beam " << i;
    }
  }
  // Straight left, towards the pillar at (0, 3) of radius 0.5, from (1, 0): the beam at angle
  // atan2(3, -1) hits it at distance sqrt(10) - 0.5.
  const double a = std::atan2(3.0, -1.0);
  const auto beam = static_cast<std::size_t>(std::lround((a - scan.angle_min) / scan.angle_increment));
  const double beam_angle = scan.angle_min + static_cast<double>(beam) * scan.angle_increment;
  const double along = std::cos(beam_angle - a) * std::sqrt(10.0);
  const double perp = std::sin(beam_angle - a) * std::sqrt(10.0);
  EXPECT_NEAR(scan.ranges[beam], along - std::sqrt(0.25 - perp * perp), 1e-6);
}

// Found by the soak: the simulator's people walk through the robot, and with the LiDAR inside a person
// every ray left the circle without meeting a surface: +inf on every beam, "free all round", and the
// robot drove on. A LiDAR inside a solid is covered: every beam too close to measure (REP-117: -inf).
TEST(SimLidar, ALidarInsideAPersonOrPillarIsCoveredNotFree) {
  Simulation sim(loadWorldFromString(room(5, "{centre: [2, 2], radius: 0.5, height: 2, texture: red}"), "room"));
  const auto inside = sim.scanAt({2.2, 2.1, 0.0});
  ASSERT_EQ(inside.ranges.size(), 360u);
  for (const float r : inside.ranges) EXPECT_TRUE(std::isinf(r) && r < 0) << r;
  // Just outside it the pillar is seen at its true distance again.
  const auto outside = sim.scanAt({2.8, 2.0, 0.0});
  EXPECT_NEAR(outside.ranges[0], 0.3, 1e-6);  // beam 0 points backwards (angle -pi), towards the pillar's edge at x = 2.5
}

TEST(SimLidar, LowObstaclesAreBelowTheBeamAndDropoutsAreNaN) {
  auto world = loadWorldFromString(room(5, "{centre: [3, 0], radius: 0.3, height: 0.2, texture: red}"), "room");
  Simulation low(world);
  const auto scan = low.scanAt({0, 0, 0});
  EXPECT_NEAR(scan.ranges[180], 5.0, 1e-6);  // beam 180 points forward; the 0.2 m tall pillar is under the 0.3 m beam
  world.lidar.dropout = 0.5;
  Simulation noisy(world);
  const auto dropped = noisy.scanAt({0, 0, 0});
  const auto missing = std::count_if(dropped.ranges.begin(), dropped.ranges.end(), [](float r) { return std::isnan(r); });
  EXPECT_GT(missing, 130);
  EXPECT_LT(missing, 230);
}
