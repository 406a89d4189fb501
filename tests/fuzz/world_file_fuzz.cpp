// World files (samples/worlds/*.yaml): any input is loaded or refused with an exception, never a crash,
// a hang or a giant allocation (the loader's bounds).
#include <exception>

#include "ffi/sim/world_loader.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)ffi::sim::loadWorldFromString(ffi::fuzz::inputText(data, size), "fuzz.yaml");
  } catch (const std::exception&) {
  }
  return 0;
}
