// CARMEN laser logs (shared/datasets, drivers/carmen_log): any input is parsed, malformed lines skipped
// and counted, or the file refused with an exception.
#include <exception>

#include "ffi/drivers/carmen_log.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = ffi::fuzz::inputFile(data, size, "log.clf");
  try {
    (void)ffi::drivers::readCarmenLog(file);
  } catch (const std::exception&) {
  }
  return 0;
}
