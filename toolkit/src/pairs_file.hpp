#pragma once
// The pairs file of `ffi-map match --pairs`: one `REF QUERY` pair of image paths per line; blank lines
// and lines starting with `#` are skipped; a line with one path is an error for that line only.

#include <istream>
#include <string>
#include <vector>

namespace ffi::toolkit {

struct PairLine {
  int line = 0;       // 1-based line number
  std::string reference, query;
  std::string error;  // "FILE:LINE: ..." when the line is not a pair; reference may still be set
};

std::vector<PairLine> readPairLines(std::istream& in, const std::string& file_name);

}  // namespace ffi::toolkit
