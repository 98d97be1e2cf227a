// RowChecksum: a 64-bit FNV-1a hash of one stored row (its table name, then every value, key
// columns included), kept in the row's `checksum` column. SQLite checks only the file's
// structure; this catches a changed byte inside a stored number, text or blob, and a row copied
// under another key or into another table.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ratslam::store {

//! 64-bit FNV-1a of `bytes` bytes at `data`, continuing from `hash` (default: FNV's offset
//! basis, i.e. a fresh hash).
std::uint64_t fnv1a_64(const void* data, std::size_t bytes,
                       std::uint64_t hash = 14695981039346656037ULL);

class RowChecksum {
 public:
  //! Starts a row of `table`.
  explicit RowChecksum(const std::string& table);

  // Each value is hashed with a tag byte for its kind, and text and blobs with their length, so
  // no two different rows give the same byte stream. A double is hashed as SQLite gives it back:
  // NaN as NULL (SQLite stores NaN as NULL) and -0.0 as 0.0 (stored as the integer 0).
  RowChecksum& add(std::int64_t value);
  RowChecksum& add(double value);
  RowChecksum& add(const std::string& text);
  RowChecksum& add_blob(const std::uint8_t* data, std::size_t bytes);
  RowChecksum& add_blob(const std::vector<std::uint8_t>& bytes) {
    return add_blob(bytes.data(), bytes.size());
  }
  RowChecksum& add_null();

  //! The hash as SQLite's signed 64-bit INTEGER (the same bits).
  std::int64_t value() const;

 private:
  void feed(const void* data, std::size_t bytes);
  void feed_u64(std::uint64_t v);
  std::uint64_t hash_;
};

}  // namespace ratslam::store
