#include "import/bag_structure.hpp"

#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace ffi::toolkit {

namespace {

std::uint32_t littleEndian32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 | static_cast<std::uint32_t>(p[2]) << 16 |
         static_cast<std::uint32_t>(p[3]) << 24;
}

}  // namespace

BagStructure checkBagStructure(const std::filesystem::path& bag) {
  std::ifstream in(bag, std::ios::binary);
  if (!in) throw BagStructureError("cannot be opened");
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(bag, ec);
  if (ec) throw BagStructureError("cannot tell its size (" + ec.message() + ")");
  const auto fail = [&](std::uint64_t at, const std::string& what) -> BagStructureError {
    return BagStructureError("byte " + std::to_string(at) + ": " + what);
  };
  const std::string_view magic = "#ROSBAG V2.0\n";
  std::string head(magic.size(), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  BagStructure out;
  if (head.rfind("#ROSBAG V", 0) == 0 && head != magic) {
    // Format 1.2 (before 2010) goes through rosbag's older reader, which nothing here has checked or fuzzed.
    throw BagStructureError("bag format " + head.substr(9, head.find('\n') == std::string::npos ? 3 : head.find('\n') - 9) +
                            ": only format 2.0 (every ROS 1 release since 2010) is imported");
  }
  if (!in || head != magic) throw BagStructureError("it does not start with \"#ROSBAG V2.0\", as a ROS 1 bag does");
  std::uint64_t at = magic.size();
  std::vector<unsigned char> header;
  while (at < size) {
    unsigned char length[4];
    if (size - at < 4 || !in.read(reinterpret_cast<char*>(length), 4)) throw fail(at, "a record's header length is cut short");
    const std::uint64_t header_len = littleEndian32(length);
    if (header_len > size - at - 4) throw fail(at, "a record's header of " + std::to_string(header_len) + " bytes runs past the end of the file");
    header.resize(header_len);
    if (header_len && !in.read(reinterpret_cast<char*>(header.data()), static_cast<std::streamsize>(header_len))) throw fail(at, "cannot read a record's header");
    // The header's fields: a 4-byte length, then name=value.
    std::string op, compression;
    std::optional<std::uint64_t> chunk_size;
    for (std::uint64_t f = 0; f < header_len;) {
      if (header_len - f < 4) throw fail(at, "a header field's length is cut short");
      const std::uint64_t field_len = littleEndian32(header.data() + f);
      f += 4;
      if (field_len > header_len - f) throw fail(at, "a header field of " + std::to_string(field_len) + " bytes runs past its header");
      const std::string_view field(reinterpret_cast<const char*>(header.data() + f), field_len);
      f += field_len;
      const auto eq = field.find('=');
      if (eq == std::string_view::npos) throw fail(at, "a header field without '='");
      const auto name = field.substr(0, eq), value = field.substr(eq + 1);
      if (name == "op") op = std::string(value);
      if (name == "compression") compression = std::string(value);
      if (name == "size" && value.size() == 4) chunk_size = littleEndian32(reinterpret_cast<const unsigned char*>(value.data()));
    }
    const std::uint64_t data_at = at + 4 + header_len;
    if (size - data_at < 4 || !in.read(reinterpret_cast<char*>(length), 4)) throw fail(data_at, "a record's data length is cut short");
    const std::uint64_t data_len = littleEndian32(length);
    if (data_len > size - data_at - 4) throw fail(data_at, "a record's data of " + std::to_string(data_len) + " bytes runs past the end of the file");
    if (op == std::string(1, '\x05')) {  // a chunk: its messages, compressed or not
      ++out.chunks;
      if (!chunk_size) throw fail(at, "a chunk without its size");
      if (*chunk_size > kMaxChunkBytes) throw fail(at, "a chunk claims " + std::to_string(*chunk_size) + " bytes uncompressed (more than 1 GiB)");
      if (compression == "none" && *chunk_size != data_len) throw fail(at, "an uncompressed chunk whose size differs from its data length");
    }
    ++out.records;
    at = data_at + 4 + data_len;
    in.seekg(static_cast<std::streamoff>(at));
  }
  return out;
}

}  // namespace ffi::toolkit
