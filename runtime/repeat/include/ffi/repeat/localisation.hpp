#pragma once
// Localisation stage of the repeat loop: features of the live image, then keyframe tracking with the
// odometry travel since the previous frame (the one odometry motion model, odometry_travel.hpp).

#include <optional>

#include "ffi/messages/odometry.hpp"
#include "ffi/repeat/keyframe_tracker.hpp"
#include "ffi/vision/feature_extractor.hpp"

namespace ffi::repeat {

class Localisation {
 public:
  Localisation(KeyframeSource& route, vision::FeatureExtractor& extractor, const vision::FlowEstimatorConfig& estimator,
               const TrackingConfig& tracking);

  vision::ImageFeatures extract(const cv::Mat& image);
  // `odometry`: the newest sample, if one arrived since the previous frame (travel is measured between
  // consecutive samples; without a new one the robot is taken not to have moved).
  TrackingResult track(const vision::ImageFeatures& live, const std::optional<msg::Odometry>& odometry);
  // Going round an obstacle: the tracker takes a place found by search only when confirmed (keyframe_tracker.hpp).
  void setDetouring(bool detouring) { tracker_.setDetouring(detouring); }
  // The camera's focal length at the live image's width, px (tracking.place_by_heading).
  void setFocalLength(double fx_px) { tracker_.setFocalLength(fx_px); }
  // f(live | K_index) alone (repeat.method: published, its K_g+3).
  vision::PairFlow flowAgainst(const vision::ImageFeatures& live, std::size_t index) { return tracker_.matchKeyframe(live, index); }
  // The flows against K_index and K_index+1 only, with no tracking (repeat.method: bearnav, which picks
  // the keyframe by odometry distance): state Tracking when the match with K_index has the tracker's
  // min_inliers, Searching otherwise.
  TrackingResult flowsAt(const vision::ImageFeatures& live, std::size_t index, double position, int min_inliers);

 private:
  KeyframeSource& route_;
  vision::FeatureExtractor& extractor_;
  KeyframeTracker tracker_;
  std::optional<msg::Odometry> last_odometry_;
};

}  // namespace ffi::repeat
