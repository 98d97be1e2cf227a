#include "store/row_io.hpp"

#include "store/map_store.hpp"

namespace ratslam::store {

RowWriter& RowWriter::integer(std::int64_t v) {
  s_.bind(++index_, v);
  sum_.add(v);
  return *this;
}

RowWriter& RowWriter::real(double v) {
  s_.bind(++index_, v);  // SQLite stores NaN as NULL
  sum_.add(v);           // and RowChecksum hashes it as NULL
  return *this;
}

RowWriter& RowWriter::text(const std::string& v) {
  s_.bind(++index_, v);
  sum_.add(v);
  return *this;
}

RowWriter& RowWriter::blob(const std::vector<std::uint8_t>& v) {
  s_.bind_blob(++index_, v.data(), v.size());
  sum_.add_blob(v);
  return *this;
}

void RowWriter::run() {
  s_.bind(++index_, sum_.value());
  s_.run();
}

std::int64_t RowReader::integer() {
  const std::int64_t v = s_.column_int(index_++);
  sum_.add(v);
  return v;
}

double RowReader::real() {
  const double v = s_.column_double(index_++);
  sum_.add(v);
  return v;
}

std::string RowReader::text() {
  std::string v = s_.column_text(index_++);
  sum_.add(v);
  return v;
}

std::vector<std::uint8_t> RowReader::blob() {
  std::vector<std::uint8_t> v = s_.column_blob(index_++);
  sum_.add_blob(v);
  return v;
}

void RowReader::verify(const std::string& path, const std::string& row) const {
  if (s_.is_null(index_) || s_.column_int(index_) != sum_.value())
    throw MapStoreError(path + ": table " + table_ + ", " + row +
                        ": checksum mismatch (the stored data was changed or damaged)");
}

void RowReader::verify_numbered(const std::string& path, std::int64_t id, const char* what,
                                std::size_t expected) const {
  const std::string n = std::to_string(id);
  verify(path, "row " + n + " (" + what + " " + n + ")");
  if (id != static_cast<std::int64_t>(expected))
    throw MapStoreError(path + ": table " + table_ + " has row " + n + " where row " +
                        std::to_string(expected) + " belongs");
}

}  // namespace ratslam::store
