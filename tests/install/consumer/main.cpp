// Another project using the installed ffi-vtr: writes a map and reads it back.
#include <cstdio>

#include "ffi/mapformat/map_store.hpp"
#include "ffi/version.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  ffi::mapformat::MapInfo info;
  info.features.name = "orb";
  {
    auto map = ffi::mapformat::MapStore::create(argv[1], info, true);
    map.addSegment({0, "from-consumer", "", ""});
  }
  const auto map = ffi::mapformat::MapStore::open(argv[1]);
  std::printf("consumer linked ffi-vtr %s: map has %zu segment(s)\n", ffi::kSoftwareVersion, map.segments().size());
  return map.segments().size() == 1 ? 0 : 1;
}
