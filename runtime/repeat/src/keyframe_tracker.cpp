#include "ffi/repeat/keyframe_tracker.hpp"

#include <algorithm>
#include <cmath>

#include "ffi/repeat/odometry_travel.hpp"

namespace ffi::repeat {

const char* toString(TrackingState state) {
  switch (state) {
    case TrackingState::Tracking: return "tracking";
    case TrackingState::Searching: return "searching";
    case TrackingState::Lost: return "lost";
  }
  return "?";
}

KeyframeTracker::KeyframeTracker(KeyframeSource& route, vision::FlowEstimatorConfig estimator, TrackingConfig config,
                                 double start_position)
    : route_(route), estimator_(estimator), config_(config), s_(start_position) {}

vision::PairFlow KeyframeTracker::matchKeyframe(const vision::ImageFeatures& live, std::size_t index) {
  return estimator_.estimate(live, route_.features(index));  // f(I_t | K_index)
}

TrackingResult KeyframeTracker::update(const vision::ImageFeatures& live, double travelled_m) {
  const double last = static_cast<double>(route_.size() - 1);
  // Predict: odometry travel in keyframes.
  const auto here = static_cast<std::size_t>(std::clamp(std::floor(s_), 0.0, last));
  const double ds = travelled_m / keyframeSpacing(route_, here);
  s_ = std::min(s_ + ds, last);
  p_ += config_.process_noise * std::abs(ds) + 0.01;

  TrackingResult r;
  const auto l = static_cast<std::size_t>(std::clamp(std::floor(s_), 0.0, last));
  const std::size_t next = std::min<std::size_t>(l + 1, route_.size() - 1);
  std::vector<std::pair<std::size_t, vision::PairFlow>> matches;
  matches.emplace_back(l, matchKeyframe(live, l));
  if (next != l) matches.emplace_back(next, matchKeyframe(live, next));
  for (const auto& [index, m] : matches) {
    r.flows.push_back(m.flow.valid ? std::optional<double>(m.value) : std::nullopt);
  }

  const auto bestOf = [&](const std::vector<std::pair<std::size_t, vision::PairFlow>>& ms) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < ms.size(); ++k) {
      if (ms[k].second.flow.inliers > ms[best].second.flow.inliers) best = k;
    }
    return best;
  };
  std::size_t best = bestOf(matches);
  const auto good = [&](const vision::PairFlow& m) { return m.flow.valid && m.flow.inliers >= config_.min_inliers; };

  if (!good(matches[best].second)) {
    // Local loop detection in a window around l, widening while lost.
    const int widen = failures_ >= config_.lost_after_frames ? std::min(3, 1 + failures_ / config_.lost_after_frames) : 1;
    const int w = config_.search_window * widen;
    const auto lo = static_cast<std::size_t>(std::max(0, static_cast<int>(l) - w));
    const auto hi = std::min(route_.size() - 1, l + static_cast<std::size_t>(w));
    for (std::size_t k = lo; k <= hi; ++k) {
      if (k == l || k == next) continue;
      matches.emplace_back(k, matchKeyframe(live, k));
    }
    best = bestOf(matches);
    if (good(matches[best].second)) {
      r.relocalised = true;
      s_ = static_cast<double>(matches[best].first);
      p_ = 1.0;
      // Steer by the keyframes found, not by those that failed: the flow window restarts at the match.
      const std::size_t found = matches[best].first, after = std::min<std::size_t>(found + 1, route_.size() - 1);
      const auto flowOf = [&](std::size_t k) -> std::optional<double> {
        for (const auto& [index, m] : matches) {
          if (index == k) return m.flow.valid ? std::optional<double>(m.value) : std::nullopt;
        }
        matches.emplace_back(k, matchKeyframe(live, k));
        const auto& m = matches.back().second;
        return m.flow.valid ? std::optional<double>(m.value) : std::nullopt;
      };
      r.flows = {flowOf(found)};
      if (after != found) r.flows.push_back(flowOf(after));
    }
  }

  for (const auto& [index, m] : matches) {
    r.matched.push_back(index);
    r.inliers.push_back(m.flow.inliers);
    r.match_ms += m.match_ms;
    r.verify_ms += m.verify_ms;
  }
  if (good(matches[best].second)) {
    failures_ = 0;
    const auto z = static_cast<double>(matches[best].first);
    const double R = config_.measurement_noise * 100.0 / std::max(1, matches[best].second.flow.inliers);
    const double K = p_ / (p_ + R);
    s_ = std::clamp(s_ + K * (z - s_), 0.0, last);
    p_ = (1.0 - K) * p_;
    r.state = TrackingState::Tracking;
    r.tracked = matches[best].first;
    r.tracked_flow = matches[best].second;
  } else {
    ++failures_;
    r.state = failures_ >= config_.lost_after_frames ? TrackingState::Lost : TrackingState::Searching;
    r.tracked = l;
  }
  r.position = s_;
  r.variance = p_;
  return r;
}

}  // namespace ffi::repeat
