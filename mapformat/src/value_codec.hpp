#pragma once
// Encodings shared by both stores: float blobs, camera intrinsics as JSON, the meta key/value table,
// identities and timestamps.

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ffi/mapformat/session_records.hpp"
#include "sqlite_database.hpp"

namespace ffi::mapformat::detail {

// Little-endian IEEE float32 array (the machines we target are little-endian; checked at compile time).
std::vector<std::uint8_t> floatsToBlob(std::span<const float> values);
// Decodes a float32 blob of exactly `count` values; throws BadBlob naming `what` otherwise.
std::vector<float> blobToFloats(const Database& db, const std::vector<std::uint8_t>& blob, std::size_t count,
                                const std::string& what);

std::string intrinsicsToJson(const CameraIntrinsics& camera);
CameraIntrinsics intrinsicsFromJson(const Database& db, const std::string& json);

using MetaValues = std::map<std::string, std::string>;
void writeMeta(Database& db, const MetaValues& values);  // insert or replace
MetaValues readMeta(Database& db);
// The value of a required key; throws MissingTable (a missing key is a damaged file).
const std::string& requireMeta(const Database& db, const MetaValues& meta, const std::string& key);

// A required integer value; throws BadValue when the text is not an integer.
int requireIntMeta(const Database& db, const MetaValues& meta, const std::string& key);

std::string utcNow();       // ISO 8601 with seconds, e.g. 2026-12-12T16:00:00Z
std::string randomHexId();  // 128 random bits as 32 hex digits

void requireFinite(const Database& db, double value, const char* what);

}  // namespace ffi::mapformat::detail
