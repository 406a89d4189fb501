#include "html_report.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <map>
#include <sstream>

#include "ffi/toolkit/map_review.hpp"

namespace ffi::toolkit {

namespace {

std::string base64(const std::vector<std::uint8_t>& data) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < data.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t{data[i]} << 16) | (i + 1 < data.size() ? std::uint32_t{data[i + 1]} << 8 : 0) |
                            (i + 2 < data.size() ? data[i + 2] : 0);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < data.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += i + 2 < data.size() ? kAlphabet[n & 63] : '=';
  }
  return out;
}

std::string imageTag(const cv::Mat& image, const std::string& ext, const std::string& alt, const std::string& cls = "") {
  std::vector<std::uint8_t> bytes;
  cv::imencode(ext, image, bytes);
  const std::string mime = ext == ".png" ? "image/png" : "image/jpeg";
  return "<img class=\"" + cls + "\" alt=\"" + alt + "\" src=\"data:" + mime + ";base64," + base64(bytes) + "\">";
}

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

const char* kStyle = R"(
body { font-family: sans-serif; margin: 24px; color: #222; max-width: 1100px; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ddd; }
table { border-collapse: collapse; margin: 8px 0; } td, th { border: 1px solid #ddd; padding: 3px 8px; text-align: left; }
th { background: #f4f4f4; } .warn { color: #a40; } .ok { color: #070; }
.thumbs { display: flex; flex-wrap: wrap; gap: 6px; } .thumbs figure { margin: 0; font-size: 0.75em; text-align: center; }
img.plot { max-width: 100%; }
)";

}  // namespace

std::string renderHtmlReport(const mapformat::MapStore& map, const ReportOptions& options) {
  const auto& info = map.info();
  const auto segments = map.segments();
  const auto warnings = reviewMap(map);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>ffi-vtr map report: "
    << escape(map.path().filename().string()) << "</title><style>" << kStyle << "</style></head><body>\n";
  h << "<h1>Map report: " << escape(map.path().filename().string()) << "</h1>\n";
  h << "<table><tr><th>file</th><td>" << escape(map.path().string()) << "</td></tr>"
    << "<tr><th>map id</th><td>" << escape(info.map_id) << "</td></tr>"
    << "<tr><th>created</th><td>" << escape(info.created_utc) << " by ffi-vtr " << escape(info.software_version) << "</td></tr>"
    << "<tr><th>features</th><td>" << escape(info.features.name) << ", budget " << info.features.keypoint_budget
    << (info.features.model_sha256.empty() ? "" : ", model " + escape(info.features.model_sha256.substr(0, 16)) + "...") << "</td></tr>"
    << "<tr><th>keyframes</th><td>" << map.keyframeCount() << " in " << segments.size() << " segment(s)</td></tr>"
    << "<tr><th>routes</th><td>" << map.routes().size() << "</td></tr>"
    << "<tr><th>edits</th><td>" << map.history().size() << "</td></tr></table>\n";

  h << "<h2>Warnings</h2>\n";
  if (warnings.empty()) {
    h << "<p class=\"ok\">none</p>\n";
  } else {
    h << "<table id=\"warnings\"><tr><th>segment</th><th>kind</th><th>what</th></tr>";
    for (const auto& w : warnings) {
      h << "<tr class=\"warn\"><td>" << escape(w.segment) << "</td><td>" << w.kind << "</td><td>" << escape(w.message) << "</td></tr>";
    }
    h << "</table>\n";
  }

  h << "<h2>Keyframes from above</h2>\n" << imageTag(drawKeyframePositions(map), ".png", "keyframe positions", "plot") << "\n";

  std::size_t total = 0;
  for (const auto& seg : segments) total += map.keyframeHeaders(seg.id).size();
  const double stride = std::max(1.0, static_cast<double>(total) / options.max_thumbnails);
  for (const auto& seg : segments) {
    const auto headers = map.keyframeHeaders(seg.id);
    h << "<h2>Segment '" << escape(seg.name) << "'</h2>\n<p>" << headers.size() << " keyframes";
    if (!seg.source_session.empty()) h << ", from session " << escape(seg.source_session);
    h << "</p>\n" << imageTag(drawFlowPlot(map, seg), ".png", "flow and inliers of " + seg.name, "plot") << "\n<div class=\"thumbs\">";
    for (double k = 0; k < static_cast<double>(headers.size()); k += stride) {
      const auto& kf = headers[static_cast<std::size_t>(k)];
      const auto image = map.loadImage(kf.id);
      if (!image) continue;
      cv::Mat decoded = cv::imdecode(image->data, cv::IMREAD_COLOR);
      if (decoded.empty()) continue;
      cv::Mat small;
      cv::resize(decoded, small, cv::Size(options.thumbnail_width, options.thumbnail_width * decoded.rows / decoded.cols), 0, 0, cv::INTER_AREA);
      h << "<figure>" << imageTag(small, ".jpg", "keyframe " + std::to_string(kf.id)) << "<figcaption>#" << kf.id << " seq " << kf.seq
        << ", " << kf.feature_count << " feat.</figcaption></figure>";
    }
    h << "</div>\n";
  }
  h << "<h2>Edit history</h2>\n<table><tr><th>when</th><th>command</th><th>parameters</th></tr>";
  for (const auto& e : map.history()) {
    h << "<tr><td>" << escape(e.utc) << "</td><td>" << escape(e.command) << "</td><td><code>" << escape(e.parameters_json.substr(0, 300))
      << "</code></td></tr>";
  }
  h << "</table>\n";
  // Marks the page as rendered (the report test reads these attributes from the browser's DOM).
  h << "<script>window.addEventListener('load', function () {"
       "var imgs = Array.prototype.slice.call(document.images);"
       "var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;"
       "document.body.setAttribute('data-rendered', 'ok');"
       "document.body.setAttribute('data-images', ok + '/' + imgs.length); });</script>\n";
  h << "</body></html>\n";
  return h.str();
}

}  // namespace ffi::toolkit
