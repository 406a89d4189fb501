#include "ffi/repeat/route_keyframes.hpp"

#include <stdexcept>

#include "ffi/vision/feature_set_codec.hpp"

namespace ffi::repeat {

RouteKeyframes::RouteKeyframes(const mapformat::MapStore& map, const std::string& route, std::size_t cache_size)
    : map_(map), cache_size_(std::max<std::size_t>(cache_size, 4)) {
  const auto routes = map.routes();
  const auto segments = map.segments();
  std::optional<mapformat::Route> chosen;
  if (!route.empty()) {
    chosen = map.route(route);
    if (!chosen) {
      std::string names;
      for (const auto& r : routes) names += (names.empty() ? "" : ", ") + r.name;
      throw std::runtime_error(map.path().string() + ": no route named '" + route + "' (routes: " + (names.empty() ? "none" : names) + ")");
    }
  } else if (routes.size() == 1) {
    chosen = routes.front();
  } else if (routes.empty() && segments.size() == 1) {
    chosen = mapformat::Route{0, segments.front().name, {{segments.front().id, std::nullopt, std::nullopt}}};
  } else {
    throw std::runtime_error(map.path().string() + ": the map has " + std::to_string(routes.size()) + " routes and " +
                             std::to_string(segments.size()) + " segments; choose one with --route (stitch segments with ffi-map stitch)");
  }
  name_ = chosen->name;
  for (std::size_t i = 0; i < chosen->spans.size(); ++i) {  // what `ffi-map check` reports as well
    const auto& span = chosen->spans[i];
    if (span.first_seq && span.last_seq && *span.first_seq > *span.last_seq) {
      throw std::runtime_error(map.path().string() + ": route '" + name_ + "' span " + std::to_string(i + 1) +
                               " runs backwards; a route is driven forwards only (stitch it again)");
    }
    if (i > 0 && chosen->spans[i - 1].segment_id == span.segment_id) {
      throw std::runtime_error(map.path().string() + ": route '" + name_ + "' span " + std::to_string(i + 1) +
                               " repeats the segment before it: the route loops back on itself (stitch it again)");
    }
  }
  for (const auto& span : chosen->spans) {
    for (const auto& h : map.keyframeHeaders(span.segment_id)) {
      if (span.first_seq && h.seq < *span.first_seq) continue;
      if (span.last_seq && h.seq > *span.last_seq) continue;
      headers_.push_back(h);
    }
  }
  if (headers_.empty()) throw std::runtime_error(map.path().string() + ": route '" + name_ + "' has no keyframes");
}

std::shared_ptr<const vision::ImageFeatures> RouteKeyframes::features(std::size_t i) {
  for (auto it = cache_.begin(); it != cache_.end(); ++it) {
    if (it->first == i) {
      cache_.splice(cache_.begin(), cache_, it);
      return cache_.front().second;
    }
  }
  const auto& h = headers_.at(i);
  cache_.emplace_front(i, std::make_shared<const vision::ImageFeatures>(vision::fromFeatureSet(map_.loadFeatures(h.id), {h.image_width, h.image_height})));
  ++loads_;
  if (cache_.size() > cache_size_) cache_.pop_back();
  return cache_.front().second;
}

void RouteKeyframes::verifyAll() const {
  for (const auto& h : headers_) (void)vision::fromFeatureSet(map_.loadFeatures(h.id), {h.image_width, h.image_height});
}

TaughtPose RouteKeyframes::taughtPose(std::size_t i) const {
  const auto& h = headers_.at(i);
  return {h.segment_id, h.odom.x, h.odom.y, h.odom.theta, h.stamp_ns};
}

double RouteKeyframes::taughtDurationS() const {
  double total = 0.0;
  for (std::size_t i = 1; i < headers_.size(); ++i) {
    if (headers_[i].segment_id == headers_[i - 1].segment_id) total += static_cast<double>(headers_[i].stamp_ns - headers_[i - 1].stamp_ns) / 1e9;
  }
  return total;
}

}  // namespace ffi::repeat
