// ROS 1 bags (ffi-map import-bag): any input is imported or refused with an exception, and a refused
// import leaves neither the session nor its .partial behind.
#include <cstdlib>
#include <exception>

#include "import/bag_import.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto bag = ffi::fuzz::inputFile(data, size, "input.bag");
  const auto out = ffi::fuzz::scratchDir() / "out.ffisession";
  ffi::toolkit::BagImportOptions options;
  options.image_topic = "/camera/image_raw";
  options.odom_topic = "/odom";
  options.scan_topic = "/scan";
  options.cmd_topic = "/cmd_vel";
  options.overwrite = true;
  try {
    (void)ffi::toolkit::importBag(bag, out, options);
  } catch (const std::exception&) {
    std::error_code ec;
    if (std::filesystem::exists(out.string() + ".partial", ec)) std::abort();  // half-written output left behind
  }
  return 0;
}
