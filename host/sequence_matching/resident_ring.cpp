// The sequence search's resident ring: its size and the machine's bound on it.
#include "sequence_matching/resident_ring.hpp"

#include <unistd.h>

#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace ratslam::sequence_matching {
namespace {

std::string gigabytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f GB", static_cast<double>(bytes) / 1e9);
  return text;
}

}  // namespace

std::uint64_t resident_ring_bytes(int length, std::size_t entries) {
  const auto columns = static_cast<std::uint64_t>(length > 0 ? length : 0);
  const std::uint64_t per_column = static_cast<std::uint64_t>(entries) * sizeof(float);
  if (columns != 0 && per_column > std::numeric_limits<std::uint64_t>::max() / columns)
    return std::numeric_limits<std::uint64_t>::max();
  return columns * per_column;
}

std::uint64_t resident_ring_limit_bytes() {
  static const std::uint64_t limit = [] {  // read once: online runs check every frame
    const long pages = sysconf(_SC_PHYS_PAGES);
    const long page_size = sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page_size <= 0) return std::uint64_t{0};
    return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page_size) / 2;
  }();
  return limit;
}

void check_resident_ring(int length, std::size_t entries, std::uint64_t limit_bytes) {
  const std::uint64_t bytes = resident_ring_bytes(length, entries);
  if (limit_bytes == 0 || bytes <= limit_bytes) return;
  throw std::invalid_argument(
      "sequence.length " + std::to_string(length) + " over " + std::to_string(entries) +
      " stored frames needs a resident ring of " + gigabytes(bytes) +
      " (L x frames x 4 bytes), more than the " + gigabytes(limit_bytes) +
      " allowed (half of this machine's memory): use a shorter sequence.length or fewer frames");
}

}  // namespace ratslam::sequence_matching
