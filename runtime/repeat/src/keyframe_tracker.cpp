#include "ffi/repeat/keyframe_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <future>

#include "ffi/repeat/heading_place.hpp"
#include "ffi/repeat/odometry_travel.hpp"

namespace ffi::repeat {

namespace {

std::size_t keyframeGap(std::size_t a, std::size_t b) { return a > b ? a - b : b - a; }

}  // namespace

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
    : route_(route), estimator_(estimator), config_(config), s_(start_position), cell_s_(start_position),
      furthest_(static_cast<std::size_t>(std::max(0.0, std::floor(start_position)))) {}

vision::PairFlow KeyframeTracker::matchKeyframe(const vision::ImageFeatures& live, std::size_t index) {
  return estimator_.estimate(live, *route_.features(index));  // f(I_t | K_index)
}

std::vector<vision::PairFlow> KeyframeTracker::matchKeyframes(const vision::ImageFeatures& live, const std::vector<std::size_t>& indices) {
  std::vector<vision::PairFlow> out(indices.size());
  const auto threads = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, config_.match_threads)), indices.size());
  if (threads <= 1) {
    for (std::size_t i = 0; i < indices.size(); ++i) out[i] = matchKeyframe(live, indices[i]);
    return out;
  }
  // Loaded here, on this thread (the source is not thread-safe); the helpers share ownership.
  std::vector<std::shared_ptr<const vision::ImageFeatures>> keyframes;
  keyframes.reserve(indices.size());
  for (const std::size_t i : indices) keyframes.push_back(route_.features(i));
  const auto work = [&](std::size_t first) {
    for (std::size_t i = first; i < indices.size(); i += threads) out[i] = estimator_.estimate(live, *keyframes[i]);
  };
  std::vector<std::future<void>> helpers;
  for (std::size_t t = 1; t < threads; ++t) helpers.push_back(std::async(std::launch::async, work, t));
  work(0);
  for (auto& h : helpers) h.get();  // rethrows a helper's exception
  return out;
}

bool KeyframeTracker::turnTaughtOnTheSpot(std::size_t i) const {
  const TaughtPose a = route_.taughtPose(i), b = route_.taughtPose(i + 1);
  if (a.segment_id != b.segment_id) return false;
  const BodyMotion e = bodyMotion(a.x, a.y, a.theta, b.x, b.y, b.theta);
  return std::hypot(e.forward_m, e.left_m) < kMinSpacingM && std::abs(e.turn_rad) * 180.0 / M_PI >= config_.turn_lookahead_deg;
}

double KeyframeTracker::cellReach(std::size_t k, bool ahead) const {
  double reach = 0.0, travelled = 0.0;
  for (std::size_t step = 0; step < 64; ++step) {  // a cell of 64 keyframes either way at most
    if (ahead ? k + step + 1 >= route_.size() : step >= k) break;
    const std::size_t i = ahead ? k + step : k - step - 1;  // the edge i -> i+1
    const TaughtPose a = route_.taughtPose(i), b = route_.taughtPose(i + 1);
    if (a.segment_id != b.segment_id) break;
    const double length = motionLength(bodyMotion(a.x, a.y, a.theta, b.x, b.y, b.theta));
    if (step == 0 && 0.5 * length >= config_.cell_reach_m) return 0.5;
    if (length <= 0.0 || travelled + length >= config_.cell_reach_m) {
      reach += length > 0.0 ? (config_.cell_reach_m - travelled) / length : 1.0;
      return std::max(0.5, reach);
    }
    travelled += length;
    reach += 1.0;
  }
  return std::max(0.5, reach);
}

bool KeyframeTracker::onAStraight(std::size_t j) const {
  bool long_enough = false;
  for (std::size_t i = j == 0 ? 0 : j - 1; i <= j && i + 1 < route_.size(); ++i) {  // the edges into and out of j
    const TaughtPose a = route_.taughtPose(i), b = route_.taughtPose(i + 1);
    if (a.segment_id != b.segment_id) continue;
    const BodyMotion e = bodyMotion(a.x, a.y, a.theta, b.x, b.y, b.theta);
    if (std::abs(e.turn_rad) * 180.0 / M_PI > config_.scale_max_turn_deg) return false;
    if (isTightTurnEdge(a, b, config_.heading_place_curvature)) return false;  // a corner's first or last keyframe
    long_enough = long_enough || std::hypot(e.forward_m, e.left_m) >= 0.1;
  }
  return long_enough;
}

double KeyframeTracker::taughtTravel(double from, double to) const {
  double travel = 0.0;
  const double last = static_cast<double>(route_.size() - 1);
  from = std::clamp(from, 0.0, last);
  to = std::clamp(to, 0.0, last);
  for (auto i = static_cast<std::size_t>(std::floor(from)); static_cast<double>(i) < to && i + 1 < route_.size(); ++i) {
    const TaughtPose a = route_.taughtPose(i), b = route_.taughtPose(i + 1);
    // Across a junction the two poses are in different odometry frames: a typical spacing, as routeProgress counts it.
    const double length = a.segment_id == b.segment_id ? std::hypot(b.x - a.x, b.y - a.y) : kJunctionSpacingM;
    const double part = std::min(to, static_cast<double>(i + 1)) - std::max(from, static_cast<double>(i));  // of the edge i -> i+1
    travel += length * std::max(0.0, part);
  }
  return travel;
}

bool KeyframeTracker::isGood(const vision::PairFlow& m) const { return m.flow.valid && m.flow.inliers >= config_.min_inliers; }

std::vector<std::size_t> KeyframeTracker::matchWindow(std::size_t l, std::size_t next) const {
  std::vector<std::size_t> window{l};
  if (next != l) window.push_back(next);
  // In a turn taught on the spot the keyframes are a few degrees apart and the robot passes more than
  // one per frame; with K_l and K_l+1 alone the measurement can never be ahead of l + 1 and the
  // position fell 3 to 5 keyframes behind through such corners. There the window reaches K_l+2.
  if (config_.turn_lookahead_deg > 0 && next != l && next + 1 < route_.size() && turnTaughtOnTheSpot(next)) window.push_back(next + 1);
  // window_at_cell: where the odometry has carried the cell position past K_l+1 (a corner's entry, where
  // K_l and K_l+1 tie while the robot has passed both), the keyframes up to the first one ahead of it are
  // matched too, kMaxLookaheadKeyframes at most.
  if (config_.window_at_cell) {
    const double last = static_cast<double>(route_.size() - 1);
    const auto ahead_of_cell = static_cast<std::size_t>(std::clamp(std::floor(cell_s_) + 1.0, 0.0, last));
    for (std::size_t k = next + 1; k <= ahead_of_cell && window.size() < 2 + kMaxLookaheadKeyframes; ++k) {
      if (route_.taughtPose(k).segment_id != route_.taughtPose(next).segment_id) break;
      if (std::find(window.begin(), window.end(), k) == window.end()) window.push_back(k);
    }
  }
  return window;
}

std::pair<double, double> KeyframeTracker::matchCell(const KeyframeMatches& matches, std::size_t best, double z, bool placed_by_heading) const {
  // The winner's cell, widened to a neighbour that matched about as well (a tie).
  double cell_lo = z, cell_hi = z;
  const double tie = config_.cell_tie_ratio * matches[best].second.flow.inliers;
  for (const auto& [index, m] : matches) {
    if (!placed_by_heading && keyframeGap(index, matches[best].first) == 1 && isGood(m) && m.flow.inliers >= tie) {
      cell_lo = std::min(cell_lo, static_cast<double>(index));
      cell_hi = std::max(cell_hi, static_cast<double>(index));
    }
  }
  // (From a fractional place, the reach of the keyframe behind it back and of the one ahead of it on: at least cell_reach_m.)
  const double lo = cell_lo - cellReach(static_cast<std::size_t>(std::floor(cell_lo)), false);
  const double hi = cell_hi + cellReach(static_cast<std::size_t>(std::ceil(cell_hi)), true);
  if (!config_.cell_by_scale || placed_by_heading) return {lo, hi};
  return cellByScale(matches, matches[best].first, lo, hi);
}

std::pair<double, double> KeyframeTracker::cellByScale(const KeyframeMatches& matches, std::size_t w, double lo, double hi) const {
  // On a straight a scale ratio above 1 says the robot has passed that keyframe (the winner w, or the one
  // after it); with scale_two_sided, one below 1 that it has not reached it yet (the winner, or the one
  // before it). Neither from further than scale_max_pull_m (ahead of, or behind, the cell position: the
  // odometry within the last cell).
  const double last = static_cast<double>(route_.size() - 1);
  const double k = cell_s_;
  std::optional<std::size_t> passed, unreached;
  for (const auto& [index, m] : matches) {
    if (!isGood(m) || !onAStraight(index)) continue;
    const auto at = static_cast<double>(index);
    if (index >= w && index <= w + 1 && m.flow.scale_ratio > 1.0 + config_.scale_margin && taughtTravel(k, at) <= config_.scale_max_pull_m) {
      passed = std::max(passed.value_or(index), index);
    }
    if (config_.scale_two_sided && index + 1 >= w && index <= w && index > 0 && m.flow.scale_ratio < 1.0 - config_.scale_margin &&
        taughtTravel(at, k) <= config_.scale_max_pull_m) {
      unreached = std::min(unreached.value_or(index), index);
    }
  }
  if (passed && unreached && *passed >= *unreached) return {lo, hi};  // they disagree: the winner's cell
  // "Passed j" says the robot is at or past j, not how far: it raises the cell's back end to j (and the
  // front end at least to j's own reach ahead, cellReach, where j is the keyframe after the winner); the
  // winner's front end stays, so that a lead the odometry carries is still trimmed at the next keyframe.
  // "Not reached j" lowers the front end to j the same way.
  double out_lo = lo, out_hi = hi;
  if (passed) {
    out_lo = std::max(out_lo, static_cast<double>(*passed));
    out_hi = std::max(out_hi, std::min(last, static_cast<double>(*passed) + cellReach(*passed, true)));
  }
  if (unreached) {
    out_hi = std::min(out_hi, static_cast<double>(*unreached));
    out_lo = std::min(out_lo, static_cast<double>(*unreached) - cellReach(*unreached, false));
  }
  // Only one of the two is set here (passed >= w >= unreached would have returned above), and each keeps
  // out_lo <= out_hi when lo <= hi; the check guards that invariant rather than a case that occurs.
  if (out_lo > out_hi) return {lo, hi};
  return {out_lo, out_hi};
}

TrackingResult KeyframeTracker::update(const vision::ImageFeatures& live, const BodyMotion& move) {
  const double last = static_cast<double>(route_.size() - 1);
  // Predict: the odometry move projected on the taught edge, in keyframes (odometry_travel.hpp).
  const auto here = static_cast<std::size_t>(std::clamp(std::floor(s_), 0.0, last));
  const double ds = routeProgress(route_, here, move);
  s_ = std::clamp(s_ + ds, 0.0, last);
  // The cell position moves on its own edge (which may be another, of another length, than the filter's).
  const auto cell_edge = static_cast<std::size_t>(std::clamp(std::floor(cell_s_), 0.0, last));
  cell_s_ = std::clamp(cell_s_ + (cell_edge == here ? ds : routeProgress(route_, cell_edge, move)), 0.0, last);
  p_ += config_.process_noise * std::abs(ds) + 0.01;
  since_advance_ += std::max(0.0, ds);
  since_found_m_ += std::hypot(move.forward_m, move.left_m);

  TrackingResult r;
  const auto l = static_cast<std::size_t>(std::clamp(std::floor(s_), 0.0, last));
  const std::size_t next = std::min<std::size_t>(l + 1, route_.size() - 1);
  KeyframeMatches matches;
  const auto matchAll = [&](const std::vector<std::size_t>& indices) {
    std::vector<vision::PairFlow> flows = matchKeyframes(live, indices);
    for (std::size_t i = 0; i < indices.size(); ++i) matches.emplace_back(indices[i], std::move(flows[i]));
  };
  const std::vector<std::size_t> window = matchWindow(l, next);
  matchAll(window);
  r.flows_from = l;
  for (std::size_t k = 0; k < matches.size() && k < 2; ++k) {  // the flow window: K_l, K_l+1
    const auto& m = matches[k].second;
    r.flows.push_back(m.flow.valid ? std::optional<double>(m.value) : std::nullopt);
  }
  const auto report = [&] {
    for (const auto& [index, m] : matches) {
      r.matched.push_back(index);
      r.inliers.push_back(m.flow.inliers);
      r.scale_ratios.push_back(m.flow.valid ? std::optional<double>(m.flow.scale_ratio) : std::nullopt);
      r.match_ms += m.match_ms;
      r.verify_ms += m.verify_ms;
    }
    r.position = s_;
    r.cell_position = cell_s_;
    r.variance = p_;
  };
  if (at_rest_ && tracked_ && failures_ < config_.lost_after_frames) {  // standing still: held (see the header)
    const bool any = std::any_of(matches.begin(), matches.end(), [&](const auto& m) { return isGood(m.second); });
    failures_ = any ? 0 : failures_ + 1;
    if (any) since_found_m_ = 0.0;
    r.state = any ? TrackingState::Tracking : failures_ >= config_.lost_after_frames ? TrackingState::Lost : TrackingState::Searching;
    r.tracked = *tracked_;
    for (const auto& [index, m] : matches) {
      if (index == *tracked_ && isGood(m)) r.tracked_flow = m;
    }
    report();
    return r;
  }

  const auto bestOf = [&](const KeyframeMatches& ms) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < ms.size(); ++k) {
      if (ms[k].second.flow.inliers > ms[best].second.flow.inliers) best = k;
    }
    return best;
  };
  std::size_t best = bestOf(matches);
  // A place found by search must stand out: relocalise_margin x the median inliers of the other keyframes
  // matched (its neighbours excepted, they look alike). At the noise floor (outdoors 20 to 30 inliers
  // with any keyframe) every keyframe looks the same and none is taken.
  const auto distinct = [&](std::size_t i) {
    std::vector<int> others;
    for (const auto& [index, m] : matches) {
      if (keyframeGap(index, matches[i].first) >= 2) others.push_back(m.flow.inliers);
    }
    if (others.size() < 2) return true;
    std::nth_element(others.begin(), others.begin() + static_cast<std::ptrdiff_t>(others.size() / 2), others.end());
    return matches[i].second.flow.inliers >= config_.relocalise_margin * others[others.size() / 2];
  };
  bool found = isGood(matches[best].second);

  // Relocalise at matches[i]: the position jumps there and steering uses the keyframes found, not those
  // that failed (the flow window restarts at the match).
  const auto relocaliseAt = [&](std::size_t i) {
    r.relocalised = true;
    const std::size_t at = matches[i].first, after = std::min<std::size_t>(at + 1, route_.size() - 1);
    s_ = cell_s_ = static_cast<double>(at);
    p_ = 1.0;
    const auto flowOf = [&](std::size_t k) -> std::optional<double> {
      for (const auto& [index, m] : matches) {
        if (index == k) return m.flow.valid ? std::optional<double>(m.value) : std::nullopt;
      }
      matches.emplace_back(k, matchKeyframe(live, k));
      const auto& m = matches.back().second;
      return m.flow.valid ? std::optional<double>(m.value) : std::nullopt;
    };
    r.flows = {flowOf(at)};
    r.flows_from = at;
    if (after != at) r.flows.push_back(flowOf(after));
  };

  if (!found) {
    // Local loop detection in a window around l as wide as the position's uncertainty: a robot that
    // has not moved is not searched for far away, however well a look-alike matches.
    const double reach = std::ceil(config_.relocalise_gate_sigmas * std::sqrt(p_));
    const int w = static_cast<int>(std::clamp(reach, 2.0, 3.0 * config_.search_window));
    const auto lo = static_cast<std::size_t>(std::max(0, static_cast<int>(l) - w));
    const auto hi = std::min(route_.size() - 1, l + static_cast<std::size_t>(w));
    // Not yet lost: nothing further back than the robot can have come since its last match.
    const bool searching = failures_ < config_.lost_after_frames && !detouring_;
    const double back_reach_m = config_.search_back_reach_m + since_found_m_;
    std::vector<std::size_t> search;
    for (std::size_t k = lo; k <= hi; ++k) {
      if (searching && k < l && taughtTravel(static_cast<double>(k), s_) > back_reach_m) continue;
      if (std::none_of(matches.begin(), matches.end(), [k](const auto& m) { return m.first == k; })) search.push_back(k);
    }
    matchAll(search);
    best = bestOf(matches);
    found = isGood(matches[best].second) && distinct(best);
    if (failures_ >= config_.lost_after_frames || detouring_) {
      // Lost (or going round an obstacle): take the place only when consecutive frames find it (the same
      // keyframe or the next).
      if (!found) {
        pending_.reset();
        pending_frames_ = 0;
      } else {
        const std::size_t at = matches[best].first;
        const bool again = pending_ && at >= *pending_ && at <= *pending_ + 1;
        pending_frames_ = again ? pending_frames_ + 1 : 1;
        pending_ = at;
        found = pending_frames_ >= config_.relocalise_confirm_frames;
      }
    }
    if (found) {
      pending_.reset();
      pending_frames_ = 0;
      relocaliseAt(best);
    }
  } else if (since_advance_ >= config_.stall_probe_keyframes && next + 1 < route_.size()) {
    // Stalled: odometry has moved on by stall_probe_keyframes while the tracked keyframe did not advance
    // (K_l keeps winning a comparison in which neither keyframe is near). Look ahead once; move on only to
    // a keyframe that matches better than K_l and K_l+1.
    since_advance_ = 0.0;
    const std::size_t before = matches.size();
    const auto hi = std::min(route_.size() - 1, next + static_cast<std::size_t>(config_.search_window));
    std::vector<std::size_t> ahead_of_next;
    for (std::size_t k = next + 1; k <= hi; ++k) {
      if (std::none_of(matches.begin(), matches.end(), [k](const auto& m) { return m.first == k; })) ahead_of_next.push_back(k);
    }
    matchAll(ahead_of_next);
    const std::size_t ahead = bestOf(matches);
    if (ahead >= before && isGood(matches[ahead].second) && distinct(ahead)) {
      best = ahead;
      relocaliseAt(best);
    }
  }

  // A keyframe beyond K_l+1 (the turn lookahead, the cell's) matched best: steering follows the keyframes
  // the robot is between now, the winner and the one before it, not those it has passed.
  if (found && !r.relocalised && best >= 2 && best < window.size()) {
    r.flows.clear();
    r.flows_from = window[best] - 1;
    for (const std::size_t k : {window[best] - 1, window[best]}) {
      const auto m = std::find_if(matches.begin(), matches.end(), [k](const auto& x) { return x.first == k; });
      r.flows.push_back(m != matches.end() && m->second.flow.valid ? std::optional<double>(m->second.value) : std::nullopt);
    }
  }
  if (found) {
    failures_ = 0;
    since_found_m_ = 0.0;
    pending_.reset();  // a find waiting for confirmation must be confirmed by the frames right after it
    pending_frames_ = 0;
    // In a tight turn the winner's flow says where in the turn the robot is (heading_place.hpp).
    const vision::PairFlow& win = matches[best].second;
    if (config_.place_by_heading && fx_px_ > 0.0 && !r.relocalised && win.flow.valid && std::isfinite(win.value)) {
      r.heading_place = placeByHeading(route_, matches[best].first, headingOffsetFromFlow(win.value, fx_px_),
                                       config_.heading_place_curvature, config_.heading_place_max_deg * M_PI / 180.0);
    }
    // ... and where it points outside the turn, the turn's start or end (turnEndBeyond).
    if (config_.turn_ends_by_heading && !r.heading_place && fx_px_ > 0.0 && !r.relocalised && win.flow.valid && std::isfinite(win.value)) {
      if (const auto end = turnEndBeyond(route_, matches[best].first, headingOffsetFromFlow(win.value, fx_px_), config_.heading_place_curvature,
                                         config_.heading_place_max_deg * M_PI / 180.0)) {
        r.heading_place = static_cast<double>(*end);
      }
    }
    const double z = r.heading_place.value_or(static_cast<double>(matches[best].first));
    const double R = config_.measurement_noise * 100.0 / std::max(1, matches[best].second.flow.inliers);
    const double K = p_ / (p_ + R);
    s_ = std::clamp(s_ + K * (z - s_), 0.0, last);
    p_ = (1.0 - K) * p_;
    const auto [lo, hi] = matchCell(matches, best, z, r.heading_place.has_value());
    cell_s_ = std::clamp(cell_s_, lo, hi);
    r.state = TrackingState::Tracking;
    r.tracked = matches[best].first;
    r.tracked_flow = matches[best].second;
    tracked_ = r.tracked;
    if (r.relocalised || r.tracked > furthest_) {
      furthest_ = r.tracked;
      since_advance_ = 0.0;
    }
  } else {
    ++failures_;
    r.state = failures_ >= config_.lost_after_frames ? TrackingState::Lost : TrackingState::Searching;
    r.tracked = l;
  }
  report();
  return r;
}

}  // namespace ffi::repeat
