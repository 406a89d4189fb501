#include "ffi/toolkit/map_diff.hpp"

#include <cmath>
#include <map>
#include <sstream>

namespace ffi::toolkit {

namespace {

using mapformat::Edge;
using mapformat::KeyframeHeader;
using mapformat::MapStore;

std::string keyOf(const std::string& segment, mapformat::Nanoseconds stamp) {
  return segment + "@" + std::to_string(stamp) + "ns";
}

struct Snapshot {
  std::map<std::string, KeyframeHeader> keyframes;  // by key
  std::map<std::int64_t, std::string> key_of_id;
  std::map<std::string, Edge> edges;                // by "kind from -> to"
  std::map<std::string, std::vector<std::string>> segments;  // name -> keyframe keys in order
  std::map<std::string, std::string> routes;         // name -> description
};

Snapshot snapshot(const MapStore& map) {
  Snapshot s;
  std::map<std::int64_t, std::string> segment_names;
  for (const auto& seg : map.segments()) {
    segment_names[seg.id] = seg.name;
    auto& keys = s.segments[seg.name];
    for (const auto& h : map.keyframeHeaders(seg.id)) {
      const std::string key = keyOf(seg.name, h.stamp_ns);
      s.keyframes[key] = h;
      s.key_of_id[h.id] = key;
      keys.push_back(key);
    }
  }
  for (const Edge& e : map.edges()) {
    const std::string key = std::string(toString(e.kind)) + " " + s.key_of_id[e.from_keyframe] + " -> " + s.key_of_id[e.to_keyframe];
    s.edges[key] = e;
  }
  for (const auto& r : map.routes()) {
    std::ostringstream text;
    for (const auto& span : r.spans) {
      text << segment_names[span.segment_id] << "[" << (span.first_seq ? std::to_string(*span.first_seq) : "") << ":"
           << (span.last_seq ? std::to_string(*span.last_seq) : "") << "] ";
    }
    s.routes[r.name] = text.str();
  }
  return s;
}

template <class Map, class Changed>
void compareMaps(const Map& a, const Map& b, const std::string& what, std::vector<MapDifference>& out, Changed&& changed) {
  for (const auto& [key, value] : a) {
    const auto it = b.find(key);
    if (it == b.end()) {
      out.push_back({what, "removed", key, ""});
    } else if (const std::string detail = changed(value, it->second); !detail.empty()) {
      out.push_back({what, "changed", key, detail});
    }
  }
  for (const auto& [key, value] : b) {
    if (!a.count(key)) out.push_back({what, "added", key, ""});
  }
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace

MapDiff diffMaps(const MapStore& a, const MapStore& b, const DiffTolerance& tol) {
  MapDiff diff;
  auto& out = diff.differences;
  if (tol.compare_meta) {
    const auto& ia = a.info();
    const auto& ib = b.info();
    const auto meta = [&](const std::string& key, const std::string& va, const std::string& vb) {
      if (va == vb) return;
      std::ostringstream detail;  // (not string concatenation: it trips a false g++ 12 -Wrestrict)
      detail << "'" << va.substr(0, 80) << "' -> '" << vb.substr(0, 80) << "'";
      out.push_back({"meta", "changed", key, detail.str()});
    };
    meta("feature_backend", ia.features.name, ib.features.name);
    meta("feature_model_sha256", ia.features.model_sha256, ib.features.model_sha256);
    meta("feature_keypoint_budget", std::to_string(ia.features.keypoint_budget), std::to_string(ib.features.keypoint_budget));
    meta("build_parameters", ia.build_parameters_yaml, ib.build_parameters_yaml);
    std::string sa, sb;
    for (const auto& s : ia.source_sessions) sa += s + " ";
    for (const auto& s : ib.source_sessions) sb += s + " ";
    meta("source_sessions", sa, sb);
  }
  const Snapshot sa = snapshot(a), sb = snapshot(b);
  compareMaps(sa.segments, sb.segments, "segment", out, [](const auto& x, const auto& y) {
    return x.size() != y.size() ? std::to_string(x.size()) + " -> " + std::to_string(y.size()) + " keyframes" : std::string();
  });
  compareMaps(sa.keyframes, sb.keyframes, "keyframe", out, [&](const KeyframeHeader& x, const KeyframeHeader& y) {
    std::string d;
    if (x.feature_count != y.feature_count) d += "features " + std::to_string(x.feature_count) + " -> " + std::to_string(y.feature_count) + "; ";
    if (std::hypot(x.odom.x - y.odom.x, x.odom.y - y.odom.y) > tol.pose_m || std::abs(x.odom.theta - y.odom.theta) > tol.pose_m) {
      d += "odometry pose (" + number(x.odom.x) + ", " + number(x.odom.y) + ") -> (" + number(y.odom.x) + ", " + number(y.odom.y) + "); ";
    }
    return d;
  });
  compareMaps(sa.edges, sb.edges, "edge", out, [&](const Edge& x, const Edge& y) {
    std::string d;
    if (x.flow_statistic != y.flow_statistic) {
      d += "flow statistic " + std::string(mapformat::toString(x.flow_statistic)) + " -> " + std::string(mapformat::toString(y.flow_statistic)) + "; ";
    }
    if (std::abs(x.flow() - y.flow()) > tol.flow_px) d += "flow " + number(x.flow()) + " -> " + number(y.flow()) + " px; ";
    if (std::abs(x.inliers - y.inliers) > tol.inliers) d += "inliers " + std::to_string(x.inliers) + " -> " + std::to_string(y.inliers) + "; ";
    return d;
  });
  compareMaps(sa.routes, sb.routes, "route", out, [](const std::string& x, const std::string& y) {
    return x == y ? std::string() : x + "-> " + y;
  });
  return diff;
}

}  // namespace ffi::toolkit
