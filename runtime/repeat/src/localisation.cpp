#include "ffi/repeat/localisation.hpp"

#include <cmath>

#include "ffi/repeat/odometry_travel.hpp"

namespace ffi::repeat {

Localisation::Localisation(KeyframeSource& route, vision::FeatureExtractor& extractor, const vision::FlowEstimatorConfig& estimator,
                           const TrackingConfig& tracking)
    : route_(route), extractor_(extractor), tracker_(route, estimator, tracking) {}

vision::ImageFeatures Localisation::extract(const cv::Mat& image) { return extractor_.detectAndCompute(image); }

TrackingResult Localisation::flowsAt(const vision::ImageFeatures& live, std::size_t index, double position, int min_inliers) {
  TrackingResult r;
  r.tracked = index;
  r.position = r.cell_position = position;  // the odometry's along-route position
  r.state = TrackingState::Searching;
  r.flows_from = index;
  for (std::size_t k = index; k <= index + 1 && k < route_.size(); ++k) {
    const vision::PairFlow m = tracker_.matchKeyframe(live, k);
    r.flows.push_back(m.flow.valid ? std::optional<double>(m.value) : std::nullopt);
    r.matched.push_back(k);
    r.inliers.push_back(m.flow.inliers);
    r.scale_ratios.push_back(m.flow.valid ? std::optional<double>(m.flow.scale_ratio) : std::nullopt);
    r.match_ms += m.match_ms;
    r.verify_ms += m.verify_ms;
    if (k == index) {
      r.tracked_flow = m;
      if (m.flow.valid && m.flow.inliers >= min_inliers) r.state = TrackingState::Tracking;
    }
  }
  return r;
}

TrackingResult Localisation::track(const vision::ImageFeatures& live, const std::optional<msg::Odometry>& odometry) {
  BodyMotion move;
  bool at_rest = false;
  if (odometry) {
    if (last_odometry_) {
      move = bodyMotion(last_odometry_->x, last_odometry_->y, last_odometry_->theta, odometry->x, odometry->y, odometry->theta);
      // Still: no move since the last frame and no speed now (1 mm, 1 mrad; 1 mm/s, 1 mrad/s).
      at_rest = std::hypot(move.forward_m, move.left_m) < 1e-3 && std::abs(move.turn_rad) < 1e-3 && std::abs(odometry->v) < 1e-3 &&
                std::abs(odometry->omega) < 1e-3;
    }
    last_odometry_ = odometry;
  }
  tracker_.setAtRest(at_rest);
  return tracker_.update(live, move);
}

}  // namespace ffi::repeat
