// Internal: the checks every backend's SequenceSearch makes before push_column changes anything
// and before search runs (sequence_search.hpp), defined in kernel_params.cpp so that the Vulkan
// library, which links without the reference and cpu backends, shares it.
#pragma once

#include <cstddef>

namespace ratslam::engine {

//! Throws std::invalid_argument for n = 0 or a non-finite distance, naming its index.
void check_column(const float* distances, std::size_t n);
//! Throws std::logic_error unless all `length` columns are resident (search's precondition).
void check_search_ready(std::size_t columns, std::size_t length);
//! Throws std::invalid_argument unless 1 <= n <= stored (push_sad_column, push_gist_column);
//! defined in sequence_search_columns.cpp.
void check_column_source(std::size_t n, std::size_t stored);
//! newest_distances' checks: a column is resident (std::logic_error) and every entry < n
//! (std::out_of_range).
void check_distance_entries(const std::size_t* entries, std::size_t count, std::size_t columns,
                            std::size_t n);

}  // namespace ratslam::engine
