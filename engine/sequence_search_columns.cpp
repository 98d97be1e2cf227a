// SequenceSearch's columns from a store (sequence_search.hpp), the host way: the store's
// distances come to the host, are converted to distances and pushed. Reference and cpu use it
// as it is (their stores and columns are host memory); vulkan overrides it for its own stores.
// Part of ratslam_engine_vulkan, as kernel_params.cpp, so the Vulkan library links alone.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "column_check.hpp"
#include "ratslam/engine/sequence_search.hpp"

namespace ratslam::engine {

void check_column_source(std::size_t n, std::size_t stored) {
  if (n == 0 || n > stored)
    throw std::invalid_argument("SequenceSearch: a column of " + std::to_string(n) +
                                " entries from a store of " + std::to_string(stored));
}

void check_distance_entries(const std::size_t* entries, std::size_t count, std::size_t columns,
                            std::size_t n) {
  if (columns == 0) throw std::logic_error("SequenceSearch::newest_distances: no column pushed");
  for (std::size_t k = 0; k < count; ++k)
    if (entries[k] >= n)
      throw std::out_of_range("SequenceSearch::newest_distances: entry " +
                              std::to_string(entries[k]) + " of " + std::to_string(n));
}

void SequenceSearch::push_sad_column(SadTemplateStore& store, const std::uint8_t* query,
                                     std::size_t n, double scale) {
  check_column_source(n, store.size());
  std::vector<std::uint32_t> sad(store.size());
  store.similarity(query, 1, sad.data());
  std::vector<float> distances(n);
  for (std::size_t i = 0; i < n; ++i) distances[i] = static_cast<float>(sad[i] * scale);
  push_column(distances.data(), n);
}

void SequenceSearch::push_gist_column(GistStore& store, const float* query, std::size_t n) {
  check_column_source(n, store.size());
  std::vector<float> squared;
  store.match(query, &squared);
  for (std::size_t i = 0; i < n; ++i) squared[i] = std::sqrt(std::max(0.0f, squared[i]));
  push_column(squared.data(), n);
}

}  // namespace ratslam::engine
