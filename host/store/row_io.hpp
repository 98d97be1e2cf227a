// RowWriter and RowReader: one stored row's values bound or read in column order, each value
// also fed to the row's checksum (row_checksum.hpp), so no caller handles a checksum itself.
// table.hpp drives them from a table's column description.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/sqlite_database.hpp"
#include "store/row_checksum.hpp"

namespace ratslam::store {

//! Binds one row's values in column order and checksums them; run() binds the checksum as the
//! last parameter and runs the statement. One RowWriter per row.
class RowWriter {
 public:
  RowWriter(SqliteStatement& statement, const std::string& table) : s_(statement), sum_(table) {}
  RowWriter& integer(std::int64_t v);
  //! NaN is bound as NULL, as SQLite would store it (and hashed as NULL).
  RowWriter& real(double v);
  RowWriter& text(const std::string& v);
  RowWriter& blob(const std::vector<std::uint8_t>& v);
  void run();

 private:
  SqliteStatement& s_;
  RowChecksum sum_;
  int index_ = 0;
};

//! Reads one row's columns in order, checksumming what it reads; verify() compares the next
//! column, the stored checksum. Every column before it must have been read.
class RowReader {
 public:
  RowReader(const SqliteStatement& statement, const std::string& table)
      : s_(statement), table_(table), sum_(table) {}
  std::int64_t integer();
  double real();  //!< NULL reads as NaN
  std::string text();
  std::vector<std::uint8_t> blob();

  //! Throws MapStoreError naming the file, the table and `row` when the stored checksum differs.
  void verify(const std::string& path, const std::string& row) const;
  //! For tables keyed 0, 1, 2, ...: verify() for row `id`, described as "row <id> (<what> <id>)",
  //! then that it is row `expected` of the table (a MapStoreError naming the gap otherwise).
  void verify_numbered(const std::string& path, std::int64_t id, const char* what,
                       std::size_t expected) const;

 private:
  const SqliteStatement& s_;
  std::string table_;
  RowChecksum sum_;
  int index_ = 0;
};

}  // namespace ratslam::store
