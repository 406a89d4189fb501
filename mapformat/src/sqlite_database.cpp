#include "sqlite_database.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>

namespace ffi::mapformat::detail {

namespace {

ErrorKind kindOf(int rc) {
  switch (rc & 0xff) {
    case SQLITE_CORRUPT: return ErrorKind::Corrupt;
    case SQLITE_NOTADB: return ErrorKind::NotSqlite;
    case SQLITE_CANTOPEN: return ErrorKind::NotFound;
    default: return ErrorKind::Io;
  }
}

std::string remedyFor(int rc) {
  switch (rc & 0xff) {
    case SQLITE_CORRUPT: return "the file is damaged; restore it from a copy, or run `ffi-map check` to see what is wrong";
    case SQLITE_NOTADB: return "the file is not an SQLite database; check the path";
    case SQLITE_BUSY: return "another process holds a lock on the file; stop it or wait";
    case SQLITE_READONLY: return "the file or its folder is read-only";
    case SQLITE_FULL: return "the disk is full";
    default: return {};
  }
}

// "file:/a%20b/map.ffimap?immutable=1": the path percent-encoded where a URI needs it.
std::string immutableUri(const std::filesystem::path& path) {
  std::error_code ec;
  const auto absolute = std::filesystem::absolute(path, ec);
  const std::string text = (ec ? path : absolute).string();
  std::string uri = "file:";
  for (const unsigned char c : text) {
    if (std::isalnum(c) || c == '/' || c == '.' || c == '_' || c == '-' || c == '~') {
      uri += static_cast<char>(c);
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      uri += hex;
    }
  }
  return uri + "?immutable=1";
}

}  // namespace

// ---------------------------------------------------------------------------------------------- Database

Database::Database(std::filesystem::path path, OpenMode mode) : path_(std::move(path)), db_(nullptr, sqlite3_close) {
  int flags = SQLITE_OPEN_NOMUTEX;
  switch (mode) {
    case OpenMode::ReadOnly: flags |= SQLITE_OPEN_READONLY; break;
    case OpenMode::ReadWrite: flags |= SQLITE_OPEN_READWRITE; break;
    case OpenMode::Create: flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE; break;
  }
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path_.c_str(), &raw, flags, nullptr);
  db_.reset(raw);
  if (rc != SQLITE_OK) fail(rc, "cannot open");
  sqlite3_extended_result_codes(raw, 1);
  sqlite3_busy_timeout(raw, 5000);
  // A file written in WAL mode needs its -shm (and -wal) beside it even to be read; on a read-only mount
  // or in someone else's folder they cannot be created and the first read fails ("attempt to write a
  // readonly database"). Nobody can be writing such a file here, so it is read as immutable instead.
  if (mode == OpenMode::ReadOnly && sqlite3_exec(raw, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr) != SQLITE_OK) {
    const int first = sqlite3_extended_errcode(raw);
    // Only where the -shm could not be made, and only when no writer left anything behind: a -journal
    // (a rollback to apply) or a non-empty -wal (commits not yet in the file) would be ignored by an
    // immutable read, which would then see old or torn data. A busy file is not read around either.
    std::error_code ec;
    const auto wal_bytes = std::filesystem::file_size(path_.string() + "-wal", ec);
    const bool pending_wal = !ec && wal_bytes > 0;
    const bool journal = std::filesystem::exists(path_.string() + "-journal", ec);
    const bool no_shm = ((first & 0xff) == SQLITE_READONLY && first != SQLITE_READONLY_ROLLBACK) || (first & 0xff) == SQLITE_CANTOPEN;
    if (!no_shm || pending_wal || journal) fail(first, "cannot read");
    sqlite3* immutable = nullptr;
    const int again = sqlite3_open_v2(immutableUri(path_).c_str(), &immutable, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI | SQLITE_OPEN_NOMUTEX, nullptr);
    if (again == SQLITE_OK && sqlite3_exec(immutable, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr) == SQLITE_OK) {
      db_.reset(immutable);
      sqlite3_extended_result_codes(immutable, 1);
    } else {
      sqlite3_close(immutable);
      fail(first, "cannot read");
    }
  }
}

void Database::fail(int rc, std::string_view what) const {
  std::string detail = db_ ? sqlite3_errmsg(db_.get()) : sqlite3_errstr(rc);
  throw MapFormatError(kindOf(rc), path_, std::string(what) + ": " + detail, remedyFor(rc));
}

void Database::exec(std::string_view sql) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db_.get(), std::string(sql).c_str(), nullptr, nullptr, &message);
  if (rc != SQLITE_OK) {
    std::string text = message ? message : sqlite3_errstr(rc);
    sqlite3_free(message);
    throw MapFormatError(kindOf(rc), path_, "SQL failed: " + text, remedyFor(rc));
  }
}

std::int64_t Database::lastInsertId() const { return sqlite3_last_insert_rowid(db_.get()); }
int Database::changes() const { return sqlite3_changes(db_.get()); }

int Database::userVersion() {
  Statement st(*this, "PRAGMA user_version");
  st.step();
  return st.integer(0);
}

std::int64_t Database::applicationId() {
  Statement st(*this, "PRAGMA application_id");
  st.step();
  return st.int64(0);
}

bool Database::hasTable(std::string_view table) {
  Statement st(*this, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?");
  st.bind(1, table);
  return st.step();
}

std::vector<std::string> Database::columns(std::string_view table) {
  Statement st(*this, "SELECT name FROM pragma_table_info(?)");
  st.bind(1, table);
  std::vector<std::string> names;
  while (st.step()) names.push_back(st.text(0));
  return names;
}

// --------------------------------------------------------------------------------------------- Statement

Statement::Statement(const Database& db, std::string_view sql) : db_(&db), stmt_(nullptr, sqlite3_finalize) {
  sqlite3_stmt* raw = nullptr;
  const int rc = sqlite3_prepare_v3(db.handle(), sql.data(), static_cast<int>(sql.size()), 0, &raw, nullptr);
  stmt_.reset(raw);
  if (rc != SQLITE_OK) fail(rc, "cannot prepare query");
}

void Statement::fail(int rc, std::string_view what) const { db_->fail(rc, what); }

void Statement::badValue(int col, std::string_view problem) const {
  std::string where = columnName(col);
  if (!row_label_.empty()) where += " of " + row_label_;
  throw MapFormatError(ErrorKind::BadValue, db_->path(), "column " + where + " " + std::string(problem),
                       "the file was written by a faulty tool or edited by hand; run `ffi-map check`");
}

Statement& Statement::bind(int index, std::int64_t value) {
  if (const int rc = sqlite3_bind_int64(stmt_.get(), index, value); rc != SQLITE_OK) fail(rc, "bind");
  return *this;
}

Statement& Statement::bind(int index, double value) {
  if (!std::isfinite(value)) {
    throw MapFormatError(ErrorKind::InvalidArgument, db_->path(),
                         "refusing to store a non-finite number (NaN or infinity) in parameter " +
                             std::to_string(index) + " of: " + sqlite3_sql(stmt_.get()));
  }
  if (const int rc = sqlite3_bind_double(stmt_.get(), index, value); rc != SQLITE_OK) fail(rc, "bind");
  return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
  const int rc = sqlite3_bind_text(stmt_.get(), index, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
  if (rc != SQLITE_OK) fail(rc, "bind");
  return *this;
}

Statement& Statement::bind(int index, std::span<const std::uint8_t> blob) {
  // A zero-length blob is still a blob, not NULL.
  static const std::uint8_t empty = 0;
  const void* data = blob.empty() ? &empty : blob.data();
  const int rc = sqlite3_bind_blob(stmt_.get(), index, data, static_cast<int>(blob.size()), SQLITE_TRANSIENT);
  if (rc != SQLITE_OK) fail(rc, "bind");
  return *this;
}

Statement& Statement::bindNull(int index) {
  if (const int rc = sqlite3_bind_null(stmt_.get(), index); rc != SQLITE_OK) fail(rc, "bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_.get());
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  // Keep the message, then reset so the statement can be used again after the caller handles the error.
  const std::string message = sqlite3_errmsg(db_->handle());
  sqlite3_reset(stmt_.get());
  throw MapFormatError(kindOf(rc), db_->path(), "query failed: " + message, remedyFor(rc));
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

void Statement::reset() {
  sqlite3_reset(stmt_.get());
  sqlite3_clear_bindings(stmt_.get());
}

bool Statement::isNull(int col) const { return sqlite3_column_type(stmt_.get(), col) == SQLITE_NULL; }

std::int64_t Statement::int64(int col) const {
  const int type = sqlite3_column_type(stmt_.get(), col);
  if (type == SQLITE_NULL) badValue(col, "is NULL where an integer is required");
  if (type != SQLITE_INTEGER) badValue(col, "holds a non-integer where an integer is required");
  return sqlite3_column_int64(stmt_.get(), col);
}

int Statement::integer(int col) const { return static_cast<int>(int64(col)); }

double Statement::real(int col) const {
  const int type = sqlite3_column_type(stmt_.get(), col);
  if (type == SQLITE_NULL) badValue(col, "is NULL (or NaN) where a number is required");
  if (type != SQLITE_FLOAT && type != SQLITE_INTEGER) badValue(col, "holds text or a blob where a number is required");
  const double value = sqlite3_column_double(stmt_.get(), col);
  if (!std::isfinite(value)) badValue(col, "is not a finite number");
  return value;
}

std::optional<double> Statement::optionalReal(int col) const {
  if (isNull(col)) return std::nullopt;
  return real(col);
}

std::string Statement::text(int col) const {
  const auto* data = sqlite3_column_text(stmt_.get(), col);
  if (!data) return {};
  return {reinterpret_cast<const char*>(data), static_cast<std::size_t>(sqlite3_column_bytes(stmt_.get(), col))};
}

std::vector<std::uint8_t> Statement::blob(int col) const {
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_.get(), col));
  const int bytes = sqlite3_column_bytes(stmt_.get(), col);
  if (!data || bytes <= 0) return {};
  return {data, data + bytes};
}

int Statement::blobBytes(int col) const { return sqlite3_column_bytes(stmt_.get(), col); }

std::string Statement::columnName(int col) const {
  const char* table = sqlite3_column_table_name(stmt_.get(), col);
  const char* name = sqlite3_column_name(stmt_.get(), col);
  std::string label = table ? std::string(table) + "." : std::string();
  return label + (name ? name : "?");
}

// ------------------------------------------------------------------------------------------- Transaction

Transaction::Transaction(Database& db) : db_(db) { db_.exec("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (open_) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  db_.exec("COMMIT");
  open_ = false;
}

Savepoint::Savepoint(Database& db) : db_(db) { db_.exec("SAVEPOINT ffi_edit"); }

Savepoint::~Savepoint() {
  if (open_) {
    sqlite3_exec(db_.handle(), "ROLLBACK TO ffi_edit", nullptr, nullptr, nullptr);
    sqlite3_exec(db_.handle(), "RELEASE ffi_edit", nullptr, nullptr, nullptr);
  }
}

void Savepoint::release() {
  db_.exec("RELEASE ffi_edit");
  open_ = false;
}

}  // namespace ffi::mapformat::detail
