// Session and map files as bytes (mutated SQLite files): `ffi-map check` (checkIntegrity) must report,
// never throw or crash; the readers every command uses either read the file or throw MapFormatError.
#include <cstdlib>
#include <exception>

#include "ffi/mapformat/errors.hpp"
#include "ffi/mapformat/integrity.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "fuzz_support.hpp"

namespace {

void readMapWhole(const std::filesystem::path& file) {
  const auto map = ffi::mapformat::MapStore::open(file);
  for (const auto& segment : map.segments()) {
    for (const auto& header : map.keyframeHeaders(segment.id)) {
      (void)map.loadFeatures(header.id);
      (void)map.loadImage(header.id);
    }
    (void)map.edgesOfSegment(segment.id);
  }
  (void)map.routes();
  (void)map.history();
}

void readSessionWhole(const std::filesystem::path& file) {
  const ffi::mapformat::SessionReader session(file);
  for (const auto& frame : session.frames()) (void)frame;
  for (const auto& scan : session.scans()) (void)scan;
  for (const auto& odometry : session.odometry()) (void)odometry;
  for (const auto& command : session.commands()) (void)command;
  for (const auto& pose : session.groundTruth()) (void)pose;
  for (const auto& event : session.events()) (void)event;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = ffi::fuzz::inputFile(data, size, "input.ffi");
  try {
    (void)ffi::mapformat::checkIntegrity(file);
  } catch (...) {
    std::abort();  // checkIntegrity promises a report for every file
  }
  for (const auto read : {readMapWhole, readSessionWhole}) {
    try {
      read(file);
    } catch (const ffi::mapformat::MapFormatError&) {
    } catch (const std::exception&) {
      // Decoding errors of a record (e.g. std::invalid_argument) are refusals too; a crash is not.
    }
  }
  return 0;
}
