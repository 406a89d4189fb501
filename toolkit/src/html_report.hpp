#pragma once
// The HTML map report: one self-contained file (images inlined as base64), readable offline.

#include <string>

#include "ffi/mapformat/map_store.hpp"

namespace ffi::toolkit {

struct ReportOptions {
  int max_thumbnails = 120;  // over the whole map; evenly spaced along each segment
  int thumbnail_width = 160; // px
};

std::string renderHtmlReport(const mapformat::MapStore& map, const ReportOptions& options = {});

}  // namespace ffi::toolkit
