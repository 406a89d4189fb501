// Telemetry files (telemetry.jsonl, ffi-map telemetry and ffi-bench read them): read or refused with an
// exception naming the line; the summary of whatever was read is computed without a crash.
#include <exception>

#include "ffi/toolkit/telemetry_log.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = ffi::fuzz::inputFile(data, size, "telemetry.jsonl");
  try {
    const auto log = ffi::toolkit::readTelemetryLog(file);
    (void)ffi::toolkit::toJson(ffi::toolkit::summarizeTelemetry(log.records)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  } catch (const std::exception&) {
  }
  return 0;
}
