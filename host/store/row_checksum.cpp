#include "store/row_checksum.hpp"

#include <cmath>
#include <cstring>

namespace ratslam::store {
namespace {

// FNV-1a, 64-bit (offset basis and prime from the FNV specification).
constexpr std::uint64_t kFnvOffsetBasis = 14695981039346656037ULL;
constexpr std::uint64_t kFnvPrime = 1099511628211ULL;

enum Tag : std::uint8_t { kNull = 0, kInteger = 1, kReal = 2, kText = 3, kBlob = 4 };

}  // namespace

RowChecksum::RowChecksum(const std::string& table) : hash_(kFnvOffsetBasis) { add(table); }

std::uint64_t fnv1a_64(const void* data, std::size_t bytes, std::uint64_t hash) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < bytes; ++i) {
    hash ^= p[i];
    hash *= kFnvPrime;
  }
  return hash;
}

void RowChecksum::feed(const void* data, std::size_t bytes) {
  hash_ = fnv1a_64(data, bytes, hash_);
}

void RowChecksum::feed_u64(std::uint64_t v) {
  // Byte by byte, least significant first: the same hash on any host.
  for (int i = 0; i < 8; ++i) {
    const std::uint8_t b = static_cast<std::uint8_t>(v >> (8 * i));
    feed(&b, 1);
  }
}

RowChecksum& RowChecksum::add(std::int64_t value) {
  const std::uint8_t tag = kInteger;
  feed(&tag, 1);
  feed_u64(static_cast<std::uint64_t>(value));
  return *this;
}

RowChecksum& RowChecksum::add(double value) {
  if (std::isnan(value)) return add_null();
  if (value == 0.0) value = 0.0;  // -0.0 comes back from SQLite as 0.0
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  const std::uint8_t tag = kReal;
  feed(&tag, 1);
  feed_u64(bits);
  return *this;
}

RowChecksum& RowChecksum::add(const std::string& text) {
  const std::uint8_t tag = kText;
  feed(&tag, 1);
  feed_u64(text.size());
  feed(text.data(), text.size());
  return *this;
}

RowChecksum& RowChecksum::add_blob(const std::uint8_t* data, std::size_t bytes) {
  const std::uint8_t tag = kBlob;
  feed(&tag, 1);
  feed_u64(bytes);
  feed(data, bytes);
  return *this;
}

RowChecksum& RowChecksum::add_null() {
  const std::uint8_t tag = kNull;
  feed(&tag, 1);
  return *this;
}

std::int64_t RowChecksum::value() const {
  std::int64_t v = 0;
  std::memcpy(&v, &hash_, sizeof v);
  return v;
}

}  // namespace ratslam::store
