// Internal: the shared check of an index list given to a store's match_among (every backend
// throws the same message for the same bad list).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace ratslam::engine {

//! Throws std::invalid_argument unless indices[0, count) are strictly ascending and < size.
inline void check_index_list(const char* store, const std::uint32_t* indices, std::size_t count,
                             std::size_t size) {
  for (std::size_t i = 0; i < count; ++i) {
    if (indices[i] >= size)
      throw std::invalid_argument(std::string(store) + "::match_among: index " +
                                  std::to_string(indices[i]) + " beyond size " +
                                  std::to_string(size));
    if (i > 0 && indices[i] <= indices[i - 1])
      throw std::invalid_argument(std::string(store) + "::match_among: indices not strictly " +
                                  "ascending at position " + std::to_string(i) + " (" +
                                  std::to_string(indices[i - 1]) + ", " +
                                  std::to_string(indices[i]) + ")");
  }
}

}  // namespace ratslam::engine
