#include "value_codec.hpp"

#include <bit>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <random>

#include <nlohmann/json.hpp>

#include "ffi/mapformat/json_value.hpp"

namespace ffi::mapformat::detail {

static_assert(std::endian::native == std::endian::little, "blob encodings assume a little-endian machine");

std::vector<std::uint8_t> floatsToBlob(std::span<const float> values) {
  std::vector<std::uint8_t> blob(values.size_bytes());
  if (!values.empty()) std::memcpy(blob.data(), values.data(), values.size_bytes());
  return blob;
}

std::vector<float> blobToFloats(const Database& db, const std::vector<std::uint8_t>& blob, std::size_t count,
                                const std::string& what) {
  if (blob.size() != count * sizeof(float)) {
    throw MapFormatError(ErrorKind::BadBlob, db.path(),
                         what + " has " + std::to_string(blob.size()) + " bytes, expected " +
                             std::to_string(count * sizeof(float)) + " (" + std::to_string(count) + " float32)",
                         "the file is damaged or was written by a faulty tool; run `ffi-map check`");
  }
  std::vector<float> values(count);
  if (count) std::memcpy(values.data(), blob.data(), blob.size());
  return values;
}

std::string intrinsicsToJson(const CameraIntrinsics& c) {
  nlohmann::json j = {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy},
                      {"cx", c.cx},       {"cy", c.cy},         {"distortion", c.distortion}};
  return j.dump();
}

CameraIntrinsics intrinsicsFromJson(const Database& db, const std::string& json) {
  try {
    const auto j = nlohmann::json::parse(json);
    CameraIntrinsics c;
    for (const char* side : {"width", "height"}) {
      if (!jsonValueAs<int>(j.at(side))) {
        throw MapFormatError(ErrorKind::BadValue, db.path(), std::string("meta 'camera_intrinsics': ") + side + " " + j.at(side).dump() + " is not a whole number of pixels",
                             "the file was edited by hand or written by a faulty tool");
      }
    }
    c.width = *jsonValueAs<int>(j.at("width"));
    c.height = *jsonValueAs<int>(j.at("height"));
    c.fx = j.at("fx").get<double>();
    c.fy = j.at("fy").get<double>();
    c.cx = j.at("cx").get<double>();
    c.cy = j.at("cy").get<double>();
    c.distortion = j.value("distortion", std::vector<double>{});
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw MapFormatError(ErrorKind::BadValue, db.path(), std::string("meta 'camera_intrinsics' is not valid: ") + e.what(),
                         "the file was edited by hand or written by a faulty tool");
  }
}

void writeMeta(Database& db, const MetaValues& values) {
  Statement st(db, "INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)");
  for (const auto& [key, value] : values) {
    st.bind(1, key).bind(2, value);
    st.run();
  }
}

MetaValues readMeta(Database& db) {
  Statement st(db, "SELECT key, value FROM meta");
  MetaValues values;
  while (st.step()) values[st.text(0)] = st.text(1);
  return values;
}

const std::string& requireMeta(const Database& db, const MetaValues& meta, const std::string& key) {
  const auto it = meta.find(key);
  if (it == meta.end()) {
    throw MapFormatError(ErrorKind::MissingTable, db.path(), "meta key '" + key + "' is missing",
                         "the file is incomplete or was edited by hand");
  }
  return it->second;
}

int requireIntMeta(const Database& db, const MetaValues& meta, const std::string& key) {
  const std::string& text = requireMeta(db, meta, key);
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) {
    throw MapFormatError(ErrorKind::BadValue, db.path(), "meta '" + key + "' is '" + text + "', not an integer",
                         "the file was edited by hand or written by a faulty tool");
  }
  return value;
}

std::string utcNow() {
  const auto now = std::chrono::floor<std::chrono::seconds>(std::chrono::system_clock::now());
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::string randomHexId() {
  std::random_device device;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id;
  for (int i = 0; i < 4; ++i) {
    std::uint32_t word = device();
    for (int k = 0; k < 8; ++k, word >>= 4) id += kHex[word & 0xf];
  }
  return id;
}

void requireFinite(const Database& db, double value, const char* what) {
  if (!std::isfinite(value)) {
    throw MapFormatError(ErrorKind::InvalidArgument, db.path(), std::string("refusing to store non-finite ") + what,
                         "the caller produced NaN or infinity; fix the source of the value");
  }
}

}  // namespace ffi::mapformat::detail
