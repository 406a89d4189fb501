// A 10 000-keyframe map opens without reading its features: checked by counting blob reads and by the
// process's resident memory, not by timing (the time is printed for information only).

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

#include "ffi/mapformat/map_store.hpp"
#include "fixtures.hpp"
#include "temp_dir.hpp"

using namespace ffi::mapformat;
using ffi::test::TempDir;

namespace {

std::int64_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::int64_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * 4096;
}

}  // namespace

TEST(MapStoreLazy, TenThousandKeyframesOpenWithoutReadingFeatures) {
  TempDir dir;
  const auto file = dir / "long.ffimap";
  constexpr int kSegments = 10, kPerSegment = 1000, kFeatures = 100;
  std::int64_t feature_bytes_written = 0;
  {
    auto map = MapStore::create(file, ffi::test::sampleMapInfo());
    map.transaction([&] {
      for (int s = 0; s < kSegments; ++s) {
        const auto seg = map.addSegment({0, "segment-" + std::to_string(s), "", ""});
        for (int i = 0; i < kPerSegment; ++i) {
          Keyframe kf;
          kf.header.segment_id = seg;
          kf.header.seq = i;
          kf.header.odom = {0.3 * i, 0.0, 0.0};
          kf.features = ffi::test::sampleFeatures(kFeatures, static_cast<unsigned>(s * kPerSegment + i));
          feature_bytes_written += static_cast<std::int64_t>(kf.features.descriptors.size() + 12 * kFeatures);
          map.addKeyframe(kf);
        }
      }
    });
  }

  const std::int64_t rss_before = residentBytes();
  const auto t0 = std::chrono::steady_clock::now();
  auto map = MapStore::open(file);
  std::size_t headers = 0;
  for (const auto& segment : map.segments()) headers += map.keyframeHeaders(segment.id).size();
  const auto elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::int64_t rss_growth = residentBytes() - rss_before;

  std::printf("[ info ] opened %d keyframes (%.1f MB of features) and read all headers in %.3f s; RSS grew %.1f MB\n",
              kSegments * kPerSegment, feature_bytes_written / 1e6, elapsed, rss_growth / 1e6);
  EXPECT_EQ(map.keyframeCount(), kSegments * kPerSegment);
  EXPECT_EQ(headers, static_cast<std::size_t>(kSegments * kPerSegment));
  EXPECT_EQ(map.stats().feature_loads, 0);
  EXPECT_EQ(map.stats().feature_bytes, 0);
  EXPECT_EQ(map.stats().image_loads, 0);
  // Holding the features would take feature_bytes_written; the headers and SQLite's page cache take a few MB.
  EXPECT_LT(rss_growth, feature_bytes_written / 10);

  // Reading one keyframe reads exactly that keyframe's blobs.
  const auto some = map.keyframeHeaders(map.segment("segment-7")->id).at(500);
  const FeatureSet f = map.loadFeatures(some.id);
  EXPECT_EQ(f.keypoints.size(), static_cast<std::size_t>(kFeatures));
  EXPECT_EQ(map.stats().feature_loads, 1);
  EXPECT_EQ(map.stats().feature_bytes, static_cast<std::int64_t>(f.descriptors.size() + 12 * kFeatures));
}
