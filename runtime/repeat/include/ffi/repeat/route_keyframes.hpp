#pragma once
// The keyframes of one route in driving order (across segments and junctions), with their features read
// from the map on demand and kept in a small cache around the tracked position: a long map is never in
// memory whole.

#include <list>
#include <string>
#include <vector>

#include "ffi/mapformat/map_store.hpp"
#include "ffi/repeat/keyframe_source.hpp"

namespace ffi::repeat {

class RouteKeyframes final : public KeyframeSource {
 public:
  // `route`: a route name; empty: the map's only route, or its only segment. Throws std::runtime_error
  // with the choices when that is ambiguous or the route is unknown.
  RouteKeyframes(const mapformat::MapStore& map, const std::string& route, std::size_t cache_size = 24);

  std::size_t size() const override { return headers_.size(); }
  TaughtPose taughtPose(std::size_t i) const override;
  // Loads on demand; a damaged feature blob throws (mapformat's error names the keyframe).
  std::shared_ptr<const vision::ImageFeatures> features(std::size_t i) override;

  const mapformat::KeyframeHeader& header(std::size_t i) const { return headers_[i]; }
  const std::string& name() const { return name_; }
  // How long the teach took over this route's keyframes (s): capture-time differences between
  // consecutive keyframes of the same segment, summed (segments come from different sessions).
  double taughtDurationS() const;
  std::int64_t featureLoads() const { return loads_; }
  // Reads and decodes every keyframe's features once, keeping none: a damaged blob is found before the
  // robot moves, not mid-route. Throws what features() would (the keyframe named).
  void verifyAll() const;

 private:
  const mapformat::MapStore& map_;
  std::string name_;
  std::vector<mapformat::KeyframeHeader> headers_;
  std::size_t cache_size_;
  std::list<std::pair<std::size_t, std::shared_ptr<const vision::ImageFeatures>>> cache_;  // most recent first
  std::int64_t loads_ = 0;
};

}  // namespace ffi::repeat
