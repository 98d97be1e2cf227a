// SqliteDatabase, SqliteStatement, SqliteTransaction: a small RAII layer over SQLite's C API for
// the map store and the ROS 2 bag reader (in io, the lower of the two layers). Every failure
// throws SqliteError naming the database file and SQLite's message, so no caller checks a result
// code.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace ratslam {

//! A failed SQLite call; what() names the file, what was attempted and SQLite's message.
class SqliteError : public std::runtime_error {
 public:
  SqliteError(const std::string& message, int code) : std::runtime_error(message), code_(code) {}
  //! SQLite's (extended) result code, e.g. SQLITE_NOTADB, SQLITE_CORRUPT.
  int code() const { return code_; }
  //! True for SQLITE_CORRUPT (and its extended codes): the file is damaged or truncated.
  bool is_damaged() const;
  //! SQLite's own words for code(), without the file or statement ("database disk image is
  //! malformed").
  std::string reason() const;

 private:
  int code_;
};

class SqliteDatabase;

//! One prepared statement. Bind parameters are 1-based, columns 0-based (as in SQLite).
class SqliteStatement {
 public:
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;
  SqliteStatement(SqliteStatement&& other) noexcept;
  SqliteStatement& operator=(SqliteStatement&&) = delete;
  ~SqliteStatement();

  SqliteStatement& bind(int index, std::int64_t value);
  SqliteStatement& bind(int index, double value);
  SqliteStatement& bind(int index, const std::string& value);
  SqliteStatement& bind_blob(int index, const void* data, std::size_t bytes);
  SqliteStatement& bind_null(int index);

  //! Advances; true while a row is available.
  bool step();
  //! Runs a statement that returns no rows (throws if it does).
  void run();
  //! Clears the bindings and rewinds, ready to run again.
  void reset();

  bool is_null(int column) const;
  std::int64_t column_int(int column) const;
  double column_double(int column) const;  //!< NULL reads as NaN (SQLite stores NaN as NULL)
  std::string column_text(int column) const;
  std::vector<std::uint8_t> column_blob(int column) const;
  int columns() const;

 private:
  friend class SqliteDatabase;
  SqliteStatement(const SqliteDatabase& db, const std::string& sql);
  void check(int code, const char* what) const;

  const SqliteDatabase* db_;
  sqlite3_stmt* statement_ = nullptr;
  std::string sql_;
};

class SqliteDatabase {
 public:
  enum class Mode {
    kReadOnly,   //!< the file must exist
    kReadWrite,  //!< the file must exist
    kCreate,     //!< read-write, created if missing
    //! Read-only, and SQLite takes the file to be unchanging (its `immutable` URI parameter): no
    //! locks and no `-shm`/`-wal` files beside it. Only for a file that nothing is writing and
    //! that has no `-wal` file holding part of its content.
    kImmutable,
  };
  //! Opens `path`. Throws SqliteError naming the file if it cannot be opened.
  SqliteDatabase(const std::string& path, Mode mode);
  SqliteDatabase(const SqliteDatabase&) = delete;
  SqliteDatabase& operator=(const SqliteDatabase&) = delete;
  SqliteDatabase(SqliteDatabase&& other) noexcept;
  SqliteDatabase& operator=(SqliteDatabase&&) = delete;
  ~SqliteDatabase();

  //! Runs one or more statements that return no rows.
  void exec(const std::string& sql);
  SqliteStatement prepare(const std::string& sql) const;
  //! The single integer a query such as "PRAGMA user_version" returns.
  std::int64_t query_int(const std::string& sql) const;

  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }
  //! "<path>: <what>: <SQLite's message>" for the last failure on this connection.
  std::string describe(const std::string& what) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

//! BEGIN IMMEDIATE on construction; ROLLBACK on destruction unless commit() ran, so an exception
//! mid-way leaves the database as it was.
class SqliteTransaction {
 public:
  explicit SqliteTransaction(SqliteDatabase& db);
  SqliteTransaction(const SqliteTransaction&) = delete;
  SqliteTransaction& operator=(const SqliteTransaction&) = delete;
  ~SqliteTransaction();
  void commit();

 private:
  SqliteDatabase& db_;
  bool open_ = true;
};

}  // namespace ratslam
