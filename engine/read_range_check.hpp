// Internal: the range check of the stores' range reads (SadTemplateStore::read and min_sads,
// GistStore::read), shared by every backend so that each refuses the same reads alike.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace ratslam::engine {

//! Throws std::out_of_range (naming `call`) unless entries first .. first + count - 1 exist in a
//! store of `size`.
inline void check_read_range(const char* store, std::size_t first, std::size_t count,
                             std::size_t size, const char* call = "read") {
  if (first > size || count > size - first)
    throw std::out_of_range(std::string(store) + "::" + call + ": entries " +
                            std::to_string(first) + " + " + std::to_string(count) +
                            " beyond size " + std::to_string(size));
}

}  // namespace ratslam::engine
