// `ffi-map match --pairs FILE` lines: each is a pair, a comment, blank, or an error naming the line.
#include <exception>
#include <sstream>

#include "fuzz_support.hpp"
#include "pairs_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(ffi::fuzz::inputText(data, size));
  try {
    for (const auto& line : ffi::toolkit::readPairLines(in, "pairs.txt")) (void)line;
  } catch (const std::exception&) {
  }
  return 0;
}
