#include "io/sqlite_database.hpp"

#include <sqlite3.h>

#include <cmath>
#include <limits>
#include <utility>

namespace ratslam {
namespace {

// "file:<path>?immutable=1", the path percent-escaped where a URI would misread it.
std::string immutable_uri(const std::string& path) {
  std::string uri = "file:";
  // A relative path stays relative; "//" at the start would be read as an authority.
  if (path.compare(0, 2, "//") == 0) uri += "/";
  for (const char c : path) {
    if (c == '%')
      uri += "%25";
    else if (c == '?')
      uri += "%3f";
    else if (c == '#')
      uri += "%23";
    else
      uri += c;
  }
  return uri + "?immutable=1";
}

}  // namespace

// ---- SqliteError ----

bool SqliteError::is_damaged() const { return (code_ & 0xff) == SQLITE_CORRUPT; }

std::string SqliteError::reason() const { return sqlite3_errstr(code_); }

// ---- SqliteDatabase ----

SqliteDatabase::SqliteDatabase(const std::string& path, Mode mode) : path_(path) {
  int flags = SQLITE_OPEN_NOMUTEX;
  switch (mode) {
    case Mode::kReadOnly:
      flags |= SQLITE_OPEN_READONLY;
      break;
    case Mode::kReadWrite:
      flags |= SQLITE_OPEN_READWRITE;
      break;
    case Mode::kCreate:
      flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
    case Mode::kImmutable:
      flags |= SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
      break;
  }
  const std::string name = mode == Mode::kImmutable ? immutable_uri(path) : path;
  const int code = sqlite3_open_v2(name.c_str(), &db_, flags, nullptr);
  if (code != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(code);
    sqlite3_close(db_);
    db_ = nullptr;
    throw SqliteError(path + ": cannot open: " + message, code);
  }
  sqlite3_extended_result_codes(db_, 1);
  // A concurrent reader (ratslam localise while a run saves) waits briefly instead of failing.
  sqlite3_busy_timeout(db_, 5000);
}

SqliteDatabase::SqliteDatabase(SqliteDatabase&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), path_(std::move(other.path_)) {}

SqliteDatabase::~SqliteDatabase() {
  if (db_) sqlite3_close_v2(db_);
}

std::string SqliteDatabase::describe(const std::string& what) const {
  return path_ + ": " + what + ": " + sqlite3_errmsg(db_);
}

void SqliteDatabase::exec(const std::string& sql) {
  char* error = nullptr;
  const int code = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error);
  if (code != SQLITE_OK) {
    const std::string message = error ? error : sqlite3_errstr(code);
    sqlite3_free(error);
    throw SqliteError(path_ + ": " + message + " (in: " + sql.substr(0, 60) + ")", code);
  }
}

SqliteStatement SqliteDatabase::prepare(const std::string& sql) const {
  return SqliteStatement(*this, sql);
}

std::int64_t SqliteDatabase::query_int(const std::string& sql) const {
  SqliteStatement statement = prepare(sql);
  if (!statement.step()) throw SqliteError(path_ + ": '" + sql + "' returned no row", SQLITE_ERROR);
  return statement.column_int(0);
}

// ---- SqliteStatement ----

SqliteStatement::SqliteStatement(const SqliteDatabase& db, const std::string& sql)
    : db_(&db), sql_(sql) {
  check(sqlite3_prepare_v2(db.handle(), sql.c_str(), static_cast<int>(sql.size()), &statement_,
                           nullptr),
        "cannot prepare");
}

SqliteStatement::SqliteStatement(SqliteStatement&& other) noexcept
    : db_(other.db_),
      statement_(std::exchange(other.statement_, nullptr)),
      sql_(std::move(other.sql_)) {}

SqliteStatement::~SqliteStatement() { sqlite3_finalize(statement_); }

void SqliteStatement::check(int code, const char* what) const {
  if (code == SQLITE_OK || code == SQLITE_ROW || code == SQLITE_DONE) return;
  throw SqliteError(db_->describe(std::string(what) + " '" + sql_.substr(0, 60) + "'"), code);
}

SqliteStatement& SqliteStatement::bind(int index, std::int64_t value) {
  check(sqlite3_bind_int64(statement_, index, value), "cannot bind an integer in");
  return *this;
}

SqliteStatement& SqliteStatement::bind(int index, double value) {
  check(sqlite3_bind_double(statement_, index, value), "cannot bind a number in");
  return *this;
}

SqliteStatement& SqliteStatement::bind(int index, const std::string& value) {
  check(sqlite3_bind_text(statement_, index, value.data(), static_cast<int>(value.size()),
                          SQLITE_TRANSIENT),
        "cannot bind text in");
  return *this;
}

SqliteStatement& SqliteStatement::bind_blob(int index, const void* data, std::size_t bytes) {
  // A zero-length blob must still be a blob, not NULL: SQLite needs a non-null pointer for it.
  static const char kEmpty = 0;
  check(sqlite3_bind_blob64(statement_, index, bytes ? data : &kEmpty, bytes, SQLITE_TRANSIENT),
        "cannot bind a blob in");
  return *this;
}

SqliteStatement& SqliteStatement::bind_null(int index) {
  check(sqlite3_bind_null(statement_, index), "cannot bind NULL in");
  return *this;
}

bool SqliteStatement::step() {
  const int code = sqlite3_step(statement_);
  check(code, "cannot run");
  return code == SQLITE_ROW;
}

void SqliteStatement::run() {
  if (step()) throw SqliteError(db_->path() + ": '" + sql_ + "' returned rows", SQLITE_MISUSE);
  reset();
}

void SqliteStatement::reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

int SqliteStatement::columns() const { return sqlite3_column_count(statement_); }

bool SqliteStatement::is_null(int column) const {
  return sqlite3_column_type(statement_, column) == SQLITE_NULL;
}

std::int64_t SqliteStatement::column_int(int column) const {
  return sqlite3_column_int64(statement_, column);
}

double SqliteStatement::column_double(int column) const {
  if (is_null(column)) return std::numeric_limits<double>::quiet_NaN();
  return sqlite3_column_double(statement_, column);
}

std::string SqliteStatement::column_text(int column) const {
  const unsigned char* text = sqlite3_column_text(statement_, column);
  const int bytes = sqlite3_column_bytes(statement_, column);
  return text ? std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(bytes))
              : std::string();
}

std::vector<std::uint8_t> SqliteStatement::column_blob(int column) const {
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(statement_, column));
  const int bytes = sqlite3_column_bytes(statement_, column);
  return data ? std::vector<std::uint8_t>(data, data + bytes) : std::vector<std::uint8_t>();
}

// ---- SqliteTransaction ----

SqliteTransaction::SqliteTransaction(SqliteDatabase& db) : db_(db) { db_.exec("BEGIN IMMEDIATE"); }

SqliteTransaction::~SqliteTransaction() {
  if (!open_) return;
  try {
    db_.exec("ROLLBACK");
  } catch (...) {  // nothing more can be done in a destructor; SQLite rolls back on close
  }
}

void SqliteTransaction::commit() {
  db_.exec("COMMIT");
  open_ = false;
}

}  // namespace ratslam
