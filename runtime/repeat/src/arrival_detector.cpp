#include "ffi/repeat/arrival_detector.hpp"

namespace ffi::repeat {

bool ArrivalDetector::update(const TrackingResult& t, std::size_t route_size) {
  const bool at_last = t.state == TrackingState::Tracking && t.tracked + 1 == route_size && t.tracked_flow &&
                       t.tracked_flow->flow.scale_ratio >= ratio_;
  frames_ = at_last ? frames_ + 1 : 0;
  return frames_ >= confirm_;
}

}  // namespace ffi::repeat
