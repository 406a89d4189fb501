#pragma once
// End of route (DESIGN.md section 8, step 8): arrived when tracking holds the route's last keyframe and
// the live image's feature spread has grown to the keyframe's (spread(live) / spread(K) >=
// scale_ratio_reached) for confirm_frames consecutive frames.

#include <cstddef>

#include "ffi/repeat/keyframe_tracker.hpp"

namespace ffi::repeat {


class ArrivalDetector {
 public:
  ArrivalDetector(double scale_ratio_reached, int confirm_frames) : ratio_(scale_ratio_reached), confirm_(confirm_frames) {}
  // One processed frame; true once arrival is confirmed.
  bool update(const TrackingResult& tracking, std::size_t route_size);

 private:
  double ratio_;
  int confirm_;
  int frames_ = 0;
};

}  // namespace ffi::repeat
