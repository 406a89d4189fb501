#include "pairs_file.hpp"

#include <sstream>

namespace ffi::toolkit {

std::vector<PairLine> readPairLines(std::istream& in, const std::string& file_name) {
  std::vector<PairLine> out;
  std::string text;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    std::istringstream fields(text);
    PairLine line;
    line.line = line_no;
    if (!(fields >> line.reference)) continue;  // blank line
    if (line.reference[0] == '#') continue;     // comment
    if (!(fields >> line.query)) line.error = file_name + ":" + std::to_string(line_no) + ": expected two image paths";
    out.push_back(std::move(line));
  }
  return out;
}

}  // namespace ffi::toolkit
