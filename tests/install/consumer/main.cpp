// Another project using the installed ffi-vtr: writes a map, reads it back, and runs ORB on an image.
#include <cstdio>

#include "ffi/mapformat/map_store.hpp"
#include "ffi/sim/world_loader.hpp"
#include "ffi/toolkit/keyframe_selector.hpp"
#include "ffi/version.hpp"
#include "ffi/vision/orb_extractor.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  ffi::mapformat::MapInfo info;
  info.features.name = "orb";
  {
    auto map = ffi::mapformat::MapStore::create(argv[1], info, true);
    map.addSegment({0, "from-consumer", "", ""});
  }
  const auto map = ffi::mapformat::MapStore::open(argv[1]);
  cv::Mat image(480, 640, CV_8UC1);
  cv::randu(image, 0, 255);
  const auto features = ffi::vision::OrbExtractor().detectAndCompute(image);
  const ffi::toolkit::KeyframeSelector selector;
  const auto world = ffi::sim::loadWorldFromString(
      "textures: {g: {kind: plain}}\nwalls: [{from: [0, 2], to: [5, 2], texture: g}]\nteach_path: [[0, 0], [3, 0]]\n");
  std::printf("consumer linked ffi-vtr %s: map has %zu segment(s); ORB found %zu features; min_inliers %d\n",
              ffi::kSoftwareVersion, map.segments().size(), features.size(), selector.config().min_inliers);
  return map.segments().size() == 1 && !features.empty() && world.walls.size() == 1 ? 0 : 1;
}
