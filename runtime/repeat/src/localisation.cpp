#include "ffi/repeat/localisation.hpp"

#include "ffi/repeat/odometry_travel.hpp"

namespace ffi::repeat {

Localisation::Localisation(KeyframeSource& route, vision::FeatureExtractor& extractor, const vision::FlowEstimatorConfig& estimator,
                           const TrackingConfig& tracking)
    : extractor_(extractor), tracker_(route, estimator, tracking) {}

vision::ImageFeatures Localisation::extract(const cv::Mat& image) { return extractor_.detectAndCompute(image); }

TrackingResult Localisation::track(const vision::ImageFeatures& live, const std::optional<msg::Odometry>& odometry) {
  BodyMotion move;
  if (odometry) {
    if (last_odometry_) {
      move = bodyMotion(last_odometry_->x, last_odometry_->y, last_odometry_->theta, odometry->x, odometry->y, odometry->theta);
    }
    last_odometry_ = odometry;
  }
  return tracker_.update(live, move);
}

}  // namespace ffi::repeat
