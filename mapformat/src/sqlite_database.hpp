#pragma once
// Thin RAII layer over the SQLite C API, private to mapformat: no SQL leaves this library.
// Every failure becomes a MapFormatError naming the file.

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ffi/mapformat/errors.hpp"

namespace ffi::mapformat::detail {

class Database;

class Statement {
 public:
  Statement(const Database& db, std::string_view sql);

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, double value);  // refuses NaN and infinity
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, std::span<const std::uint8_t> blob);
  Statement& bindNull(int index);
  template <class T>
  Statement& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bindNull(index);
  }

  // Steps once: true when a row is available, false when done.
  bool step();
  // Steps to completion; for statements without result rows.
  void run();
  void reset();

  bool isNull(int col) const;
  std::int64_t int64(int col) const;  // refuses NULL and non-integers
  int integer(int col) const;
  double real(int col) const;         // refuses NULL, text, NaN
  std::optional<double> optionalReal(int col) const;
  std::string text(int col) const;
  std::vector<std::uint8_t> blob(int col) const;
  int blobBytes(int col) const;
  std::string columnName(int col) const;

  // What a bad-value message should say about where the value is ("keyframes.odom_x of row 12").
  void setRowLabel(std::string label) { row_label_ = std::move(label); }

 private:
  [[noreturn]] void fail(int rc, std::string_view what) const;
  [[noreturn]] void badValue(int col, std::string_view problem) const;

  const Database* db_;
  std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> stmt_;
  std::string row_label_;
};

enum class OpenMode { ReadOnly, ReadWrite, Create };

class Database {
 public:
  Database(std::filesystem::path path, OpenMode mode);

  void exec(std::string_view sql);  // one or more statements without parameters
  std::int64_t lastInsertId() const;
  int changes() const;
  sqlite3* handle() const { return db_.get(); }
  const std::filesystem::path& path() const { return path_; }

  int userVersion();
  std::int64_t applicationId();
  bool hasTable(std::string_view table);
  std::vector<std::string> columns(std::string_view table);

  [[noreturn]] void fail(int rc, std::string_view what) const;

 private:
  std::filesystem::path path_;
  std::unique_ptr<sqlite3, int (*)(sqlite3*)> db_;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back when destroyed without commit().
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

// SAVEPOINT ... RELEASE: nests inside an open transaction or starts one; rolled back when destroyed
// without release().
class Savepoint {
 public:
  explicit Savepoint(Database& db);
  ~Savepoint();
  Savepoint(const Savepoint&) = delete;
  Savepoint& operator=(const Savepoint&) = delete;
  void release();

 private:
  Database& db_;
  bool open_ = true;
};

}  // namespace ffi::mapformat::detail
