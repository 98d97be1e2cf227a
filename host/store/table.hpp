// Table<Row>: one map-store table described once, as its name and a list of columns, each a
// name, the field of the row struct it holds and its SQL constraint. The SQL type comes from the
// field's C++ type (std::int64_t INTEGER, double REAL, std::string TEXT, Blob BLOB), and every
// table ends in the `checksum` column (row_checksum.hpp). From that one list come the CREATE
// TABLE statement, the INSERT and the SELECT, and the binding and reading of a row with its
// checksum, so a column cannot be written in one order and read in another.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "io/sqlite_database.hpp"
#include "store/row_io.hpp"

namespace ratslam::store {

using Blob = std::vector<std::uint8_t>;

//! Column constraints other than the default "NOT NULL".
inline constexpr const char* kPrimaryKey = "PRIMARY KEY";
inline constexpr const char* kNullable = "";

template <class Row>
class Table {
 public:
  using Field = std::variant<std::int64_t Row::*, double Row::*, std::string Row::*, Blob Row::*>;
  struct Column {
    const char* name;
    Field field;
    const char* constraint = "NOT NULL";  //!< SQL after the type
  };
  //! table_constraint: SQL after the columns inside the parentheses ("PRIMARY KEY(a, b)");
  //! options: after them ("WITHOUT ROWID").
  Table(std::string name, std::vector<Column> columns, std::string table_constraint = "",
        std::string options = "")
      : name_(std::move(name)),
        columns_(std::move(columns)),
        table_constraint_(std::move(table_constraint)),
        options_(std::move(options)) {}

  const std::string& name() const { return name_; }

  //! "CREATE TABLE name(col TYPE CONSTRAINT, ..., checksum INTEGER NOT NULL[, constraint])
  //! [options]", one line.
  std::string create_sql() const {
    std::string sql = "CREATE TABLE " + name_ + "(";
    for (const Column& c : columns_) {
      sql += c.name;
      sql += ' ';
      sql += sql_type(c.field);
      if (*c.constraint) sql += std::string(" ") + c.constraint;
      sql += ", ";
    }
    sql += "checksum INTEGER NOT NULL";
    if (!table_constraint_.empty()) sql += ", " + table_constraint_;
    sql += ")";
    if (!options_.empty()) sql += " " + options_;
    return sql;
  }

  //! "INSERT [OR REPLACE] INTO name(cols..., checksum) VALUES(?, ...)"; insert() binds it.
  std::string insert_sql(bool or_replace = false) const {
    std::string sql = std::string("INSERT ") + (or_replace ? "OR REPLACE " : "") + "INTO " + name_ +
                      "(" + column_list() + ") VALUES(";
    for (std::size_t i = 0; i <= columns_.size(); ++i) sql += i ? ", ?" : "?";
    return sql + ")";
  }

  //! "SELECT cols..., checksum FROM name <tail>" (tail: "ORDER BY id", "WHERE id = 1", ...). The
  //! columns are named, so a store whose table lacks one fails to prepare (a named error) rather
  //! than reading past the row.
  std::string select_sql(const std::string& tail = "") const {
    return "SELECT " + column_list() + " FROM " + name_ + (tail.empty() ? "" : " " + tail);
  }

  //! Binds `row` and its checksum to a prepared insert_sql() and runs it.
  void insert(SqliteStatement& statement, const Row& row) const {
    RowWriter writer(statement, name_);
    for (const Column& c : columns_)
      std::visit([&](auto field) { write(writer, row.*field); }, c.field);
    writer.run();
  }

  //! The current row of a select_sql() statement; `reader` (made on that statement for this
  //! table) then holds its checksum, for RowReader::verify.
  Row read(RowReader& reader) const {
    Row row;
    for (const Column& c : columns_)
      std::visit([&](auto field) { read_value(reader, row.*field); }, c.field);
    return row;
  }

 private:
  static const char* sql_type(const Field& field) {
    static const char* const kTypes[] = {"INTEGER", "REAL", "TEXT", "BLOB"};
    return kTypes[field.index()];
  }
  std::string column_list() const {
    std::string list;
    for (const Column& c : columns_) list += std::string(c.name) + ", ";
    return list + "checksum";
  }
  static void write(RowWriter& w, std::int64_t v) { w.integer(v); }
  static void write(RowWriter& w, double v) { w.real(v); }
  static void write(RowWriter& w, const std::string& v) { w.text(v); }
  static void write(RowWriter& w, const Blob& v) { w.blob(v); }
  static void read_value(RowReader& r, std::int64_t& v) { v = r.integer(); }
  static void read_value(RowReader& r, double& v) { v = r.real(); }
  static void read_value(RowReader& r, std::string& v) { v = r.text(); }
  static void read_value(RowReader& r, Blob& v) { v = r.blob(); }

  std::string name_;
  std::vector<Column> columns_;
  std::string table_constraint_, options_;
};

}  // namespace ratslam::store
