#include "ffi/repeat/localisation.hpp"

#include "ffi/repeat/odometry_travel.hpp"

namespace ffi::repeat {

Localisation::Localisation(KeyframeSource& route, vision::FeatureExtractor& extractor, const vision::FlowEstimatorConfig& estimator,
                           const TrackingConfig& tracking)
    : extractor_(extractor), tracker_(route, estimator, tracking) {}

vision::ImageFeatures Localisation::extract(const cv::Mat& image) { return extractor_.detectAndCompute(image); }

TrackingResult Localisation::track(const vision::ImageFeatures& live, const std::optional<mapformat::OdometrySample>& odometry) {
  double travelled = 0.0;
  if (odometry) {
    if (last_odometry_) {
      travelled = travelMetres(odometry->x - last_odometry_->x, odometry->y - last_odometry_->y, odometry->theta - last_odometry_->theta);
    }
    last_odometry_ = odometry;
  }
  return tracker_.update(live, travelled);
}

}  // namespace ffi::repeat
