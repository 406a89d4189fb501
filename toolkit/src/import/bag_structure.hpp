#pragma once
// A ROS 1 bag's record structure checked before rosbag reads it. rosbag trusts the length fields of a
// bag: a 35-byte file whose first record claims a 4 GB header makes rosbag::Bag::open allocate 4 GB
// (found by fuzzing ffi-map import-bag), and a chunk may claim any uncompressed size. This walks the
// top-level records of a version 2.0 bag (ROS wiki, "Bags/Format/2.0": each record is a 4-byte header
// length, the header's name=value fields, a 4-byte data length and the data) and refuses one whose
// lengths run past the end of the file, or a chunk claiming more than kMaxChunkBytes uncompressed
// (rosbag writes chunks of about 768 kB plus one message), naming the byte offset. Bags of format 1.2
// (before 2010) are refused; the records inside a chunk are left to rosbag (not checked here).
// No ROS dependency: plain file reading.

#include <cstdint>
#include <filesystem>
#include <stdexcept>

namespace ffi::toolkit {

inline constexpr std::uint64_t kMaxChunkBytes = 1ull << 30;  // 1 GiB uncompressed per chunk

struct BagStructureError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct BagStructure {
  std::uint64_t records = 0, chunks = 0;
};

// Throws BagStructureError ("byte N: what") on anything rosbag would over-allocate on or misread.
BagStructure checkBagStructure(const std::filesystem::path& bag);

}  // namespace ffi::toolkit
