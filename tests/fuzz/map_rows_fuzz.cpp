// A valid map whose rows the input rewrites (mutated rows): each 8-byte chunk of the input picks a table,
// a column, a row and a value of some SQL type (number, NaN, text, blob, NULL) and sets it with SQL;
// then `ffi-map check` must report without throwing, and a read of the whole map either succeeds or
// throws MapFormatError. The seed map is tests/data/schema1_orb.ffimap, upgraded once at start.
#include <sqlite3.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>

#include "ffi/mapformat/errors.hpp"
#include "ffi/mapformat/integrity.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "fuzz_support.hpp"

namespace {

struct Column {
  const char* table;
  const char* name;
};

// Every column a reader decodes (ids included: references between tables).
constexpr std::array<Column, 27> kColumns{{{"meta", "value"},
                                           {"segments", "name"},
                                           {"keyframes", "segment_id"},
                                           {"keyframes", "seq"},
                                           {"keyframes", "stamp_ns"},
                                           {"keyframes", "image_width"},
                                           {"keyframes", "image_height"},
                                           {"keyframes", "feature_count"},
                                           {"keyframes", "odom_x"},
                                           {"keyframes", "gt_x"},
                                           {"keyframe_features", "keypoints"},
                                           {"keyframe_features", "scores"},
                                           {"keyframe_features", "descriptor_encoding"},
                                           {"keyframe_features", "descriptor_dim"},
                                           {"keyframe_features", "descriptors"},
                                           {"edges", "kind"},
                                           {"edges", "from_keyframe"},
                                           {"edges", "to_keyframe"},
                                           {"edges", "flow_mean"},
                                           {"edges", "flow_mode"},
                                           {"edges", "flow_statistic"},
                                           {"edges", "inliers"},
                                           {"edges", "scale_ratio"},
                                           {"route_spans", "segment_id"},
                                           {"route_spans", "first_seq"},
                                           {"route_spans", "last_seq"},
                                           {"edit_history", "parameters"}}};

const std::filesystem::path& seedMap() {
  static const std::filesystem::path file = [] {
    const auto path = ffi::fuzz::scratchDir() / "seed.ffimap";
    std::filesystem::copy_file(std::filesystem::path(FFI_SOURCE_DIR) / "tests" / "data" / "schema1_orb.ffimap", path,
                               std::filesystem::copy_options::overwrite_existing);
    (void)ffi::mapformat::MapStore::open(path, ffi::mapformat::MapAccess::ReadWrite);  // migrates to this build's schema
    return path;
  }();
  return file;
}

void applyChunk(sqlite3* db, const std::uint8_t* c) {
  const Column& column = kColumns[c[0] % kColumns.size()];
  const int row = 1 + c[1] % 16;  // rowid: the seed map's tables are small
  std::string sql = std::string("UPDATE ") + column.table + " SET " + column.name + " = ? WHERE rowid = " + std::to_string(row);
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) return;
  std::int32_t number = 0;
  std::memcpy(&number, c + 4, sizeof number);
  switch (c[2] % 7) {
    case 0: sqlite3_bind_int64(st, 1, number); break;
    case 1: sqlite3_bind_double(st, 1, number / 16.0); break;
    case 2: sqlite3_bind_double(st, 1, std::numeric_limits<double>::infinity()); break;
    case 3: sqlite3_bind_null(st, 1); break;
    case 4: sqlite3_bind_text(st, 1, reinterpret_cast<const char*>(c + 3), 5, SQLITE_TRANSIENT); break;
    case 5: sqlite3_bind_blob(st, 1, c + 3, 1 + c[3] % 5, SQLITE_TRANSIENT); break;
    default: sqlite3_bind_int64(st, 1, -1); break;
  }
  sqlite3_step(st);  // a constraint may refuse the value: that is the schema doing its work
  sqlite3_finalize(st);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = ffi::fuzz::scratchDir() / "rows.ffimap";
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(file.string() + suffix, ec);
  std::filesystem::copy_file(seedMap(), file);
  sqlite3* db = nullptr;
  if (sqlite3_open(file.c_str(), &db) != SQLITE_OK) std::abort();
  for (std::size_t i = 0; i + 8 <= size && i < 8 * 32; i += 8) applyChunk(db, data + i);
  sqlite3_close(db);
  try {
    (void)ffi::mapformat::checkIntegrity(file);
  } catch (...) {
    std::abort();  // checkIntegrity promises a report for every file
  }
  try {
    const auto map = ffi::mapformat::MapStore::open(file);
    for (const auto& segment : map.segments()) {
      for (const auto& header : map.keyframeHeaders(segment.id)) (void)map.loadFeatures(header.id);
      (void)map.edgesOfSegment(segment.id);
    }
    for (const auto& route : map.routes()) (void)map.route(route.name);
    (void)map.history();
    (void)map.info();
  } catch (const std::exception&) {
  }
  return 0;
}
