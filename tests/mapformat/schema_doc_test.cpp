// docs/map-format.md documents exactly the tables, columns and meta keys the code creates.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>

#include "ffi/mapformat/map_store.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "fixtures.hpp"
#include "temp_dir.hpp"

#include <sqlite3.h>

using namespace ffi::mapformat;
using ffi::test::TempDir;

namespace {

using Names = std::map<std::string, std::set<std::string>>;  // table -> columns ("meta keys" -> keys)

std::vector<std::string> queryColumn(const std::filesystem::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  std::vector<std::string> out;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK) {
    while (sqlite3_step(st) == SQLITE_ROW) out.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)));
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

Names schemaOf(const std::filesystem::path& file) {
  Names names;
  for (const auto& table : queryColumn(file, "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'")) {
    for (const auto& column : queryColumn(file, "SELECT name FROM pragma_table_info('" + table + "')")) {
      names[table].insert(column);
    }
  }
  for (const auto& key : queryColumn(file, "SELECT key FROM meta")) names["meta keys"].insert(key);
  return names;
}

// Reads "## Session file" / "## Map file" sections, their "### Table `name`" and "### Meta keys"
// headings, and the first `code` cell of each table row under them.
std::map<std::string, Names> documented(const std::filesystem::path& doc) {
  std::ifstream in(doc);
  std::map<std::string, Names> out;
  std::string line, kind, table;
  const auto firstCode = [](const std::string& text) -> std::string {
    const auto a = text.find('`');
    const auto b = a == std::string::npos ? a : text.find('`', a + 1);
    return b == std::string::npos ? std::string() : text.substr(a + 1, b - a - 1);
  };
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) {
      kind = line.find("Session file") != std::string::npos ? "session"
             : line.find("Map file") != std::string::npos   ? "map"
                                                            : "";
      table.clear();
    } else if (line.rfind("### ", 0) == 0) {
      table = line.find("Meta keys") != std::string::npos ? "meta keys" : firstCode(line);
    } else if (!kind.empty() && !table.empty() && line.rfind("| `", 0) == 0) {
      out[kind][table].insert(firstCode(line));
    }
  }
  return out;
}

void compare(const Names& actual, const Names& doc, const std::string& kind) {
  for (const auto& [table, columns] : actual) {
    ASSERT_TRUE(doc.count(table)) << kind << " table '" << table << "' is not documented in docs/map-format.md";
    for (const auto& column : columns) {
      EXPECT_TRUE(doc.at(table).count(column)) << kind << " " << table << "." << column << " is not documented";
    }
  }
  for (const auto& [table, columns] : doc) {
    ASSERT_TRUE(actual.count(table)) << "docs/map-format.md documents " << kind << " table '" << table << "' that the code does not create";
    for (const auto& column : columns) {
      EXPECT_TRUE(actual.at(table).count(column)) << "docs/map-format.md documents " << kind << " " << table << "." << column << " that does not exist";
    }
  }
}

}  // namespace

TEST(MapFormatDocs, EveryTableColumnAndMetaKeyIsDocumented) {
  TempDir dir;
  { SessionWriter writer(dir / "s.ffisession", ffi::test::sampleSessionInfo()); }
  { MapStore::create(dir / "m.ffimap", ffi::test::sampleMapInfo()); }
  const auto doc = documented(std::filesystem::path(FFI_SOURCE_DIR) / "docs" / "map-format.md");
  ASSERT_TRUE(doc.count("session")) << "docs/map-format.md has no '## Session file' section";
  ASSERT_TRUE(doc.count("map")) << "docs/map-format.md has no '## Map file' section";
  compare(schemaOf(dir / "s.ffisession"), doc.at("session"), "session");
  compare(schemaOf(dir / "m.ffimap"), doc.at("map"), "map");
}
