// Internal: the input check every backend's SequenceSearch::push_column makes before it changes
// anything (sequence_search.hpp), defined in kernel_params.cpp so that the Vulkan library, which
// links without the reference and cpu backends, shares it.
#pragma once

#include <cstddef>

namespace ratslam::engine {

//! Throws std::invalid_argument for n = 0 or a non-finite distance, naming its index.
void check_column(const float* distances, std::size_t n);

}  // namespace ratslam::engine
