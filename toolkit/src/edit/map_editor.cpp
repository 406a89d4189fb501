#include "ffi/toolkit/map_editor.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "ffi/vision/edge_record.hpp"
#include "ffi/vision/feature_set_codec.hpp"

namespace ffi::toolkit {

using mapformat::Edge;
using mapformat::EdgeKind;
using mapformat::KeyframeHeader;

MapEditor::MapEditor(mapformat::MapStore& map, EditConfig config)
    : map_(map), config_(config), estimator_(config.estimator) {}

mapformat::Segment MapEditor::requireSegment(const std::string& name) const {
  if (auto s = map_.segment(name)) return *s;
  std::string known;
  for (const auto& s : map_.segments()) known += (known.empty() ? "" : ", ") + s.name;
  throw EditError("no segment named '" + name + "' in " + map_.path().string() + " (segments: " + (known.empty() ? "none" : known) + ")");
}

vision::PairFlow MapEditor::flowBetween(std::int64_t from_keyframe, std::int64_t to_keyframe) const {
  const auto a = map_.keyframeHeader(from_keyframe), b = map_.keyframeHeader(to_keyframe);
  const auto fa = vision::fromFeatureSet(map_.loadFeatures(from_keyframe), {a->image_width, a->image_height});
  const auto fb = vision::fromFeatureSet(map_.loadFeatures(to_keyframe), {b->image_width, b->image_height});
  return estimator_.estimate(fb, fa);  // f(to | from)
}

void MapEditor::rejoin(std::int64_t segment_id, EditSummary& summary) {
  const auto headers = map_.keyframeHeaders(segment_id);
  std::set<std::pair<std::int64_t, std::int64_t>> present;
  for (const Edge& e : map_.edgesOfSegment(segment_id)) {
    if (e.kind == EdgeKind::Temporal) present.emplace(e.from_keyframe, e.to_keyframe);
  }
  for (std::size_t i = 1; i < headers.size(); ++i) {
    const auto key = std::pair{headers[i - 1].id, headers[i].id};
    if (present.count(key)) continue;
    map_.addEdge(vision::edgeFromFlow(flowBetween(key.first, key.second), estimator_.config().statistic, EdgeKind::Temporal, key.first, key.second));
    ++summary.edges_recomputed;
  }
  // Temporal edges that no longer join neighbours (after a split or a move) are stale.
  std::set<std::pair<std::int64_t, std::int64_t>> wanted;
  for (std::size_t i = 1; i < headers.size(); ++i) wanted.emplace(headers[i - 1].id, headers[i].id);
  for (const Edge& e : map_.edgesOfSegment(segment_id)) {
    if (e.kind == EdgeKind::Temporal && !wanted.count({e.from_keyframe, e.to_keyframe})) map_.removeEdge(e.id);
  }
}

void MapEditor::record(const std::string& command, const std::string& parameters_json) {
  map_.appendHistory({0, "", command, parameters_json, ""});
}

EditSummary MapEditor::prune(const std::vector<std::int64_t>& keyframe_ids) {
  if (keyframe_ids.empty()) throw EditError("prune: no keyframes given");
  EditSummary summary;
  map_.transaction([&] {
    std::set<std::int64_t> segments;
    const std::set<std::int64_t> ids(keyframe_ids.begin(), keyframe_ids.end());
    for (std::int64_t id : ids) {
      const auto h = map_.keyframeHeader(id);
      if (!h) throw EditError("prune: no keyframe with id " + std::to_string(id) + " in " + map_.path().string());
      segments.insert(h->segment_id);
    }
    for (std::int64_t seg : segments) {
      const auto headers = map_.keyframeHeaders(seg);
      const auto left = std::count_if(headers.begin(), headers.end(), [&](const KeyframeHeader& h) { return !ids.count(h.id); });
      if (left == 0) {
        throw EditError("prune: that would remove every keyframe of segment '" + map_.segment(seg)->name +
                        "'; remove the segment instead, or keep at least one keyframe");
      }
    }
    for (std::int64_t id : ids) map_.removeKeyframe(id);
    for (std::int64_t seg : segments) rejoin(seg, summary);
    summary.keyframes_removed = static_cast<int>(ids.size());
    record("prune", nlohmann::json{{"keyframes", std::vector<std::int64_t>(ids.begin(), ids.end())}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  });
  summary.description = "removed " + std::to_string(summary.keyframes_removed) + " keyframe(s), recomputed " +
                        std::to_string(summary.edges_recomputed) + " edge(s)";
  return summary;
}

EditSummary MapEditor::pruneRedundant(const std::string& segment) {
  const auto seg = requireSegment(segment);
  EditSummary summary;
  map_.transaction([&] {
    auto headers = map_.keyframeHeaders(seg.id);
    std::vector<std::int64_t> removed;
    // Greedy: keep the first keyframe; drop the next one while the kept keyframe still matches the one
    // after it well enough. Never drop the last keyframe (the end of the route).
    std::size_t kept = 0;
    for (std::size_t i = 1; i + 1 < headers.size(); ++i) {
      const auto p = flowBetween(headers[kept].id, headers[i + 1].id);
      if (p.flow.valid && p.flow.inliers >= config_.redundant_min_inliers && std::abs(p.value) <= config_.redundant_max_flow_px) {
        removed.push_back(headers[i].id);
      } else {
        kept = i;
      }
    }
    for (std::int64_t id : removed) map_.removeKeyframe(id);
    rejoin(seg.id, summary);
    summary.keyframes_removed = static_cast<int>(removed.size());
    record("prune", nlohmann::json{{"segment", segment}, {"redundant", true}, {"keyframes", removed},
                                   {"min_inliers", config_.redundant_min_inliers}, {"max_flow_px", config_.redundant_max_flow_px}}
                        .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  });
  summary.description = "removed " + std::to_string(summary.keyframes_removed) + " redundant keyframe(s) from '" + segment + "'";
  return summary;
}

EditSummary MapEditor::split(const std::string& segment, int at_seq, const std::string& new_name) {
  const auto seg = requireSegment(segment);
  EditSummary summary;
  map_.transaction([&] {
    const auto headers = map_.keyframeHeaders(seg.id);
    const auto at = std::find_if(headers.begin(), headers.end(), [&](const KeyframeHeader& h) { return h.seq == at_seq; });
    if (at == headers.end()) throw EditError("split: segment '" + segment + "' has no keyframe with seq " + std::to_string(at_seq));
    if (at == headers.begin()) throw EditError("split: at its first keyframe the first part would be empty; choose a later seq");
    const std::int64_t part = map_.addSegment({0, new_name, seg.source_session, ""});
    int seq = 0;
    for (auto it = at; it != headers.end(); ++it) map_.moveKeyframe(it->id, part, seq++);
    rejoin(seg.id, summary);
    rejoin(part, summary);
    record("split", nlohmann::json{{"segment", segment}, {"at_seq", at_seq}, {"new_segment", new_name}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  });
  summary.description = "split '" + segment + "' at seq " + std::to_string(at_seq) + " into '" + segment + "' and '" + new_name + "'";
  return summary;
}

EditSummary MapEditor::merge(const std::string& first, const std::string& second) {
  const auto a = requireSegment(first), b = requireSegment(second);
  if (a.id == b.id) throw EditError("merge: a segment cannot be merged with itself");
  EditSummary summary;
  map_.transaction([&] {
    for (const auto& r : map_.routes()) {
      for (const auto& span : r.spans) {
        if (span.segment_id == b.id) throw EditError("merge: segment '" + second + "' is used by route '" + r.name + "'; remove the route first");
      }
    }
    const auto ha = map_.keyframeHeaders(a.id), hb = map_.keyframeHeaders(b.id);
    const auto junction = flowBetween(ha.back().id, hb.front().id);
    if (!junction.flow.valid || junction.flow.inliers < config_.min_junction_inliers) {
      throw EditError("merge: the end of '" + first + "' and the start of '" + second + "' do not match (" +
                      std::to_string(junction.flow.inliers) + " verified matches, " + std::to_string(config_.min_junction_inliers) +
                      " needed): they are not consecutive parts of one route");
    }
    int seq = ha.back().seq + 1;
    for (const auto& h : hb) map_.moveKeyframe(h.id, a.id, seq++);
    map_.removeSegment(b.id);
    rejoin(a.id, summary);
    record("merge", nlohmann::json{{"first", first}, {"second", second}, {"junction_inliers", junction.flow.inliers}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  });
  summary.description = "appended '" + second + "' to '" + first + "'";
  return summary;
}

EditSummary MapEditor::trim(const std::string& segment, int head, int tail) {
  const auto seg = requireSegment(segment);
  if (head < 0 || tail < 0) throw EditError("trim: counts must be >= 0");
  if (head == 0 && tail == 0) throw EditError("trim: nothing to trim (give --head and/or --tail)");
  const auto headers = map_.keyframeHeaders(seg.id);
  if (static_cast<std::size_t>(head + tail) >= headers.size()) {
    throw EditError("trim: segment '" + segment + "' has " + std::to_string(headers.size()) + " keyframes; trimming " +
                    std::to_string(head + tail) + " would leave none");
  }
  std::vector<std::int64_t> ids;
  for (int i = 0; i < head; ++i) ids.push_back(headers[static_cast<std::size_t>(i)].id);
  for (int i = 0; i < tail; ++i) ids.push_back(headers[headers.size() - 1 - static_cast<std::size_t>(i)].id);
  EditSummary summary;
  map_.transaction([&] {
    for (std::int64_t id : ids) map_.removeKeyframe(id);
    rejoin(seg.id, summary);
    summary.keyframes_removed = static_cast<int>(ids.size());
    record("trim", nlohmann::json{{"segment", segment}, {"head", head}, {"tail", tail}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  });
  summary.description = "trimmed " + std::to_string(head) + " keyframe(s) from the start and " + std::to_string(tail) +
                        " from the end of '" + segment + "'";
  return summary;
}

EditSummary MapEditor::rename(const std::string& segment, const std::string& new_name) {
  const auto seg = requireSegment(segment);
  EditSummary summary;
  map_.transaction([&] {
    map_.renameSegment(seg.id, new_name);
    record("rename", nlohmann::json{{"segment", segment}, {"new_name", new_name}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  });
  summary.description = "renamed '" + segment + "' to '" + new_name + "'";
  return summary;
}

EditSummary MapEditor::stitch(const std::string& route, const std::vector<std::string>& segments) {
  if (segments.size() < 1) throw EditError("stitch: give the route's segments in driving order");
  if (map_.route(route)) throw EditError("stitch: a route named '" + route + "' already exists");
  EditSummary summary;
  nlohmann::json junctions = nlohmann::json::array();
  map_.transaction([&] {
    mapformat::Route r;
    r.name = route;
    std::optional<int> first_seq;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const auto seg = requireSegment(segments[i]);
      if (i + 1 < segments.size()) {
        const auto next = requireSegment(segments[i + 1]);
        if (next.id == seg.id) {
          throw EditError("stitch: segment '" + segments[i] + "' follows itself: a route would loop back on itself (drive it as two routes, or split the segment)");
        }
        const auto ha = map_.keyframeHeaders(seg.id), hb = map_.keyframeHeaders(next.id);
        // The best match of this segment's end among the first keyframes of the next one.
        int best_inliers = -1;
        std::size_t best = 0;
        vision::PairFlow best_flow;
        for (std::size_t k = 0; k < hb.size() && k < static_cast<std::size_t>(config_.junction_window); ++k) {
          const auto p = flowBetween(ha.back().id, hb[k].id);
          const int inliers = p.flow.valid ? p.flow.inliers : 0;
          if (inliers > best_inliers) {
            best_inliers = inliers;
            best = k;
            best_flow = p;
          }
        }
        if (best_inliers < config_.min_junction_inliers) {
          throw EditError("stitch: segment '" + segments[i] + "' does not connect to '" + segments[i + 1] + "': its last keyframe "
                          "matches the first " + std::to_string(std::min<std::size_t>(hb.size(), config_.junction_window)) +
                          " keyframes of '" + segments[i + 1] + "' with at most " + std::to_string(std::max(best_inliers, 0)) +
                          " verified matches (" + std::to_string(config_.min_junction_inliers) + " needed)");
        }
        // The junction's neighbours must agree, as consecutive keyframes of one drive do: the keyframe
        // before this segment's end matches the junction keyframe, and this segment's end matches the
        // keyframe after it, each with at least half the junction's needed inliers. One view that only
        // looks like the other segment's start (a look-alike place: stitching in the wrong order) is
        // refused; it rarely has look-alike neighbours as well.
        const int need = std::max(8, config_.min_junction_inliers / 2);
        const auto inliersOf = [](const vision::PairFlow& p) { return p.flow.valid ? p.flow.inliers : 0; };
        const int approach = ha.size() >= 2 ? inliersOf(flowBetween(ha[ha.size() - 2].id, hb[best].id)) : need;
        const int onward = best + 1 < hb.size() ? inliersOf(flowBetween(ha.back().id, hb[best + 1].id)) : need;
        if (approach < need || onward < need) {
          throw EditError("stitch: the end of '" + segments[i] + "' looks like keyframe " + std::to_string(hb[best].seq) + " of '" + segments[i + 1] + "' (" +
                          std::to_string(best_inliers) + " verified matches), but their neighbours do not match (" + std::to_string(approach) +
                          " from the keyframe before the end, " + std::to_string(onward) + " to the keyframe after; " + std::to_string(need) +
                          " needed): the two places only look alike. Check the order of the segments");
        }
        // A junction another route already verified is shared, not added twice.
        const auto existing = map_.edgesFrom(ha.back().id);
        const bool known = std::any_of(existing.begin(), existing.end(), [&](const mapformat::Edge& e) {
          return e.kind == EdgeKind::Junction && e.to_keyframe == hb[best].id;
        });
        if (!known) map_.addEdge(vision::edgeFromFlow(best_flow, estimator_.config().statistic, EdgeKind::Junction, ha.back().id, hb[best].id));
        junctions.push_back({{"from_segment", segments[i]}, {"to_segment", segments[i + 1]}, {"to_seq", hb[best].seq}, {"inliers", best_inliers},
                             {"approach_inliers", approach}, {"onward_inliers", onward}});
        r.spans.push_back({seg.id, first_seq, std::nullopt});
        first_seq = hb[best].seq;
      } else {
        r.spans.push_back({seg.id, first_seq, std::nullopt});
      }
    }
    map_.addRoute(r);
    record("stitch", nlohmann::json{{"route", route}, {"segments", segments}, {"junctions", junctions}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  });
  summary.description = "route '" + route + "' through " + std::to_string(segments.size()) + " segment(s), " +
                        std::to_string(junctions.size()) + " verified junction(s)";
  return summary;
}

}  // namespace ffi::toolkit
