#include "ffi/repeat/obstacle_grid.hpp"

#include <opencv2/imgproc.hpp>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ffi::repeat {

cv::Point ObstacleGrid::toCell(double x, double y) const {
  const int half = occupied.rows / 2;
  return {half - static_cast<int>(std::floor(y / cell_m)), half - static_cast<int>(std::floor(x / cell_m))};
}

bool ObstacleGrid::blocked(double x, double y) const {
  const cv::Point c = toCell(x, y);
  if (c.x < 0 || c.y < 0 || c.x >= inflated.cols || c.y >= inflated.rows) return false;
  return inflated.at<uchar>(c) != 0;
}

double ObstacleGrid::distanceAt(double x, double y) const {
  const cv::Point c = toCell(x, y);
  if (distance.empty() || c.x < 0 || c.y < 0 || c.x >= distance.cols || c.y >= distance.rows) return std::numeric_limits<double>::infinity();
  return distance.at<float>(c);
}

double ObstacleGrid::pointDistance(double x, double y) const {
  double nearest = std::numeric_limits<double>::infinity();
  for (const cv::Point2f& p : points) nearest = std::min(nearest, std::hypot(p.x - x, p.y - y));
  return nearest;
}

bool ObstacleGrid::escapes(double x, double y, double from_m) const {
  constexpr double kRipple = 0.005;  // m
  if (points.empty()) return false;  // inside a margin with nothing to measure from: fail closed
  const double d = pointDistance(x, y);
  return d > robot_radius_m + 0.5 * voxel_m && d + kRipple >= from_m;
}

namespace {

bool tooClose(float measured) { return std::isinf(measured) && measured < 0.f; }

// Beams in a run of at least min_beams neighbouring too-close beams (a full ring wraps round).
std::vector<bool> contactBeams(const msg::LaserScan& scan, int min_beams) {
  const std::size_t n = scan.ranges.size();
  std::vector<bool> contact(n, false);
  const bool ring = static_cast<double>(n) * std::abs(static_cast<double>(scan.angle_increment)) >= 2.0 * M_PI - 1e-3;
  // A ring is walked from a beam that is not too close, so that no run crosses the walk's ends.
  std::size_t start = 0;
  if (ring) {
    while (start < n && tooClose(scan.ranges[start])) ++start;
    if (start == n) return std::vector<bool>(n, true);  // covered all round
  }
  const auto at = [&](std::size_t k) { return (start + k) % n; };
  std::size_t k = 0;
  while (k < n) {
    std::size_t run = 0;
    while (k + run < n && tooClose(scan.ranges[at(k + run)])) ++run;
    if (run > 0 && static_cast<int>(run) >= min_beams) {
      for (std::size_t j = 0; j < run; ++j) contact[at(k + j)] = true;
    }
    k += std::max<std::size_t>(run, 1);
  }
  return contact;
}

}  // namespace

ObstacleGrid buildObstacleGrid(const msg::LaserScan& scan, const ObstacleGridConfig& config) {
  ObstacleGrid grid;
  grid.cell_m = config.cell_m;
  grid.voxel_m = config.voxel_m;
  grid.robot_radius_m = config.robot_radius_m;
  const int cells = static_cast<int>(std::lround(config.size_m / config.cell_m)) | 1;
  grid.occupied = cv::Mat::zeros(cells, cells, CV_8U);

  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  grid.beams = static_cast<int>(scan.ranges.size());
  const std::vector<bool> contact = contactBeams(scan, config.contact_min_beams);
  std::vector<cv::Point2d> contact_points;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float measured = scan.ranges[i];
    const bool too_close = tooClose(measured);  // REP-117: something nearer than range_min
    if (!too_close) {
      if (std::isnan(measured) || measured < scan.range_min) continue;  // not a measurement
      ++grid.valid_beams;
      if (!std::isfinite(measured) || measured > scan.range_max) continue;  // no return within range: free along the beam
    }
    const double r = too_close ? static_cast<double>(scan.range_min) : static_cast<double>(measured);
    ++grid.points_in;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const double x = config.lidar_x_m + r * std::cos(a), y = config.lidar_y_m + r * std::sin(a);
    if (std::hypot(x, y) <= config.self_filter_radius_m) continue;  // the robot's own parts (a mast, a bumper)
    if (contact[i]) {
      contact_points.emplace_back(x, y);
      continue;
    }
    cloud->push_back(pcl::PointXYZ(static_cast<float>(x), static_cast<float>(y), 0.f));
  }
  if (cloud->empty() && contact_points.empty()) {
    grid.inflated = grid.occupied.clone();
    return grid;
  }
  // Crop to the working range.
  pcl::CropBox<pcl::PointXYZ> crop;
  const auto range = static_cast<float>(std::min(config.max_range_m, config.size_m / 2.0));
  crop.setMin(Eigen::Vector4f(-range, -range, -1.f, 1.f));
  crop.setMax(Eigen::Vector4f(range, range, 1.f, 1.f));
  crop.setInputCloud(cloud);
  auto outside = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  if (!cloud->empty()) crop.filter(*outside);
  // Thin out, then drop isolated returns (dust, rain, a stray beam).
  auto thinned = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  if (!outside->empty()) {
    pcl::VoxelGrid<pcl::PointXYZ> voxel;
    voxel.setInputCloud(outside);
    voxel.setLeafSize(static_cast<float>(config.voxel_m), static_cast<float>(config.voxel_m), 1.f);
    voxel.filter(*thinned);
  }
  pcl::PointCloud<pcl::PointXYZ> kept;
  if (static_cast<int>(thinned->size()) > config.outlier_neighbours) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(thinned);
    sor.setMeanK(config.outlier_neighbours);
    sor.setStddevMulThresh(config.outlier_stddev);
    sor.filter(kept);
  } else {
    kept = *thinned;
  }
  for (const cv::Point2d& p : contact_points) kept.push_back(pcl::PointXYZ(static_cast<float>(p.x), static_cast<float>(p.y), 0.f));
  grid.points_kept = static_cast<int>(kept.size());
  grid.points.reserve(kept.size());
  for (const auto& p : kept) {
    grid.points.emplace_back(p.x, p.y);
    const cv::Point c = grid.toCell(p.x, p.y);
    if (c.x >= 0 && c.y >= 0 && c.x < cells && c.y < cells) grid.occupied.at<uchar>(c) = 255;
  }
  const int r = static_cast<int>(std::ceil((config.robot_radius_m + config.safety_margin_m) / config.cell_m));
  cv::dilate(grid.occupied, grid.inflated, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  if (grid.points_kept > 0) {
    cv::Mat free_cells = grid.occupied == 0;
    cv::distanceTransform(free_cells, grid.distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    grid.distance *= config.cell_m;
  }
  return grid;
}

}  // namespace ffi::repeat
